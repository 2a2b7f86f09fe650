// kill -9 during `fqcheck check` (issue 16): whenever the process dies, the report folder
// holds the complete previous set or the complete new one (never a mixture, never nothing),
// the JSON file likewise, and the next run removes what the killed one left behind.
// Publication: io/atomic_file.hpp (publish_folder_atomically, write_file_atomically).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <map>
#include <set>
#include <thread>

#include "cli_support.hpp"

using namespace fqcheck::testing;
namespace fs = std::filesystem;

namespace {

// Every entry under `root` with its content (regular files) or its type.
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> out;
  if (!fs::exists(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const auto rel = fs::relative(e.path(), root).string();
    out[rel] = e.is_regular_file() ? read_file(e.path()) : "(dir)";
  }
  return out;
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(dir)) s.insert(e.path().filename().string());
  return s;
}

// Starts `fqcheck ARGS...` in the source directory with its output discarded.
pid_t spawn(const std::vector<std::string>& args) {
  std::vector<std::string> argv_s{FQCHECK_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(FQCHECK_SOURCE_DIR) != 0) ::_exit(127);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for `pid`; returns its exit status, or 128 + signal.
int wait_for(pid_t pid) {
  int s = 0;
  ::waitpid(pid, &s, 0);
  return WIFEXITED(s) ? WEXITSTATUS(s) : 128 + (WIFSIGNALED(s) ? WTERMSIG(s) : 0);
}

int run_to_end(const std::vector<std::string>& args) {
  return wait_for(spawn(args));
}

void copy_tree(const fs::path& from, const fs::path& to) {
  fs::remove_all(to);
  fs::create_directories(to.parent_path());
  fs::copy(from, to, fs::copy_options::recursive);
}

constexpr std::size_t kNoTemporary = static_cast<std::size_t>(-1);

// The number of files in the report-folder temporary in `dir` (.fqcheck-tmp-*), or
// kNoTemporary when there is none.
std::size_t temporary_files(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().rfind(".fqcheck-tmp-", 0) != 0) continue;
    std::size_t n = 0;
    std::error_code ec2;
    for (fs::directory_iterator f(it->path(), ec2); !ec2 && f != end; f.increment(ec2)) ++n;
    return n;
  }
  return kNoTemporary;
}

}  // namespace

