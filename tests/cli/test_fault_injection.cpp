// Fault injection (issue 16): adversarial inputs through the real binary, each with its
// expected exit status and message pattern, under a 4 GiB address-space limit and a 10-s
// time limit. Nothing may crash (a signal), hang (timeout) or exhaust memory; a refusal is
// exit 2 with a message naming the file and key (or the option), never an internal error
// (exit 3); a valid but odd input runs (exit 0 or 1); no output lands outside --out.
// Under AddressSanitizer (scripts/asan.sh) the address-space limit is left out: ASan reserves
// terabytes of shadow address space at start-up.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "cli_support.hpp"

using namespace fqcheck::testing;
namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
#define FQCHECK_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FQCHECK_TEST_ASAN 1
#endif
#endif

namespace {

#if defined(FQCHECK_TEST_ASAN)
const char* const kMemoryLimit = "";
#else
const char* const kMemoryLimit = "ulimit -v 4194304 && ";
#endif

// `fqcheck ARGS` in `dir` under ulimit -v 4 GiB and timeout 10 s; 124 = timed out.
RunResult run_limited(const fs::path& dir, const std::string& args) {
  const std::string cmd = "cd '" + dir.string() + "' && " + kMemoryLimit + "timeout 10 '" +
                          std::string(FQCHECK_BINARY) + "' " + args + " 2>&1";
  RunResult r;
  FILE* p = ::popen(("bash -c \"" + cmd + "\"").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int s = ::pclose(p);
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : 128 + (WIFSIGNALED(s) ? WTERMSIG(s) : 0);
  return r;
}

// A temporary folder of this process (concurrent test runs do not share it).
fs::path own_temp_dir(const std::string& name) {
  return fresh_temp_dir(name + "-" + std::to_string(::getpid()));
}

std::string replace_text(std::string text, const std::string& from, const std::string& to) {
  const auto i = text.find(from);
  REQUIRE(i != std::string::npos);
  return text.replace(i, from.size(), to);
}

std::string replace_line(const std::string& text, const std::string& key,
                         const std::string& value) {
  std::istringstream in(text);
  std::string line, out;
  bool done = false;
  while (std::getline(in, line)) {
    if (!done && line.rfind(key + " = ", 0) == 0) {
      line = key + " = " + value;
      done = true;
    }
    out += line + "\n";
  }
  REQUIRE(done);
  return out;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) s.insert(e.path().string());
  return s;
}

const std::string& example() {
  static const std::string text = read_file(fs::path(FQCHECK_SOURCE_DIR) / "tests" / "data" /
                                            "cases" / "example_dimensional.toml");
  return text;
}

}  // namespace

TEST_CASE("fault injection: every numeric case key at 0 - -1 - nan - inf - 1e308 - 1e-308",
          "[cli][faults]") {
  const auto dir = own_temp_dir("faults-keys");
  struct Key {
    const char* key;
    bool positive;      // 0 and negatives are refused
    bool tiny_refused;  // 1e-308 is outside the key's physical range
    const char* named;  // the key the message names (a parameter may be refused where used)
  };
  const Key keys[] = {{"true_airspeed_ft_s", true, true, "true_airspeed_ft_s"},
                      {"trim_alpha_deg", false, false, "trim_alpha_deg"},
                      {"Y_beta", false, false, "Y_beta"},
                      {"L_p", false, false, "L_p"},
                      {"N_r", false, false, "N_r"},
                      {"L_da", false, false, "L_da"},
                      {"K_r", false, false, "K_r"},
                      {"rudder_limit_deg", true, false, "limit_deg"}};
  const char* values[] = {"0", "-1", "nan", "inf", "1e308", "1e-308"};
  int runs = 0;
  for (const auto& k : keys) {
    for (const char* v : values) {
      const std::string value = v;
      write(dir / "c.toml", replace_line(example(), k.key, value));
      fs::remove_all(dir / "out");
      const auto before = listing(dir);
      const auto r =
          run_limited(dir, "check c.toml --criteria '" + std::string(FQCHECK_SOURCE_DIR) +
                               "/criteria/mil-f-8785c.toml' --out out --json out.json --quiet");
      INFO(k.key << " = " << value << ": exit " << r.status << "\n" << r.out);
      ++runs;
      const bool refused = value == "nan" || value == "inf" || value == "1e308" ||
                           (k.positive && (value == "0" || value == "-1")) ||
                           (k.tiny_refused && value == "1e-308");
      if (refused) {
        CHECK(r.status == 2);
        // located: file:line:column: the key
        CHECK(std::regex_search(
            r.out, std::regex("c\\.toml:[0-9]+:[0-9]+: [^ ]*" + std::string(k.named))));
        CHECK_FALSE(fs::exists(dir / "out.json"));
      } else {
        CHECK((r.status == 0 || r.status == 1));
        CHECK(fs::exists(dir / "out.json"));
      }
      // nothing outside the working folder's expected outputs
      for (const auto& p : listing(dir)) {
        if (before.count(p)) continue;
        const bool ours = p.find((dir / "out").string()) == 0 || p == (dir / "out.json").string();
        CHECK(ours);
      }
      fs::remove(dir / "out.json");
    }
  }
  CHECK(runs == 48);
  fs::remove_all(dir);
}

