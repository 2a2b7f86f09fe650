#include "fqcheck/cli/app.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <new>
#include <optional>

#include "fqcheck/cli/commands.hpp"
#include "fqcheck/core/error.hpp"
#include "fqcheck/io/atomic_file.hpp"

#ifndef FQCHECK_VERSION
#define FQCHECK_VERSION "unknown"
#endif

namespace fqcheck::cli {

namespace {

constexpr int status(ExitStatus s) {
  return static_cast<int>(s);
}

const std::vector<std::string>& command_names() {
  static const std::vector<std::string> names{"modal", "simulate", "check", "analyze"};
  return names;
}

std::string joined(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const auto& x : items) out += (out.empty() ? "" : separator) + x;
  return out;
}

std::string unknown_command_message(std::string_view word) {
  std::string msg = fmt::format("unknown command '{}'", printable(word));
  if (const auto near = nearest_name(word, command_names()); !near.empty()) {
    msg += fmt::format("; did you mean '{}'?", near);
  }
  return msg + fmt::format(" (known: {})", joined(command_names(), ", "));
}

// The first option token among `args` that `app` does not define ("--qiet", "--qiet=1",
// "-quiet"), stopping at "--"; with the message naming the nearest known option.
std::optional<std::string> unknown_option_message(const CLI::App& app,
                                                  const std::vector<std::string>& args,
                                                  const std::string& command) {
  std::vector<std::string> longs, shorts;
  for (const auto* o : app.get_options()) {
    for (const auto& n : o->get_lnames()) longs.push_back(n);
    for (const auto& n : o->get_snames()) shorts.push_back(n);
  }
  const auto is_letter = [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z');
  };
  for (const auto& t : args) {
    if (t == "--") break;
    std::string name;
    if (t.size() > 2 && t.compare(0, 2, "--") == 0) {
      name = t.substr(2, t.find('=') == std::string::npos ? std::string::npos : t.find('=') - 2);
      if (std::find(longs.begin(), longs.end(), name) != longs.end()) continue;
    } else if (t.size() >= 2 && t[0] == '-' && is_letter(t[1])) {
      // "-h", or "-quiet": a long name with one dash (fqcheck has no other short options;
      // "-1" is a value)
      name = t.substr(1);
      if (std::find(shorts.begin(), shorts.end(), name) != shorts.end()) continue;
    } else {
      continue;
    }
    std::string msg =
        fmt::format("{}unknown option '{}'", command.empty() ? "" : command + ": ", printable(t));
    if (const auto near = nearest_name(name, longs); !near.empty()) {
      msg += fmt::format("; did you mean '--{}'?", near);
    }
    return msg + fmt::format(" (fqcheck {}--help lists the options)",
                             command.empty() ? "" : command + " ");
  }
  return std::nullopt;
}

}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // d[i][j]: distance between the first i characters of a and the first j of b.
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates) {
  if (word.empty() || word.size() > 64) return "";
  const std::size_t limit = word.size() <= 4 ? 1 : 2;
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const auto& c : candidates) {
    const std::size_t dist = edit_distance(word, c);
    if (dist < best_distance) {
      best = c;
      best_distance = dist;
    }
  }
  if (!best.empty()) return best;
  if (word.size() >= 3) {
    for (const auto& c : candidates) {
      if (c.size() > word.size() && c.compare(0, word.size(), word) == 0) return c;
    }
  }
  return "";
}

int report_exception(std::exception_ptr e, std::ostream& err) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError& x) {
    err << "fqcheck: error: " << x.what() << "\n";
    return status(ExitStatus::bad_input);
  } catch (const IoError& x) {
    err << "fqcheck: error: " << x.what() << "\n";
    return status(ExitStatus::bad_input);
  } catch (const std::filesystem::filesystem_error& x) {
    // The system refused an operation on a path the user named (permission, missing folder).
    err << "fqcheck: error: " << x.what() << "\n";
    return status(ExitStatus::bad_input);
  } catch (const std::bad_alloc&) {
    err << "fqcheck: error: out of memory: the command needs more memory than this process may "
           "use (see ulimit -v); shorten the records or lower the sample rate\n";
    return status(ExitStatus::internal_error);
  } catch (const NumericalError& x) {
    err << "fqcheck: internal error: numerical failure: " << x.what() << "\n"
        << "fqcheck: the model was accepted but a numerical method failed on it; unless its "
           "gains or derivatives are extreme, this is a bug in fqcheck "
        << FQCHECK_VERSION << ": please report it with the command line and the input files\n";
    return status(ExitStatus::internal_error);
  } catch (const std::exception& x) {
    err << "fqcheck: internal error: " << x.what() << "\n"
        << "fqcheck: this is a bug in fqcheck " << FQCHECK_VERSION
        << " (bad input is refused with a located message and exit status 2); please report "
           "it with the command line and the input files\n";
    return status(ExitStatus::internal_error);
  } catch (...) {
    err << "fqcheck: internal error: an exception of unknown type\n"
        << "fqcheck: this is a bug in fqcheck " << FQCHECK_VERSION
        << "; please report it with the command line and the input files\n";
    return status(ExitStatus::internal_error);
  }
}

