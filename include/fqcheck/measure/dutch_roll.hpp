#pragma once
// Dutch-roll damping ratio, natural frequency, their product and the damped period from the
// free oscillation after a disturbance (thesis Ch. III, Figs 16-17, eqs 3-1 and 3-2;
// MIL-F-8785C 3.3.1.1, Table VI, definitions 6.2.6 [C-p21, C-p77]).
//
// Definitions used:
// * Peaks and valleys are the alternating extrema of the channel (default sideslip) found
//   by find_extrema() about the steady-state reference (0 after a doublet, Ch. III).
//   Extrema at or before input_end_s are discounted; the first one after it is No. 1 (the
//   thesis's numbering: "the first peak or valley after 2 s is No. 1").
// * Half-cycle transient peak ratio of each successive pair (eq 3-1):
//       TPR_i = |dX_{i+1}| / |dX_i|,  dX = extremum value - reference,
//       zeta_i = -ln(TPR_i) / sqrt(pi^2 + ln^2 TPR_i)
//   (exact for x = A e^{-sigma t} cos(omega_d t + phi); TPR > 1, a growing oscillation,
//   gives zeta < 0).
//   Alternative (open point 1), amplitude = peak_to_peak_swing: with the swings
//   S_i = |X_{i+1} - X_i| between successive extrema, TPR_i = S_{i+1} / S_i. For a pure
//   damped sinusoid it equals the half-cycle ratio; a slowly varying offset (the spiral and
//   heading residue of a fourth-order response, an unknown trim) cancels to first order,
//   where it biases the deviations of alternate extrema in opposite directions. Uses
//   extrema i, i+1, i+2 per pair (one pair fewer).
// * Damped period of pair i (open point 4): T_i = t_{i+2} - t_i, the time between the
//   successive same-sign extrema starting at No. i. When extremum i+2 is not available
//   (last pair), T_i = 2 (t_{i+1} - t_i), a half-period estimate, flagged in notes and in the
//   table column half_period_estimate. (Alternate zero crossings are not used: they depend
//   on the reference more than the extrema do.)
// * omega_n_i = (2 pi / T_i) / sqrt(1 - zeta_i^2) (eq 3-2); product_i = zeta_i omega_n_i
//   (= -2 ln(TPR_i)/T_i, the decay rate of the pair).
// * Smallest peak (open point 2): with Emax = the largest |dX| of the whole free response
//   (every extremum after the input end, including those before least_favourable_from_s),
//   the extrema used are the contiguous run that starts at the first extremum with
//   |dX| >= min_peak_fraction * Emax and ends before the first one below it, or before the
//   first extremum that does not lie on the other side of the reference than its
//   predecessor. Fewer than 2 extrema in the run -> indeterminate.
// * Least favourable values (open points 5, 6; Ch. III "the least favorable values in each
//   run"): every pair of the run is evaluated and listed in the provenance table
//   "peak pairs". Reported: zeta = min_i zeta_i, omega_n = min_i omega_n_i and
//   zeta omega_n = min_i (zeta_i omega_n_i), each over all pairs, so that they may come from
//   different pairs (the pair of each is named in notes; the product of the two minima is
//   given as a parameter). The period reported is T of the pair giving min omega_n.
//   With two interacting oscillatory modes (SAS) the per-pair values beat; these rules are
//   applied unchanged (no eigenvalue information is used here).
//
// Noise-aware reading (options.noise_aware; recorded data, evaluation/trace_metrics.cpp).
// The rules above are exact on noise-free traces but not on records: a least-favourable
// minimum over pairs down to 5 % of the largest peak picks the pair the noise hurt most
// (zeta -12 % from sensor noise alone, negative in light turbulence). Instead:
// 1. Noise (noise.hpp): sensor sigma_w and the trim scatter sigma_t, rho of the segment
//    [record start, trim_end_s] (the quiet flight before the input); sigma = max(sigma_t,
//    sigma_w), or sigma_w without a trim segment (floor 1e-6 of the response's half range).
// 2. Period estimate T1 = 2 x the lower median spacing of the first (up to 6) confirmed
//    extrema found with a hysteresis of max(8 sigma, 0.25 x the half range).
// 3. Detection: find_extrema on a centred moving average of +- T1/12 with hysteresis
//    h = max(6 sigma_s, 0.01 x the half range), sigma_s = the noise of that average
//    (noise.hpp, AR(1) factor); an extremum no reversal of h confirms is dropped. Location:
//    fit_extremum_locally() over +- T1/8 on the raw samples, with the standard
//    uncertainties sigma_v (value, = coefficient_sigma of the fit) and sigma_t (time).
// 4. Usable extrema: locally fitted, and the half-swing a_k (the mean of half the swings to
//    its neighbours) >= min_peak_snr x max(sigma_v, sigma_s) (default 5: a peak counts only
//    when it stands 5 sigma above the noise), and, after the first, 0.65-1.35 x T1/2 after
//    its predecessor (a drift or noise bump long after the decay is not the next half
//    cycle). The run is the contiguous stretch from the first such extremum to the one
//    before the first that is not; extrema before
//    least_favourable_from_s are left out of the fits when at least 3 usable ones follow
//    it. Fewer than 2 -> too_few_extrema.
// 5. Decay rate lambda (= zeta omega_n): weighted (1/sigma_v^2) least squares
//    (Levenberg-Marquardt) of the extremum values, X_k = P(t_k) + s_k A exp(-lambda (t_k -
//    t_1)), s_k = +1 for a peak, -1 for a valley, P a polynomial trend of degree 2 (n >= 9
//    extrema), 1 (n >= 5) or 0 (n = 3, 4): the steady-state value, an unknown trim and a
//    slow drift (spiral, heading) are fitted, not assumed. n = 2: P = the trim mean (or
//    reference_level without a trim segment), lambda = ln(A_1/A_2)/(t_2 - t_1) (eq 3-1).
//    With n <= 4 and a trim segment the trim line's slope is taken out first and its
//    uncertainty (refits at slope +- sigma) added; without one a drift is assumed absent
//    (noted: 2-4 extrema cannot tell a drift from the decay).
// 6. Period T: weighted least squares of the extremum times, t_k = tau + (k-1) T/2 + s_k delta
//    (n >= 3; delta absorbs the opposite shifts of peaks and valleys by a trend); n = 2:
//    T = 2 (t_2 - t_1) with each time corrected by d/x'' for the trim slope d (x'' = the
//    local fit's curvature), flagged as a half-period estimate.
// 7. omega_d = 2 pi/T, omega_n = sqrt(lambda^2 + omega_d^2), zeta = lambda/omega_n (the same
//    relations as eqs 3-1, 3-2 for a damped sinusoid); zeta omega_n = lambda.
// 8. Uncertainty: the fits' covariances (J'WJ)^-1, scaled by the Birge ratio
//    sqrt(chi^2/dof) when it exceeds 1 (scatter beyond the noise: turbulence, a second
//    mode, a response that is not one damped sinusoid); expanded with the coverage factor 2,
//    or Student's t(97.5 %, dof) when scaled; propagated to zeta and omega_n (lambda and T
//    taken as independent). Stated in Measurement::uncertainty, with the fit (chi^2, dof,
//    Birge ratios, coverage_factor, per-extremum sigmas in the table "extrema") in the
//    provenance. The thesis's pair values about the fitted trend are listed in "peak pairs"
//    (used = 0: for comparison) and the least favourable as least_favourable_pair_zeta.
// Validated (tests/measure/test_dutch_roll_noise.cpp) for zeta 0.03-0.2, omega_n 0.5-3
// rad/s, white noise 0.5-5 % of the amplitude, drift, 20-100 Hz. zeta = 0.5 (2-3 usable
// extrema) is not yet read reliably. Simulated traces keep the rules above (noise_aware =
// false): the definition differs from the thesis's least-favourable rule.
#include <limits>
#include <string>

