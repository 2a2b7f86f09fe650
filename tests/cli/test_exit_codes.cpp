// Exit statuses and command-line misspellings (issue 16): 0 success, 1 a gated requirement
// fails, 2 usage or input error, 3 internal error or out of memory; unknown commands and
// options are answered with the nearest known name; `help [COMMAND]` and `--version` work on
// every command.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <new>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "cli_support.hpp"
#include "fqcheck/cli/app.hpp"
#include "fqcheck/core/error.hpp"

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

const char* const kCommands[] = {"modal", "simulate", "check", "analyze"};

// `sh -c SCRIPT` in the source directory, $FQCHECK the binary: exit status and standard output.
RunResult shell(const std::string& script) {
  const std::string cmd = std::string("cd '") + FQCHECK_SOURCE_DIR + "' && FQCHECK='" +
                          FQCHECK_BINARY + "' sh -c '" + script + "'";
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

// Only the standard error of `fqcheck ARGS` (standard output discarded); ARGS without quotes.
RunResult run_stderr(const std::string& args) {
  return shell("\"$FQCHECK\" " + args + " 2>&1 >/dev/null");
}

struct Caught {
  int status;
  std::string message;
};

template <class Throw>
Caught classify(Throw&& thrower) {
  std::ostringstream err;
  try {
    thrower();
  } catch (...) {
    const int status = fqcheck::cli::report_exception(std::current_exception(), err);
    return {status, err.str()};
  }
  FAIL("nothing thrown");
  return {-1, ""};
}

}  // namespace

TEST_CASE("exit status 0 for success 1 for a failed gate 2 for bad input", "[cli][exit]") {
  CHECK(run_fqcheck("modal cases/mc135.toml").status == 0);
  // The thesis's MC-135 basic airframe fails MIL-F-8785A Dutch-roll damping (reports/mc135).
  const auto gated = run_fqcheck("check cases/mc135.toml --quiet");
  CHECK(gated.status == 1);
  const auto missing = run_fqcheck("modal no-such-case.toml");
  CHECK(missing.status == 2);
  CHECK_THAT(missing.out, Catch::Contains("fqcheck: error: no-such-case.toml: cannot open"));
  CHECK_THAT(missing.out, !Catch::Contains("internal error"));
  const auto conversion = run_fqcheck("check cases/mc135.toml --level three");
  CHECK(conversion.status == 2);
  CHECK_THAT(conversion.out, Catch::Contains("--level"));
}

TEST_CASE("out of memory is exit 3 with a clear message", "[cli][exit]") {
#if defined(FQCHECK_TEST_ASAN)
  // ASan reserves terabytes of shadow memory (no ulimit -v) and aborts on a failed operator
  // new instead of throwing std::bad_alloc.
  WARN("skipped under AddressSanitizer");
#else
  // 1e10 samples inside a raised budget: the first allocation (80 GB) fails under 1 GiB.
  const std::string args =
      "simulate cases/mc135.toml --condition cruise1 --config basic --maneuver aileron-step:1 "
      "--rate 1e6 --duration 1e4 --max-values 1e12";
  // (timeout: should the simulator ever stop allocating the record up front, this fails
  // after 30 s instead of simulating 1e10 samples)
  const auto r = shell("ulimit -v 1048576 && exec timeout 30 \"$FQCHECK\" " + args + " 2>&1");
  INFO(r.out);
  CHECK(r.status == 3);
  CHECK_THAT(r.out, Catch::StartsWith("fqcheck: error: out of memory"));
  CHECK_THAT(r.out, !Catch::Contains("internal error"));
#endif
}

TEST_CASE("an output the system refuses to write is exit 2 naming the path", "[cli][exit]") {
  // /proc takes no new files, not even from root.
  const auto r = run_fqcheck(
      "analyze tests/data/traces/recorder_example.csv --describe "
      "tests/data/traces/recorder_example.toml --quiet --json /proc/fqcheck-test.json");
  INFO(r.out);
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Catch::StartsWith("fqcheck: error: cannot write '/proc/"));
  CHECK_THAT(r.out, !Catch::Contains("internal error"));
}

