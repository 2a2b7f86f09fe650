// Safe output (io/atomic_file.hpp): the id rule, paths kept inside their folder, links and
// special files never replaced, temporaries of dead runs cleaned, report folders published
// as a whole.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "fqcheck/io/atomic_file.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("fqcheck-atomic-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// The PID of a process that has exited and been reaped.
long dead_pid() {
  const pid_t p = ::fork();
  if (p == 0) ::_exit(0);
  REQUIRE(p > 0);
  int status = 0;
  ::waitpid(p, &status, 0);
  return static_cast<long>(p);
}

}  // namespace

TEST_CASE("atomic writes replace whole files and report the real error", "[io]") {
  const auto dir = fresh("replace");
  const auto f = dir / "sub" / "out.txt";
  fqcheck::write_file_atomically(f, "first\n");
  fqcheck::write_file_atomically(f, "second\n");
  CHECK(slurp(f) == "second\n");
  CHECK(names_in(dir / "sub") == std::set<std::string>{"out.txt"});  // no temporary left
  // A directory in the way: refused, named, nothing left behind.
  fs::create_directories(dir / "blocked" / "inner");
  try {
    fqcheck::write_file_atomically(dir / "blocked", "x");
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("refusing to replace directory"));
    CHECK_THAT(std::string(e.what()), Catch::Contains("blocked"));
    CHECK_THAT(std::string(e.what()), !Catch::Contains("Success"));
  }
  CHECK(fs::is_directory(dir / "blocked" / "inner"));
  CHECK(names_in(dir) == std::set<std::string>{"blocked", "sub"});
}

TEST_CASE("ids that name files: one rule", "[io][paths]") {
  struct Id {
    std::string id;
    bool safe;
  };
  const Id ids[] = {
      {"cruise1", true},
      {"power_approach", true},
      {"Cruise-2", true},
      {"7", true},
      {std::string(64, 'a'), true},
      {"", false},
      {"../../escaped_report", false},
      {"/abs/path", false},
      {"README", false},
      {"readme", false},
      {"Index", false},
      {"a|b", false},
      {std::string("a\x01") + "b", false},
      {"a\nb", false},
      {"a.b", false},
      {"a b", false},
      {"a/b", false},
      {"a\\b", false},
      {"_a", false},
      {"-a", false},
      {std::string(65, 'a'), false},
      {"caf\xC3\xA9", false},
  };
  for (const auto& x : ids) {
    INFO("'" << fqcheck::printable(x.id) << "'");
    CHECK(fqcheck::is_safe_id(x.id) == x.safe);
  }
  CHECK(fqcheck::printable(std::string("a\x01|") + "b") == "a\\x01|b");
  CHECK(fqcheck::is_safe_folder_name("mc135"));
  CHECK(fqcheck::is_safe_folder_name("flight 12.v2"));
  for (const char* bad : {"", ".", "..", ".hidden", "a/b", "a\tb"}) {
    INFO(bad);
    CHECK_FALSE(fqcheck::is_safe_folder_name(bad));
  }
}

TEST_CASE("output paths are resolved and must stay inside their folder", "[io][paths]") {
  const auto dir = fresh("inside");
  fs::create_directories(dir / "out");
  fs::create_directories(dir / "elsewhere");
  fs::create_symlink(dir / "elsewhere", dir / "out" / "link");
  CHECK(fqcheck::path_inside(dir / "out", "a.md") == dir / "out" / "a.md");
  CHECK(fqcheck::path_inside(dir / "out", "mc135") == dir / "out" / "mc135");
  for (const char* bad : {"../a.md", "/abs/path.md", "sub/../../a.md", ".", "link/a.md", ""}) {
    INFO(bad);
    CHECK_THROWS_AS(fqcheck::path_inside(dir / "out", bad), std::logic_error);
  }
}

TEST_CASE("links and special files at an output path are never replaced", "[io][paths]") {
  const auto dir = fresh("special");
  { std::ofstream(dir / "target.json") << "keep\n"; }
  fs::create_symlink(dir / "target.json", dir / "link.json");
  fs::create_symlink(dir / "nowhere.json", dir / "dangling.json");
  REQUIRE(::mkfifo((dir / "fifo.json").c_str(), 0600) == 0);
  fs::create_directories(dir / "folder.json");
  struct Special {
    const char* name;
    const char* kind;
  };
  const Special cases[] = {{"link.json", "symlink"},
                           {"dangling.json", "symlink"},
                           {"fifo.json", "FIFO"},
                           {"folder.json", "directory"}};
  for (const auto& s : cases) {
    INFO(s.name);
    CHECK(fqcheck::unreplaceable_kind(dir / s.name) == s.kind);
    try {
      fqcheck::write_file_atomically(dir / s.name, "new\n");
      FAIL("accepted");
    } catch (const std::runtime_error& e) {
      CHECK_THAT(std::string(e.what()),
                 Catch::Contains(std::string("refusing to replace ") + s.kind));
    }
  }
  CHECK(fs::is_symlink(dir / "link.json"));
  CHECK(fs::is_symlink(dir / "dangling.json"));
  CHECK_FALSE(fs::exists(dir / "nowhere.json"));  // not created through the link
  CHECK(fs::is_fifo(fs::symlink_status(dir / "fifo.json")));
  CHECK(slurp(dir / "target.json") == "keep\n");
  CHECK(fqcheck::unreplaceable_kind(dir / "target.json").empty());
  CHECK(fqcheck::unreplaceable_kind(dir / "missing.json").empty());
  CHECK(names_in(dir) == std::set<std::string>{"dangling.json", "fifo.json", "folder.json",
                                               "link.json", "target.json"});
}

