#pragma once
// Spiral stability: time for the bank angle to double (or halve) after release from a bank
// angle phi0 with the controls free (thesis Ch. III "Spiral Stability"; MIL-F-8785C 3.3.1.3,
// Table VIII [C-p23]; 20 deg in both).
//
// phi0 = phi(release) (interpolated). With u(t) = phi(t) sign(phi0):
// * direct reading (preferred, the thesis's): T_2 = first time after release with
//   u = 2 |phi0|, minus the release time; T_1/2 likewise for u = |phi0| / 2.
// * trend (open point 14, Dutch-roll wobble): a straight-line least-squares fit of ln u
//   against t over [release + trend_fit_start_delay_s, end] (samples with u > 0), i.e. an
//   exponential u = A e^{lambda t}; the wobble averages out over the fit. Used only when
//   the record does not reach the level: the time at which the fitted trend reaches
//   2 |phi0| (lambda > 0) or |phi0| / 2 (lambda < 0), minus the release time, with the note
//   "extrapolated". lambda, A, the fit window and ln 2 / |lambda| are in the parameters.
// * a convergent spiral (halves, or lambda < 0) gives time_to_double = +inf (measured, with
//   a note); a divergent one gives time_to_half = +inf; lambda = 0 exactly gives both +inf.
#include <string>

#include "fqcheck/measure/measurement.hpp"
#include "fqcheck/measure/preconditions.hpp"

namespace fqcheck::measure {

struct SpiralOptions {
  std::string channel{channels::bank};
  double release_s = 0.0;
  double trend_fit_start_delay_s = 5.0;  // skip the roll-mode transient and early wobble
  double min_fit_duration_s = 5.0;
  std::size_t min_fit_samples = 10;
};

struct SpiralResult {
  Measurement time_to_double;  // spiral_time_to_double, s
  Measurement time_to_half;    // spiral_time_to_half, s
};

SpiralResult measure_spiral(const Trace& trace, const SpiralOptions& options = {});

}  // namespace fqcheck::measure
