// Where `check`, `analyze` and `simulate` write: never outside --out, never through a link or
// into a special file, never two cases into one folder, report sets published as a whole,
// free text escaped in the Markdown.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <set>
#include <sstream>

#include "cli_support.hpp"

using namespace fqcheck::testing;
namespace fs = std::filesystem;

namespace {

// Every entry under `root`: regular files with their content, links with their target,
// other types by name; so that "nothing else changed" can be checked.
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const auto rel = fs::relative(it->path(), root).string();
    const auto st = it->symlink_status();
    if (fs::is_symlink(st)) {
      out[rel] = "-> " + fs::read_symlink(it->path()).string();
    } else if (fs::is_regular_file(st)) {
      out[rel] = read_file(it->path());
    } else if (fs::is_directory(st)) {
      out[rel] = "(dir)";
    } else {
      out[rel] = "(special)";
    }
  }
  return out;
}

std::string example_case() {
  return read_file(fs::path(FQCHECK_TEST_DATA_DIR) / "cases" / "example_dimensional.toml");
}

std::string replace_first(std::string text, const std::string& from, const std::string& to) {
  const auto i = text.find(from);
  REQUIRE(i != std::string::npos);
  return text.replace(i, from.size(), to);
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

long dead_pid() {
  const pid_t p = ::fork();
  if (p == 0) ::_exit(0);
  REQUIRE(p > 0);
  int status = 0;
  ::waitpid(p, &status, 0);
  return static_cast<long>(p);
}

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

}  // namespace

TEST_CASE("hostile ids are refused with exit 2 - a located message - and nothing written",
          "[cli][paths]") {
  const auto root = fresh_temp_dir("hostile-ids");
  const auto out = root / "out" / "reports";
  fs::create_directories(root / "out");
  write(out / "c" / "README.md", "previous\n");
  const std::string abs = (root / "escaped_abs").string();
  const std::string ids[] = {"../../escaped_report", abs, "README", "", "a|b", "a\\u0007b", "a.b",
                             std::string(65, 'x')};
  for (const auto& id : ids) {
    INFO("id = \"" << id << "\"");
    const auto case_file = root / "cases" / "c.toml";
    write(case_file, replace_first(example_case(), "id = \"cruise\"", "id = \"" + id + "\""));
    const auto before = snapshot(root);
    const auto r =
        run_fqcheck("check " + q(case_file) + " --criteria criteria/mil-f-8785a.toml --out " +
                    q(out) + " --json " + q(root / "out" / "r.json"));
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Catch::Contains("c.toml:8:6: condition[0].id: "));
    CHECK_THAT(r.out, Catch::Contains("condition id"));
    CHECK(snapshot(root) == before);
    CHECK_FALSE(fs::exists(abs + ".md"));
  }
  // A case file whose stem cannot name a folder ("..toml" -> "."): refused too.
  const auto dotted = root / "cases" / "..toml";
  write(dotted, example_case());
  const auto before = snapshot(root);
  const auto r = run_fqcheck("check " + q(dotted) + " --out " + q(out));
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Catch::Contains("--out: the report folder is named after the file's stem"));
  CHECK(snapshot(root) == before);
}

TEST_CASE("two cases whose report folders collide are refused before anything is written",
          "[cli][paths]") {
  const auto root = fresh_temp_dir("collide");
  write(root / "a" / "x.toml", example_case());
  write(root / "b" / "X.toml", example_case());  // one folder on a case-insensitive system
  const auto before = snapshot(root);
  const auto r = run_fqcheck("check " + q(root / "a" / "x.toml") + " " + q(root / "b" / "X.toml") +
                             " --out " + q(root / "out") + " --json " + q(root / "r.json"));
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Catch::Contains((root / "a" / "x.toml").string()));
  CHECK_THAT(r.out, Catch::Contains((root / "b" / "X.toml").string()));
  CHECK_THAT(r.out, Catch::Contains("would both go to"));
  CHECK(snapshot(root) == before);
}

