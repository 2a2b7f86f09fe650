#include "fqcheck/io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <system_error>
#include <utility>
#include <vector>

#include "fqcheck/core/error.hpp"

namespace fqcheck {

namespace fs = std::filesystem;

const char* const kSafeIdRule =
    "1 to 64 characters: letters, digits, '_' or '-', starting with a letter or digit (no dots, "
    "spaces or path separators), and not README or index";

namespace {

bool is_alnum(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
}
bool is_control(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7F;
}
std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

// A plain file name inside a folder being published: no separators, no leading dot (no ".",
// "..", hidden files or temporaries), no control characters.
bool is_plain_file_name(std::string_view name) {
  if (name.empty() || name.size() > 255 || name.front() == '.') return false;
  for (char c : name) {
    if (c == '/' || c == '\\' || is_control(c)) return false;
  }
  return true;
}

std::string errno_text(int e) {
  return std::error_code(e, std::generic_category()).message();
}

// ---- Liveness of the process that left a temporary --------------------------------------

std::optional<long> parse_pid(std::string_view digits) {
  if (digits.empty() || digits.size() > 10) return std::nullopt;
  long v = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + (c - '0');
  }
  if (v <= 0 || v > INT_MAX) return std::nullopt;
  return v;
}

bool process_alive(long pid) {
  if (pid == static_cast<long>(::getpid())) return true;
  if (::kill(static_cast<pid_t>(pid), 0) == 0) return true;
  return errno == EPERM;  // exists, owned by someone else
}

// ".fqcheck-tmp-NAME-PID" -> {NAME, PID} for the given prefix.
std::optional<std::pair<std::string, long>> parse_folder_temporary(std::string_view name,
                                                                   std::string_view prefix) {
  if (name.substr(0, prefix.size()) != prefix) return std::nullopt;
  const auto rest = name.substr(prefix.size());
  const auto dash = rest.rfind('-');
  if (dash == std::string_view::npos || dash == 0) return std::nullopt;
  const auto pid = parse_pid(rest.substr(dash + 1));
  if (!pid) return std::nullopt;
  return std::make_pair(std::string(rest.substr(0, dash)), *pid);
}

// ".NAME.tmp.PID" -> PID.
std::optional<long> parse_file_temporary(std::string_view name) {
  if (name.size() < 8 || name.front() != '.') return std::nullopt;
  const auto at = name.rfind(".tmp.");
  if (at == std::string_view::npos || at < 2) return std::nullopt;
  return parse_pid(name.substr(at + 5));
}

constexpr std::string_view kFolderTmpPrefix = ".fqcheck-tmp-";
constexpr std::string_view kFolderOldPrefix = ".fqcheck-old-";

std::string pid_text() {
  return fmt::format("{}", static_cast<long>(::getpid()));
}

// ---- Removing our own temporary files when the run is interrupted ----------------------
// A few slots (a streamed CSV and its sidecar are pending together); the handler removes every
// active one before the default action. Only async-signal-safe calls in the handler.

constexpr std::size_t kPendingSlots = 4;
char g_pending_tmp[kPendingSlots][PATH_MAX];
volatile std::sig_atomic_t g_pending_active[kPendingSlots] = {};
constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_pending_tmp_and_reraise(int sig) {
  for (std::size_t k = 0; k < kPendingSlots; ++k) {
    if (g_pending_active[k]) ::unlink(g_pending_tmp[k]);
    g_pending_active[k] = 0;
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// While alive, SIGINT/SIGTERM/SIGHUP remove the temporary file before the default action.
// Signals that were ignored (nohup) stay ignored. Instances nest (last in, first out). With
// every slot taken the file is still removed on every error path, only not on a signal.
class PendingTemporary {
 public:
  explicit PendingTemporary(const fs::path& tmp) {
    const std::string s = tmp.string();
    if (s.size() >= PATH_MAX) return;
    for (std::size_t k = 0; k < kPendingSlots; ++k) {
      if (g_pending_active[k]) continue;
      std::memcpy(g_pending_tmp[k], s.c_str(), s.size() + 1);
      g_pending_active[k] = 1;
      slot_ = k;
      break;
    }
    if (slot_ == kPendingSlots) return;
    for (std::size_t i = 0; i < std::size(kCleanupSignals); ++i) {
      struct sigaction now {};
      if (::sigaction(kCleanupSignals[i], nullptr, &old_[i]) != 0) continue;
      saved_[i] = true;
      if (old_[i].sa_handler == SIG_IGN) continue;
      now.sa_handler = remove_pending_tmp_and_reraise;
      sigemptyset(&now.sa_mask);
      ::sigaction(kCleanupSignals[i], &now, nullptr);
    }
  }
  ~PendingTemporary() {
    if (slot_ == kPendingSlots) return;
    g_pending_active[slot_] = 0;
    for (std::size_t i = 0; i < std::size(kCleanupSignals); ++i) {
      if (saved_[i]) ::sigaction(kCleanupSignals[i], &old_[i], nullptr);
    }
  }
  PendingTemporary(const PendingTemporary&) = delete;
  PendingTemporary& operator=(const PendingTemporary&) = delete;

 private:
  std::size_t slot_ = kPendingSlots;
  struct sigaction old_[std::size(kCleanupSignals)]{};
  bool saved_[std::size(kCleanupSignals)] = {};
};

// ---- A stream buffer over a file descriptor (64 KiB; large writes go straight through) ---

class FdBuffer : public std::streambuf {
 public:
  explicit FdBuffer(int fd) : fd_(fd), buffer_(std::size_t{1} << 16) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  int error() const { return error_; }
  std::uintmax_t bytes() const { return bytes_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (static_cast<std::size_t>(n) < buffer_.size()) return std::streambuf::xsputn(s, n);
    if (!drain() || !write_all(s, static_cast<std::size_t>(n))) return 0;
    return n;
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const auto n = static_cast<std::size_t>(pptr() - pbase());
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return write_all(buffer_.data(), n);
  }
  bool write_all(const char* s, std::size_t n) {
    if (error_) return false;
    while (n > 0) {
      const ::ssize_t w = ::write(fd_, s, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      s += w;
      n -= static_cast<std::size_t>(w);
      bytes_ += static_cast<std::uintmax_t>(w);
    }
    return true;
  }

  int fd_;
  int error_ = 0;
  std::uintmax_t bytes_ = 0;
  std::vector<char> buffer_;
};

// ---- Low-level writing ------------------------------------------------------------------

// Creates `path` (which must not exist; a final symlink is not followed) for writing.
int open_new_file(const fs::path& path) {
  int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0 && errno == EEXIST) {
    // Our own name (PID reuse after a crash): that file is stale by construction.
    ::unlink(path.c_str());
    fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  }
  if (fd < 0) {
    throw IoError(fmt::format("cannot write '{}': {}", path.string(), errno_text(errno)));
  }
  return fd;
}

// Flushes `stream` (over `buffer` on `fd`), fsyncs and closes `fd`; 0 or the first errno.
int finish_file(std::ostream& stream, const FdBuffer& buffer, int fd) {
  stream.flush();
  int err = buffer.error();
  if (!err && !stream) err = EIO;
  if (!err && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  return err;
}

// Creates `path`, writes, fsyncs. Throws IoError; the file is removed on failure.
void write_new_file(const fs::path& path, std::string_view content) {
  const int fd = open_new_file(path);
  FdBuffer buffer(fd);
  std::ostream stream(&buffer);
  stream.write(content.data(), static_cast<std::streamsize>(content.size()));
  if (const int err = finish_file(stream, buffer, fd)) {
    ::unlink(path.c_str());
    throw IoError(fmt::format("cannot write '{}': {}", path.string(), errno_text(err)));
  }
}

// fsync of a directory, so that a rename in it is durable. File systems that cannot sync
// directories (EINVAL) are accepted.
void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    throw IoError(
        fmt::format("cannot open directory '{}' to sync it: {}", dir.string(), errno_text(errno)));
  }
  const int rc = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  if (rc != 0 && e != EINVAL) {
    throw IoError(fmt::format("cannot sync directory '{}': {}", dir.string(), errno_text(e)));
  }
}

void create_parent(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw IoError(fmt::format("cannot create directory '{}': {}", dir.string(), ec.message()));
  }
}

fs::path parent_or_dot(const fs::path& p) {
  return p.has_parent_path() ? p.parent_path() : fs::path(".");
}

// Exchanges two directory entries atomically; false when the file system or kernel cannot.
bool exchange_entries(const fs::path& a, const fs::path& b, int& err) {
#if defined(__linux__) && defined(RENAME_EXCHANGE)
  if (::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0) return true;
  err = errno;
#else
  (void)a;
  (void)b;
  err = ENOSYS;
#endif
  return false;
}

}  // namespace