TEST_CASE("temporaries of dead runs are removed by the next write there", "[io][paths]") {
  const auto dir = fresh("stale");
  const long dead = dead_pid();
  const long alive = static_cast<long>(::getppid());
  const std::string stale_file = ".x.json.tmp." + std::to_string(dead);
  const std::string live_file = ".x.json.tmp." + std::to_string(alive);
  const std::string stale_folder = ".fqcheck-tmp-mc135-" + std::to_string(dead);
  const std::string live_folder = ".fqcheck-tmp-mc135-" + std::to_string(alive);
  { std::ofstream(dir / stale_file) << std::string(1 << 20, 'x'); }
  { std::ofstream(dir / live_file) << "in progress"; }
  fs::create_directories(dir / stale_folder);
  { std::ofstream(dir / stale_folder / "README.md") << "half"; }
  fs::create_directories(dir / live_folder);
  { std::ofstream(dir / ".notes.tmp.txt") << "not ours"; }  // no PID: not a temporary
  fqcheck::write_file_atomically(dir / "y.json", "{}\n");
  CHECK(names_in(dir) == std::set<std::string>{".notes.tmp.txt", "y.json", live_file, live_folder});
}

TEST_CASE("a report folder is published as a whole - and an interrupted one leaves the old set",
          "[io][paths]") {
  const auto out = fresh("publish");
  const auto dir = out / "mc135";
  fqcheck::publish_folder_atomically(dir, {{"README.md", "old index\n"}, {"a.md", "old a\n"}});
  CHECK(names_in(out) == std::set<std::string>{"mc135"});
  CHECK(slurp(dir / "a.md") == "old a\n");

  // A run killed while building its set leaves a temporary folder: the old set is untouched
  // by it, and the next publication removes it.
  const long dead = dead_pid();
  const auto crashed = out / (".fqcheck-tmp-mc135-" + std::to_string(dead));
  fs::create_directories(crashed);
  { std::ofstream(crashed / "README.md") << "half-written"; }
  CHECK(names_in(dir) == std::set<std::string>{"README.md", "a.md"});
  CHECK(slurp(dir / "README.md") == "old index\n");

  fqcheck::publish_folder_atomically(dir, {{"README.md", "new index\n"}, {"b.md", "new b\n"}});
  CHECK(names_in(out) == std::set<std::string>{"mc135"});
  CHECK(names_in(dir) == std::set<std::string>{"README.md", "b.md"});  // a.md went with the set
  CHECK(slurp(dir / "README.md") == "new index\n");

  // A bad file name: refused before the old set is touched, the temporary removed.
  CHECK_THROWS_AS(fqcheck::publish_folder_atomically(dir, {{"ok.md", "x"}, {"../../x.md", "x"}}),
                  std::logic_error);
  CHECK_THROWS_AS(fqcheck::publish_folder_atomically(dir, {{".hidden.md", "x"}}), std::logic_error);
  CHECK(names_in(out) == std::set<std::string>{"mc135"});
  CHECK(names_in(dir) == std::set<std::string>{"README.md", "b.md"});
  CHECK_FALSE(fs::exists(out.parent_path() / "x.md"));

  // A crash between "old aside" and "new in" (the fallback without an atomic exchange): the
  // next run puts the old set back before anything else.
  fs::rename(dir, out / (".fqcheck-old-mc135-" + std::to_string(dead)));
  fqcheck::remove_stale_temporaries(out);
  CHECK(names_in(out) == std::set<std::string>{"mc135"});
  CHECK(slurp(dir / "README.md") == "new index\n");

  // A symlink where the folder goes is refused, and stays a link.
  fs::create_directories(out / "real");
  fs::create_symlink(out / "real", out / "linked");
  CHECK_THROWS_WITH(fqcheck::publish_folder_atomically(out / "linked", {{"README.md", "x"}}),
                    Catch::Contains("refusing to replace symlink"));
  CHECK(fs::is_symlink(out / "linked"));
  CHECK(fs::is_empty(out / "real"));
}