TEST_CASE("kill -9 during check leaves the old or the new report set and the next run cleans up",
          "[cli][paths][kill]") {
  const auto root = fresh_temp_dir("kill-during-check-" + std::to_string(::getpid()));
  const auto out = root / "out";
  const auto json = root / "r.json";
  const std::vector<std::string> new_args{"check",  "cases/mc135.toml", "--out",  out.string(),
                                          "--json", json.string(),      "--quiet"};
  std::vector<std::string> old_args = new_args;
  old_args.insert(old_args.end(), {"--criteria", "criteria/mil-f-8785c.toml"});

  // Reference sets at the same paths: the old one (MIL-F-8785C), then the new one (8785A).
  REQUIRE(run_to_end(old_args) == 1);
  const auto old_set = snapshot(out / "mc135");
  const std::string old_json = read_file(json);
  copy_tree(out, root / "saved-old");
  fs::copy_file(json, root / "saved-old.json");
  REQUIRE(run_to_end(new_args) == 1);
  const auto new_set = snapshot(out / "mc135");
  const std::string new_json = read_file(json);
  REQUIRE(old_set.count("README.md") == 1);
  REQUIRE(new_set.count("README.md") == 1);
  REQUIRE(old_set != new_set);
  REQUIRE(old_json != new_json);
  REQUIRE(names_in(out) == std::set<std::string>{"mc135"});

  // A complete run, timed, to place the kills.
  copy_tree(root / "saved-old", out);
  fs::copy_file(root / "saved-old.json", json, fs::copy_options::overwrite_existing);
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(run_to_end(new_args) == 1);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // When to kill: after a delay, or as soon as the publication reaches a state (polled).
  enum class Moment { after_delay, temporary_appears, temporary_half_full, temporary_gone };
  struct Kill {
    std::string when;
    Moment moment;
    double after_s = 0.0;
  };
  const std::size_t set_size = new_set.size();
  const std::vector<Kill> kills{
      {"at once", Moment::after_delay, 0.0},
      {"simulating (1/3 of a run)", Moment::after_delay, run_s / 3},
      {"simulating (2/3 of a run)", Moment::after_delay, 2 * run_s / 3},
      {"the temporary set appears", Moment::temporary_appears},
      {"the temporary set is half written", Moment::temporary_half_full},
      {"the temporary set is gone (published; the JSON next)", Moment::temporary_gone}};

  int saw_old = 0, saw_new = 0, hit_writing = 0, hit_published = 0;
  for (const auto& k : kills) {
    // A polled moment can be missed (the process is faster than the polling): retried.
    for (int attempt = 0; attempt < 5; ++attempt) {
      INFO("kill when " << k.when << ", attempt " << attempt + 1 << " (a complete run takes "
                        << run_s << " s)");
      copy_tree(root / "saved-old", out);
      fs::copy_file(root / "saved-old.json", json, fs::copy_options::overwrite_existing);
      const pid_t pid = spawn(new_args);
      REQUIRE(pid > 0);
      int status = -1;  // set when the polling reaped a process that finished by itself
      if (k.moment == Moment::after_delay) {
        std::this_thread::sleep_for(std::chrono::duration<double>(k.after_s));
      } else {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        bool seen = false;
        while (std::chrono::steady_clock::now() < deadline) {
          int st = 0;
          if (::waitpid(pid, &st, WNOHANG) == pid) {
            status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
            break;
          }
          const std::size_t files = temporary_files(out);
          if (files != kNoTemporary) seen = true;
          if ((k.moment == Moment::temporary_appears && files != kNoTemporary) ||
              (k.moment == Moment::temporary_half_full && files != kNoTemporary &&
               files >= (set_size + 1) / 2) ||
              (k.moment == Moment::temporary_gone && seen && files == kNoTemporary)) {
            break;
          }
          std::this_thread::yield();
        }
      }
      if (status < 0) {  // still ours (not reaped): kill it and collect its status
        ::kill(pid, SIGKILL);
        status = wait_for(pid);
      }
      INFO("exit " << status);
      CHECK((status == 128 + SIGKILL || status == 1));

      // Right after the kill: the old set or the new one at mc135, whole; the JSON whole.
      const auto now = snapshot(out / "mc135");
      const bool is_old = now == old_set, is_new = now == new_set;
      CHECK((is_old || is_new));
      const std::string j = read_file(json);
      CHECK((j == old_json || j == new_json));
      // The JSON is written after the report folders: a new JSON implies the new set.
      if (j == new_json) CHECK(is_new);
      saw_old += is_old;
      saw_new += is_new;
      const auto leftovers = names_in(out);
      for (const auto& n : leftovers) {
        INFO("left in --out: " << n);
        CHECK((n == "mc135" || n.rfind(".fqcheck-tmp-mc135-", 0) == 0 ||
               n.rfind(".fqcheck-old-mc135-", 0) == 0));
      }
      const bool killed = status == 128 + SIGKILL;
      const bool hit =
          k.moment == Moment::after_delay ||
          (k.moment == Moment::temporary_gone ? killed && is_new : killed && leftovers.size() > 1);
      if (k.moment == Moment::temporary_appears || k.moment == Moment::temporary_half_full) {
        hit_writing += hit;
      }
      if (k.moment == Moment::temporary_gone) hit_published += hit;

      // The next run removes every temporary and publishes the complete new set.
      REQUIRE(run_to_end(new_args) == 1);
      CHECK(names_in(out) == std::set<std::string>{"mc135"});
      CHECK(snapshot(out / "mc135") == new_set);
      CHECK(read_file(json) == new_json);
      std::set<std::string> beside_json;
      for (const auto& n : names_in(root)) {
        if (n.rfind(".r.json.tmp.", 0) == 0) beside_json.insert(n);
      }
      CHECK(beside_json.empty());
      if (hit) break;
    }
  }
  // Both outcomes occurred, and kills landed while the set was being written and between
  // its publication and the JSON's (a test that never interrupts anything cannot fail).
  CHECK(saw_old > 0);
  CHECK(saw_new > 0);
  CHECK(hit_writing > 0);
  CHECK(hit_published > 0);
  fs::remove_all(root);
}
