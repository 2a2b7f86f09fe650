#include "fqcheck/measure/extrema.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

namespace fqcheck::measure {
namespace {

// Least-squares parabola v = a + b x + c x^2 (x = t - tc); returns false if singular.
bool fit_parabola(const Signal& s, std::size_t lo, std::size_t hi, double tc, double& a, double& b,
                  double& c) {
  std::array<double, 5> sx{};  // sums of x^k
  std::array<double, 3> sy{};  // sums of y x^k
  double scale = 0.0;
  for (std::size_t i = lo; i <= hi; ++i) scale = std::max(scale, std::abs(s.time_s[i] - tc));
  if (scale <= 0.0) return false;
  for (std::size_t i = lo; i <= hi; ++i) {
    const double x = (s.time_s[i] - tc) / scale;
    double xk = 1.0;
    for (int k = 0; k < 5; ++k) {
      sx[k] += xk;
      if (k < 3) sy[k] += s.values[i] * xk;
      xk *= x;
    }
  }
  // Solve the 3x3 normal equations by Cramer's rule.
  const double m[3][3] = {{sx[0], sx[1], sx[2]}, {sx[1], sx[2], sx[3]}, {sx[2], sx[3], sx[4]}};
  auto det3 = [](const double q[3][3]) {
    return q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) -
           q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
           q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
  };
  const double d = det3(m);
  if (!(std::abs(d) > 1e-14 * std::max(1.0, sx[0] * sx[0] * sx[0]))) return false;
  double r[3];
  for (int col = 0; col < 3; ++col) {
    double q[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) q[i][j] = (j == col) ? sy[i] : m[i][j];
    r[col] = det3(q) / d;
  }
  a = r[0];
  b = r[1] / scale;
  c = r[2] / (scale * scale);
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

std::vector<double> moving_average(const Signal& s, std::size_t lo, std::size_t hi, double w) {
  std::vector<double> out(s.values.begin() + static_cast<std::ptrdiff_t>(lo),
                          s.values.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
  if (!(w > 0.0)) return out;
  const std::size_t n = out.size();
  std::vector<double> pre(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) pre[i + 1] = pre[i] + s.values[lo + i];
  std::size_t a = 0, b = 0;  // window [a, b)
  for (std::size_t i = 0; i < n; ++i) {
    const double t = s.time_s[lo + i];
    while (a < i && s.time_s[lo + a] < t - w) ++a;
    if (b < i + 1) b = i + 1;
    while (b < n && s.time_s[lo + b] <= t + w) ++b;
    // symmetric in samples so that the average does not shift extrema near the edges
    const std::size_t left = i - a, right = b - 1 - i, k = std::min(left, right);
    out[i] = (pre[i + k + 1] - pre[i - k]) / static_cast<double>(2 * k + 1);
  }
  return out;
}

}  // namespace

std::size_t flat_run_length(const Signal& s, std::size_t c) {
  if (c >= s.size()) return 0;
  std::size_t run = 1;
  for (std::size_t k = c; k > 0 && s.values[k - 1] == s.values[c]; --k) ++run;
  for (std::size_t k = c; k + 1 < s.size() && s.values[k + 1] == s.values[c]; ++k) ++run;
  return run;
}

double noise_level(const Signal& s, double from_s, double to_s) {
  auto r = samples_in(s, from_s, to_s);
  if (!r || r->count() < 8) return 0.0;
  std::vector<double> d3;
  d3.reserve(r->count() - 3);
  for (std::size_t i = r->first; i + 3 <= r->last; ++i) {
    d3.push_back(
        std::abs(s.values[i + 3] - 3.0 * s.values[i + 2] + 3.0 * s.values[i + 1] - s.values[i]));
  }
  auto mid = d3.begin() + static_cast<std::ptrdiff_t>(d3.size() / 2);
  std::nth_element(d3.begin(), mid, d3.end());
  return *mid / (0.6745 * std::sqrt(20.0));
}

LocalExtremumFit fit_extremum_locally(const Signal& s, double guess, double hw, ExtremumKind kind,
                                      double min_time_s, double max_time_s) {
  LocalExtremumFit out;
  if (s.size() < 5 || !std::isfinite(guess) || !(hw > 0.0) || !std::isfinite(hw)) return out;
  const double dt_typical = (s.end_s() - s.start_s()) / static_cast<double>(s.size() - 1);
  double tc = guess;
  for (int iteration = 0; iteration < 6; ++iteration) {
    const double lo_t = std::max(tc - hw, min_time_s), hi_t = std::min(tc + hw, max_time_s);
    const auto range = samples_in(s, lo_t, hi_t);
    if (!range || range->count() < 5) return out;
    // normal equations in x / hw (conditioning)
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (std::size_t i = range->first; i <= range->last; ++i) {
      const double x = (s.time_s[i] - tc) / hw;
      const Eigen::Vector3d row(1.0, x, x * x);
      m += row * row.transpose();
      r += row * s.values[i];
    }
    Eigen::FullPivLU<Eigen::Matrix3d> lu(m);
    if (!lu.isInvertible()) return out;
    const Eigen::Matrix3d inv = lu.inverse();
    const Eigen::Vector3d coef = inv * r;
    const double a = coef[0], b = coef[1] / hw, c = coef[2] / (hw * hw);
    const bool right_curvature = kind == ExtremumKind::peak ? c < 0.0 : c > 0.0;
    if (!right_curvature || !std::isfinite(a) || !std::isfinite(b)) return out;
    const double shift = -b / (2.0 * c);
    out.samples = range->count();
    out.fits = iteration + 1;
    out.curvature = 2.0 * c;
    if (std::abs(shift) < 0.5 * dt_typical || iteration == 5) {
      if (!(std::abs(shift) <= hw) || tc + shift < s.time_s[range->first] ||
          tc + shift > s.time_s[range->last]) {
        return out;
      }
      out.ok = true;
      out.time_s = tc + shift;
      out.value = a + b * shift + c * shift * shift;
      out.value_variance_factor = inv(0, 0);
      out.time_variance_factor = inv(1, 1) / (hw * hw) / (4.0 * c * c);
      return out;
    }
    if (!(std::abs(shift) <= hw)) return out;  // the vertex left the window
    tc += shift;
  }
  return out;
}

const char* extremum_kind_name(ExtremumKind k) {
  return k == ExtremumKind::peak ? "peak" : "valley";
}

ExtremaResult find_extrema(const Signal& s, double reference, double from_s, double to_s,
                           const ExtremumOptions& o) {
  ExtremaResult res;
  if (s.size() < 3 || !std::isfinite(reference)) return res;
  auto range = samples_in(s, from_s, to_s);
  if (!range || range->count() < 3) return res;
  std::size_t lo = range->first, hi = range->last;
  // samples at or before from_s are discounted (input end); the sample at to_s is kept
  if (s.time_s[lo] <= from_s && lo + 1 <= hi) ++lo;
  if (hi < lo + 2) return res;
  res.window_start_s = s.time_s[lo];
  res.window_end_s = s.time_s[hi];

  const std::vector<double> y = moving_average(s, lo, hi, o.smoothing_half_width_s);
  const std::size_t n = y.size();
  double E = 0.0;
  for (double v : y) E = std::max(E, std::abs(v - reference));
  res.largest_excursion = E;
  const double ripple =
      std::clamp(std::isfinite(o.ripple_fraction) ? o.ripple_fraction : 0.0, 0.0, 1.0);
  // A floor keeps exactly constant or round-off-level signals from producing extrema.
  const double floor_h = 1e-12 * std::max(1.0, std::abs(reference));
  const double h = o.hysteresis_canonical_unit > 0.0 && std::isfinite(o.hysteresis_canonical_unit)
                       ? std::max(o.hysteresis_canonical_unit, floor_h)
                       : std::max(ripple * E, floor_h);
  res.hysteresis = h;
  if (!(E > floor_h)) return res;

  struct Raw {
    ExtremumKind kind;
    std::size_t i;  // index into y
    bool confirmed;
  };
  std::vector<Raw> raw;
  enum class Mode { unknown, seek_peak, seek_valley } mode = Mode::unknown;
  std::size_t imax = 0, imin = 0;
  for (std::size_t i = 1; i < n; ++i) {
    switch (mode) {
      case Mode::unknown:
        if (y[i] > y[imax]) imax = i;
        if (y[i] < y[imin]) imin = i;
        // The first extremum needs a swing of h on its left as well (window start).
        if (y[i] < y[imax] - h) {
          if (imax != 0 && y[imax] - *std::min_element(y.begin(), y.begin() + imax) >= h) {
            raw.push_back({ExtremumKind::peak, imax, true});
          }
          mode = Mode::seek_valley;
          imin = i;
        } else if (y[i] > y[imin] + h) {
          if (imin != 0 && *std::max_element(y.begin(), y.begin() + imin) - y[imin] >= h) {
            raw.push_back({ExtremumKind::valley, imin, true});
          }
          mode = Mode::seek_peak;
          imax = i;
        }
        break;
      case Mode::seek_peak:
        if (y[i] > y[imax]) {
          imax = i;
        } else if (y[i] < y[imax] - h) {
          raw.push_back({ExtremumKind::peak, imax, true});
          mode = Mode::seek_valley;
          imin = i;
        }
        break;
      case Mode::seek_valley:
        if (y[i] < y[imin]) {
          imin = i;
        } else if (y[i] > y[imin] + h) {
          raw.push_back({ExtremumKind::valley, imin, true});
          mode = Mode::seek_peak;
          imax = i;
        }
        break;
    }
  }
  if (mode == Mode::seek_peak && imax + 1 < n && imax != 0) {
    raw.push_back({ExtremumKind::peak, imax, false});
  } else if (mode == Mode::seek_valley && imin + 1 < n && imin != 0) {
    raw.push_back({ExtremumKind::valley, imin, false});
  }

  // Refinement on the raw samples.
  const std::size_t smooth_reach = [&] {
    if (!(o.smoothing_half_width_s > 0.0)) return std::size_t{0};
    const double dt = (s.time_s[hi] - s.time_s[lo]) / static_cast<double>(hi - lo);
    return static_cast<std::size_t>(std::ceil(o.smoothing_half_width_s / dt));
  }();
  for (const auto& r : raw) {
    const bool is_peak = r.kind == ExtremumKind::peak;
    std::size_t c = lo + r.i;
    if (smooth_reach > 0) {  // raw sample extremum near the detected one
      const std::size_t a = c > lo + smooth_reach ? c - smooth_reach : lo;
      const std::size_t b = std::min(hi, c + smooth_reach);
      for (std::size_t k = a; k <= b; ++k) {
        if (is_peak ? s.values[k] > s.values[c] : s.values[k] < s.values[c]) c = k;
      }
    }
    Extremum e;
    e.kind = r.kind;
    e.sample_index = c;
    e.confirmed = r.confirmed;
    e.time_s = s.time_s[c];
    e.value = s.values[c];
    // clipping: run of identical samples through c
    const std::size_t run = flat_run_length(s, c);
    e.clipped = o.clip_min_samples >= 2 && run >= o.clip_min_samples;
    if (c > 0 && c + 1 < s.size()) {
      std::size_t a = c - 1, b = c + 1;
      if (o.parabola_half_width_s > 0.0) {
        while (a > 0 && s.time_s[a - 1] >= s.time_s[c] - o.parabola_half_width_s) --a;
        while (b + 1 < s.size() && s.time_s[b + 1] <= s.time_s[c] + o.parabola_half_width_s) ++b;
      }
      double pa = 0, pb = 0, pc = 0;
      if (fit_parabola(s, a, b, s.time_s[c], pa, pb, pc) && (is_peak ? pc < 0 : pc > 0)) {
        const double x = -pb / (2.0 * pc);
        if (s.time_s[c] + x >= s.time_s[a] && s.time_s[c] + x <= s.time_s[b]) {
          const double v = pa + pb * x + pc * x * x;
          if (std::isfinite(v)) {
            e.time_s = s.time_s[c] + x;
            e.value = v;
            e.refined = true;
          }
        }
      }
    }
    e.deviation = e.value - reference;
    res.extrema.push_back(e);
  }
  return res;
}

}  // namespace fqcheck::measure