int run(int argc, char** argv) {
  // `fqcheck help [COMMAND]` is `fqcheck [COMMAND] --help`; an unknown command is answered
  // here (CLI11 would let `fqcheck sweep --help` print the main help and exit 0).
  std::vector<std::string> args(argv + std::min(argc, 1), argv + std::max(argc, 1));
  const std::string program = argc > 0 && argv[0] && *argv[0] ? argv[0] : "fqcheck";
  const auto known = [](const std::string& w) {
    const auto& n = command_names();
    return std::find(n.begin(), n.end(), w) != n.end();
  };
  if (args.empty()) {
    std::cerr << "fqcheck: error: a command is required (known: " << joined(command_names(), ", ")
              << "; fqcheck help COMMAND describes one)\n";
    return status(ExitStatus::bad_input);
  }
  if (args[0] == "help") {
    if (args.size() > 2) {
      std::cerr << "fqcheck: error: help takes at most one command (fqcheck help COMMAND)\n";
      return status(ExitStatus::bad_input);
    }
    if (args.size() == 2 && !known(args[1]) && args[1] != "--help" && args[1] != "-h") {
      std::cerr << "fqcheck: error: " << unknown_command_message(args[1]) << "\n";
      return status(ExitStatus::bad_input);
    }
    args = args.size() == 2 && known(args[1]) ? std::vector<std::string>{args[1], "--help"}
                                              : std::vector<std::string>{"--help"};
  } else if ((args[0].empty() || args[0][0] != '-') && !known(args[0])) {
    std::cerr << "fqcheck: error: " << unknown_command_message(args[0]) << "\n";
    return status(ExitStatus::bad_input);
  }

  CLI::App app{
      "fqcheck: lateral-directional flying-qualities checks (MIL-F-8785A/C) from "
      "simulated or recorded time histories"};
  const std::string version = std::string("fqcheck ") + FQCHECK_VERSION;
  app.set_version_flag("--version", version);
  app.require_subcommand(1);
  app.footer(
      "fqcheck help COMMAND (or fqcheck COMMAND --help) describes a command.\n"
      "Exit status: 0 success, 1 a gated requirement fails or is indeterminate (or analyze "
      "found no usable maneuver), 2 usage or input error, 3 internal error or out of memory.");

  ModalArgs modal;
  auto* m = app.add_subcommand("modal", "eigenvalues, modes and numerators of each configuration");
  m->add_option("case", modal.case_file, "case file (TOML)")->required();
  m->add_option("--condition", modal.conditions, "flight condition id (repeatable; default all)");
  m->add_option("--config", modal.configurations, "configuration id (repeatable; default all)");
  m->add_option("--set", modal.parameters, "parameter override NAME=VALUE (repeatable)");
  m->add_flag("--json", modal.json, "JSON (schema fqcheck-modal/1) instead of a table");

  SimulateArgs sim;
  auto* s = app.add_subcommand("simulate", "simulate one maneuver and write the trace as CSV");
  s->add_option("case", sim.case_file, "case file (TOML)")->required();
  s->add_option("--condition", sim.condition, "flight condition id")->required();
  s->add_option("--config", sim.configuration, "configuration id")->required();
  s->add_option("--maneuver", sim.maneuver,
                "KIND:MAGNITUDE[:HOLD[:SECOND_HOLD]], e.g. aileron-step:1, rudder-doublet:5, "
                "bank-release:20, or a test-plan id such as aileron_step_20")
      ->required();
  s->add_option("--csv", sim.csv,
                "output CSV file: plain CSV, header first, units in the column names; the "
                "metadata in FILE.json beside it (default: standard output, the CSV alone, no "
                "metadata; see --metadata)");
  s->add_option("--metadata", sim.metadata,
                "where the metadata goes: sidecar (default; FILE.json beside --csv FILE, none "
                "on standard output), comments ('#' lines before the header, the earlier "
                "format), none");
  s->add_option("--rate", sim.sample_rate_hz, "sample rate, Hz (default 100)");
  s->add_option("--max-values", sim.max_values,
                "budget of recorded values, samples x channels (default 2e7, about 160 MB)");
  s->add_option("--duration", sim.duration_s, "record length, s");
  s->add_option("--start", sim.start_s,
                "input start, s (a quiet lead-in, as in recorded data; the record is extended)");
  s->add_option("--integrator", sim.integrator, "odeint (default) or exact");
  s->add_option("--set", sim.parameters, "parameter override NAME=VALUE (repeatable)");

  CheckArgs check;
  auto* c = app.add_subcommand("check", "simulate the test plan, measure, grade and report");
  c->add_option("case", check.case_files, "case file(s) (TOML)")->required();
  c->add_option("--criteria", check.criteria_file,
                "criteria file or a shipped criteria name (default mil-f-8785a; also mil-f-8785c)");
  c->add_option("--out", check.out_dir, "directory for the Markdown reports");
  c->add_option("--json", check.json_file, "JSON results file (schema fqcheck-results/2)");
  c->add_option("--junit", check.junit_file, "JUnit XML file");
  c->add_option("--condition", check.conditions,
                "flight condition id to check (repeatable; default all)");
  c->add_option("--config", check.configurations,
                "configuration id to check (repeatable; default all)");
  c->add_option("--gate", check.gate,
                "configuration ids whose verdicts set the exit code (default all)");
  c->add_flag("--gate-on-disagreement", check.gate_on_disagreement,
              "also fail (exit 1) when a gated verdict's reading disagrees with its model "
              "cross-check");
  c->add_option("--level", check.level, "Level to grade against (MIL-F-8785C; default 1)");
  c->add_option("--set", check.parameters, "parameter override NAME=VALUE (repeatable)");
  c->add_flag("--quiet", check.quiet, "no summary on standard output");

  AnalyzeArgs an;
  auto* a = app.add_subcommand("analyze", "measure (and grade) a recorded trace (CSV)");
  a->add_option("trace", an.trace_file, "trace file (CSV)")->required();
  a->add_option("--describe", an.describe_file, "trace description (TOML)");
  a->add_option("--maneuver", an.maneuver, "maneuver kind of the whole trace (skip segmentation)");
  a->add_option("--map", an.maps, "channel mapping NAME=COLUMN[:UNIT] (repeatable)");
  a->add_option("--criteria", an.criteria_file, "criteria file: grade the measurements");
  a->add_option("--class", an.aircraft_class, "aircraft Class (I, II-L, II-C, III, IV)");
  a->add_option("--category", an.category, "Flight Phase Category (A, B, C)");
  a->add_option("--out", an.out_dir, "directory for the Markdown report");
  a->add_option("--json", an.json_file, "JSON results file");
  a->add_option("--junit", an.junit_file, "JUnit XML file");
  a->add_option("--level", an.level, "Level to grade against (default 1)");
  a->add_flag("--quiet", an.quiet, "no summary on standard output");

  for (auto* sub : {m, s, c, a}) sub->set_version_flag("--version", version);

  // CLI11 takes the arguments in reverse order, without the program name.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  app.name(program);
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      app.exit(e, std::cout, std::cerr);  // --help, --version
      return status(ExitStatus::pass);
    }
    // A misspelled option is the likeliest cause of any parse error it comes with (a
    // required option reported missing, an unexpected argument): name it first.
    const bool sub = known(args[0]);
    const CLI::App& scope = sub ? *app.get_subcommand(args[0]) : app;
    const std::vector<std::string> rest(args.begin() + (sub ? 1 : 0), args.end());
    if (const auto msg = unknown_option_message(scope, rest, sub ? args[0] : "")) {
      std::cerr << "fqcheck: error: " << *msg << "\n";
    } else {
      std::cerr << "fqcheck: error: " << (sub ? args[0] + ": " : std::string()) << e.what()
                << " (fqcheck " << (sub ? args[0] + " " : std::string())
                << "--help lists the options)\n";
    }
    return status(ExitStatus::bad_input);
  } catch (...) {
    return report_exception(std::current_exception(), std::cerr);
  }
  try {
    if (m->parsed()) return run_modal(modal);
    if (s->parsed()) return run_simulate(sim);
    if (c->parsed()) return run_check(check);
    if (a->parsed()) return run_analyze(an);
  } catch (...) {
    return report_exception(std::current_exception(), std::cerr);
  }
  std::cerr << "fqcheck: error: a command is required (known: " << joined(command_names(), ", ")
            << ")\n";
  return status(ExitStatus::bad_input);
}

}  // namespace fqcheck::cli
