#pragma once
// `fqcheck check`: for every flight condition and configuration of a case, simulate the test
// plan (the case's own plan if it has one, else the criteria's), measure each maneuver,
// grade every requirement with the rule engine, and keep everything (traces, measurements
// with provenance, verdicts) for the reports.
//
// Grading context per condition: the aircraft's Class, the condition's Flight Phase
// Category, flight phase and speed range (case file), the Level asked for. Plan entries sized
// to the airplane are resolved per configuration (size_for_airplane); waivers of the case
// are attached to their verdicts (Verdict::waiver) and left out of the gate. T_d, zeta_d and tau_R
// for the maneuvers that need them come from the configuration's rudder-doublet and aileron-pulse
// traces (evaluation/trace_metrics.hpp), else from the eigenvalues; |phi/beta|_d from the
// eigenvector of the Dutch-roll mode.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fqcheck/criteria/criteria.hpp"
#include "fqcheck/criteria/engine.hpp"
#include "fqcheck/evaluation/model_cross_check.hpp"
#include "fqcheck/evaluation/trace_metrics.hpp"
#include "fqcheck/io/case_file.hpp"
#include "fqcheck/modal/modal_analysis.hpp"
#include "fqcheck/sim/simulate.hpp"

namespace fqcheck::evaluation {

struct ManeuverResult {
  ManeuverSpec spec;  // as flown (record_for_modes may have extended the record)
  ManeuverTiming timing;
  SimulationResult simulation;
  std::vector<measure::Measurement> measurements;  // standard set + what grading asked for
  std::vector<CrossCheck> cross_checks;            // each reading beside the model's value
};

struct ConfigurationResult {
  std::string id, name;
  modal::ModalAnalysis modes;
  MeasurementContext context;
  std::vector<ManeuverResult> maneuvers;
  std::vector<criteria::Verdict> verdicts;
  bool gated = true;
};

struct ConditionResult {
  FlightCondition condition;
  std::vector<ConfigurationResult> configurations;
};

struct CaseResult {
  CaseFile case_file;
  std::vector<ConditionResult> conditions;
};

struct CheckOptions {
  int level = 1;
  std::vector<std::string> gate;  // configuration ids; empty = all
  // Scope (check --condition / --config): ids to check; empty = every one. Ids a case does
  // not have are skipped for that case (the CLI checks that each names something).
  std::vector<std::string> conditions, configurations;
  ParameterSet parameter_overrides;
  SimulationOptions simulation;
};

struct CheckResult {
  std::string criteria_file;
  std::string criteria_spec, criteria_title;
  std::string fqcheck_version;
  int level = 1;
  // --set NAME=VALUE overrides the run used (every output names them: a study is traceable).
  ParameterSet parameter_overrides;
  // --condition / --config scope of the run (empty = every one).
  std::vector<std::string> condition_scope, configuration_scope;
  std::vector<CaseResult> cases;

  // True when every verdict of every gated configuration is pass or not_applicable; waived
  // verdicts (Verdict::waiver) are left out.
  bool gated_pass() const;
  // Aggregate verdicts of gated configurations with Verdict::model_disagreement set.
  std::size_t gated_model_disagreements() const;
};

// Measures a configuration's maneuvers and grades them (shared by check and analyze):
//   1. the rudder doublet(s) and aileron pulse(s) with `first_pass` context (the model's
//      eigenvalues in a check, nothing for recorded data);
//   2. the context for the others: trace values from step 1 (add_trace_context), then
//      `complete` fills what is still missing (eigenvalues; recorded-data peak fitting);
//   3. every other maneuver's standard measurements with that context;
//   4. grading (if `criteria` is given) with the same sources, so every number is taken once.
// `make_source(i, context)` builds maneuver i's source. Fills cfg.context,
// cfg.maneuvers[i].measurements and cfg.verdicts.
using SourceFactory =
    std::function<std::unique_ptr<ManeuverMetricSource>(std::size_t, const MeasurementContext&)>;
void measure_and_grade(ConfigurationResult& cfg, const MeasurementContext& first_pass,
                       const std::function<void(MeasurementContext&)>& complete,
                       const SourceFactory& make_source,
                       std::optional<criteria::RollPerformanceRequirement> roll_performance,
                       const criteria::Criteria* criteria, const criteria::GradingContext& grading,
                       criteria::MetricSource* condition_source,
                       criteria::MetricSource* model_source = nullptr);

// Sets Verdict::model_disagreement (with a note) on every verdict whose governing
// maneuver's reading of a metric it used disagrees with its model cross-check; for verdicts
// graded on the modes, on any maneuver's reading of the same metric.
void mark_model_disagreements(ConfigurationResult& cfg);

// The maneuver as flown for a model: a spiral (bank-and-release) record is extended to two
// time constants of the model's spiral root after the release (at most 600 s), so that the
// trend of |phi| can be read; the note says so. Other maneuvers unchanged.
ManeuverSpec record_for_modes(const ManeuverSpec& spec, const modal::ModalAnalysis& modes);

// A plan entry sized to the airplane (core/maneuver.hpp, "Sizing to the airplane"):
//   magnitude_fraction_of_travel  magnitude_deg = fraction x the case's aileron or rudder travel
//   hold_roll_time_constants      hold_s = N x tau_R, tau_R = -1 / lambda of the model's roll
//                                 root
//   duration_dutch_roll_periods   duration_s = max(duration_s, end of the timed input + N x
//                                 T_d), T_d = 2 pi / omega_d of the model's Dutch-roll pair
//                                 (end of input = start for a held or stop-rule step), at most
//                                 kMaxManeuverTime_s
// and the note says what was chosen. An entry the model cannot size (no real roll root, no
// Dutch-roll pair and no duration_s) is an InputError naming the case file, the entry and the
// condition / configuration. Other entries are returned unchanged.
ManeuverSpec size_for_airplane(const ManeuverSpec& spec, const modal::ModalAnalysis& modes,
                               const CaseFile& c, std::string_view condition_id,
                               std::string_view configuration_id);

// The waiver of `c` that applies to a verdict of a condition / configuration, if any.
const Waiver* find_waiver(const CaseFile& c, const criteria::Verdict& v,
                          std::string_view condition_id, std::string_view configuration_id);

// Every waiver's requirement must name a requirement (id or paragraph) of the criteria:
// InputError at the waiver otherwise.
void check_waivers(const CaseFile& c, const criteria::Criteria& criteria);

CaseResult check_case(const CaseFile& c, const criteria::Criteria& criteria,
                      const CheckOptions& options);

// The roll-performance requirement for k at a Level (Tables IX / the thesis's 30 deg in 2 s),
// or nullopt when the criteria have no row for the Class/Category.
std::optional<criteria::RollPerformanceRequirement> roll_performance_for(
    const criteria::Criteria& criteria, AircraftClass c, FlightPhaseCategory cat, int level,
    std::optional<std::string> flight_phase = std::nullopt,
    std::optional<SpeedRange> speed_range = std::nullopt);

}  // namespace fqcheck::evaluation
