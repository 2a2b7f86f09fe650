#pragma once
// Extremum finder: alternating peaks and valleys of a Signal inside a time window, located
// between samples by a parabola, with values measured about a reference level.
//
// Detection (ripple rule, open point 2 of measurement-methods.md section 3): a hysteresis
// ("zig-zag") scan. With E = the largest |x - reference| inside the window and
// h = ripple_fraction * E, a running maximum is accepted as a peak once the signal has
// fallen h below it, a running minimum as a valley once the signal has risen h above it.
// Peaks and valleys therefore alternate and every accepted swing between neighbours is at
// least h: ripples, plateaus with small wiggles and spurious local minima smaller than h are
// ignored (e.g. the 0.006 deg/s dip of the published Cruise 2 roll rate at 2.8 s). The
// first extremum also needs a swing of h from the lowest (highest) value before it, so that
// a signal that merely leaves the window start (noise on a monotonic start) is not a peak.
// The last running extremum, which no reversal of h has confirmed, is kept (flagged
// `confirmed = false`) when it is a true sample extremum, i.e. not the last sample of the
// window; extrema on the first or last sample of the window are never reported (the
// signal may continue beyond it). Detection may use a centred moving average of
// +-smoothing_half_width_s (noisy data; default off).
//
// Location (open point 3): a parabola through the sample extremum and its two neighbours
// (uneven spacing allowed), or, when parabola_half_width_s > 0, a least-squares parabola
// through all raw samples within +-parabola_half_width_s (recommended for noisy data, e.g.
// about T/12). The vertex is used when the parabola has the right curvature and its vertex
// lies inside the fitted samples; otherwise the sample itself (refined = false).
//
// Clipping: an extremum whose sample value repeats exactly on >= clip_min_samples
// consecutive samples is flagged `clipped` (a saturated sensor or a flat-topped trace);
// measurements that use its value answer indeterminate(clipped).
#include <cstddef>
#include <limits>
#include <vector>

#include "fqcheck/measure/preconditions.hpp"

namespace fqcheck::measure {

enum class ExtremumKind { peak, valley };  // local maximum / local minimum

struct Extremum {
  ExtremumKind kind = ExtremumKind::peak;
  double time_s = 0.0;
  double value = 0.0;      // refined value, canonical unit of the signal
  double deviation = 0.0;  // value - reference
  std::size_t sample_index = 0;
  bool refined = false;   // parabolic vertex used
  bool confirmed = true;  // followed by a reversal of at least h
  bool clipped = false;
};

struct ExtremumOptions {
  double ripple_fraction = 0.03;        // h = ripple_fraction * largest excursion
  double smoothing_half_width_s = 0.0;  // detection on a moving average (0 = raw samples)
  double parabola_half_width_s = 0.0;   // 0 = three-point parabola
  std::size_t clip_min_samples = 3;     // identical consecutive samples at an extremum
  // Absolute hysteresis h in the signal's canonical unit, replacing ripple_fraction * E
  // when > 0 (e.g. a noise-based h from noise_level(): every reversal larger than the
  // noise is an extremum). 0 = the ripple rule.
  double hysteresis_canonical_unit = 0.0;
};

struct ExtremaResult {
  std::vector<Extremum> extrema;   // alternating, in time order
  double largest_excursion = 0.0;  // E, about the reference, inside the window
  double hysteresis = 0.0;         // h
  double window_start_s = std::numeric_limits<double>::quiet_NaN();
  double window_end_s = std::numeric_limits<double>::quiet_NaN();
};

// Extrema of the samples with from_s < t <= to_s (window clipped to the record), excluding
// the first and last sample of that range. Never throws; an empty or flat window gives no extrema.
ExtremaResult find_extrema(const Signal& s, double reference, double from_s, double to_s,
                           const ExtremumOptions& options = {});

const char* extremum_kind_name(ExtremumKind k);  // "peak" / "valley"

// Robust estimate of the white-noise standard deviation of the samples in [from_s, to_s]:
// sigma = MAD(d3) / (0.6745 sqrt(20)), d3 = third differences (var(d3) = 20 sigma^2 for
// white noise; a smooth signal's third differences are O(omega^3 A dt^3), so its curvature
// is not mistaken for noise). 0 for fewer than 8 samples. Uneven spacing is ignored
// (sample differences), which is conservative for jittered clocks.
double noise_level(const Signal& s, double from_s, double to_s);

// Local least-squares location of one extremum (noisy data): the parabola
// v = a + b x + c x^2, x = t - t_c, fitted to every raw sample with |t - t_c| <= half_width_s
// (and inside [min_time_s, max_time_s]), then re-centred on its vertex t_c = t_c - b/(2c)
// and fitted again, until the centre moves less than half a sample interval (at most 6
// fits), so that the window is placed alike around every extremum (no dependence on which
// noisy sample happens to be largest). Value = a, time = t_c at the last fit. The variance
// factors are those of white noise of unit variance: var(value) = sigma^2 value_variance_factor
// ([(X'X)^-1]_00), var(time) = sigma^2 time_variance_factor ([(X'X)^-1]_11 / (4 c^2)), to be
// scaled by the channel's noise (noise.hpp). ok = false when fewer than 5 samples are in the
// window, the curvature has the wrong sign for `kind`, or the vertex leaves the window.
struct LocalExtremumFit {
  bool ok = false;
  double time_s = std::numeric_limits<double>::quiet_NaN();
  double value = std::numeric_limits<double>::quiet_NaN();
  double curvature = std::numeric_limits<double>::quiet_NaN();  // 2c, unit/s^2
  double value_variance_factor = std::numeric_limits<double>::quiet_NaN();
  double time_variance_factor = std::numeric_limits<double>::quiet_NaN();  // s^2 / unit^2
  std::size_t samples = 0;
  int fits = 0;
};
LocalExtremumFit fit_extremum_locally(const Signal& s, double time_guess_s, double half_width_s,
                                      ExtremumKind kind,
                                      double min_time_s = -std::numeric_limits<double>::infinity(),
                                      double max_time_s = std::numeric_limits<double>::infinity());

// Number of consecutive samples with exactly the value of sample `index` (through it).
std::size_t flat_run_length(const Signal& s, std::size_t index);

}  // namespace fqcheck::measure