TEST_CASE("links - FIFOs and directories at output paths are refused and left alone",
          "[cli][paths]") {
  const auto root = fresh_temp_dir("special-targets");
  const auto case_file = root / "x.toml";
  write(case_file, example_case());
  write(root / "real.txt", "keep me\n");
  fs::create_symlink(root / "real.txt", root / "link");
  REQUIRE(::mkfifo((root / "fifo").c_str(), 0600) == 0);
  fs::create_directories(root / "dir");
  fs::create_directories(root / "elsewhere");
  fs::create_directories(root / "out");
  fs::create_symlink(root / "elsewhere", root / "out" / "x");  // the report folder of x.toml
  const std::string check = "check " + q(case_file) + " --criteria criteria/mil-f-8785a.toml ";
  const std::string simulate =
      "simulate " + q(case_file) + " --condition cruise --config basic --maneuver rudder-step:1 ";
  struct Target {
    std::string args, expect;
  };
  const Target targets[] = {
      {check + "--json " + q(root / "link"), "--json: refusing to replace symlink"},
      {check + "--json " + q(root / "fifo"), "--json: refusing to replace FIFO"},
      {check + "--json " + q(root / "dir"), "--json: refusing to replace directory"},
      {check + "--junit " + q(root / "link"), "--junit: refusing to replace symlink"},
      {check + "--json " + q(root / "r.json") + " --junit " + q(root / "r.json"),
       "is also the --json file"},
      {check + "--out " + q(root / "out"), "--out: refusing to replace symlink"},
      {check + "--out " + q(root / "o2") + " --json " + q(root / "o2" / "x" / "r.json"),
       "inside the report folder"},
      {check + "--out " + q(root / "real.txt"),
       "--out: '" + (root / "real.txt").string() + "' is not a directory"},
      {simulate + "--csv " + q(root / "link"), "--csv: refusing to replace symlink"},
      {simulate + "--csv " + q(root / "fifo"), "--csv: refusing to replace FIFO"},
  };
  const auto before = snapshot(root);
  for (const auto& t : targets) {
    INFO(t.args);
    const auto r = run_fqcheck(t.args);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Catch::Contains(t.expect));
    CHECK(snapshot(root) == before);
  }
  CHECK(fs::is_symlink(root / "link"));
  CHECK(read_file(root / "real.txt") == "keep me\n");
  CHECK(fs::is_fifo(fs::symlink_status(root / "fifo")));
  CHECK(fs::is_empty(root / "elsewhere"));
}

TEST_CASE("a report set is replaced as a whole - and leftovers of killed runs are cleaned",
          "[cli][paths]") {
  const auto root = fresh_temp_dir("publish-set");
  const auto case_file = root / "x.toml";
  write(case_file, example_case());
  const auto out = root / "out";
  const std::string args = "check " + q(case_file) +
                           " --criteria criteria/mil-f-8785a.toml --out " + q(out) + " --json " +
                           q(out / "r.json") + " --quiet";
  auto r = run_fqcheck(args);
  REQUIRE((r.status == 0 || r.status == 1));
  const auto first = snapshot(out / "x");
  CHECK(first.count("README.md") == 1);
  CHECK(first.count("cruise.md") == 1);
  const std::string json = read_file(out / "r.json");

  // What kill -9 leaves: a half-built set and a temporary JSON file. The published set is
  // untouched by them; the next run removes them and publishes a complete set.
  const auto dead = std::to_string(dead_pid());
  write(out / (".fqcheck-tmp-x-" + dead) / "README.md", "half-written\n");
  write(out / (".r.json.tmp." + dead), std::string(1 << 20, '{'));
  write(out / "x" / "stale-condition.md", "from an older case file\n");
  CHECK(read_file(out / "x" / "README.md") == first.at("README.md"));
  r = run_fqcheck(args);
  REQUIRE((r.status == 0 || r.status == 1));
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(out)) names.insert(e.path().filename().string());
  CHECK(names == std::set<std::string>{"r.json", "x"});
  CHECK(snapshot(out / "x") == first);  // the whole set, without the stale page
  CHECK(read_file(out / "r.json") == json);
}

TEST_CASE("display names are escaped in the Markdown tables", "[cli][paths]") {
  const auto root = fresh_temp_dir("escaped-names");
  std::string text = replace_first(example_case(), "id = \"cruise\"",
                                   "id = \"cruise\"\nname = \"Cruise | 1\\nsecond line\\u0007\"");
  text = replace_first(text, "name = \"washed-out yaw damper\"", "name = \"YD [a|b] <i>\"");
  write(root / "x.toml", text);
  const auto r =
      run_fqcheck("check " + q(root / "x.toml") +
                  " --criteria criteria/mil-f-8785a.toml --quiet --out " + q(root / "out"));
  REQUIRE((r.status == 0 || r.status == 1));
  for (const char* page : {"README.md", "cruise.md"}) {
    INFO(page);
    const auto md = read_file(root / "out" / "x" / page);
    for (char c : md) {
      const auto u = static_cast<unsigned char>(c);
      CHECK((u >= 0x20 || c == '\n'));
    }
    CHECK_THAT(md, Catch::Contains("YD &#91;a&#124;b&#93; &lt;i&gt;"));
    CHECK_THAT(md, !Catch::Contains("a|b"));
  }
  // The summary table keeps its 8 cell borders on every row.
  const auto index = read_file(root / "out" / "x" / "README.md");
  CHECK_THAT(index, Catch::Contains("[Cruise &#124; 1 second line ](cruise.md)"));
  std::istringstream lines(index);
  std::string line;
  std::size_t rows = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("| [", 0) != 0) continue;
    CHECK(std::count(line.begin(), line.end(), '|') == 10);
    ++rows;
  }
  CHECK(rows == 2);
}