bool is_reserved_output_name(std::string_view id) {
  const std::string l = lower(id);
  return l == "readme" || l == "index";
}

bool is_safe_id(std::string_view id) {
  if (id.empty() || id.size() > 64 || !is_alnum(id.front())) return false;
  for (char c : id) {
    if (!is_alnum(c) && c != '_' && c != '-') return false;
  }
  return !is_reserved_output_name(id);
}

std::string printable(std::string_view text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7F || c == '\\') {
      out += c == '\\' ? std::string("\\\\") : fmt::format("\\x{:02X}", static_cast<unsigned>(u));
    } else {
      out += c;
    }
    if (out.size() > 80) {
      out += "...";
      break;
    }
  }
  return out;
}

bool is_safe_folder_name(std::string_view name) {
  if (name.empty() || name.size() > 128 || name.front() == '.') return false;
  for (char c : name) {
    if (c == '/' || c == '\\' || is_control(c)) return false;
  }
  return true;
}

fs::path path_inside(const fs::path& base, const fs::path& relative) {
  auto refuse = [&](const std::string& why) -> void {
    throw std::logic_error(fmt::format("internal error: output path '{}' under '{}' {}",
                                       printable(relative.string()), base.string(), why));
  };
  if (relative.empty() || relative.is_absolute() || relative.has_root_name() ||
      relative.has_root_directory()) {
    refuse("is not a relative path");
  }
  for (const auto& part : relative) {
    if (part == ".." || part == "." || part.empty()) refuse("has '.', '..' or empty components");
  }
  const fs::path b = base.empty() ? fs::path(".") : base;
  std::error_code ec;
  fs::path rb = fs::weakly_canonical(b, ec);
  if (ec) {
    throw IoError(fmt::format("cannot resolve '{}': {}", b.string(), ec.message()));
  }
  const fs::path rp = fs::weakly_canonical(b / relative, ec);
  if (ec) {
    throw IoError(fmt::format("cannot resolve '{}': {}", (b / relative).string(), ec.message()));
  }
  if (rb.filename().empty()) rb = rb.parent_path();
  auto bi = rb.begin();
  auto pi = rp.begin();
  for (; bi != rb.end(); ++bi, ++pi) {
    if (pi == rp.end() || *bi != *pi)
      refuse(fmt::format("resolves outside it ('{}')", rp.string()));
  }
  if (pi == rp.end() || pi->empty()) refuse("resolves to the folder itself");
  return b / relative;
}

