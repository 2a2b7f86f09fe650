#pragma once
// The subcommands of the fqcheck program. Each returns the process exit status:
// 0 success; 1 a gated requirement failed or was indeterminate (check, analyze);
// 2 usage or input error (reported on stderr by the caller, which catches InputError).
#include <optional>
#include <string>
#include <vector>

namespace fqcheck::cli {

struct ModalArgs {
  std::string case_file;
  std::vector<std::string> conditions, configurations;  // empty = all
  std::vector<std::string> parameters;                  // NAME=VALUE overrides
  bool json = false;
};
int run_modal(const ModalArgs& a);

struct SimulateArgs {
  std::string case_file, condition, configuration, maneuver;
  std::vector<std::string> parameters;
  std::optional<std::string> csv;  // file; stdout when absent
  double sample_rate_hz = 100.0;
  double max_values = 2e7;  // budget of recorded values (SimulationOptions::max_recorded_values)
  std::optional<double> duration_s;
  std::optional<double> start_s;  // quiet lead-in before the input (recorded-data style)
  std::string integrator = "odeint";
  // Where the trace's metadata goes (report/trace_output.hpp): "sidecar" (FILE.json beside
  // --csv FILE; none on standard output), "comments" ('#' lines before the header), "none".
  std::string metadata = "sidecar";
};
int run_simulate(const SimulateArgs& a);

struct CheckArgs {
  std::vector<std::string> case_files;
  std::string criteria_file;
  std::optional<std::string> out_dir, json_file, junit_file;
  std::vector<std::string> gate;                        // configuration ids; empty = all
  std::vector<std::string> conditions, configurations;  // scope; empty = all
  bool gate_on_disagreement =
      false;  // a gated verdict whose reading disagrees with the model fails
  std::optional<int> level;
  std::vector<std::string> parameters;
  bool quiet = false;
};
int run_check(const CheckArgs& a);

struct AnalyzeArgs {
  std::string trace_file;
  std::optional<std::string> describe_file, maneuver, criteria_file, aircraft_class, category;
  std::vector<std::string> maps;
  std::optional<std::string> out_dir, json_file, junit_file;
  std::optional<int> level;
  bool quiet = false;
};
int run_analyze(const AnalyzeArgs& a);

// "K_A=125" -> {"K_A", 125}; throws InputError.
std::pair<std::string, double> parse_parameter_override(const std::string& text);

}  // namespace fqcheck::cli

#include "fqcheck/io/case_file.hpp"

namespace fqcheck::cli {
// The --set items as a parameter set (the last value of a repeated name wins). A name that is
// no parameter of any condition or configuration of the cases is an InputError listing the
// known ones, so that a typo in a study cannot pass silently.
ParameterSet parameter_overrides(const std::vector<std::string>& items,
                                 const std::vector<const CaseFile*>& cases);

}  // namespace fqcheck::cli