TEST_CASE("fault injection: case and criteria files truncated at every eighth of their length",
          "[cli][faults]") {
  const auto dir = own_temp_dir("faults-truncated");
  const std::string crit =
      read_file(fs::path(FQCHECK_SOURCE_DIR) / "criteria" / "mil-f-8785c.toml");
  for (int k = 1; k < 8; ++k) {
    write(dir / "c.toml", example().substr(0, example().size() * k / 8));
    auto r = run_limited(dir, "modal c.toml");
    INFO("case cut at " << k << "/8: " << r.out);
    CHECK((r.status == 0 || r.status == 2));
    if (r.status == 2) CHECK(std::regex_search(r.out, std::regex("c\\.toml:[0-9]+")));
    write(dir / "c.toml", example());
    write(dir / "k.toml", crit.substr(0, crit.size() * k / 8));
    r = run_limited(dir, "check c.toml --criteria k.toml --quiet");
    INFO("criteria cut at " << k << "/8: " << r.out);
    CHECK(r.status == 2);
    CHECK(std::regex_search(r.out, std::regex("k\\.toml:[0-9]+")));
  }
  fs::remove_all(dir);
}

TEST_CASE("fault injection: absurd command-line numbers - criteria values and recorded files",
          "[cli][faults]") {
  const auto dir = own_temp_dir("faults-misc");
  write(dir / "c.toml", example());
  const std::string src = FQCHECK_SOURCE_DIR;
  const std::string crit = read_file(fs::path(src) / "criteria" / "mil-f-8785c.toml");
  write(dir / "inf.toml", [&] {
    std::string t = crit;
    const std::string from =
        "{ level = 3, value = 10.0, source = \"the Level 3 cell spans all rows\" }";
    REQUIRE(t.find(from) != std::string::npos);
    t.replace(t.find(from), from.size(), "{ level = 3, value = inf }");
    return t;
  }());
  write(dir / "far.csv", "time_s,p_deg_s\n0,0\n0.01,0.1\n0.02,0.2\n0.03,0.3\n0.04,0.4\n1e12,0.5\n");
  write(dir / "empty.csv", "");
  write(dir / "garbage.csv", std::string("\x00\xff\xfe binary \x01\x02", 14));
  struct Row {
    std::string args;
    int status;
    const char* pattern;  // regex the output must contain
  };
  const Row rows[] = {
      {"simulate c.toml --condition cruise --config basic --maneuver aileron-step:1 --rate 0", 2,
       "--rate"},
      {"simulate c.toml --condition cruise --config basic --maneuver aileron-step:1 --rate 1.6e6",
       2, "--rate"},
      {"simulate c.toml --condition cruise --config basic --maneuver aileron-step:1 --duration -1",
       2, "--duration"},
      {"simulate c.toml --condition cruise --config basic --maneuver aileron-step:1 --duration 5e5",
       2, "budget"},
      {"simulate c.toml --condition cruise --config basic --maneuver aileron-step:1e308", 2,
       "maneuver.*outside"},
      {"simulate c.toml --condition cruise --config basic --maneuver aileron-pulse:5:1e9", 2,
       "hold time"},
      {"check c.toml --criteria '" + src + "/criteria/mil-f-8785c.toml' --set K_r=1e308 --quiet", 2,
       "--set.*K_r.*outside"},
      {"check c.toml --criteria '" + src + "/criteria/mil-f-8785c.toml' --set K_r=1e12 --quiet", 2,
       "--set"},
      {"check c.toml --level 9 --criteria '" + src + "/criteria/mil-f-8785c.toml' --quiet", 2,
       "--level"},
      // Named by the requirement's id (quoted: it has dots), the limit row by its position.
      {"check c.toml --criteria inf.toml --quiet", 2,
       "inf\\.toml:239:[0-9]+: requirement\\.\"8785C-3\\.3\\.1\\.2\"\\.limits\\[[0-9]+\\]\\.value: "
       "a limit must be a finite number"},
      {"analyze far.csv --map p=p_deg_s", 2, "far\\.csv.*samples"},
      {"analyze empty.csv", 2, "empty\\.csv"},
      {"analyze garbage.csv", 2, "garbage\\.csv"},
      {"check c.toml --criteria '" + src + "/criteria/mil-f-8785c.toml' --json /dev/null --quiet",
       2, "--json"},
  };
  for (const auto& row : rows) {
    const auto r = run_limited(dir, row.args);
    INFO(row.args << ": exit " << r.status << "\n" << r.out);
    CHECK(r.status == row.status);
    CHECK(std::regex_search(r.out, std::regex(row.pattern)));
  }
  fs::remove_all(dir);
}

