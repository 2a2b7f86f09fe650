#pragma once
// Small-input sideslip and its applicability (thesis Ch. III "Sideslip Requirement (Small
// Inputs)", Figs 23-24; MIL-F-8785C 3.3.2.4.1, Figure 6, definition of Delta beta [C-p26,
// C-p78]).
//
// Delta beta_max (open point 10):
// * window: `specification` (default) [t0, t0 + max(2 s, T_d / 2)] from the step (8785C
//   wording; T_d required), or `program_fixed` [t0, t0 + 2 s] (the digital program's DBMAX,
//   Appendix D). The thesis's sliding window placed by the trace shape (Fig 23) is not
//   offered: it is not defined precisely enough to implement.
// * amount: `change_from_initial` (default; "maximum change in sideslip") = the largest
//   |beta - beta(t0)| in the window, or `max_minus_min` (DBMAX) = max - min in the window.
//   Both are reported as a magnitude (>= 0); the sense is the sign of the largest excursion
//   from beta(t0): parameter `adverse` = 1 when it is in the command direction (right
//   command, right sideslip), else 0, with a note.
// * window ends are linearly interpolated; extrema inside by a three-point parabola.
// Applicability of the small-input requirements (open point 16): the largest bank change
// in the command direction within a window of max(periods x T_d, minimum_s) from the step,
// metric small_input_bank_change. The window is the criteria file's (applicability
// window_dutch_roll_periods / window_minimum_s): 8785C 3.3.2.2.1 says 1.7 T_d, 3.3.2.4.1
// max(T_d, 2 s); the criteria compare the change with 60 deg.
#include <optional>
#include <string>

#include "fqcheck/measure/measurement.hpp"
#include "fqcheck/measure/preconditions.hpp"

namespace fqcheck::measure {

enum class SideslipWindow { specification, program_fixed };
enum class SideslipAmount { change_from_initial, max_minus_min };

struct SideslipMaxChangeOptions {
  std::string channel{channels::sideslip};
  double input_start_s = 0.0;
  std::optional<double> dutch_roll_period_s;  // required for the specification window
  SideslipWindow window = SideslipWindow::specification;
  SideslipAmount amount = SideslipAmount::change_from_initial;
  double fixed_window_s = 2.0;
  RollDirection direction = RollDirection::right;
};
Measurement measure_sideslip_max_change(const Trace& trace,
                                        const SideslipMaxChangeOptions& options = {});

struct SmallInputBankChangeOptions {
  std::string channel{channels::bank};
  double input_start_s = 0.0;
  std::optional<double> dutch_roll_period_s;  // required when window_dutch_roll_periods > 0
  double window_dutch_roll_periods = 1.7;     // window = max(periods x T_d, minimum_s)
  double window_minimum_s = 0.0;
  RollDirection direction = RollDirection::right;
};
Measurement measure_small_input_bank_change(const Trace& trace,
                                            const SmallInputBankChangeOptions& options = {});

}  // namespace fqcheck::measure
