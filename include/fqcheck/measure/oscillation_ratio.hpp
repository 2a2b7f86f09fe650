#pragma once
// p_osc/p_av and phi_osc/phi_av (thesis Ch. III eq 3-4, Fig 19; MIL-F-8785C 3.3.2.2.1,
// 3.3.2.3, definitions [C-p24, C-p78]):
//     zeta >  0.2:  (x1 - x2) / (x1 + x2)
//     zeta <= 0.2:  (x1 + x3 - 2 x2) / (x1 + x3 + 2 x2)
// x1, x2, x3 = the first peak after the input, the following minimum and the following
// peak of u = (x - x_pre) * direction (changes from the pre-input value, i.e.
// "absolute" roll rates when the airplane starts from p = 0; open point 1), found by
// find_extrema: x1 by the ripple rule (the published Cruise 2 dip at 2.8 s is ignored),
// x2 and x3 after it with a hysteresis tied to the trace's own noise,
// h = max(noise_hysteresis_sigmas * sigma, 1e-6 E) with sigma = noise_level(): every
// reversal larger than the noise counts, so a genuine shallow minimum of a well-damped
// oscillation (MC-135 Cruise 2 SAS: P2 4.029, then 4.054 deg/s) is kept; single-sample
// glitches (a spike whose second difference opposes both neighbours' and exceeds 10 sigma)
// are replaced by their neighbours' mean first, so that a one-sample glitch is no reversal.
// Pre-input value x_pre (given, or from the data before the input): the mean of x over the
// samples in [t0 - g - pre_input_window_s, t0 - g], g = pre_input_guard_s (0.5 s: the
// control leaves trim before its 50 % time origin t0), raised to 1 / fc when the trace says
// (metadata "lowpass_cutoff_hz" and "lowpass_channels", written by
// flighttest::condition_trace) that this channel was low-passed at fc: a zero-phase filter
// is not causal and lifts x before the input (by 0.35 slope / (2 pi fc) at t0 for a kink of
// that slope, by < 0.5 % of that 1 / fc earlier). Needs >= 3 samples spanning
// >= min_pre_input_window_s (0.25 s); otherwise x at t0 (interpolated; on an unfiltered
// record of a trimmed airplane that is the trim value), with a note when the channel was
// low-passed. Provenance: the value, its source and the window.
// Formula choice (open point 7): by the caller's damping_ratio (e.g. the Dutch-roll zeta
// measured on the doublet, or the eigenvalue one); exactly 0.2 takes the three-peak form.
// Without it, zeta is measured from the trace's own oscillation, the ratio of successive
// peak-to-peak swings (x3 - x2)/(x1 - x2) taken as the half-cycle TPR (which needs x3).
// No oscillation gives 0, measured, with the reason in notes (the thesis's "no
// oscillation"; 8785C's p_osc is the oscillatory component): no peak at all after the input,
// or a first peak followed by a monotonic change to the end of the record (upper_bound in
// the parameters: h / x1). Both need the record to show it: at least one Dutch-roll period
// (dutch_roll_period_s, required) after the input start, resp. after the first peak;
// otherwise indeterminate (record_too_short), never 0. x3 needed and not in the record:
// indeterminate (not_reached).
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
  // x before the input (deg/s or deg); default: the mean over the data before the input
  // (see above), else interpolated at input_start_s (which must then lie inside the record)
  std::optional<double> pre_input_value_canonical_unit;
  double pre_input_guard_s = 0.5;
  double pre_input_window_s = 5.0;
  double min_pre_input_window_s = 0.25;
  std::optional<double> damping_ratio;  // selects the formula
  // T_d: the record needed to call a monotonic response "no oscillation" (see above)
  std::optional<double> dutch_roll_period_s;
  double noise_hysteresis_sigmas = 5.0;  // x2, x3: reversals above this many noise sigmas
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
