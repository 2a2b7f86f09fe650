#pragma once
// Metrics of one maneuver's trace, on demand: the bridge between the rule engine (which asks
// for a metric only when a verdict depends on it) and the measurement modules. The same
// source serves simulated traces (`fqcheck check`) and recorded ones (`fqcheck analyze`).
//
// Timing comes from the maneuver definition, never guessed from the response:
//   input start   spec.start_s (for recorded data: the 8785C 50 %-of-amplitude time)
//   input end     doublet: start + hold + second_hold; pulse: start + hold;
//                 step: the stop-rule removal time if it fired, else start + hold if finite
// Quantities one maneuver cannot give by itself come from the configuration's other
// maneuvers (MeasurementContext): T_d and zeta_d from the rudder doublet (the thesis's own
// practice) and tau_R from the aileron pulse, falling back to the eigenvalues of the model
// when the trace measurement is indeterminate or there is no model; the provenance notes
// say which source was used.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fqcheck/core/maneuver.hpp"
#include "fqcheck/core/trace.hpp"
#include "fqcheck/criteria/engine.hpp"

namespace fqcheck::evaluation {

struct ContextValue {
  double value = 0.0;
  std::string source;  // "trace: rudder_doublet_5", "eigenvalue", ...
};

struct MeasurementContext {
  std::optional<ContextValue> dutch_roll_period_s;
  std::optional<ContextValue> dutch_roll_damping_ratio;
  std::optional<ContextValue> roll_mode_time_constant_s;
  // Recorded (noisy) data: peak times and values from a least-squares parabola over
  // +- this half width instead of three samples (phases, oscillation ratios). 0 = off.
  double peak_fit_half_width_s = 0.0;
};

struct ManeuverTiming {
  double input_start_s = 0.0;
  double input_end_s = std::numeric_limits<double>::quiet_NaN();  // NaN: held to the end
};
// The timing rules above; `input_removed_s` is the simulator's stop-rule time (NaN if none).
ManeuverTiming maneuver_timing(const ManeuverSpec& spec, double input_removed_s);

// A metric source that remembers what it was asked (for reports and JSON).
class ManeuverMetricSource : public criteria::MetricSource {
 public:
  // Every measurement taken so far, in query order.
  virtual const std::vector<measure::Measurement>& taken() const = 0;
};

class TraceMetricSource : public ManeuverMetricSource {
 public:
  TraceMetricSource(const Trace& trace, ManeuverSpec spec, ManeuverTiming timing,
                    MeasurementContext context);
  measure::Measurement measure(const criteria::MetricQuery& query) override;
  const std::vector<measure::Measurement>& taken() const override { return taken_; }
  const ManeuverTiming& timing() const { return timing_; }

 private:
  measure::Measurement compute(const criteria::MetricQuery& q);
  const Trace& trace_;
  ManeuverSpec spec_;
  ManeuverTiming timing_;
  MeasurementContext context_;
  std::vector<std::pair<criteria::MetricQuery, measure::Measurement>> cache_;
  std::vector<measure::Measurement> taken_;
};

// A maneuver whose data cannot be measured (a recorded segment across a gap, an
// unclassified input): every metric indeterminate with the reason.
class UnavailableMetricSource : public ManeuverMetricSource {
 public:
  explicit UnavailableMetricSource(std::string reason) : reason_(std::move(reason)) {}
  measure::Measurement measure(const criteria::MetricQuery& query) override;
  const std::vector<measure::Measurement>& taken() const override { return taken_; }

 private:
  std::string reason_;
  std::vector<measure::Measurement> taken_;
};

// Configuration-level metrics that no trace gives (|phi/beta|_d from modal analysis).
class FixedMetricSource : public criteria::MetricSource {
 public:
  void set(measure::Measurement m);
  measure::Measurement measure(const criteria::MetricQuery& query) override;

 private:
  std::map<std::string, measure::Measurement> values_;
};

// The Dutch-roll period other measurements are scaled by (psi_beta, angle p/beta,
// Delta beta_max windows): the mean of the full-period readings of every peak pair of a
// dutch_roll_period measurement (its provenance table), not the least favourable pair that
// the requirement grades: psi_beta = -(360/T_d) t_n + (n-1) 360 is proportional to T_d's
// error, so the best estimate of T_d is wanted there. Falls back to the measured value.
ContextValue representative_dutch_roll_period(const measure::Measurement& period,
                                              const std::string& source);

// Context values taken from a configuration's dutch_roll and roll_mode maneuvers
// (first measured value of each), T_d by representative_dutch_roll_period.
void add_trace_context(MeasurementContext& ctx, const std::vector<measure::Measurement>& taken,
                       const std::string& maneuver_id);

// The metrics tabulated for a maneuver purpose in the reports (the thesis's Tables V-XIV
// columns); roll-performance k uses `roll_performance`.
std::vector<criteria::MetricQuery> standard_queries(
    ManeuverPurpose purpose, std::optional<criteria::RollPerformanceRequirement> roll_performance);

}  // namespace fqcheck::evaluation
