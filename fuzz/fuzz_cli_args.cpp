// libFuzzer target: the command line (issue 16). The input is split at NUL and newline bytes
// into the arguments after "fqcheck" and run in-process through fqcheck::cli::run: CLI11
// parsing, the command and option spelling answers, `help`, the option validation of every
// command and, when the arguments are valid, the commands themselves on small fixtures.
//
// It must return 0, 1 or 2. Exit status 3 (an internal error: an exception other than
// InputError / IoError escaped, which is what a bad-input path throwing std::invalid_argument
// looks like), any other status, a crash, a hang or a sanitizer report is a bug: the target
// prints the arguments and the message, then traps.
//
// Confinement and speed (the choice documented here):
// * Everything runs in a private temporary folder (the working directory), holding the
//   fixtures: c.toml (the example case with a short test plan: a whole `check` takes
//   milliseconds), k.toml (MIL-F-8785C), criteria/mil-f-8785a.toml (the default criteria),
//   s.csv (a simulated trace of c.toml), t.csv + d.toml (the recorder example and its
//   description). Each argument has '/' replaced by '_' and ".." by "._", so every path an
//   argument names is a plain name inside that folder: nothing is read or written elsewhere.
// * After each run, everything but the fixtures is removed and a fixture an output replaced
//   is restored, so runs do not depend on each other.
// * `simulate` always gets --max-values 2e5 (a user --max-values is dropped): a record of at
//   most 200,000 values, whatever --rate and --duration say. At most 24 arguments of at most
//   256 bytes each; the check plan's durations come from the fixture.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <streambuf>
#include <string>
#include <system_error>
#include <vector>

#include "fqcheck/cli/app.hpp"

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (!in && !in.eof()) {
    std::fprintf(stderr, "fuzz_cli_args: cannot read %s\n", p.c_str());
    std::abort();
  }
  return ss.str();
}

const char* const kShortPlan = R"(
# fuzz_cli_args: the default plan's maneuvers, shortened so that a check takes milliseconds.
[[test_plan]]
id = "rudder_doublet_5"
kind = "rudder-doublet"
purpose = "dutch_roll"
magnitude_deg = 5.0
hold_s = 1.0
second_hold_s = 1.0
duration_s = 8.0

[[test_plan]]
id = "aileron_pulse_5"
kind = "aileron-pulse"
purpose = "roll_mode"
magnitude_deg = 5.0
hold_s = 1.0
duration_s = 4.0

[[test_plan]]
id = "bank_release_20"
kind = "bank-release"
purpose = "spiral"
initial_bank_deg = 20.0
duration_s = 8.0

[[test_plan]]
id = "aileron_step_20"
kind = "aileron-step"
purpose = "large_roll"
magnitude_deg = 20.0
initial_bank_deg = -45.0
stop_bank_change_deg = 90.0
duration_s = 5.0

[[test_plan]]
id = "aileron_step_6"
kind = "aileron-step"
purpose = "small_roll"
magnitude_deg = 6.0
duration_s = 5.0
)";

// A stream buffer that swallows everything (the commands' results and messages).
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c == EOF ? 0 : c; }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

struct Fixture {
  fs::path path;  // relative to the work folder
  std::string text;
  fs::file_time_type mtime;
  std::uintmax_t size = 0;
};

class Workspace {
 public:
  Workspace() {
    const std::string src = FQCHECK_SOURCE_DIR;
    char tmpl[] = "/tmp/fqcheck-fuzz-cli-XXXXXX";
    if (!::mkdtemp(tmpl)) {
      std::perror("fuzz_cli_args: mkdtemp");
      std::abort();
    }
    dir_ = tmpl;
    fs::current_path(dir_);
    add("c.toml", read_text(src + "/tests/data/cases/example_dimensional.toml") + kShortPlan);
    add("k.toml", read_text(src + "/criteria/mil-f-8785c.toml"));
    add("criteria/mil-f-8785a.toml", read_text(src + "/criteria/mil-f-8785a.toml"));
    add("t.csv", read_text(src + "/tests/data/traces/recorder_example.csv"));
    add("recorder_example.csv", read_text(src + "/tests/data/traces/recorder_example.csv"));
    add("d.toml", read_text(src + "/tests/data/traces/recorder_example.toml"));
    // A simulated trace of the fixture case, for `analyze` (segmentation and measurements).
    std::vector<std::string> args{"fqcheck",     "simulate",   "c.toml",
                                  "--condition", "cruise",     "--config",
                                  "yd",          "--maneuver", "rudder-doublet:5",
                                  "--duration",  "12",         "--rate",
                                  "50",          "--csv",      "s.csv"};
    if (run(args) != 0) {
      std::fprintf(stderr, "fuzz_cli_args: the fixture simulation failed\n");
      std::abort();
    }
    add("s.csv", read_text("s.csv"));
  }