TEST_CASE("check and simulate outputs the system refuses are exit 2", "[cli][exit]") {
  // io/atomic_file.cpp throws IoError for I/O failures, for single files, streamed CSVs and
  // report folders alike.
  const std::string check = "check tests/data/cases/example_dimensional.toml --quiet ";
  const std::string sim =
      "simulate cases/mc135.toml --condition cruise1 --config basic --maneuver aileron-step:1 ";
  for (const std::string& args : {check + "--json /proc/fqcheck-test.json",
                                  check + "--out /proc/sys", sim + "--csv /proc/fqcheck.csv"}) {
    const auto r = run_fqcheck(args);
    INFO(args << ": exit " << r.status << "\n" << r.out);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Catch::Contains("/proc/") && !Catch::Contains("internal error"));
  }
}

TEST_CASE("simulating a diverging configuration past overflow is exit 2 naming --duration",
          "[cli][exit]") {
  // N_beta = -1000 per rad: a violently divergent directional mode, overflowing long before
  // 50 s.
  const auto dir = fresh_temp_dir("diverging-" + std::to_string(::getpid()));
  std::string text =
      read_file(fs::path(FQCHECK_TEST_DATA_DIR) / "cases" / "example_dimensional.toml");
  const std::string from = "N_beta = 0.72048";
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), "N_beta = -1000.0");
  std::ofstream(dir / "c.toml") << text;
  const auto r = run_fqcheck("simulate '" + (dir / "c.toml").string() +
                             "' --condition cruise --config basic --maneuver aileron-step:1 "
                             "--duration 50 --csv '" +
                             (dir / "c.csv").string() + "'");
  INFO(r.out);
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Catch::Contains("--duration") && Catch::Contains("diverges"));
  CHECK_FALSE(fs::exists(dir / "c.csv"));
  fs::remove_all(dir);
}

TEST_CASE("exceptions map to exit statuses and messages", "[cli][exit]") {
  using fqcheck::cli::ExitStatus;
  const auto bad = static_cast<int>(ExitStatus::bad_input);
  const auto internal = static_cast<int>(ExitStatus::internal_error);

  auto c = classify([] { throw fqcheck::InputError({"c.toml", 3, 7, "condition[0].id"}, "no"); });
  CHECK(c.status == bad);
  CHECK(c.message == "fqcheck: error: c.toml:3:7: condition[0].id: no\n");

  c = classify([] { throw fqcheck::IoError("cannot write 'x': Permission denied"); });
  CHECK(c.status == bad);
  CHECK(c.message == "fqcheck: error: cannot write 'x': Permission denied\n");

  c = classify([] {
    throw fs::filesystem_error("cannot create directory", fs::path("/x"),
                               std::make_error_code(std::errc::permission_denied));
  });
  CHECK(c.status == bad);
  CHECK_THAT(c.message, Catch::StartsWith("fqcheck: error: "));
  CHECK_THAT(c.message, Catch::Contains("/x"));

  c = classify([] { throw std::bad_alloc(); });
  CHECK(c.status == internal);
  CHECK_THAT(c.message, Catch::StartsWith("fqcheck: error: out of memory"));

  const auto asks_for_report = [](const std::string& m) {
    return m.rfind("fqcheck: internal error: ", 0) == 0 &&
           m.find("this is a bug in fqcheck") != std::string::npos &&
           m.find("please report it") != std::string::npos;
  };
  c = classify([] { throw std::invalid_argument("analyze_modes: non-finite entry in A"); });
  CHECK(c.status == internal);
  CHECK(asks_for_report(c.message));
  CHECK_THAT(c.message, Catch::Contains("non-finite entry in A"));
  c = classify([] { throw fqcheck::NumericalError("polynomial_roots: did not converge"); });
  CHECK(c.status == internal);
  CHECK(asks_for_report(c.message));
  CHECK_THAT(c.message, Catch::Contains("did not converge"));
  c = classify([] { throw std::logic_error("internal error: path outside"); });
  CHECK(c.status == internal);
  c = classify([] { throw std::runtime_error("anything else"); });
  CHECK(c.status == internal);
  CHECK(asks_for_report(c.message));
  c = classify([] { throw 42; });
  CHECK(c.status == internal);
  CHECK_THAT(c.message, Catch::StartsWith("fqcheck: internal error: an exception of unknown"));
}

