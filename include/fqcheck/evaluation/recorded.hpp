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
#include <optional>
#include <string>
#include <vector>

#include "fqcheck/criteria/criteria.hpp"
#include "fqcheck/evaluation/check_case.hpp"
#include "fqcheck/flighttest/conditioning.hpp"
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
};

struct RecordedAnalysis {
  CaseResult result;  // one condition ("recorded"), one configuration ("recorded")
  flighttest::ConditioningReport conditioning;
  flighttest::SegmentationResult segmentation;
};

ManeuverPurpose recorded_purpose(ManeuverKind kind, double magnitude_deg,
                                 double large_step_threshold_deg);

// `criteria` null: measure only (no verdicts).
RecordedAnalysis analyze_recorded(const Trace& trace, const std::string& source_name,
                                  const criteria::Criteria* criteria,
                                  const RecordedOptions& options);

}  // namespace fqcheck::evaluation
