#pragma once
// Model cross-checks: every simulated reading that has a counterpart in the linear model is
// put beside it, with a stated tolerance and an outcome, so that a reading that has gone
// wrong (a beating multi-mode response, a contaminated peak) is shown, never swallowed.
//
// Modal components of a response (what a reading "sees"). After the input has become
// constant (doublet, pulse: from the input end; step: from the step), the response of the
// linear closed loop is a constant plus one exponential per eigenvalue:
//     y(t) = y_c + sum_real c_i e^{lambda_i tau} + sum_pairs A_k e^{sigma_k tau} cos(omega_k tau +
//     theta_k), tau = t - t_from
// With the eigenvalues from the model, the amplitudes and phases are linear least-squares
// unknowns fitted to the simulated trace (exact for the linear simulation; approximate while
// a limiter clips, which the note says). Modes faster than 5 samples per e-fold and zero
// eigenvalues (the constant) are left out.
//
// Counterparts (model value; tolerance; the reading agrees when inside):
//   dutch_roll_damping_ratio, _natural_frequency, _damping_frequency_product, _period
//       (doublet, sideslip from the input end): the range over the oscillatory modes the
//       response contains with an amplitude >= 10 % of the largest ("modes seen"); zeta
//       10 % or 0.01, omega_n 5 % or 0.02 rad/s, zeta omega_n 10 % or 0.005 rad/s, T_d 5 % or
//       0.05 s, each beyond the range's ends
//   roll_mode_time_constant   -1/lambda_R of the identified roll mode; 10 %
//   spiral_time_to_double/_half   ln 2 / |lambda_S| with its sign (+inf when the spiral goes
//       the other way); 10 %; a lower-bound reading agrees when it is below the model value
//   sideslip_phase (psi_beta, step from its start): theta_d - atan(sigma_d/omega_d) of the
//       Dutch-roll component of sideslip (the phase of its peaks; +180 deg for a left
//       command), wrapped into (-360, 0]; 15 deg. A not_observable reading (no reversal in
//       the trace to read a peak from) is not_comparable: the model's component may be large
//       and so heavily damped that it never reverses the response; its phase is shown
//   roll_rate_sideslip_phase (angle p/beta): theta_p - theta_beta of the Dutch-roll
//       components, wrapped into [0, 360); 15 deg
// Readings without a modal counterpart (p_osc/p_av, phi_osc/phi_av, Delta beta, k, P2/P1,
// times to steady state, deflections) get no cross-check: they are time-history quantities
// by definition (docs/measurements.md).
//
// Recorded data (cross_check_readings_against_fit): the counterpart is the equivalent system
// fitted to the recorded maneuver (flighttest/equivalent_system.hpp) instead of the linear
// model, through exactly the checks above (its modal analysis, its eigenvalues in the modal
// components of the recorded response), with three differences:
//   * the counterpart is labelled (CrossCheck::counterpart = "equivalent system fitted to
//     <maneuver>") and carries its 1-sigma bound (the larger of the fit's white and
//     coloured-residual Cramer-Rao bounds, propagated below) and the fit's validity;
//   * agreement is within the stated tolerance OR within 2 sigma of the fitted value
//     (a disagreement must exceed both): zeta_d, omega_nd and tau_R use their own bounds;
//     sigma(zeta omega) = sqrt((omega s_zeta)^2 + (zeta s_omega)^2) and
//     sigma(T_d)/T_d = sqrt((s_omega/omega)^2 + (zeta^2/(1-zeta^2) s_zeta/zeta)^2) (first
//     order, zeta and omega taken as uncorrelated); spiral times T = ln 2/|lambda_S|,
//     sigma(T) = T s_lambda/|lambda_S|; phases: the 15 deg alone;
//   * a mode the fit does not support (fit_support below) gives not_comparable with the
//     reason: an invalid fit never raises a disagreement.
#include <complex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fqcheck/core/maneuver.hpp"
#include "fqcheck/core/trace.hpp"
#include "fqcheck/evaluation/trace_metrics.hpp"
#include "fqcheck/flighttest/equivalent_system.hpp"
#include "fqcheck/measure/measurement.hpp"
#include "fqcheck/modal/modal_analysis.hpp"
#include "fqcheck/sim/simulate.hpp"

