#pragma once
// Equivalent-system fit of a recorded lateral-directional maneuver (MIL-STD-1797A 4.1.11.1
// and Appendix A "equivalent systems"; SIDPAC's output-error practice: Klein & Morelli,
// "Aircraft System Identification", AIAA 2006, ch. 6 "Output-error method"). A low-order
// linear model is fitted to the measured response to the measured inputs by output-error
// least squares; the fit returns the parameters with Cramer-Rao bounds, the modes with
// propagated uncertainties, the mismatch per channel, and whether the record supports them.
// Details, choices and their reasons: docs/equivalent-system.md.
//
// Model (4 states, dimensional primed derivatives per rad, as model/airframe.hpp builds them:
// the state matrix is the top-left 4x4 of airframe_state_space() with Y_p = Y_r = Y_betadot
// = L_betadot = N_betadot = 0):
//   states x = [beta, p, r, phi] (rad, rad/s), inputs u = [delta_a, delta_r] (rad)
//   stability axes (theta0 = gamma0):
//     beta' = (Y_beta beta + Y_da da + Y_dr dr) / U0 - r + (g / U0) cos(theta0) phi
//     phi'  = p
//   body axes (theta0 = gamma0 + alpha0; Etkin's small-perturbation kinematics):
//     beta' = (Y_beta beta + Y_da da + Y_dr dr) / U0 + sin(alpha0) p - cos(alpha0) r
//             + (g / U0) cos(theta0) phi
//     phi'  = p + tan(theta0) r
//   both:
//     p'    = L_beta beta + L_p p + L_r r + L_da da + L_dr dr
//     r'    = N_beta beta + N_p p + N_r r + N_da da + N_dr dr
//   Units: Y_* ft/s^2 per rad; L_beta, N_beta, L_d*, N_d* 1/s^2 (per rad); L_p, L_r, N_p, N_r
//   1/s. U0, theta0, g (and alpha0 in body axes) are known, given by the caller.
//   Omitted from the thesis model: the (g/U0) sin(theta0) psi term of its stability-axis beta'
//   equation (zero in level flight; the heading is not a state of the equivalent system).
// Measurements (the trace's canonical units converted to rad, rad/s):
//   z_j(t_k) = x_j(t_k) + b_j + v_j(k),  j in {beta, p, r, phi}
//   unknowns: the derivatives above (Y_da only with estimate_Y_da), the output biases b_j and
//   the initial state x(t_0) (each set optional).
// Simulation of a candidate: exact zero-order-hold discretisation, the input held between
// samples: [Phi Gamma; 0 I] = exp([A B; 0 0] dt) (Eigen's MatrixFunctions), x_{k+1} = Phi x_k +
// Gamma u_k. The time base must be uniform (within max_relative_jitter).
// Cost (maximum likelihood with unknown diagonal noise covariance R, Maine & Iliff's relaxation):
//   J(theta) = 1/2 sum_k sum_j (z_j(k) - y_j(k))^2 / R_jj, R_jj re-estimated as the mean squared
//   residual after each converged inner solve, until R and theta settle.
// Solver: Levenberg-Marquardt (Marquardt's diagonal scaling) written with Eigen dense algebra;
// output sensitivities dy/dtheta by central finite differences of the simulation. Start: an
// equation-error regression on low-passed signals and their central-difference derivatives.
// Uncertainty: Cramer-Rao bounds, sqrt(diag(M^-1)), M = sum_k S_k^T R^-1 S_k at the solution,
// with R the final residual variance; optionally Morelli & Klein's correction for coloured
// residuals (J. Guidance, Control, and Dynamics 20(1), 1997, 74-80):
//   Cov = M^-1 [sum_i sum_j S_i^T R^-1 Rvv(i - j) R^-1 S_j] M^-1,
//   Rvv(l) = 1/N sum_k v(k) v(k + l)^T (all lags, all channel pairs).
// Modes of the fitted 4x4 A: the complex pair is the Dutch roll (zeta_d, omega_nd), the
// faster real root the roll mode (tau_R = -1/lambda_R), the slower the spiral (lambda_S).
// Their standard errors: J_m Cov J_m^T with J_m the central-difference Jacobian of the mode
// values with respect to the derivatives.
//
// Never throws on bad data: a trace without the needed channels, with non-finite samples, a
// non-uniform time base, or invalid options gives termination = invalid_input and a message.
#include <complex>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "fqcheck/core/trace.hpp"
#include "fqcheck/model/aircraft.hpp"
#include "fqcheck/model/state_space.hpp"

