#pragma once
// Roll-mode time constant from a roll-rate time history (thesis Ch. III, Fig 18, eq 3-3;
// MIL-F-8785C 3.3.1.2, Table VII, definition of tau_R [C-p23, C-p77]).
//
// Decay form (default, the thesis's): after the aileron input is removed the roll rate
// decays from K towards its final value p_f (0 by default):
//     T0 = the time the decay starts, K = p(T0) - p_f
//     T1 = first time after T0 with p - p_f = e^-1 K (36.79 %; the OCR's "36.2" is a misprint)
//     tau_R = T1 - T0                                              (3-3)
// T0 (open point 13): `peak_after_removal` (default) takes the sample of largest |p - p_f|
// at or after the removal within peak_search_s (the roll rate may still rise briefly after
// the removal through actuator or Dutch-roll dynamics); `at_removal` takes the removal time
// itself with K extrapolated linearly from the two samples after it (not interpolated across
// the cusp). For a first-order decay both give tau_R exactly.
// Rise form (for steps): p0 = p(input start), p_ss = the steady roll rate (given, or the
// mean over the last steady_window_s of the record, which must vary by less than
// steady_tolerance_fraction of |p_ss - p0|), T1 = first time p - p0 reaches
// (1 - e^-1)(p_ss - p0) (63.21 %), tau_R = T1 - input start.
// Crossings are interpolated linearly between samples. Dutch-roll wobble in the decay is
// not removed: with strong coupling the result is the time-history value of the thesis,
// not the eigenvalue time constant (measurement-methods.md 1.2); an undershoot below p_f
// after T1 does not matter.
#include <limits>
#include <optional>
#include <string>

#include "fqcheck/measure/measurement.hpp"
#include "fqcheck/measure/preconditions.hpp"

namespace fqcheck::measure {

enum class RollModeForm { decay_after_removal, rise_after_step };
enum class DecayOrigin { peak_after_removal, at_removal };

struct RollModeOptions {
  std::string channel{channels::roll_rate};
  RollModeForm form = RollModeForm::decay_after_removal;
  double input_start_s = 0.0;                                         // rise form: the step's start
  double input_removal_s = std::numeric_limits<double>::quiet_NaN();  // decay form: required
  DecayOrigin origin = DecayOrigin::peak_after_removal;
  double peak_search_s = 1.0;
  double final_value_canonical_unit = 0.0;            // p_f, deg/s
  std::optional<double> steady_value_canonical_unit;  // rise form p_ss, deg/s
  double steady_window_s = 1.0;
  double steady_tolerance_fraction = 0.02;
};

Measurement measure_roll_mode_time_constant(const Trace& trace, const RollModeOptions& options);

}  // namespace fqcheck::measure
