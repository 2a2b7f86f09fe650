#pragma once
// p_osc/p_av and phi_osc/phi_av (thesis Ch. III eq 3-4, Fig 19; MIL-F-8785C 3.3.2.2.1,
// 3.3.2.3, definitions [C-p24, C-p78]):
//     zeta >  0.2:  (x1 - x2) / (x1 + x2)
//     zeta <= 0.2:  (x1 + x3 - 2 x2) / (x1 + x3 + 2 x2)
// x1, x2, x3 = the first peak after the input, the following minimum and the following
// peak of u = (x - x(input start)) * direction (changes from the pre-input value, i.e.
// "absolute" roll rates when the airplane starts from p = 0; open point 1), found by
// find_extrema (ripple rule included; the published Cruise 2 dip at 2.8 s is ignored).
// Formula choice (open point 7): by the caller's damping_ratio (e.g. the Dutch-roll zeta
// measured on the doublet, or the eigenvalue one); exactly 0.2 takes the three-peak form.
// Without it, zeta is measured from the trace's own oscillation, the ratio of successive
// peak-to-peak swings (x3 - x2)/(x1 - x2) taken as the half-cycle TPR (which needs x3).
// No peak at all after the input (a monotonic response: no Dutch roll visible in the
// trace) gives 0, measured, with the reason in notes (the thesis's "no oscillation").
// A peak without a following minimum, or x3 needed and not in the record: indeterminate
// (not_reached).
// Bank angle after an impulse: the same definitions on phi, where x1, x2, x3 are extrema
// of the bank angle itself (phi-dot = 0: the overshoot, drop-back and second rise of the
// 8785C Figure 15 shape). If the wobble only modulates the rise (a "staircase": phi-dot
// oscillates without changing sign) phi has no extrema and the result is 0 with a note;
// the number of phi-dot minima seen is given as a parameter so that this case is visible.
// input_start_s for the impulse is the time origin given by the caller (8785C: the middle
// of a pulse); only extrema after it count.
#include <optional>
#include <string>

#include "fqcheck/measure/extrema.hpp"
#include "fqcheck/measure/measurement.hpp"

namespace fqcheck::measure {

struct OscillationRatioOptions {
  std::string channel;  // default set by the functions below when empty
  double input_start_s = 0.0;
  // x before the input (deg/s or deg); default: interpolated at input_start_s (which must
  // then lie inside the record)
  std::optional<double> pre_input_value_canonical_unit;
  std::optional<double> damping_ratio;  // selects the formula
  double formula_threshold_damping_ratio = 0.2;
  RollDirection direction = RollDirection::right;
  ExtremumOptions extrema{};
};

// channel default: "p"
Measurement measure_roll_rate_oscillation_ratio(const Trace& trace,
                                                const OscillationRatioOptions& options = {});
// channel default: "phi"
Measurement measure_bank_oscillation_ratio(const Trace& trace,
                                           const OscillationRatioOptions& options = {});

}  // namespace fqcheck::measure