namespace fqcheck::flighttest {

// The trim the model needs besides the derivatives (given by the caller, not estimated).
struct EquivalentSystemCondition {
  double true_airspeed_ft_s = 0.0;  // U0
  double theta0_deg = 0.0;          // pitch attitude at trim (stability axes: = gamma0)
  double gravity_ft_s2 = 32.174;
  DerivativeAxes axes = DerivativeAxes::stability;  // axes of p, r (and of the derivatives)
  double trim_alpha_deg = 0.0;                      // alpha0; used in body axes only
};

struct EquivalentSystemOptions {
  // Channel names (canonical defaults, core/trace.hpp); any angle or rate unit is converted.
  // All four response channels are required (the equation-error start needs them); a missing
  // input channel is taken as zero (and is then "not excited").
  std::string beta_channel = "beta", p_channel = "p", r_channel = "r", phi_channel = "phi";
  std::string aileron_channel = "delta_a", rudder_channel = "delta_r";

  bool estimate_Y_da = false;          // else held at 0 (or at fixed_parameters["Y_da"])
  bool estimate_output_biases = true;  // b_j; else 0
  bool estimate_initial_state = true;  // x(t_0); else the first low-passed sample
  // Derivatives held at a given value (per rad; names as in equivalent_system_parameter_names,
  // e.g. {"N_dr", -4.6}); they are not estimated and carry no standard error.
  std::map<std::string, double> fixed_parameters;

  // An input is excited when its peak-to-peak change over the window is at least this (deg).
  // An unexcited input's derivatives are held (at fixed_parameters or 0) and flagged.
  double min_input_excitation_deg = 0.5;

  // Solver.
  int max_iterations = 200;              // Levenberg-Marquardt steps over all noise updates
  int max_noise_updates = 20;            // re-estimations of R
  double function_tolerance = 1e-10;     // relative cost decrease that ends an inner solve
  double parameter_tolerance = 1e-10;    // max |step_i| / (|theta_i| + typical_i) that ends it
  double noise_tolerance = 1e-3;         // relative change of every R_jj that ends the relaxation
  double initial_lambda = 1e-3;          // Marquardt parameter at the start
  double finite_difference_step = 1e-6;  // relative step of the central differences
  // Equation-error start: zero-phase Butterworth cutoff (Hz); 0 = min(2 Hz, 0.35 x Nyquist).
  double start_filter_cutoff_hz = 0.0;

  // Uncertainty.
  bool coloured_residual_correction = true;  // Morelli & Klein; else those fields are NaN

  // Data checks.
  double max_relative_jitter = 0.01;  // max |dt_i - dt| / dt (dt = span / (n - 1))
  std::size_t min_samples = 50;
  // The sensitivity matrix holds 4 n x (number of estimates) doubles (about 0.7 kB per
  // sample); 60000 samples are 10 min at 100 Hz, far more than one maneuver window.
  std::size_t max_samples = 60000;
  // Validity rules (see docs/equivalent-system.md, "Validity").
  double max_condition_number = 1e8;          // of the correlation-normalised information matrix
  double min_r_squared = 0.8;                 // per measured channel
  double min_dutch_roll_periods = 2.0;        // record length / Dutch-roll period
  double min_roll_mode_time_constants = 5.0;  // record length / tau_R
  double max_dt_to_roll_mode_time_constant = 0.2;  // sampling interval / tau_R
  double max_mode_relative_standard_error = 0.25;  // 1-sigma / |value|, zeta_d, omega_nd, tau_R
  double high_correlation = 0.98;  // |correlation| of two estimates reported in the notes