std::string unreplaceable_kind(const fs::path& path) {
  std::error_code ec;
  const auto st = fs::symlink_status(path, ec);
  if (ec) return "";
  switch (st.type()) {
    case fs::file_type::not_found:
    case fs::file_type::none:
    case fs::file_type::regular:
      return "";
    case fs::file_type::symlink:
      return "symlink";
    case fs::file_type::directory:
      return "directory";
    case fs::file_type::fifo:
      return "FIFO";
    case fs::file_type::block:
    case fs::file_type::character:
      return "device";
    case fs::file_type::socket:
      return "socket";
    default:
      return "special file";
  }
}

void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  if (ec) return;
  std::vector<fs::path> stale_folders, stale_files;
  std::vector<std::pair<fs::path, std::string>> old_sets;
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    if (name.empty() || name.front() != '.') continue;
    if (auto t = parse_folder_temporary(name, kFolderTmpPrefix)) {
      if (!process_alive(t->second)) stale_folders.push_back(it->path());
    } else if (auto o = parse_folder_temporary(name, kFolderOldPrefix)) {
      if (!process_alive(o->second)) old_sets.emplace_back(it->path(), o->first);
    } else if (auto pid = parse_file_temporary(name)) {
      std::error_code sec;
      if (!process_alive(*pid) &&
          fs::symlink_status(it->path(), sec).type() == fs::file_type::regular) {
        stale_files.push_back(it->path());
      }
    }
  }
  for (const auto& p : stale_files) fs::remove(p, ec);
  for (const auto& p : stale_folders) fs::remove_all(p, ec);
  for (const auto& [p, name] : old_sets) {
    // The old set of a publication interrupted between its two renames: put it back if the
    // folder is missing, so that a crash leaves the old set in place.
    std::error_code sec;
    const auto target = dir / name;
    if (is_safe_folder_name(name) &&
        fs::symlink_status(target, sec).type() == fs::file_type::not_found &&
        fs::symlink_status(p, sec).type() == fs::file_type::directory) {
      fs::rename(p, target, sec);
      if (!sec) continue;
    }
    fs::remove_all(p, sec);
  }
}

struct AtomicFileStream::State {
  explicit State(fs::path target_in)
      : target(std::move(target_in)),
        dir(parent_or_dot(target)),
        tmp(dir / fmt::format(".{}.tmp.{}", target.filename().string(), pid_text())) {}
  fs::path target, dir, tmp;
  std::optional<PendingTemporary> guard;
  int fd = -1;
  std::optional<FdBuffer> buffer;
  std::ostream stream{nullptr};
  bool finished = false, published = false;
};

AtomicFileStream::AtomicFileStream(const fs::path& target) {
  if (target.filename().empty() || target.filename() == "." || target.filename() == "..") {
    throw IoError(fmt::format("cannot write '{}': not a file name", target.string()));
  }
  auto state = std::make_unique<State>(target);
  create_parent(state->dir);
  if (const auto kind = unreplaceable_kind(target); !kind.empty()) {
    throw IoError(fmt::format("refusing to replace {} '{}'", kind, target.string()));
  }
  remove_stale_temporaries(state->dir);
  state->guard.emplace(state->tmp);
  state->fd = open_new_file(state->tmp);
  state->buffer.emplace(state->fd);
  state->stream.rdbuf(&*state->buffer);
  state_ = std::move(state);
}