TEST_CASE("unknown commands get exit 2 and the nearest command", "[cli][exit][spelling]") {
  struct Row {
    const char* args;
    const char* expect;
  };
  const Row rows[] = {
      {"chek",
       "fqcheck: error: unknown command 'chek'; did you mean 'check'? (known: modal, "
       "simulate, check, analyze)\n"},
      {"chek cases/mc135.toml --quiet",
       "fqcheck: error: unknown command 'chek'; did you mean 'check'? (known: modal, simulate, "
       "check, analyze)\n"},
      {"simulat",
       "fqcheck: error: unknown command 'simulat'; did you mean 'simulate'? (known: "
       "modal, simulate, check, analyze)\n"},
      {"anaylze",
       "fqcheck: error: unknown command 'anaylze'; did you mean 'analyze'? (known: "
       "modal, simulate, check, analyze)\n"},
      {"sweep --help",
       "fqcheck: error: unknown command 'sweep' (known: modal, simulate, check, analyze)\n"},
      {"help chek",
       "fqcheck: error: unknown command 'chek'; did you mean 'check'? (known: "
       "modal, simulate, check, analyze)\n"},
      {"''", "fqcheck: error: unknown command '' (known: modal, simulate, check, analyze)\n"},
  };
  for (const auto& row : rows) {
    const auto r = run_fqcheck(row.args);
    INFO(row.args << ": exit " << r.status << "\n" << r.out);
    CHECK(r.status == 2);
    CHECK(r.out == row.expect);
  }
  // Nothing on standard output (no help text) for an unknown command.
  CHECK(shell("\"$FQCHECK\" sweep --help 2>/dev/null").out.empty());
  const auto none = run_fqcheck("");
  CHECK(none.status == 2);
  CHECK_THAT(none.out, Catch::Contains("a command is required (known: modal, simulate"));
  const auto two = run_fqcheck("help check modal");
  CHECK(two.status == 2);
  CHECK_THAT(two.out, Catch::Contains("help takes at most one command"));
}

TEST_CASE("help and help COMMAND print the help and exit 0", "[cli][exit][spelling]") {
  const auto main_help = run_fqcheck("--help");
  REQUIRE(main_help.status == 0);
  CHECK_THAT(main_help.out, Catch::Contains("Usage:"));
  CHECK_THAT(main_help.out, Catch::Contains("SUBCOMMAND"));
  CHECK_THAT(main_help.out, Catch::Contains("3 internal error"));
  for (const char* args : {"help", "help --help", "help -h"}) {
    const auto r = run_fqcheck(args);
    INFO(args);
    CHECK(r.status == 0);
    CHECK(r.out == main_help.out);
  }
  for (const char* cmd : kCommands) {
    INFO(cmd);
    const auto direct = run_fqcheck(std::string(cmd) + " --help");
    const auto via_help = run_fqcheck(std::string("help ") + cmd);
    CHECK(direct.status == 0);
    CHECK(via_help.status == 0);
    CHECK_THAT(direct.out, Catch::Contains(std::string("fqcheck ") + cmd + " [OPTIONS]"));
    CHECK(via_help.out == direct.out);
    CHECK(direct.out != main_help.out);
  }
}

