#pragma once
// `fqcheck analyze`: a recorded flight-test trace through the same measurements, grading and
// reports as a simulated airplane.
//
//   read (CSV + trace description) -> condition (resample, gaps, despike, trim, low-pass)
//   -> segment (inputs from the control channels, 8785C 50 % time origin) -> per segment a
//   maneuver with a purpose -> measure (evaluation/trace_metrics.hpp) -> grade (optional)
//
// Purpose of a segment (a documented rule; the file carries no test plan):
//   rudder doublet or pulse -> dutch_roll; aileron pulse -> roll_mode; bank and release ->
//   spiral; aileron step -> large_roll when |delta_a| >= large_step_threshold_deg (thesis:
//   20 and 15 deg large, 6-2 deg small), else small_roll; aileron doublet -> excitation;
//   anything else -> custom.
// A segment that is not usable (spans a data gap, unclassified, ...) is kept with every
// measurement indeterminate and its reason. Each segment's trace is the conditioned data from
// its trim window to its window end, with time zero moved to the segment's time origin.
//
// Equivalent-system fit (flighttest/equivalent_system.hpp, docs/equivalent-system.md "Use in
// fqcheck analyze"): every usable segment with a control input (all but bank-and-release) is
// fitted on its own window [trim start, window end] of the conditioned data WITHOUT the
// low-pass (output error models the noise; a filter on the responses but not on the inputs
// would bias the fit), with
//   inputs   delta_a, and the pilot's rudder: delta_r_pilot, else delta_r - delta_r_sas, else
//            delta_r (the equivalent system of an augmented airplane is its response to the
//            pilot's input), each minus its mean over the segment's trim window (before the
//            input) when that holds >= 5 samples
//   trim     RecordedOptions::equivalent_system_condition, else the trace metadata
//            (equivalent_system_condition_from_metadata); without U0 the fit is not attempted
// and timed (RecordedFit::fit_time_s). Each maneuver's readings are then cross-checked
// against a fitted system (evaluation/model_cross_check.hpp, cross_check_readings_against_fit):
// per reading, the maneuver's own fit when it supports the reading's mode, else the fit of
// the file that supports that mode with the smallest relative bound, else not_comparable with
// the reasons. Verdicts using a disagreeing reading are flagged (mark_model_disagreements).
//
// Grading basis equivalent_system (criteria/criteria.hpp): a requirement whose every metric a
// fit supports (FittedSystemMetricSource::supports) is graded once on the fitted modes, as
// maneuver "equivalent_system", basis "equivalent_system"; otherwise on the readings, with
// basis "time_history (equivalent system not valid)" and a note with the fit's reasons.
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fqcheck/criteria/criteria.hpp"
#include "fqcheck/evaluation/check_case.hpp"
#include "fqcheck/flighttest/conditioning.hpp"
#include "fqcheck/flighttest/equivalent_system.hpp"
#include "fqcheck/flighttest/segmentation.hpp"

namespace fqcheck::evaluation {

struct RecordedOptions {
  std::optional<ManeuverKind> whole_trace_kind;  // --maneuver: one maneuver of this kind
  double large_step_threshold_deg = 10.0;
  // Peak fitting on recorded data: +- T_d/6 when T_d is known from the file's doublet,
  // else this (s).
  double peak_fit_half_width_s = 0.5;
  flighttest::ConditioningOptions conditioning;
  flighttest::SegmentationOptions segmentation;
  std::vector<io::DescribedSegment> described_segments;  // from the description, if any
  AircraftClass aircraft_class = AircraftClass::III;
  FlightPhaseCategory category = FlightPhaseCategory::B;
  int level = 1;
  // Equivalent-system fit of each maneuver (see above).
  bool fit_equivalent_system = true;
  std::optional<flighttest::EquivalentSystemCondition> equivalent_system_condition;
  flighttest::EquivalentSystemOptions equivalent_system;
};

// The equivalent-system fit of one maneuver (index-aligned with the configuration's maneuvers).
struct RecordedFit {
  std::string maneuver_id;
  bool attempted = false;
  std::string reason;        // why not attempted
  std::string rudder_input;  // the rudder channel(s) used as input, in words
  double window_start_s = std::numeric_limits<double>::quiet_NaN();  // file time
  double window_end_s = std::numeric_limits<double>::quiet_NaN();
  double fit_time_s = 0.0;  // wall-clock time of the fit (window building included)
  flighttest::EquivalentSystemSummary summary;
};

struct RecordedAnalysis {
  CaseResult result;  // one condition ("recorded"), one configuration ("recorded")
  flighttest::ConditioningReport conditioning;
  flighttest::SegmentationResult segmentation;
  std::vector<RecordedFit> fits;  // one per maneuver, in maneuver order
};

// The trim of the equivalent system from the trace metadata ([metadata] of the trace
// description, docs/trace-format.md): true_airspeed_ft_s (required, > 0), theta0_deg
// (default 0), axes = "stability" | "body" (default stability), trim_alpha_deg (body axes,
// default 0), gravity_ft_s2 (default 32.174). nullopt with *why when absent or not a number.
std::optional<flighttest::EquivalentSystemCondition> equivalent_system_condition_from_metadata(
    const Trace& trace, std::string* why);

// The modal metrics of the file's fitted equivalent systems, as a MetricSource (the
// counterpart of ModelMetricSource for recorded data): zeta_d, omega_nd, zeta_d omega_nd,
// T_d, |phi/beta|_d (fitted eigenvector), tau_R, spiral T_2 / T_1/2, and
// roll_spiral_damping_frequency_product (mode_absent when the fit that supports both real
// roots has them). Each mode from the fit that supports it (model_cross_check.hpp
// fit_support) with the smallest relative 1-sigma bound; provenance: the fitted maneuver,
// the value's white and coloured-residual bounds, the fit's validity and mismatch; a mode no
// fit supports is indeterminate with the fits' reasons.
class FittedSystemMetricSource : public criteria::MetricSource {
 public:
  explicit FittedSystemMetricSource(const std::vector<RecordedFit>& fits);
  measure::Measurement measure(const criteria::MetricQuery& query) override;
  // True when a fit supports the metric; *why otherwise.
  bool supports(std::string_view metric, std::string* why) const;

 private:
  const RecordedFit* best_for(std::string_view mode, std::string* why) const;
  const std::vector<RecordedFit>& fits_;
};

ManeuverPurpose recorded_purpose(ManeuverKind kind, double magnitude_deg,
                                 double large_step_threshold_deg);

// `criteria` null: measure only (no verdicts).
RecordedAnalysis analyze_recorded(const Trace& trace, const std::string& source_name,
                                  const criteria::Criteria* criteria,
                                  const RecordedOptions& options);

}  // namespace fqcheck::evaluation