TEST_CASE("fault injection: loop gains and coefficients beyond what can be simulated",
          "[cli][faults]") {
  // Each number is accepted alone (parameters and derivatives within 1e6, literal block gains
  // and coefficients unbounded), but the closed loop overflows, has a mode far beyond any
  // flight-control model (the simulator stalled at the rudder limiter) or divides by zero:
  // refused when the case is loaded, located, exit 2, never an internal error (exit 3).
  const auto dir = own_temp_dir("faults-loops");
  const std::string crit = std::string(FQCHECK_SOURCE_DIR) + "/criteria/mil-f-8785c.toml";
  struct Row {
    const char* what;
    std::string text;
    std::string args;  // after "check c.toml"
    int status;
    std::string pattern;
  };
  const std::string located = "c\\.toml:[0-9]+:[0-9]+: configuration\\.yd";
  const Row rows[] = {
      {"servo gain 1e308", replace_text(example(), "gain = 20.0", "gain = 1e308"), "", 2,
       located + ": condition 'cruise': the closed loop.*1e\\+09"},
      {"servo gain 1e11", replace_text(example(), "gain = 20.0", "gain = 1e11"), "", 2,
       located + ": .*dynamics matrix has an entry of 5\\.24e\\+10 per second"},
      {"servo gain 1e9", replace_text(example(), "gain = 20.0", "gain = 1e9"), "", 2,
       located + ": .*a mode at 1\\.6[0-9]*e\\+04 rad/s"},
      {"servo gain 1e6 (accepted)", replace_text(example(), "gain = 20.0", "gain = 1e6"), "", 1,
       ""},
      {"N_dr -1e6 with --set K_r=1e6", replace_line(example(), "N_dr", "-1e6"), "--set K_r=1e6", 2,
       located + ": condition 'cruise': the closed loop has a mode at [0-9.]+e\\+06 rad/s"},
      {"N_dr -1e6 alone (accepted)", replace_line(example(), "N_dr", "-1e6"), "", 1, ""},
      {"washout denominator [1e-308, 1]",
       replace_text(example(), "denominator = [2.0, 1.0]", "denominator = [1e-308, 1.0]"), "", 2,
       "c\\.toml:[0-9]+:[0-9]+: configuration\\.yd\\.block\\.washout: the coefficients "
       "overflow"},
      {"Y_betadot = U0",
       replace_text(example(), "Y_beta = -41.686", "Y_beta = -41.686\nY_betadot = 726.5"), "", 2,
       "condition\\.cruise\\.derivatives\\.Y_betadot: 1 - Y_betadot / U0 = 0"},
  };
  for (const auto& row : rows) {
    write(dir / "c.toml", row.text);
    for (const std::string& cmd : {"check c.toml --quiet --criteria '" + crit + "' " + row.args,
                                   "modal c.toml " + row.args}) {
      const auto r = run_limited(dir, cmd);
      INFO(row.what << ": " << cmd << ": exit " << r.status << "\n" << r.out);
      if (row.status == 2) {
        CHECK(r.status == 2);
        CHECK(std::regex_search(r.out, std::regex(row.pattern)));
      } else {
        CHECK((r.status == 0 || r.status == 1));
      }
      CHECK_THAT(r.out, !Catch::Contains("internal error"));
    }
  }
  fs::remove_all(dir);
}