namespace fqcheck::evaluation {

enum class CrossCheckOutcome { agree, disagree, not_comparable };
std::string_view cross_check_outcome_name(CrossCheckOutcome o);  // "agree", ...

struct CrossCheck {
  std::string maneuver_id;
  std::string metric;
  std::string unit;
  std::string reading_status;  // "measured" or the reading's reason code
  double reading = std::numeric_limits<double>::quiet_NaN();
  double model = std::numeric_limits<double>::quiet_NaN();      // model value (or range centre)
  double model_low = std::numeric_limits<double>::quiet_NaN();  // range of the modes seen
  double model_high = std::numeric_limits<double>::quiet_NaN();
  std::string tolerance;  // in words: "10 % or 0.01"
  CrossCheckOutcome outcome = CrossCheckOutcome::not_comparable;
  std::string modes_seen;  // "dutch_roll zeta 0.29 (100 %), coupled_oscillatory zeta 0.62 (41 %)"
  std::string note;
  // What the reading is compared with: "linear model" (simulated responses), or "equivalent
  // system fitted to <maneuver>" (recorded data, cross_check_readings_against_fit).
  std::string counterpart = "linear model";
  // 1-sigma bound of the counterpart value (fitted systems; see the header comment); NaN for
  // the linear model, whose modes are exact.
  double counterpart_standard_error = std::numeric_limits<double>::quiet_NaN();
  // Fitted systems: "valid" (no flag at all), "supports the <mode> (flags of the whole fit:
  // <codes>)" (e.g. a rudder-only window: the Dutch roll is supported, the roll mode not), or
  // "not valid for the <mode>: <reasons>"; "no fit" when none was made; empty for the linear
  // model.
  std::string counterpart_validity;
};

// The id verdicts graded on a fitted equivalent system carry as maneuver_id /
// governing_maneuver_id (basis = equivalent_system on recorded data).
inline constexpr std::string_view kEquivalentSystemManeuverId = "equivalent_system";

struct ModalComponent {
  std::size_t mode = 0;    // index into ModalAnalysis::modes
  double amplitude = 0.0;  // A (pairs) or |c| (real), canonical unit of the channel, at t_from
  double phase_rad = 0.0;  // theta (pairs); 0 or pi for real modes (sign of c)
};

struct ComponentFit {
  bool ok = false;
  std::string reason;
  double constant = 0.0;
  double residual_rms = 0.0;
  std::vector<ModalComponent> components;
};

// The fit described above, on one channel of the trace over [from_s, to_s].
ComponentFit fit_modal_components(const Trace& trace, std::string_view channel, double from_s,
                                  double to_s, const modal::ModalAnalysis& modes);

// The model's value of psi_beta (metric sideslip_phase) or angle p/beta
// (roll_rate_sideslip_phase) on a step: the phase of the Dutch-roll components fitted to the
// response from the step (see above); nullopt without a Dutch-roll mode or component.
struct ModelPhase {
  double value_deg = 0.0;
  double sideslip_component_amplitude_deg = 0.0;
};
std::optional<ModelPhase> model_dutch_roll_phase(const Trace& trace, const ManeuverSpec& spec,
                                                 const ManeuverTiming& timing,
                                                 const modal::ModalAnalysis& modes,
                                                 std::string_view metric);

// The cross-checks of one simulated maneuver's readings (see the header comment).
std::vector<CrossCheck> cross_check_readings(const Trace& trace, const ManeuverSpec& spec,
                                             const ManeuverTiming& timing,
                                             const std::vector<ClippedInterval>& clipped,
                                             const std::vector<measure::Measurement>& readings,
                                             const modal::ModalAnalysis& modes);

// Which modes of a fitted equivalent system are supported by its record. A mode is supported
// when the fit converged, no flag discredits the whole fit (poor_fit, ill_conditioned,
// not_converged) and the mode's estimates are identifiable (the Dutch roll: zeta_d and
// omega_nd; the roll mode: tau_R; the spiral: lambda_S); `*_reason` says why not.
struct FitSupport {
  bool dutch_roll = false, roll = false, spiral = false;
  std::string dutch_roll_reason, roll_reason, spiral_reason;
};
FitSupport fit_support(const flighttest::EquivalentSystemSummary& fit);

// The modal analysis of the fitted 4-state model (modal::analyze_modes), with the Dutch roll,
// roll and spiral labelled as the fit labels them (equivalent_system.hpp "Modes"); empty when
// the fit has no finite model.
modal::ModalAnalysis fitted_modal_analysis(const flighttest::EquivalentSystemSummary& fit);

// The mode a cross-checked metric rests on: "dutch_roll", "roll", "spiral", or "" (none).
std::string_view cross_check_mode(std::string_view metric);

// The cross-checks of one recorded maneuver's readings against a fitted equivalent system
// (see the header comment); `fitted_maneuver_id` names the maneuver the system was fitted to.
std::vector<CrossCheck> cross_check_readings_against_fit(
    const Trace& trace, const ManeuverSpec& spec, const ManeuverTiming& timing,
    const std::vector<measure::Measurement>& readings,
    const flighttest::EquivalentSystemSummary& fit, std::string_view fitted_maneuver_id);

}  // namespace fqcheck::evaluation
