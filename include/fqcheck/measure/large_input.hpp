#pragma once
// Large aileron inputs (thesis Ch. III, IV, Req. 4 and 6; MIL-F-8785C 3.3.2.2, 3.3.2.4,
// 3.3.4, definition of k [C-p24, C-p26, C-p78]). All quantities are changes from the value at
// input start (so a roll started from -45 deg bank is measured like one from wings level,
// open point 12), taken in the command direction (RollDirection; right = positive aileron).
//
// * roll_rate_first_minimum_ratio (%): 100 u2/u1, u = (p - p(start)) * direction; u1 = the
//   first peak after the input start, u2 = the following minimum (extrema by find_extrema,
//   ripple rule included). If the caller gives the input removal time and no minimum occurs
//   before it, u2 = u(removal) (the thesis's rule, flagged in notes; 8785C would require the
//   command held). A minimum of the opposite sign gives a negative value, with a note
//   (8785C requires the same sign).
// * sideslip_at_90deg_bank_change (deg): beta(t90) - beta(start), t90 = first time the bank
//   change in the command direction reaches bank_change_deg (linear interpolation, open
//   point 18). Signed (+ = right sideslip); parameter `adverse` = 1 when the sideslip is
//   in the command direction (right roll command, right sideslip: 8785C 3.3.2.4), else 0.
// * bank_angle_at_time (deg): (phi(start + t) - phi(start)) * direction, interpolated;
//   roll_performance_ratio k = that / phi_required (the thesis: t = 2 s, 30 deg; 8785C:
//   Table IX for the Class, Category and Level; the time from the initiation of the input).
#include <limits>
#include <optional>
#include <string>

#include "fqcheck/measure/extrema.hpp"
#include "fqcheck/measure/measurement.hpp"

namespace fqcheck::measure {

struct FirstMinimumOptions {
  std::string channel{channels::roll_rate};
  double input_start_s = 0.0;
  // p before the input (deg/s); default: p interpolated at input_start_s (which must then
  // lie inside the record)
  std::optional<double> pre_input_value_canonical_unit;
  std::optional<double> input_removal_s;
  RollDirection direction = RollDirection::right;
  ExtremumOptions extrema{};
};
Measurement measure_roll_rate_first_minimum_ratio(const Trace& trace,
                                                  const FirstMinimumOptions& options = {});

struct SideslipAtBankChangeOptions {
  std::string sideslip_channel{channels::sideslip};
  std::string bank_channel{channels::bank};
  double input_start_s = 0.0;
  double bank_change_deg = 90.0;
  RollDirection direction = RollDirection::right;
};
Measurement measure_sideslip_at_bank_change(const Trace& trace,
                                            const SideslipAtBankChangeOptions& options = {});

struct BankAngleAtTimeOptions {
  std::string channel{channels::bank};
  double input_start_s = 0.0;
  double time_after_input_s = std::numeric_limits<double>::quiet_NaN();        // required
  double required_bank_change_deg = std::numeric_limits<double>::quiet_NaN();  // for k
  RollDirection direction = RollDirection::right;
};
struct BankAngleAtTimeResult {
  Measurement bank_angle_at_time;      // deg
  Measurement roll_performance_ratio;  // k, "1"
};
BankAngleAtTimeResult measure_bank_angle_at_time(const Trace& trace,
                                                 const BankAngleAtTimeOptions& options);

}  // namespace fqcheck::measure
