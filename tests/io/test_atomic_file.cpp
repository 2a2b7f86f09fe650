#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fqcheck/io/atomic_file.hpp"

namespace fs = std::filesystem;

TEST_CASE("atomic writes replace whole files and report the real error", "[io]") {
  const auto dir = fs::temp_directory_path() / "fqcheck-atomic";
  fs::remove_all(dir);
  const auto f = dir / "sub" / "out.txt";
  fqcheck::write_file_atomically(f, "first\n");
  fqcheck::write_file_atomically(f, "second\n");
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK(ss.str() == "second\n");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir / "sub")) {
    (void)e;
    ++files;
  }
  CHECK(files == 1);  // no temporary left behind
  // A directory in the way: the message names the cause, and nothing is left behind.
  fs::create_directories(dir / "blocked" / "inner");
  try {
    fqcheck::write_file_atomically(dir / "blocked", "x");
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("cannot replace"));
    CHECK_THAT(std::string(e.what()), !Catch::Contains("Success"));
  }
  CHECK(fs::is_directory(dir / "blocked" / "inner"));
}
