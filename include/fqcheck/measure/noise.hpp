#pragma once
// Noise of one recorded channel, for noise-aware readings (dutch_roll.hpp, recorded data).
//
// Two estimates, both in the canonical unit of the signal (deg, deg/s):
// * Sensor (white) noise sigma_w = noise_level() (extrema.hpp): MAD of the third differences
//   / (0.6745 sqrt(20)), i.e. the residual of a local cubic through four samples; a smooth
//   signal's third differences are O(A (omega dt)^3), so the response itself is not taken for
//   noise. Taken on the trim segment when it has >= min_trim_samples samples, else on the
//   response window. Low-pass filtered or correlated noise is (correctly) not white and is
//   not seen by it: that is what the trim estimate is for.
// * Trim scatter: on the trim segment before the input (quiet flight, [trim_from, trim_to]),
//   the residuals e_i of a least-squares straight line; sigma_t = sqrt(sum e_i^2 / (n - 2)),
//   and their lag-1 autocorrelation rho = sum e_i e_(i+1) / sum e_i^2, clamped to
//   [0, 0.999]. sigma_t holds everything that moves the channel in quiet flight: sensor noise,
//   filtered noise, turbulence response, quantisation.
//
// Noise of a least-squares estimate. For a coefficient whose variance with white noise of
// sigma is sigma^2 v (v from the fit's (X'X)^-1), noise that is correlated like an AR(1)
// process with rho inflates it by f = (1 + rho)/(1 - rho) (the large-sample factor of a mean;
// Bayley & Hammersley 1946), and never beyond the variance of one sample: var = sigma^2
// min(v f, 1). coefficient_sigma() applies this with sigma = sample_sigma() and rho =
// correlation() (0 without a trim segment: the noise is then assumed white).
#include <cstddef>
#include <limits>
#include <string>

#include "fqcheck/measure/preconditions.hpp"

namespace fqcheck::measure {

struct NoiseEstimate {
  double white_sigma = 0.0;      // sigma_w, canonical unit
  std::string white_source;      // "trim segment" or "response window"
  std::size_t trim_samples = 0;  // 0 = no usable trim segment
  double trim_sigma = std::numeric_limits<double>::quiet_NaN();  // sigma_t
  double trim_mean = std::numeric_limits<double>::quiet_NaN();   // mean of the trim samples
  double trim_lag1_correlation = 0.0;                            // rho
  // The trim line: trim_mean at trim_center_s, slope trim_slope (unit/s) with its standard
  // uncertainty (white-noise value x sqrt(f), as above).
  double trim_center_s = std::numeric_limits<double>::quiet_NaN();
  double trim_slope = 0.0;
  double trim_slope_sigma = std::numeric_limits<double>::quiet_NaN();

  bool has_trim() const noexcept { return trim_samples > 0; }
  // Sample-level sigma: max(sigma_t, sigma_w) with a trim segment, else sigma_w.
  double sample_sigma() const noexcept;
  // rho with a trim segment, else 0.
  double correlation() const noexcept;
  // Standard deviation of a least-squares coefficient whose white-noise variance factor is
  // v (var = sigma^2 v for unit-variance white noise): sample_sigma() sqrt(min(v f, 1)).
  double coefficient_sigma(double white_variance_factor) const noexcept;
};

// Trim segment: the samples with trim_from_s <= t <= trim_to_s (used when there are at least
// min_trim_samples of them, else none); response window: from_s < t <= to_s. Never throws.
NoiseEstimate estimate_noise(const Signal& s, double trim_from_s, double trim_to_s,
                             double response_from_s, double response_to_s,
                             std::size_t min_trim_samples = 20);

}  // namespace fqcheck::measure
