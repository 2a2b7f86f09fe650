#pragma once
// Safe output: names, places and publication of the files fqcheck writes.
//
// * Names. Ids that become file names and report links (flight conditions, configurations,
//   blocks) follow one rule, `is_safe_id`; report folders named after an input file's stem
//   follow `is_safe_folder_name`.
// * Places. Every report file is composed from checked names and verified, after resolving
//   (weakly_canonical), to lie inside its output folder (`path_inside`); a violation is an
//   internal error (std::logic_error), unreachable through validated input.
// * Special files. An existing symlink, FIFO, device, socket or directory at an output path is
//   never replaced (`unreplaceable_kind`, checked again by the writers).
// * Publication. Single files are written to `.NAME.tmp.PID` in the target's directory,
//   fsynced, renamed over the target, and the directory is fsynced. A report folder is built
//   as `.fqcheck-tmp-NAME-PID/` beside it, fsynced, and exchanged with the old folder in one
//   step (renameat2 RENAME_EXCHANGE; where unsupported the old folder is renamed aside first
//   and restored on failure), so a crash leaves the old set or the new one. Temporaries of
//   runs whose PID is no longer alive are removed by the next write into that directory.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>

namespace fqcheck {

// ^[A-Za-z0-9][A-Za-z0-9_-]{0,63}$ and not a name reserved by the report set (README, index,
// case-insensitively). No dots: JUnit consumers split class names at dots.
bool is_safe_id(std::string_view id);
bool is_reserved_output_name(std::string_view id);  // README, index (any case)
// The rule in words, for messages.
extern const char* const kSafeIdRule;
// A readable rendering of untrusted text for messages: control characters and non-ASCII bytes
// as \xNN, at most 80 characters.
std::string printable(std::string_view text);

// A folder name taken from an input file's stem: 1-128 bytes, no leading '.', no '/', '\\'
// or control characters ("..", ".hidden" and "" are refused).
bool is_safe_folder_name(std::string_view name);

// base / relative, resolved (weakly_canonical), after verifying that it lies strictly inside
// the resolved base. Throws std::logic_error ("internal error: ...") otherwise.
std::filesystem::path path_inside(const std::filesystem::path& base,
                                  const std::filesystem::path& relative);

// "symlink", "directory", "FIFO", "device", "socket" or "special file" when something that
// must not be replaced by a regular file exists at `path` (not following a final symlink);
// empty when nothing or a regular file is there.
std::string unreplaceable_kind(const std::filesystem::path& path);

// Writes `content` to `path` atomically (see above). Creates missing parent directories;
// refuses an existing symlink/FIFO/device/socket/directory at `path`; removes stale
// temporaries in the directory first. Throws fqcheck::IoError (core/error.hpp) naming the
// path on failure; its own temporary is removed on every error path and on
// SIGINT/SIGTERM/SIGHUP. (AtomicFileStream with one write.)
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// The streaming form of write_file_atomically, for outputs too large to build in memory: the
// constructor checks and prepares as write_file_atomically does and opens `.NAME.tmp.PID`;
// stream() writes into it through a 64 KiB buffer; finish() flushes, fsyncs and closes it and
// returns its size in bytes; publish() (finishing first if needed) renames it over the target
// and fsyncs the directory. Without publish() the temporary is removed on destruction, so an
// exception between the two leaves the old target untouched. Errors: fqcheck::IoError.
class AtomicFileStream {
 public:
  explicit AtomicFileStream(const std::filesystem::path& target);
  ~AtomicFileStream();
  AtomicFileStream(const AtomicFileStream&) = delete;
  AtomicFileStream& operator=(const AtomicFileStream&) = delete;

  std::ostream& stream();
  std::uintmax_t finish();
  void publish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Publishes `files` (plain file names, each a safe name ending in ".md" or similar, no
// directories) as the folder `dir`, replacing an existing folder of that name as a whole
// (its old content is removed). `dir` must not be a symlink or a non-directory. Throws
// fqcheck::IoError on I/O failure (the temporary folder is removed; the old folder stays)
// and std::logic_error for a file name that is not a plain name inside `dir`.
void publish_folder_atomically(const std::filesystem::path& dir,
                               const std::map<std::string, std::string>& files);

// Removes, in `dir`, the temporaries of runs that are no longer alive: `.NAME.tmp.PID` files
// and `.fqcheck-tmp-NAME-PID` folders; a `.fqcheck-old-NAME-PID` folder (the old set of an
// interrupted fallback publication) is renamed back to NAME when NAME is missing, otherwise
// removed. Entries of live processes (including this one) are left alone. Errors are ignored.
void remove_stale_temporaries(const std::filesystem::path& dir);

}  // namespace fqcheck
