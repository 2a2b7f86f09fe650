#pragma once
// The result of one measurement on a trace: a value with its unit, a status, and the
// provenance of how it was taken (which samples, peaks, times, windows and definition), so
// that reports and plots can show exactly how each number was obtained.
//
// Measurements are total: bad or short data never throws and never yields a silent number.
// It yields status = indeterminate with a named reason; value is then NaN.
// A measured value may be infinite where the definition makes it so (e.g. the time to double
// of a convergent spiral is +inf); such values say why in provenance.notes.
//
// Uncertainty. `uncertainty` is the expanded uncertainty U of `value`, in `unit`: the
// reading is stated as value +- U, the interval meant to hold the true value with about
// 95 % confidence (U = coverage factor x standard uncertainty; the factor, 2 or Student's
// t for the degrees of freedom of a fit, is the provenance parameter "coverage_factor").
// NaN = not estimated: noise-free (simulated) readings and measurements without a noise
// model; graders then compare the value alone. An indeterminate measurement has NaN.
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace fqcheck::measure {

enum class Status { measured, indeterminate };
std::string_view status_name(Status s);  // "measured" / "indeterminate"

// A point of the trace used by the measurement: a peak, a crossing, a sample, a time origin.
struct TracePoint {
  std::string role;  // "peak 1", "valley 2", "T0", "T1 (36.8 %)", "input end", ...
  double time_s = 0.0;
  double value = 0.0;   // in the unit of `channel`
  std::string channel;  // channel the value belongs to
};

// A small table kept for provenance (e.g. every successive peak pair of a TPR evaluation).
struct ProvenanceTable {
  std::string name;
  std::vector<std::string> columns;  // column names carry units, e.g. "t1_s"
  std::vector<std::vector<double>> rows;
};

struct Provenance {
  std::string definition;  // the formula/definition used, in words
  std::string source;      // thesis equation/figure and MIL-F-8785C paragraph
  std::string channel;     // main channel measured
  double window_start_s = std::numeric_limits<double>::quiet_NaN();
  double window_end_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<TracePoint> points;
  std::vector<std::pair<std::string, double>>
      parameters;  // options/intermediates, named with units
  std::vector<ProvenanceTable> tables;
  std::vector<std::string> notes;  // flags and choices, e.g. "p at input removal taken as minimum"
};

struct Measurement {
  std::string metric;  // metric id (measure/metrics.hpp), e.g. "dutch_roll_damping_ratio"
  Status status = Status::indeterminate;
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string unit;    // "1", "rad/s", "s", "deg", "%", ...
  std::string reason;  // why indeterminate; empty when measured
  Provenance provenance;
  double uncertainty = std::numeric_limits<double>::quiet_NaN();  // expanded, see above

  bool ok() const noexcept { return status == Status::measured; }
  bool has_uncertainty() const noexcept { return ok() && std::isfinite(uncertainty); }

  static Measurement measured(std::string metric, double value, std::string unit,
                              Provenance provenance);
  static Measurement indeterminate(std::string metric, std::string unit, std::string reason,
                                   Provenance provenance = {});
};

}  // namespace fqcheck::measure