TEST_CASE("misspelled options get exit 2 and the nearest option", "[cli][exit][spelling]") {
  const std::string sim = "simulate cases/mc135.toml --config basic --maneuver aileron-step:1 ";
  struct Row {
    std::string args;
    std::string expect;  // the whole standard error
  };
  const Row rows[] = {
      {"check cases/mc135.toml --qiet",
       "fqcheck: error: check: unknown option '--qiet'; did you mean '--quiet'? (fqcheck check "
       "--help lists the options)\n"},
      {"check cases/mc135.toml -quiet",
       "fqcheck: error: check: unknown option '-quiet'; did you mean '--quiet'? (fqcheck check "
       "--help lists the options)\n"},
      {"check cases/mc135.toml --critera=criteria/mil-f-8785c.toml",
       "fqcheck: error: check: unknown option '--critera=criteria/mil-f-8785c.toml'; did you "
       "mean '--criteria'? (fqcheck check --help lists the options)\n"},
      {"check cases/mc135.toml --crit criteria/mil-f-8785c.toml",
       "fqcheck: error: check: unknown option '--crit'; did you mean '--criteria'? (fqcheck "
       "check --help lists the options)\n"},
      // The misspelling is named, not the required option it leaves missing.
      {sim + "--conditon cruise1",
       "fqcheck: error: simulate: unknown option '--conditon'; did you mean '--condition'? "
       "(fqcheck simulate --help lists the options)\n"},
      {"analyze tests/data/traces/recorder_example.csv --descibe x.toml",
       "fqcheck: error: analyze: unknown option '--descibe'; did you mean '--describe'? "
       "(fqcheck analyze --help lists the options)\n"},
      {"modal cases/mc135.toml --jsno",
       "fqcheck: error: modal: unknown option '--jsno'; did you mean '--json'? (fqcheck modal "
       "--help lists the options)\n"},
      {"--verison",
       "fqcheck: error: unknown option '--verison'; did you mean '--version'? "
       "(fqcheck --help lists the options)\n"},
      {"check cases/mc135.toml --frobnicate",
       "fqcheck: error: check: unknown option '--frobnicate' (fqcheck check --help lists the "
       "options)\n"},
  };
  for (const auto& row : rows) {
    const auto r = run_stderr(row.args);
    INFO(row.args << ": exit " << r.status << "\n" << r.out);
    CHECK(r.status == 2);
    CHECK(r.out == row.expect);
  }
  // Other parse errors keep CLI11's reason, with the command and the way to the options.
  const auto extra = run_stderr("modal cases/mc135.toml cases/mc135.toml");
  CHECK(extra.status == 2);
  CHECK_THAT(extra.out, Catch::StartsWith("fqcheck: error: modal: "));
  CHECK_THAT(extra.out, Catch::Contains("cases/mc135.toml"));
  CHECK_THAT(extra.out, Catch::EndsWith("(fqcheck modal --help lists the options)\n"));
  // A value that looks like an option is not mistaken for one.
  const auto negative = run_stderr(sim + "--condition cruise1 --duration -1");
  CHECK(negative.status == 2);
  CHECK_THAT(negative.out, Catch::Contains("--duration: the duration must be a positive"));
}

TEST_CASE("the version flag works on every command", "[cli][exit]") {
  const auto main_version = run_fqcheck("--version");
  REQUIRE(main_version.status == 0);
  CHECK(std::regex_match(main_version.out, std::regex("fqcheck [0-9]+\\.[0-9]+\\.[0-9]+\n")));
  for (const char* cmd : kCommands) {
    INFO(cmd);
    const auto r = run_fqcheck(std::string(cmd) + " --version");
    CHECK(r.status == 0);
    CHECK(r.out == main_version.out);
  }
  // Also after the positional arguments.
  const auto after = run_fqcheck("check cases/mc135.toml --version");
  CHECK(after.status == 0);
  CHECK(after.out == main_version.out);
}

TEST_CASE("edit distance and nearest name", "[cli][spelling]") {
  using fqcheck::cli::edit_distance;
  using fqcheck::cli::nearest_name;
  CHECK(edit_distance("", "") == 0);
  CHECK(edit_distance("check", "check") == 0);
  CHECK(edit_distance("chek", "check") == 1);       // deletion
  CHECK(edit_distance("checkk", "check") == 1);     // insertion
  CHECK(edit_distance("chxck", "check") == 1);      // substitution
  CHECK(edit_distance("anaylze", "analyze") == 1);  // transposition
  CHECK(edit_distance("", "modal") == 5);
  CHECK(edit_distance("kitten", "sitting") == 3);
  const std::vector<std::string> commands{"modal", "simulate", "check", "analyze"};
  CHECK(nearest_name("chek", commands) == "check");
  CHECK(nearest_name("modl", commands) == "modal");
  CHECK(nearest_name("simulat", commands) == "simulate");
  CHECK(nearest_name("sim", commands) == "simulate");  // a prefix
  CHECK(nearest_name("sweep", commands).empty());
  CHECK(nearest_name("", commands).empty());
  CHECK(nearest_name("ab", commands).empty());
  // Words of up to 4 characters need a closer match (1 edit), or to be a prefix.
  CHECK(nearest_name("mod", commands) == "modal");
  CHECK(nearest_name("mdl", commands).empty());  // 2 edits from "modal"
  CHECK(nearest_name("xyzzy", commands).empty());
}
