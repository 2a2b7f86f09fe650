#include "fqcheck/criteria/curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fqcheck::criteria {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Interpolation inside the domain, x already wrapped.
double interpolate(const Curve& c, double x) {
  if (x < c.x.front() || x > c.x.back()) return kNaN;
  auto it = std::upper_bound(c.x.begin(), c.x.end(), x);
  if (it == c.x.end()) return c.y.back();
  const auto i = static_cast<std::size_t>(it - c.x.begin());  // x[i-1] <= x < x[i]
  const double x0 = c.x[i - 1], x1 = c.x[i];
  const double t = (x - x0) / (x1 - x0);
  return c.y[i - 1] + t * (c.y[i] - c.y[i - 1]);
}

// Range over [lo, hi] inside the domain (no wrap), lo <= hi.
void accumulate_range(const Curve& c, double lo, double hi, CurveRange& r) {
  auto take = [&](double v) {
    if (std::isnan(v)) return;
    r.minimum = std::isnan(r.minimum) ? v : std::min(r.minimum, v);
    r.maximum = std::isnan(r.maximum) ? v : std::max(r.maximum, v);
  };
  take(interpolate(c, lo));
  take(interpolate(c, hi));
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    if (c.x[i] > lo && c.x[i] < hi) take(c.y[i]);
  }
}
}  // namespace

double wrap_into_domain(const Curve& c, double x) {
  if (!c.period || c.x.empty() || !std::isfinite(x)) return x;
  const double p = *c.period;
  double w = std::fmod(x - c.x.front(), p);
  if (w < 0) w += p;
  if (w >= p) w = 0.0;  // rounding of fmod for tiny negative inputs
  return c.x.front() + w;
}

double curve_value(const Curve& c, double x) {
  if (c.x.size() < 2 || !std::isfinite(x)) return kNaN;
  return interpolate(c, wrap_into_domain(c, x));
}

double curve_minimum(const Curve& c) {
  if (c.y.empty()) return kNaN;
  return *std::min_element(c.y.begin(), c.y.end());
}

double curve_maximum(const Curve& c) {
  if (c.y.empty()) return kNaN;
  return *std::max_element(c.y.begin(), c.y.end());
}

CurveRange curve_range(const Curve& c, double lo, double hi) {
  CurveRange r{kNaN, kNaN};
  if (c.x.size() < 2 || !std::isfinite(lo) || !std::isfinite(hi) || lo > hi) return r;
  if (!c.period) {
    lo = std::max(lo, c.x.front());
    hi = std::min(hi, c.x.back());
    if (lo <= hi) accumulate_range(c, lo, hi, r);
    return r;
  }
  const double p = *c.period;
  if (hi - lo >= p) {
    r.minimum = curve_minimum(c);
    r.maximum = curve_maximum(c);
    return r;
  }
  const double a = wrap_into_domain(c, lo);
  const double b = a + (hi - lo);
  if (b <= c.x.back()) {
    accumulate_range(c, a, b, r);
  } else {  // the interval crosses the seam of the period
    accumulate_range(c, a, c.x.back(), r);
    accumulate_range(c, c.x.front(), c.x.front() + (b - c.x.back()), r);
  }
  return r;
}

bool within_uncertainty_band(const Curve& c, double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  const auto r = curve_range(c, x - c.uncertainty_x, x + c.uncertainty_x);
  if (std::isnan(r.minimum)) return false;
  return y >= r.minimum - c.uncertainty_y && y <= r.maximum + c.uncertainty_y;
}

std::string curve_defect(const Curve& c) {
  if (c.x.size() != c.y.size()) return "x and y have different lengths";
  if (c.x.size() < 2) return "a curve needs at least two points";
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i])) {
      return fmt::format("point {} is not finite", i);
    }
    if (i > 0 && !(c.x[i] > c.x[i - 1])) {
      return fmt::format("x is not strictly monotonic at point {} ({} after {})", i, c.x[i],
                         c.x[i - 1]);
    }
  }
  if (!(c.uncertainty_x >= 0.0) || !(c.uncertainty_y >= 0.0)) {
    return "uncertainties must be >= 0";
  }
  if (c.period) {
    const double p = *c.period;
    if (!(p > 0.0) || !std::isfinite(p)) return "period must be a positive number";
    if (std::abs((c.x.back() - c.x.front()) - p) > 1e-9 * p) {
      return fmt::format("a periodic curve must span exactly one period ({}), spans {}", p,
                         c.x.back() - c.x.front());
    }
    if (c.y.front() != c.y.back()) {
      return fmt::format(
          "a periodic curve must be continuous across the period: y = {} at one "
          "end, {} at the other",
          c.y.front(), c.y.back());
    }
  }
  return {};
}

double wrap_phase_lag_deg(double psi) {
  if (!std::isfinite(psi)) return psi;
  double w = std::fmod(psi, 360.0);  // (-360, 360)
  if (w > 0.0) w -= 360.0;           // (-360, 0]
  if (w <= -360.0) w += 360.0;
  return w;
}

double wrap_phase_lead_deg(double angle) {
  if (!std::isfinite(angle)) return angle;
  double w = std::fmod(angle, 360.0);
  if (w < 0.0) w += 360.0;
  if (w >= 360.0) w -= 360.0;
  return w;
}

double figure4_abscissa_deg(double psi_beta_deg, double angle_p_beta_deg) {
  const double lead = wrap_phase_lead_deg(angle_p_beta_deg);
  if (!std::isfinite(lead) || !std::isfinite(psi_beta_deg)) return kNaN;
  if (lead >= kUpperScaleLeadMinDeg && lead <= kUpperScaleLeadMaxDeg) {
    return wrap_phase_lag_deg(psi_beta_deg);
  }
  return wrap_phase_lag_deg(psi_beta_deg + 180.0);
}

}  // namespace fqcheck::criteria
