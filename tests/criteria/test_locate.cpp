// Finding criteria and case files by name (criteria/locate.hpp). These tests run from the
// build tree, so the source tree's criteria/ and cases/ are on the search path; the installed
// layout is checked by tests/consumer (scripts/consumer-test.sh).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "fqcheck/core/error.hpp"
#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/criteria/locate.hpp"
#include "fqcheck/io/case_file.hpp"

using namespace fqcheck;
using namespace fqcheck::criteria;
namespace fs = std::filesystem;

namespace {

fs::path shipped(const std::string& rel) {
  return fs::path(FQCHECK_SOURCE_DIR) / rel;
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}

fs::path fresh_dir(const std::string& name) {
  static int counter = 0;
  const auto d =
      fs::temp_directory_path() / ("fqcheck-locate-" + name + "-" + std::to_string(::getpid()) +
                                   "-" + std::to_string(counter++));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// Sets (or, with nullopt, unsets) an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      ::setenv(name, value->c_str(), 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

class ScopedCwd {
 public:
  explicit ScopedCwd(const fs::path& dir) : old_(fs::current_path()) { fs::current_path(dir); }
  ~ScopedCwd() { fs::current_path(old_); }
  ScopedCwd(const ScopedCwd&) = delete;
  ScopedCwd& operator=(const ScopedCwd&) = delete;

 private:
  fs::path old_;
};

InputError locate_error(DataKind kind, const std::string& arg) {
  try {
    locate_data_file(kind, arg);
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError for '" << arg << "'");
  throw;  // not reached
}

}  // namespace

TEST_CASE("a bare name finds the shipped criteria and cases - with or without .toml",
          "[criteria][locate]") {
  ScopedEnv no_env("FQCHECK_DATA_DIR", std::nullopt);
  CHECK(same_file(locate_criteria("mil-f-8785c"), shipped("criteria/mil-f-8785c.toml")));
  CHECK(same_file(locate_criteria("mil-f-8785c.toml"), shipped("criteria/mil-f-8785c.toml")));
  CHECK(same_file(locate_criteria("mil-f-8785a"), shipped("criteria/mil-f-8785a.toml")));
  CHECK(same_file(locate_case("mc135"), shipped("cases/mc135.toml")));
  CHECK(same_file(locate_case("navion.toml"), shipped("cases/navion.toml")));
  // The result is what the loaders take.
  CHECK(load_criteria(locate_criteria("mil-f-8785a")).spec == "MIL-F-8785A");
  CHECK(load_case(locate_case("b747")).conditions.size() == 3);
  // Kinds do not mix: a case is not a criteria file.
  CHECK_THROWS_AS(locate_criteria("mc135"), InputError);
}

TEST_CASE("an existing path is used as is - before any lookup", "[criteria][locate]") {
  ScopedEnv no_env("FQCHECK_DATA_DIR", std::nullopt);
  const auto abs = shipped("criteria/mil-f-8785c.toml");
  CHECK(locate_criteria(abs.string()) == abs);

  const auto dir = fresh_dir("cwd");
  write_file(dir / "mil-f-8785c.toml", "# a local file of the same name\n");
  write_file(dir / "mine.toml", "\n");
  write_file(dir / "sub" / "other.toml", "\n");
  ScopedCwd cwd(dir);
  CHECK(locate_criteria("mine.toml") == fs::path("mine.toml"));
  CHECK(locate_criteria("sub/other.toml") == fs::path("sub/other.toml"));
  // A file of the working directory wins over the shipped one of the same name...
  CHECK(locate_criteria("mil-f-8785c.toml") == fs::path("mil-f-8785c.toml"));
  // ...but only when it is named as it is: "mil-f-8785c" is not a file here, so it is a name.
  CHECK(same_file(locate_criteria("mil-f-8785c"), shipped("criteria/mil-f-8785c.toml")));
}

TEST_CASE("FQCHECK_DATA_DIR is searched first", "[criteria][locate]") {
  const auto data = fresh_dir("env");
  write_file(data / "criteria" / "custom.toml", "\n");
  write_file(data / "criteria" / "mil-f-8785c.toml", "# overrides the shipped one\n");
  write_file(data / "cases" / "my-airplane.toml", "\n");
  ScopedEnv env("FQCHECK_DATA_DIR", data.string());

  const auto path = data_search_path(DataKind::criteria);
  REQUIRE(path.size() >= 3);
  CHECK(path[0].path == data / "criteria");
  CHECK(path[0].origin == "$FQCHECK_DATA_DIR");
  CHECK(path[1].origin == "source tree");
  CHECK(same_file(path[1].path, shipped("criteria")));
  CHECK(path.back().origin == "installation");

  CHECK(locate_criteria("custom") == data / "criteria" / "custom.toml");
  CHECK(locate_criteria("mil-f-8785c") == data / "criteria" / "mil-f-8785c.toml");
  CHECK(locate_case("my-airplane") == data / "cases" / "my-airplane.toml");
  // Not in $FQCHECK_DATA_DIR: the next directory.
  CHECK(same_file(locate_criteria("mil-f-8785a"), shipped("criteria/mil-f-8785a.toml")));
  CHECK(same_file(locate_case("mc135"), shipped("cases/mc135.toml")));

  const auto names = known_data_names(DataKind::criteria);
  CHECK(names == std::vector<std::string>{"custom", "mil-f-8785a", "mil-f-8785c"});
}

TEST_CASE("an empty FQCHECK_DATA_DIR is ignored", "[criteria][locate]") {
  ScopedEnv env("FQCHECK_DATA_DIR", std::string());
  const auto path = data_search_path(DataKind::cases);
  REQUIRE_FALSE(path.empty());
  CHECK(path.front().origin == "source tree");
  CHECK(same_file(path.front().path, shipped("cases")));
}

TEST_CASE("the shipped names are known", "[criteria][locate]") {
  ScopedEnv no_env("FQCHECK_DATA_DIR", std::nullopt);
  CHECK(known_data_names(DataKind::criteria) ==
        std::vector<std::string>{"mil-f-8785a", "mil-f-8785c"});
  CHECK(known_data_names(DataKind::cases) == std::vector<std::string>{"b747", "mc135", "navion"});
  CHECK(data_kind_directory(DataKind::criteria) == "criteria");
  CHECK(data_kind_directory(DataKind::cases) == "cases");
}

TEST_CASE("an unknown name is an input error naming where fqcheck looked and what it knows",
          "[criteria][locate]") {
  ScopedEnv env("FQCHECK_DATA_DIR", fresh_dir("missing").string());
  const auto e = locate_error(DataKind::criteria, "mil-f-8785x");
  CHECK(e.where().file == "mil-f-8785x");
  CHECK_THAT(e.message(),
             Catch::StartsWith(
                 "cannot open criteria file: no such file here, nor a criteria file of that name"));
  CHECK_THAT(e.message(), Catch::Contains("looked for mil-f-8785x.toml in"));
  CHECK_THAT(e.message(), Catch::Contains("($FQCHECK_DATA_DIR)"));
  CHECK_THAT(e.message(), Catch::Contains(shipped("criteria").string() + " (source tree)"));
  CHECK_THAT(e.message(), Catch::Contains("(installation)"));
  CHECK_THAT(e.message(), Catch::EndsWith("known criteria (by name): mil-f-8785a, mil-f-8785c"));
  CHECK_THAT(std::string(e.what()), Catch::StartsWith("mil-f-8785x: cannot open criteria file"));

  const auto c = locate_error(DataKind::cases, "mc136");
  CHECK_THAT(
      c.message(),
      Catch::StartsWith("cannot open case file: no such file here, nor a case file of that name"));
  CHECK_THAT(c.message(), Catch::EndsWith("known cases (by name): b747, mc135, navion"));
}

TEST_CASE("a path that names nothing - a directory or nothing at all is an input error",
          "[criteria][locate]") {
  ScopedEnv no_env("FQCHECK_DATA_DIR", std::nullopt);
  const auto missing = locate_error(DataKind::criteria, "criteria/nonexistent.toml");
  CHECK(missing.where().file == "criteria/nonexistent.toml");
  CHECK_THAT(missing.message(),
             Catch::StartsWith("cannot open criteria file: no such file; known"));
  CHECK_THAT(missing.message(), Catch::Contains("mil-f-8785a, mil-f-8785c"));
  // A path is not a name: the directory part is not searched for in the data directories.
  CHECK_THROWS_AS(locate_case("./mc135"), InputError);

  const auto dir = fresh_dir("is-a-dir");
  CHECK_THAT(locate_error(DataKind::cases, dir.string()).message(),
             Catch::Contains("is a directory, not a case file"));
  CHECK_THAT(locate_error(DataKind::cases, "").message(), Catch::Contains("empty case file name"));
  CHECK_THAT(locate_error(DataKind::criteria, std::string("a\0b", 3)).message(),
             Catch::Contains("NUL"));
}