#include "fqcheck/measure/extrema.hpp"
#include "fqcheck/measure/measurement.hpp"

namespace fqcheck::measure {

enum class TprAmplitude { deviation_from_reference, peak_to_peak_swing };

struct DutchRollOptions {
  std::string channel{channels::sideslip};  // angle or angular-rate channel
  double input_end_s = 0.0;                 // extrema at t <= this are discounted (thesis 2 s)
  double record_end_s = std::numeric_limits<double>::infinity();  // analyse up to here
  // steady-state value about which peaks are measured, in the canonical unit of the
  // channel (deg for angles, deg/s for rates); 0 after a doublet
  double reference_level_canonical_unit = 0.0;
  double min_peak_fraction = 0.05;  // smallest |dX| used, fraction of the largest
  // pairs starting before this time are listed but not used for the minima (see above)
  double least_favourable_from_s = -std::numeric_limits<double>::infinity();
  TprAmplitude amplitude = TprAmplitude::deviation_from_reference;  // thesis eq 3-1
  ExtremumOptions extrema{};
  // Noise-aware reading (see above); amplitude, min_peak_fraction and extrema are then unused.
  bool noise_aware = false;
  // End of the trim segment (the input start); the segment is [record start, trim_end_s].
  // NaN = no trim segment (noise from the response window only, assumed white).
  double trim_end_s = std::numeric_limits<double>::quiet_NaN();
  double min_peak_snr = 5.0;  // a usable extremum's half-swing / its sigma_v
};

struct DutchRollResult {
  Measurement damping_ratio;              // dutch_roll_damping_ratio, "1"
  Measurement natural_frequency;          // dutch_roll_natural_frequency, "rad/s"
  Measurement damping_frequency_product;  // dutch_roll_damping_frequency_product, "rad/s"
  Measurement period;                     // dutch_roll_period, "s"
};

DutchRollResult measure_dutch_roll(const Trace& trace, const DutchRollOptions& options = {});

// The half-cycle TPR relation used above, and its inverse (exp(-pi zeta/sqrt(1-zeta^2))).
double damping_ratio_from_transient_peak_ratio(double tpr);
double transient_peak_ratio_from_damping_ratio(double zeta);

}  // namespace fqcheck::measure