  ~Workspace() {
    std::error_code ec;
    fs::current_path(fs::temp_directory_path(), ec);
    fs::remove_all(dir_, ec);
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  // Runs the arguments with standard output and error swallowed; the message is kept.
  int run(std::vector<std::string> args) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::ostringstream err;
    auto* out_buf = std::cout.rdbuf(&null_);
    auto* err_buf = std::cerr.rdbuf(err.rdbuf());
    const int status = fqcheck::cli::run(static_cast<int>(args.size()), argv.data());
    std::cout.rdbuf(out_buf);
    std::cerr.rdbuf(err_buf);
    last_message_ = err.str();
    return status;
  }

  const std::string& last_message() const { return last_message_; }

  // Removes everything that is not a fixture; restores a fixture that was replaced.
  void reset() {
    std::error_code ec;
    std::vector<fs::path> extra;
    for (auto it = fs::recursive_directory_iterator(".", ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      const fs::path rel = it->path().lexically_relative(".");
      if (!kept(rel)) {
        extra.push_back(it->path());
        if (it->is_directory(ec) && !it->is_symlink(ec)) it.disable_recursion_pending();
      }
    }
    for (const auto& p : extra) fs::remove_all(p, ec);
    for (auto& f : fixtures_) {
      std::error_code e1, e2;
      const auto mtime = fs::last_write_time(f.path, e1);
      const auto size = fs::file_size(f.path, e2);
      if (e1 || e2 || mtime != f.mtime || size != f.size || !fs::is_regular_file(f.path)) {
        write(f);
      }
    }
  }

 private:
  void add(const fs::path& path, std::string text) {
    fixtures_.push_back({path, std::move(text), {}, 0});
    write(fixtures_.back());
  }

  static void write(Fixture& f) {
    std::error_code ec;
    fs::remove_all(f.path, ec);
    if (f.path.has_parent_path()) fs::create_directories(f.path.parent_path());
    {
      std::ofstream out(f.path, std::ios::binary);
      out << f.text;
    }
    f.mtime = fs::last_write_time(f.path);
    f.size = fs::file_size(f.path);
  }

  bool kept(const fs::path& rel) const {
    for (const auto& f : fixtures_) {
      if (rel == f.path) return true;
      for (auto p = f.path.parent_path(); !p.empty(); p = p.parent_path()) {
        if (rel == p) return true;
      }
    }
    return false;
  }

  fs::path dir_;
  std::vector<Fixture> fixtures_;
  NullBuffer null_;
  std::string last_message_;
};

Workspace& workspace() {
  static Workspace w;
  return w;
}

constexpr std::size_t kMaxArgs = 24;
constexpr std::size_t kMaxArgBytes = 256;

// The arguments of one input; false when it has too many or too long ones.
bool split(const std::uint8_t* data, std::size_t size, std::vector<std::string>& args) {
  args = {"fqcheck"};
  std::string cur;
  bool any = false;
  for (std::size_t i = 0; i <= size; ++i) {
    if (i == size || data[i] == 0 || data[i] == '\n') {
      if (i < size || any) args.push_back(cur);
      cur.clear();
      any = false;
      if (args.size() > kMaxArgs + 1) return false;
      continue;
    }
    cur += static_cast<char>(data[i]);
    any = true;
    if (cur.size() > kMaxArgBytes) return false;
  }
  for (auto& a : args) {
    for (auto& ch : a) {
      if (ch == '/') ch = '_';
    }
    for (std::size_t k; (k = a.find("..")) != std::string::npos;) a[k + 1] = '_';
  }
  // simulate: a bounded record whatever the rate and duration.
  if (args.size() > 1 && args[1] == "simulate") {
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (i > 1 && args[i].rfind("--max-values", 0) == 0) {
        if (args[i].find('=') == std::string::npos) ++i;  // and its value
        continue;
      }
      kept.push_back(args[i]);
    }
    kept.insert(kept.begin() + 2, {"--max-values", "2e5"});
    args = std::move(kept);
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto& w = workspace();
  std::vector<std::string> args;
  if (!split(data, size, args)) return -1;  // not added to the corpus
  const int status = w.run(args);
  if (status != 0 && status != 1 && status != 2) {
    std::fprintf(stderr, "fuzz_cli_args: exit status %d for the arguments:\n", status);
    for (std::size_t i = 1; i < args.size(); ++i) {
      std::fprintf(stderr, "  [%zu] '%s'\n", i, args[i].c_str());
    }
    std::fprintf(stderr, "message:\n%s\n", w.last_message().c_str());
    __builtin_trap();
  }
  w.reset();
  return 0;
}