  // Ceres style: true when usable; otherwise false and *why (if given) says which option.
  bool IsValid(std::string* why) const;
};

// Ceres' TerminationType, for this solver.
enum class EquivalentSystemTermination {
  convergence,     // cost, step and noise estimate settled
  no_convergence,  // max_iterations or max_noise_updates reached first
  failure,         // numerical failure: no finite start, no descent from the start, singular
  invalid_input,   // bad trace, condition or options (message says which)
};
std::string_view termination_name(EquivalentSystemTermination t);  // "convergence", ...

enum class EquivalentParameterKind { derivative, output_bias, initial_state };

struct EquivalentParameter {
  std::string name;  // "L_beta", ..., "bias_beta", ..., "beta_0", ...
  std::string unit;  // derivatives per rad ("1/s^2", "1/s", "ft/s^2"); biases and initial
                     // states in the trace's canonical units ("deg", "deg/s")
  EquivalentParameterKind kind = EquivalentParameterKind::derivative;
  double value = std::numeric_limits<double>::quiet_NaN();
  double start_value = std::numeric_limits<double>::quiet_NaN();  // equation-error start
  // Cramer-Rao bound (1 sigma) with white residuals, and with Morelli & Klein's correction;
  // NaN when not estimated; +inf when the information matrix gives none (singular direction).
  double standard_error = std::numeric_limits<double>::quiet_NaN();
  double standard_error_coloured = std::numeric_limits<double>::quiet_NaN();
  bool estimated = false;     // false: held (options, unexcited input, channel absent)
  bool identifiable = false;  // estimated and supported by the record (see validity)
  std::string note;           // why held / why not identifiable
};

// One modal quantity with its propagated standard errors.
struct ModeEstimate {
  bool present = false;  // the fitted model has this mode
  double value = std::numeric_limits<double>::quiet_NaN();
  double standard_error = std::numeric_limits<double>::quiet_NaN();
  double standard_error_coloured = std::numeric_limits<double>::quiet_NaN();
  bool identifiable = false;  // present and supported by the record
  std::string note;
};

struct EquivalentModes {
  ModeEstimate dutch_roll_damping_ratio;          // zeta_d
  ModeEstimate dutch_roll_natural_frequency;      // omega_nd, rad/s
  ModeEstimate roll_mode_time_constant;           // tau_R = -1/lambda_R, s
  ModeEstimate spiral_root;                       // lambda_S, 1/s (> 0 divergent)
  std::vector<std::complex<double>> eigenvalues;  // of the fitted A, 1/s
};

struct EquivalentChannelFit {
  std::string channel;                                             // trace channel name
  std::string unit;                                                // canonical ("deg", "deg/s")
  double residual_rms = std::numeric_limits<double>::quiet_NaN();  // canonical unit
  double r_squared = std::numeric_limits<double>::quiet_NaN();     // 1 - SS_res / SS_tot
  double noise_sigma = std::numeric_limits<double>::quiet_NaN();   // sqrt(R_jj), canonical unit
  // First-lag autocorrelation coefficient of the residual (0 for white residuals).
  double residual_autocorrelation_lag1 = std::numeric_limits<double>::quiet_NaN();
};

struct EquivalentSystemIteration {
  int iteration = 0;
  int noise_update = 0;
  double cost = 0.0;    // J after the step
  double lambda = 0.0;  // Marquardt parameter used
  double max_relative_step = 0.0;
  bool step_accepted = false;
};

// A reason the fit (or a part of it) cannot be trusted.
struct ValidityFlag {
  std::string code;  // "no_rudder_excitation", "no_aileron_excitation", "record_too_short",
                     // "coarse_sampling", "ill_conditioned", "poor_fit", "not_converged",
                     // "mode_poorly_determined", "no_dutch_roll", "no_real_roots"
  std::string reason;
};

// Ceres style: the whole outcome of one fit.
struct EquivalentSystemSummary {
  EquivalentSystemTermination termination = EquivalentSystemTermination::invalid_input;
  std::string message;  // why it ended (and, for invalid_input, what is wrong)
  bool valid = false;   // converged and no validity flag
  std::vector<ValidityFlag> flags;
  std::vector<std::string> notes;  // informative: held parameters, correlations, ...

  EquivalentSystemCondition condition;
  std::vector<EquivalentParameter> parameters;  // derivatives, then biases, initial states
  PrimedDerivatives derivatives;                // fitted values, per rad (model/derivatives.hpp)
  StateSpace model;                             // the fitted 4-state model (rad, rad/s)
  EquivalentModes modes;
  std::vector<EquivalentChannelFit> channels;
  Eigen::MatrixXd covariance;           // of the estimated parameters (internal units: rad), in the
  Eigen::MatrixXd covariance_coloured;  // order of `parameters` with estimated == true
  double condition_number = std::numeric_limits<double>::quiet_NaN();
  double initial_cost = std::numeric_limits<double>::quiet_NaN();
  double final_cost = std::numeric_limits<double>::quiet_NaN();
  std::vector<EquivalentSystemIteration> iterations;
  int noise_updates = 0;
  std::size_t samples = 0;
  double sample_interval_s = std::numeric_limits<double>::quiet_NaN();
  double record_length_s = std::numeric_limits<double>::quiet_NaN();
  double total_time_s = 0.0;

  const EquivalentParameter* parameter(std::string_view name) const;  // nullptr if unknown
  std::string BriefReport() const;  // one line: termination, iterations, cost, modes
  std::string FullReport() const;   // parameters, modes, channels, flags, notes
};

// Names of the derivatives in parameter order: Y_beta, Y_da, Y_dr, L_beta, L_p, L_r, L_da,
// L_dr, N_beta, N_p, N_r, N_da, N_dr.
const std::vector<std::string>& equivalent_system_parameter_names();

// The 4-state model of the header comment for given derivatives (Y_p, Y_r, betadot terms
// ignored). Throws std::invalid_argument for a non-positive airspeed.
StateSpace equivalent_system_model(const PrimedDerivatives& derivatives,
                                   const EquivalentSystemCondition& condition);

// The fit. The trace is one maneuver window (e.g. a rudder doublet followed by an aileron
// doublet), uniformly sampled, inputs as deviations from trim (conditioning's remove_trim).
EquivalentSystemSummary fit_equivalent_system(const Trace& trace,
                                              const EquivalentSystemCondition& condition,
                                              const EquivalentSystemOptions& options = {});

}  // namespace fqcheck::flighttest
