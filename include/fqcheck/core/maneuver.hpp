#pragma once
// Maneuvers as data: the standard test inputs of the thesis's Chapter III/IV test plan.
//
// Sign conventions are the thesis's (Ch. I): positive aileron = right aileron up = right
// roll; positive rudder = trailing edge left (negative yawing moment). All inputs are pilot
// inputs; the pilot's rudder adds to the augmentation rudder at the surface (series damper).
// Aileron inputs are "rudder pedals free" (pilot rudder zero).
//
// Timing (all in seconds, from t = 0 of the simulation):
//   step:     magnitude from start_s, held for hold_s (infinite = held to the end) or until
//             the stop rule fires (bank changed by stop_bank_change_deg from its initial value)
//   pulse:    magnitude from start_s for hold_s, then zero
//   doublet:  +magnitude for hold_s, then -magnitude for second_hold_s, then zero
//   bank_release: initial bank angle initial_bank_deg, all controls released (zero) at start_s
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace fqcheck {

enum class ManeuverKind {
  rudder_step,
  rudder_pulse,
  rudder_doublet,
  aileron_step,
  aileron_pulse,
  aileron_doublet,
  bank_release,
};

enum class ControlAxis { aileron, rudder, none };

std::string_view maneuver_kind_name(ManeuverKind k);                 // "rudder-doublet", ...
bool parse_maneuver_kind(std::string_view name, ManeuverKind& out);  // accepts - or _
ControlAxis control_axis(ManeuverKind k);

// What a maneuver is flown for: the measurements taken on it (and the requirements that use
// them) are selected by purpose.
enum class ManeuverPurpose {
  dutch_roll,  // rudder doublet: zeta, omega_n, time to steady state (Req. 1)
  roll_mode,   // aileron pulse: roll-mode time constant (Req. 2)
  spiral,      // bank and release: time to double (Req. 3)
  large_roll,  // 20/15-deg steps from -45 deg, held to a 90-deg bank change (Req. 4, 6)
  small_roll,  // 6/4/2-deg steps from wings level (Req. 5, 7)
  excitation,  // 30-deg aileron doublet: qualitative, time histories only
  custom,      // user-defined; measured with every applicable measurement
};
std::string_view maneuver_purpose_name(ManeuverPurpose p);
bool parse_maneuver_purpose(std::string_view name, ManeuverPurpose& out);

// Largest control deflection or bank angle a maneuver may name (no control or bank angle
// exists beyond it), and the longest hold or record (1e4 s: hours of flight; a record of
// 4e5 s ran past a minute).
inline constexpr double kMaxManeuverMagnitude_deg = 180.0;
inline constexpr double kMaxManeuverTime_s = 1.0e4;

struct ManeuverSpec {
  std::string id;  // unique within a plan, e.g. "aileron_step_6"
  ManeuverKind kind = ManeuverKind::rudder_doublet;
  ManeuverPurpose purpose = ManeuverPurpose::custom;
  double magnitude_deg = 0.0;  // control deflection; unused for bank_release
  double start_s = 0.0;
  double hold_s = std::numeric_limits<double>::infinity();
  double second_hold_s = 0.0;     // doublets only
  double initial_bank_deg = 0.0;  // bank angle at t = 0 (other states zero: trimmed)
  double stop_bank_change_deg = std::numeric_limits<double>::quiet_NaN();  // NaN = no stop rule
  double duration_s = 30.0;  // length of the simulated record
  std::string note;          // which choices the thesis leaves open, and the one made

  // Sizing to the airplane (NaN = not used). A plan entry may state its input and record in
  // the airplane's own terms; evaluation::size_for_airplane turns them into the numbers above
  // from the case (control travel) and the linear model (tau_R, T_d) before simulating, and
  // the note says what was chosen:
  //   magnitude_fraction_of_travel  magnitude_deg = fraction x the control's travel
  //                                 (case [aircraft] aileron_travel_deg / rudder_travel_deg)
  //   hold_roll_time_constants      a pulse's hold_s = N x tau_R (roll-mode root)
  //   duration_dutch_roll_periods   duration_s = max(duration_s, end of input + N x T_d)
  // "Step until the bank has changed 90 deg, at most N s" is stop_bank_change_deg = 90 with
  // hold_s = N.
  double magnitude_fraction_of_travel = std::numeric_limits<double>::quiet_NaN();
  double hold_roll_time_constants = std::numeric_limits<double>::quiet_NaN();
  double duration_dutch_roll_periods = std::numeric_limits<double>::quiet_NaN();

  bool sized_to_airplane() const {
    return !std::isnan(magnitude_fraction_of_travel) || !std::isnan(hold_roll_time_constants) ||
           !std::isnan(duration_dutch_roll_periods);
  }
};

// The thesis's test plan with every open timing named (docs/case-format.md, "Test plan"):
//   rudder_doublet_5   +5 deg 1 s, -5 deg 1 s (complete at 2 s), 40 s record
//   aileron_pulse_5    5 deg for 2 s (Ch. III "1 or 2 sec"), 12 s record
//   bank_release_20    20 deg bank, controls free, 60 s record
//   aileron_step_20/15 from -45 deg bank, removed at a 90-deg bank change, 20 s record
//   aileron_step_6/4/2 from wings level, held, 20 s record
//   aileron_doublet_30 +30 deg 1 s, -30 deg 1 s (duration not stated), 30 s record
std::vector<ManeuverSpec> default_test_plan();

// Short command-line form "KIND:MAGNITUDE[:HOLD[:SECOND_HOLD]]", e.g. "aileron-step:1",
// "rudder-doublet:5", "rudder-doublet:5:1:1", "bank-release:20". Throws InputError.
ManeuverSpec parse_maneuver_spec(std::string_view text);

}  // namespace fqcheck