AtomicFileStream::~AtomicFileStream() {
  if (!state_) return;
  if (state_->fd >= 0) ::close(state_->fd);
  if (!state_->published) ::unlink(state_->tmp.c_str());
}

std::ostream& AtomicFileStream::stream() {
  return state_->stream;
}

std::uintmax_t AtomicFileStream::finish() {
  if (state_->finished) return state_->buffer->bytes();
  const int err = finish_file(state_->stream, *state_->buffer, state_->fd);
  state_->fd = -1;
  state_->finished = true;
  if (err) {
    throw IoError(fmt::format("cannot write '{}': {}", state_->target.string(), errno_text(err)));
  }
  return state_->buffer->bytes();
}

void AtomicFileStream::publish() {
  finish();
  // Checked again just before the rename, which would replace a link by the file.
  if (const auto kind = unreplaceable_kind(state_->target); !kind.empty()) {
    throw IoError(fmt::format("refusing to replace {} '{}'", kind, state_->target.string()));
  }
  if (::rename(state_->tmp.c_str(), state_->target.c_str()) != 0) {
    throw IoError(
        fmt::format("cannot replace '{}': {}", state_->target.string(), errno_text(errno)));
  }
  state_->published = true;
  sync_directory(state_->dir);
}

void write_file_atomically(const fs::path& path, std::string_view content) {
  AtomicFileStream file(path);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.publish();
}

void publish_folder_atomically(const fs::path& dir_in,
                               const std::map<std::string, std::string>& files) {
  fs::path dir = dir_in.lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();
  const std::string name = dir.filename().string();
  if (!is_safe_folder_name(name)) {
    throw std::logic_error(
        fmt::format("internal error: report folder name '{}' is not safe", printable(name)));
  }
  const fs::path parent = parent_or_dot(dir);
  create_parent(parent);
  std::error_code ec;
  const auto existing = fs::symlink_status(dir, ec).type();
  if (existing != fs::file_type::not_found && existing != fs::file_type::directory) {
    const auto kind = unreplaceable_kind(dir);
    throw IoError(fmt::format("refusing to replace {} '{}' with a report folder",
                              kind.empty() ? "file" : kind, dir.string()));
  }
  remove_stale_temporaries(parent);

  const fs::path tmp = parent / fmt::format("{}{}-{}", kFolderTmpPrefix, name, pid_text());
  fs::remove_all(tmp, ec);  // our own name: stale from a reused PID
  if (!fs::create_directory(tmp, ec) || ec) {
    throw IoError(fmt::format("cannot create directory '{}': {}", tmp.string(),
                              ec ? ec.message() : "it exists"));
  }
  try {
    for (const auto& [file, text] : files) {
      if (!is_plain_file_name(file)) {
        throw std::logic_error(fmt::format(
            "internal error: report file name '{}' is not a plain file name", printable(file)));
      }
      write_new_file(path_inside(tmp, file), text);
    }
    sync_directory(tmp);
    if (fs::symlink_status(dir, ec).type() == fs::file_type::not_found) {
      if (::rename(tmp.c_str(), dir.c_str()) != 0) {
        throw IoError(fmt::format("cannot create '{}': {}", dir.string(), errno_text(errno)));
      }
    } else {
      int err = 0;
      if (exchange_entries(tmp, dir, err)) {
        // The old set now sits at the temporary name.
        sync_directory(parent);
        fs::remove_all(tmp, ec);
        return;
      }
      if (err != EINVAL && err != ENOSYS && err != ENOTSUP && err != EOPNOTSUPP) {
        throw IoError(fmt::format("cannot replace '{}': {}", dir.string(), errno_text(err)));
      }
      // Without an atomic exchange: old aside, new in, old removed. A crash between the two
      // renames leaves the old set at .fqcheck-old-NAME-PID, restored by the next run.
      const fs::path old = parent / fmt::format("{}{}-{}", kFolderOldPrefix, name, pid_text());
      fs::remove_all(old, ec);
      if (::rename(dir.c_str(), old.c_str()) != 0) {
        throw IoError(fmt::format("cannot move '{}' aside: {}", dir.string(), errno_text(errno)));
      }
      if (::rename(tmp.c_str(), dir.c_str()) != 0) {
        const std::string why = errno_text(errno);
        ::rename(old.c_str(), dir.c_str());
        throw IoError(fmt::format("cannot replace '{}': {}", dir.string(), why));
      }
      sync_directory(parent);
      fs::remove_all(old, ec);
      return;
    }
    sync_directory(parent);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw;
  }
}

}  // namespace fqcheck
