#include "fqcheck/measure/noise.hpp"

#include <algorithm>
#include <cmath>

#include "fqcheck/measure/extrema.hpp"

namespace fqcheck::measure {

double NoiseEstimate::sample_sigma() const noexcept {
  if (has_trim() && std::isfinite(trim_sigma)) return std::max(trim_sigma, white_sigma);
  return white_sigma;
}

double NoiseEstimate::correlation() const noexcept {
  return has_trim() ? std::clamp(trim_lag1_correlation, 0.0, 0.999) : 0.0;
}

double NoiseEstimate::coefficient_sigma(double v) const noexcept {
  if (!(v >= 0.0) || !std::isfinite(v)) return sample_sigma();
  const double rho = correlation();
  const double f = (1.0 + rho) / (1.0 - rho);
  return sample_sigma() * std::sqrt(std::min(v * f, 1.0));
}

NoiseEstimate estimate_noise(const Signal& s, double trim_from_s, double trim_to_s,
                             double response_from_s, double response_to_s,
                             std::size_t min_trim_samples) {
  NoiseEstimate n;
  if (s.size() == 0) return n;
  const auto trim = samples_in(s, trim_from_s, trim_to_s);
  const std::size_t need = std::max<std::size_t>(min_trim_samples, 8);
  if (trim && trim->count() >= need) {
    const std::size_t a = trim->first, b = trim->last, m = trim->count();
    // least-squares line v = c0 + c1 (t - tbar)
    double tbar = 0.0, vbar = 0.0;
    for (std::size_t i = a; i <= b; ++i) {
      tbar += s.time_s[i];
      vbar += s.values[i];
    }
    tbar /= static_cast<double>(m);
    vbar /= static_cast<double>(m);
    double stt = 0.0, stv = 0.0;
    for (std::size_t i = a; i <= b; ++i) {
      stt += (s.time_s[i] - tbar) * (s.time_s[i] - tbar);
      stv += (s.time_s[i] - tbar) * (s.values[i] - vbar);
    }
    const double slope = stt > 0.0 ? stv / stt : 0.0;
    double sse = 0.0, lag = 0.0, previous = 0.0;
    for (std::size_t i = a; i <= b; ++i) {
      const double e = s.values[i] - vbar - slope * (s.time_s[i] - tbar);
      sse += e * e;
      if (i > a) lag += e * previous;
      previous = e;
    }
    if (std::isfinite(sse)) {
      n.trim_samples = m;
      n.trim_mean = vbar;
      n.trim_sigma = std::sqrt(sse / static_cast<double>(m - 2));
      n.trim_lag1_correlation = sse > 0.0 ? std::clamp(lag / sse, 0.0, 0.999) : 0.0;
      n.trim_center_s = tbar;
      n.trim_slope = slope;
      const double rho = n.trim_lag1_correlation;
      n.trim_slope_sigma =
          stt > 0.0 ? n.trim_sigma * std::sqrt((1.0 + rho) / (1.0 - rho) / stt) : INFINITY;
      n.white_sigma = noise_level(s, s.time_s[a], s.time_s[b]);
      n.white_source = "trim segment";
      return n;
    }
  }
  n.white_sigma = noise_level(s, response_from_s, response_to_s);
  n.white_source = "response window";
  return n;
}

}  // namespace fqcheck::measure
