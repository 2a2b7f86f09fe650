#pragma once
// Running the fqcheck program from tests: exit status and captured output.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fqcheck::testing {

struct RunResult {
  int status = -1;
  std::string out;  // stdout and stderr
};

// Runs `fqcheck ARGS` in the source directory (so relative paths match the README).
inline RunResult run_fqcheck(const std::string& args) {
  const std::string cmd =
      std::string("cd '") + FQCHECK_SOURCE_DIR + "' && '" + FQCHECK_BINARY + "' " + args + " 2>&1";
  RunResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int s = ::pclose(p);
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return r;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::filesystem::path fresh_temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("fqcheck-test-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace fqcheck::testing
