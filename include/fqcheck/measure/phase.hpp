#pragma once
// Phase of the Dutch-roll component of sideslip, psi_beta (thesis eq 3-5, Fig 20; MIL-F-8785C
// definitions of t_n beta and psi_beta, worked example [C-p81, C-p82]) and the phase of
// roll rate relative to sideslip, angle p/beta (thesis eq 3-6, Fig 21; [C-p81]).
//
//   psi_beta = -(360 / T_d) t_n + (n - 1) 360 (deg), wrapped into (-360, 0]
//   angle p/beta = (t_beta - t_p) / T_d * 360 (deg), wrapped into [0, 360)
//
// Procedure (open points 8, 9):
// * Search window W = [t0 + k tau_R, t_end], t0 = input_start_s (the time origin given by
//   the caller: 8785C's half-amplitude instant of a non-ideal step, the middle of a pulse),
//   k = roll_mode_time_constants_to_skip (1; 2 allowed); t_end = window_end_s when given
//   (the input removal of a step that is taken off: what follows is the response to the
//   removal, not to the step, and a ramp line + sinusoid fitted across it reads the phase of
//   neither), else the end of the record. Everything below (the tau_R and T_d estimates,
//   the fits, the extrema) uses W only. tau_R given, or measured by
//   measure_roll_mode_time_constant (rise form) with p_ss = the first roll-rate peak
//   (approximation, noted); T_d given, or measured as the mean spacing of same-sign
//   extrema of the ramp-removed trace in W (noted).
// * Ramp line (Fig 20: "a line through the ramping portion of the trace"): least squares
//   over W, fitted jointly with a damped sinusoid at the Dutch-roll frequency
//   [1, t, e^{-sigma t} cos(omega t), e^{-sigma t} sin(omega t)], omega = 2 pi / T_d,
//   sigma from the decay of the extrema of a first, plain line removal. The joint fit keeps
//   the oscillation from tilting the line (a plain line over a few cycles would move the
//   peaks by up to ~17/m deg over m cycles). Only the line is used: the Dutch-roll
//   component is the trace minus the line, and its peaks are where that vertical distance
//   is largest (parabolic refinement, extrema.hpp).
// * Observability (the thesis's '#'): the ramp-removed component must show a peak and a
//   valley in W, and the fitted damped sinusoid's amplitude must be at least
//   observability_ratio times the RMS of the fit's residual; otherwise the reading is
//   indeterminate with the reason code not_observable (no number: with no visible Dutch
//   roll there is no Dutch-roll phase). The rule engine's '#' logic then grades a curve
//   requirement without psi_beta where the ratio alone decides it.
// * t_n = the first local maximum (right command) or minimum (left) of the component in W;
//   wrapping into (-360, 0] chooses n (given as parameter n).
// * angle p/beta: the same ramp removal on p (its own line), t_p = the first same-kind
//   extremum of the p component in W, t_beta as above; positive when p leads.
#include <optional>
#include <string>

#include "fqcheck/measure/extrema.hpp"
#include "fqcheck/measure/measurement.hpp"

namespace fqcheck::measure {

struct PhaseOptions {
  std::string sideslip_channel{channels::sideslip};
  std::string roll_rate_channel{channels::roll_rate};
  double input_start_s = 0.0;
  // End of the search window (s, same time base): the input removal when the step is taken
  // off; absent (or beyond the record) = the end of the record. Must be finite when given.
  std::optional<double> window_end_s;
  std::optional<double> dutch_roll_period_s;
  std::optional<double> roll_mode_time_constant_s;
  // Decay rate sigma = zeta_d omega_nd (1/s) of the damped sinusoid fitted with the ramp
  // line; when absent it is estimated from the log ratio of the ramp-removed extrema, which
  // is noise-sensitive on recorded data.
  std::optional<double> dutch_roll_decay_rate_1_s;
  // angle p/beta: fit the roll-rate trend as line + c e^{-t/tau_R} (the roll subsidence that
  // follows a step), not a line alone. Off by default (the thesis's ramp line); with it the
  // MC-135 basic airframe gives 124 / 128 / 149 deg against the eigenvector's 122 / 128 /
  // 151, without it 83 / 108 / 139.
  bool remove_roll_subsidence_from_p = false;
  double roll_mode_time_constants_to_skip = 1.0;
  double observability_ratio = 3.0;  // fitted Dutch-roll amplitude / fit residual RMS
  RollDirection direction = RollDirection::right;
  ExtremumOptions extrema{};
};

Measurement measure_sideslip_phase(const Trace& trace, const PhaseOptions& options = {});
Measurement measure_roll_rate_sideslip_phase(const Trace& trace, const PhaseOptions& options = {});

// Wrap helpers: into (-360, 0] and [0, 360).
double wrap_phase_nonpositive_deg(double deg);
double wrap_phase_0_360_deg(double deg);

}  // namespace fqcheck::measure
