#pragma once
// Time to steady state of a trace (thesis Ch. IV, Tables IV and XI: the sideslip after the
// rudder doublet; no band is given there, open point 11) and the largest control
// deflections (Tables IV-XIV rudder columns).
//
// Time to steady state: band half-width b = band_fraction * (largest |x - x_ss| after
// search_from_s) (default 5 %), or an absolute band; x_ss = steady_value (0 after a
// doublet). `last_exit` (default): the last time the signal leaves the band for good, i.e.
// the crossing into the band after the last sample outside it (linear interpolation);
// `first_entry`: the first time after the largest excursion that |x - x_ss| <= b. Reported
// from time_origin_s (the input start). Outside the band at the end of the record:
// indeterminate (not_settled).
// Maximum deflection: max |delta| over [from_s, to_s] on the rudder (total) channel and on
// the augmentation channel; each indeterminate when its channel is missing.
#include <limits>
#include <optional>
#include <string>

#include "fqcheck/measure/measurement.hpp"
#include "fqcheck/measure/preconditions.hpp"

namespace fqcheck::measure {

enum class SettlingRule { last_exit, first_entry };

struct TimeToSteadyStateOptions {
  std::string channel{channels::sideslip};
  double time_origin_s = 0.0;
  std::optional<double> search_from_s;  // default: time_origin_s
  double steady_value_canonical_unit = 0.0;
  double band_fraction = 0.05;
  std::optional<double> band_absolute_canonical_unit;
  SettlingRule rule = SettlingRule::last_exit;
};
Measurement measure_time_to_steady_state(const Trace& trace,
                                         const TimeToSteadyStateOptions& options = {});

struct MaxControlDeflectionOptions {
  std::string rudder_channel{channels::rudder};
  std::string augmentation_channel{channels::rudder_augmentation};
  double from_s = -std::numeric_limits<double>::infinity();
  double to_s = std::numeric_limits<double>::infinity();
};
struct MaxControlDeflectionResult {
  Measurement rudder;        // max_rudder_deflection
  Measurement augmentation;  // max_augmentation_rudder_deflection
};
MaxControlDeflectionResult measure_max_control_deflection(
    const Trace& trace, const MaxControlDeflectionOptions& options = {});

}  // namespace fqcheck::measure
