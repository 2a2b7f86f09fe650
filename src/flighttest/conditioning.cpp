#include "fqcheck/flighttest/conditioning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "fqcheck/core/error.hpp"
#include "fqcheck/core/units.hpp"

namespace fqcheck::flighttest {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

double median_of(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}

bool strictly_increasing(const std::vector<double>& t) {
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) return false;
  }
  return !t.empty() && std::isfinite(t.front()) && std::isfinite(t.back());
}

struct Biquad {
  double b0, b1, b2, a1, a2;
};

Biquad butterworth_lowpass(double dt_s, double cutoff_hz) {
  const double k = std::tan(kPi * cutoff_hz * dt_s);
  const double s2 = std::sqrt(2.0);
  const double norm = 1.0 / (1.0 + s2 * k + k * k);
  Biquad f{};
  f.b0 = k * k * norm;
  f.b1 = 2.0 * f.b0;
  f.b2 = f.b0;
  f.a1 = 2.0 * (k * k - 1.0) * norm;
  f.a2 = (1.0 - s2 * k + k * k) * norm;
  return f;
}

// Direct form II transposed, started in steady state at x[0] (forward) or x[n-1] (reverse).
void run_biquad(const Biquad& f, double* x, std::size_t n, bool reverse) {
  if (n == 0) return;
  auto at = [&](std::size_t i) -> double& { return reverse ? x[n - 1 - i] : x[i]; };
  const double x0 = at(0);
  double z1 = (1.0 - f.b0) * x0;
  double z2 = (f.b2 - f.a2) * x0;
  for (std::size_t i = 0; i < n; ++i) {
    const double in = at(i);
    const double y = f.b0 * in + z1;
    z1 = f.b1 * in - f.a1 * y + z2;
    z2 = f.b2 * in - f.a2 * y;
    at(i) = y;
  }
}

// ceil(3 / (fc dt)), capped at n + 1 (the padding only matters up to the signal length: a
// run shorter than the padding is left as it is), so that a tiny fc dt (or a subnormal dt)
// never reaches a float-to-integer conversion out of range.
std::size_t padding_samples(double dt_s, double cutoff_hz, std::size_t n) {
  const double p = std::ceil(3.0 / (cutoff_hz * dt_s));
  if (!(p < static_cast<double>(n))) return n + 1;  // also NaN and inf
  return static_cast<std::size_t>(p);
}

// The largest accepted ConditioningOptions::max_samples: keeps the count exact in a double
// and far inside std::size_t.
constexpr double kMaxSamplesCeiling = 1e15;

void check_max_samples(double max_samples) {
  if (!std::isfinite(max_samples) || !(max_samples >= 2.0) ||
      !(max_samples <= kMaxSamplesCeiling)) {
    throw std::invalid_argument(
        fmt::format("ConditioningOptions::max_samples must be finite and in [2, {:g}], got {}",
                    kMaxSamplesCeiling, max_samples));
  }
}

std::string source_of(const Trace& trace) {
  const auto it = trace.metadata().find("source");
  return it == trace.metadata().end() ? std::string() : it->second;
}

// Filters one finite run in place with odd reflection padding.
void filtfilt_run(const Biquad& f, double* x, std::size_t n, std::size_t pad,
                  std::vector<double>& work) {
  pad = std::min(pad, n - 1);
  work.resize(n + 2 * pad);
  for (std::size_t m = 0; m < pad; ++m) {
    work[pad - 1 - m] = 2.0 * x[0] - x[m + 1];
    work[pad + n + m] = 2.0 * x[n - 1] - x[n - 2 - m];
  }
  std::copy(x, x + n, work.begin() + static_cast<std::ptrdiff_t>(pad));
  run_biquad(f, work.data(), work.size(), false);
  run_biquad(f, work.data(), work.size(), true);
  std::copy(work.begin() + static_cast<std::ptrdiff_t>(pad),
            work.begin() + static_cast<std::ptrdiff_t>(pad + n), x);
}

// Control channels used to find activity: aileron, and the pilot's rudder when it can be told
// from the augmentation (delta_r_pilot, else delta_r - delta_r_sas, else delta_r).
std::vector<std::vector<double>> control_signals(const std::vector<Channel>& chans) {
  std::vector<std::vector<double>> out;
  auto find = [&](std::string_view name) -> const Channel* {
    for (const auto& c : chans) {
      if (c.name == name) return &c;
    }
    return nullptr;
  };
  auto deg = [&](const Channel& c) {
    const double f = conversion_factor(c.unit, "deg").value_or(kNaN);
    std::vector<double> v(c.values);
    for (auto& x : v) x *= f;
    return v;
  };
  if (const auto* a = find(channels::aileron)) out.push_back(deg(*a));
  if (const auto* rp = find(channels::rudder_pilot)) {
    out.push_back(deg(*rp));
  } else if (const auto* r = find(channels::rudder)) {
    auto v = deg(*r);
    if (const auto* sas = find(channels::rudder_augmentation)) {
      const auto s = deg(*sas);
      for (std::size_t i = 0; i < v.size(); ++i) v[i] -= s[i];
    }
    out.push_back(std::move(v));
  }
  return out;
}

std::optional<QuietWindow> quiet_window_of(const std::vector<double>& t,
                                           const std::vector<Channel>& chans, double threshold_deg,
                                           double max_length_s) {
  if (t.size() < 2) return std::nullopt;
  const auto controls = control_signals(chans);
  if (controls.empty()) return std::nullopt;
  std::size_t first_active = t.size();
  for (const auto& u : controls) {
    std::vector<double> head;
    for (std::size_t i = 0; i < u.size() && t[i] <= t.front() + 1.0; ++i) {
      if (std::isfinite(u[i])) head.push_back(u[i]);
    }
    if (head.empty()) continue;
    const double ref = median_of(head);
    for (std::size_t i = 0; i < u.size() && i < first_active; ++i) {
      if (std::isfinite(u[i]) && std::abs(u[i] - ref) > threshold_deg) {
        first_active = i;
        break;
      }
    }
  }
  if (first_active >= t.size()) return std::nullopt;  // no input at all: nothing is "before"
  const double end = t[first_active] - 0.5;
  const double start = std::max(t.front(), end - max_length_s);
  if (end - start < 0.5) return std::nullopt;
  return QuietWindow{start, end};
}

double floor_in_unit(const std::string& unit, double min_deviation_canonical) {
  // The floor is stated in canonical units (deg, deg/s, ft/s^2); convert to the channel's.
  const auto info = lookup_unit(unit);
  if (!info || info->to_canonical == 0.0) return min_deviation_canonical;
  return min_deviation_canonical / info->to_canonical;
}

bool is_physical(const std::string& unit) {
  const auto info = lookup_unit(unit);
  return info &&
         (info->dimension == Dimension::angle || info->dimension == Dimension::angular_rate ||
          info->dimension == Dimension::acceleration);
}

void remove_trim_in_place(std::vector<Channel>& chans, const std::vector<double>& time, double t0,
                          double t1, const std::vector<std::string>& names,
                          std::vector<ChannelBias>& out) {
  const auto lo =
      static_cast<std::size_t>(std::lower_bound(time.begin(), time.end(), t0) - time.begin());
  const auto hi =
      static_cast<std::size_t>(std::upper_bound(time.begin(), time.end(), t1) - time.begin());
  for (auto& c : chans) {
    if (std::find(names.begin(), names.end(), c.name) == names.end()) continue;
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      if (std::isfinite(c.values[i])) {
        sum += c.values[i];
        ++n;
      }
    }
    if (n == 0) continue;
    const double bias = sum / static_cast<double>(n);
    for (auto& v : c.values) v -= bias;
    out.push_back({c.name, c.unit, bias, n});
  }
}

}  // namespace

SamplingSummary sampling_summary(const std::vector<double>& time_s, double gap_factor) {
  SamplingSummary s;
  s.samples = time_s.size();
  if (time_s.size() < 2 || !strictly_increasing(time_s)) return s;
  std::vector<double> dt(time_s.size() - 1);
  for (std::size_t i = 0; i + 1 < time_s.size(); ++i) dt[i] = time_s[i + 1] - time_s[i];
  s.min_dt_s = *std::min_element(dt.begin(), dt.end());
  s.max_dt_s = *std::max_element(dt.begin(), dt.end());
  s.median_dt_s = median_of(dt);
  const double limit = gap_factor * s.median_dt_s;
  for (std::size_t i = 0; i < dt.size(); ++i) {
    if (dt[i] > limit) {
      s.gaps.push_back({time_s[i], time_s[i + 1]});
    } else {
      s.relative_jitter =
          std::max(s.relative_jitter, std::abs(dt[i] - s.median_dt_s) / s.median_dt_s);
    }
  }
  return s;
}

bool window_has_gap(const std::vector<DataGap>& gaps, double t0_s, double t1_s) {
  for (const auto& g : gaps) {
    if (g.start_s < t1_s && g.end_s > t0_s) return true;
  }
  return false;
}

std::size_t resampled_sample_count(double t0_s, double t1_s, double dt_s, std::size_t input_samples,
                                   double max_samples, const std::string& source,
                                   const std::string& dt_label) {
  check_max_samples(max_samples);
  const SourceLocation where{source, 0, 0, "time"};
  const double span = t1_s - t0_s;
  if (!std::isfinite(span) || !(span >= 0.0)) {
    throw InputError(where, fmt::format("resampling {} samples from {:.6g} s to {:.6g} s: the "
                                        "span {:.6g} s is not a finite, non-negative time",
                                        input_samples, t0_s, t1_s, span));
  }
  if (!std::isfinite(dt_s) || !(dt_s > 0.0) || !std::isnormal(dt_s)) {
    const char* what = !std::isfinite(dt_s) ? "not finite"
                       : !(dt_s > 0.0)      ? "not positive"
                                            : "subnormal (below 2.2e-308 s)";
    throw InputError(where, fmt::format("resampling {} samples spanning {:.6g} s: the {} "
                                        "spacing {:.6g} s is {}",
                                        input_samples, span, dt_label, dt_s, what));
  }
  // In floating point first: span / dt may be far beyond any integer type.
  const double count = std::floor(span / dt_s * (1.0 + 1e-12)) + 1.0;
  if (!std::isfinite(count) || !(count <= max_samples)) {
    throw InputError(where, fmt::format("resampling {} samples spanning {:.6g} s at the {} "
                                        "spacing {:.6g} s would need {:.4g} samples; the limit "
                                        "is {:.4g} (ConditioningOptions::max_samples)",
                                        input_samples, span, dt_label, dt_s, count, max_samples));
  }
  return static_cast<std::size_t>(count);  // checked: 1 <= count <= max_samples <= 1e15
}

Trace resample_uniform(const Trace& trace, double dt_s, const std::vector<DataGap>& gaps,
                       double max_samples) {
  const auto& t = trace.time();
  if (!(dt_s > 0.0) || t.size() < 2 || !strictly_increasing(t)) return trace;
  const double t0 = t.front();
  const std::size_t n =
      resampled_sample_count(t0, t.back(), dt_s, t.size(), max_samples, source_of(trace));
  std::vector<double> grid(n);
  std::vector<std::size_t> index(n);
  std::vector<double> weight(n);  // NaN = inside a gap
  std::size_t j = 0;
  std::size_t g = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = std::min(t0 + static_cast<double>(k) * dt_s, t.back());
    grid[k] = tk;
    while (j + 2 < t.size() && t[j + 1] <= tk) ++j;
    while (g < gaps.size() && gaps[g].end_s - 1e-6 * dt_s <= tk) ++g;
    const double eps = 1e-6 * dt_s;  // grid points that coincide with the bounding samples
    const bool in_gap = g < gaps.size() && gaps[g].start_s + eps < tk && tk < gaps[g].end_s - eps;
    index[k] = j;
    weight[k] = in_gap ? kNaN : (tk - t[j]) / (t[j + 1] - t[j]);
  }
  std::vector<Channel> out;
  out.reserve(trace.channels().size());
  for (const auto& c : trace.channels()) {
    Channel r{c.name, c.unit, std::vector<double>(n)};
    for (std::size_t k = 0; k < n; ++k) {
      const double w = weight[k];
      const std::size_t i = index[k];
      r.values[k] = std::isnan(w) ? kNaN
                    : w == 0.0    ? c.values[i]
                    : w == 1.0    ? c.values[i + 1]
                                  : c.values[i] + w * (c.values[i + 1] - c.values[i]);
    }
    out.push_back(std::move(r));
  }
  return Trace(std::move(grid), std::move(out), trace.metadata());
}

SpikeReport hampel_filter(std::vector<double>& values, const std::vector<double>& time_s,
                          std::size_t half_width, double n_sigma, double min_deviation) {
  SpikeReport report;
  const std::size_t n = values.size();
  if (n < 3 || half_width == 0) return report;
  // Replacements are collected and applied after the pass, so every window sees the original
  // samples without a copy of the channel.
  std::vector<std::pair<std::size_t, double>> replacements;
  std::vector<double> window(2 * half_width + 1);
  std::vector<double> dev(2 * half_width + 1);
  auto sorted_median = [](double* w, std::size_t m) {
    for (std::size_t a = 1; a < m; ++a) {  // insertion sort: windows are small
      const double v = w[a];
      std::size_t b = a;
      while (b > 0 && w[b - 1] > v) {
        w[b] = w[b - 1];
        --b;
      }
      w[b] = v;
    }
    return m % 2 ? w[m / 2] : 0.5 * (w[m / 2 - 1] + w[m / 2]);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double x = values[i];
    if (!std::isfinite(x)) continue;
    const std::size_t lo = i >= half_width ? i - half_width : 0;
    const std::size_t hi = std::min(n - 1, i + half_width);
    std::size_t m = 0;
    double lo_v = x, hi_v = x;
    for (std::size_t k = lo; k <= hi; ++k) {
      const double v = values[k];
      if (!std::isfinite(v)) continue;
      window[m++] = v;
      lo_v = std::min(lo_v, v);
      hi_v = std::max(hi_v, v);
    }
    if (m < 3) continue;
    // The median lies in [lo_v, hi_v]: when x is within the floor of both ends, it cannot
    // deviate from the median by more than the floor.
    if (x - lo_v <= min_deviation && hi_v - x <= min_deviation) continue;
    const double med = sorted_median(window.data(), m);
    const double d = std::abs(x - med);
    if (d <= min_deviation) continue;
    for (std::size_t k = 0; k < m; ++k) dev[k] = std::abs(window[k] - med);
    const double mad = sorted_median(dev.data(), m);
    if (d <= n_sigma * 1.4826 * mad) continue;
    replacements.emplace_back(i, med);
  }
  for (const auto& [i, med] : replacements) {
    values[i] = med;
    if (report.times_s.size() < 20 && i < time_s.size()) report.times_s.push_back(time_s[i]);
  }
  report.replaced = replacements.size();
  return report;
}

std::vector<std::string> default_trim_channels() {
  return {"beta", "p", "r", "ay", "delta_a", "delta_r", "delta_r_pilot", "delta_r_sas"};
}

TrimResult remove_trim(const Trace& trace, double t0_s, double t1_s,
                       const std::vector<std::string>& channel_names) {
  TrimResult r;
  r.window_start_s = t0_s;
  r.window_end_s = t1_s;
  std::vector<Channel> chans = trace.channels();
  remove_trim_in_place(chans, trace.time(), t0_s, t1_s, channel_names, r.biases);
  r.trace = Trace(trace.time(), std::move(chans), trace.metadata());
  return r;
}

std::optional<QuietWindow> initial_quiet_window(const Trace& trace, double threshold_deg,
                                                double max_length_s) {
  return quiet_window_of(trace.time(), trace.channels(), threshold_deg, max_length_s);
}

bool lowpass_zero_phase(std::vector<double>& values, double dt_s, double cutoff_hz) {
  if (!(dt_s > 0.0) || !(cutoff_hz > 0.0) || !std::isfinite(cutoff_hz)) return false;
  const double nyquist = 0.5 / dt_s;
  if (cutoff_hz >= 0.4 * nyquist) return false;
  const Biquad f = butterworth_lowpass(dt_s, cutoff_hz);
  const std::size_t n = values.size();
  const std::size_t pad = padding_samples(dt_s, cutoff_hz, n);
  std::vector<double> work;
  std::size_t i = 0;
  while (i < n) {
    while (i < n && !std::isfinite(values[i])) ++i;
    std::size_t j = i;
    while (j < n && std::isfinite(values[j])) ++j;
    if (j - i >= std::max<std::size_t>(pad, 8))
      filtfilt_run(f, values.data() + i, j - i, pad, work);
    i = j;
  }
  return true;
}

std::optional<double> estimate_oscillation_frequency_rad_s(const std::vector<double>& values,
                                                           double dt_s, double f_min_hz,
                                                           double f_max_hz) {
  if (!(dt_s > 0.0) || !(f_max_hz > f_min_hz) || !(f_min_hz > 0.0)) return std::nullopt;
  // Block-average down to <= 5 Hz (Nyquist 2.5 Hz > f_max), then first differences (whitens
  // steps and ramps).
  // Block length floor(0.2 / dt), checked in floating point: a block longer than the signal
  // (or a subnormal dt, 0.2 / dt = inf) leaves nothing to analyse.
  const double block = std::floor(0.2 / dt_s + 1e-9);
  if (!(block < static_cast<double>(values.size()))) return std::nullopt;
  const auto m = std::max<std::size_t>(1, static_cast<std::size_t>(block));
  const double dtd = dt_s * static_cast<double>(m);
  std::vector<double> x;
  x.reserve(values.size() / m + 1);
  for (std::size_t i = 0; i + m <= values.size(); i += m) {
    double s = 0.0;
    std::size_t k = 0;
    for (std::size_t j = i; j < i + m; ++j) {
      if (std::isfinite(values[j])) {
        s += values[j];
        ++k;
      }
    }
    x.push_back(k ? s / static_cast<double>(k) : kNaN);
  }
  std::vector<double> d;
  d.reserve(x.size());
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double v = x[i] - x[i - 1];
    d.push_back(std::isfinite(v) ? v : 0.0);
  }
  const double duration = dtd * static_cast<double>(d.size());
  // 1.5 cycles of the lowest frequency searched must fit in the record.
  f_min_hz = std::max(f_min_hz, 1.5 / duration);
  if (!(f_max_hz > f_min_hz) || f_max_hz >= 0.5 / dtd) return std::nullopt;
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size());
  double energy = 0.0;
  for (auto& v : d) {
    v -= mean;
    energy += v * v;
  }
  if (!(energy > 0.0)) return std::nullopt;
  const std::size_t nf = 600;
  std::vector<double> power(nf);
  for (std::size_t k = 0; k < nf; ++k) {
    const double f = f_min_hz + (f_max_hz - f_min_hz) * static_cast<double>(k) / (nf - 1);
    const double w = 2.0 * kPi * f * dtd;
    // Goertzel recurrence
    const double c = 2.0 * std::cos(w);
    double s1 = 0.0, s2 = 0.0;
    for (double v : d) {
      const double s0 = v + c * s1 - s2;
      s2 = s1;
      s1 = s0;
    }
    power[k] = s1 * s1 + s2 * s2 - c * s1 * s2;
  }
  const auto kmax =
      static_cast<std::size_t>(std::max_element(power.begin(), power.end()) - power.begin());
  if (kmax == 0 || kmax == nf - 1) return std::nullopt;
  const double y0 = power[kmax - 1], y1 = power[kmax], y2 = power[kmax + 1];
  const double denom = y0 - 2.0 * y1 + y2;
  const double shift = denom != 0.0 ? 0.5 * (y0 - y2) / denom : 0.0;
  const double df = (f_max_hz - f_min_hz) / (nf - 1);
  const double f = f_min_hz + (static_cast<double>(kmax) + shift) * df;
  return 2.0 * kPi * f;
}

double estimate_noise_sigma(const std::vector<double>& values) {
  std::vector<double> d4;
  d4.reserve(values.size());
  for (std::size_t i = 0; i + 4 < values.size(); ++i) {
    const double v =
        values[i] - 4.0 * values[i + 1] + 6.0 * values[i + 2] - 4.0 * values[i + 3] + values[i + 4];
    if (std::isfinite(v)) d4.push_back(std::abs(v));
  }
  if (d4.size() < 5) return kNaN;
  return 1.4826 * median_of(std::move(d4)) / std::sqrt(70.0);
}

namespace {

// Half the range between the 0.5 % and 99.5 % quantiles of the finite samples.
double robust_amplitude(const std::vector<double>& values) {
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  if (v.size() < 2) return kNaN;
  const auto at = [&](double q) {  // order statistic floor(q (n - 1)), linear time
    const auto k = static_cast<std::ptrdiff_t>(std::floor(q * static_cast<double>(v.size() - 1)));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return v[static_cast<std::size_t>(k)];
  };
  const double hi = at(0.995);
  return 0.5 * (hi - at(0.005));
}

const Channel* find_channel(const std::vector<Channel>& chans, std::string_view name) {
  for (const auto& c : chans) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

// Solves the symmetric system a x = b (n <= 8) by Gaussian elimination with partial pivoting;
// also returns the diagonal of a^-1 (for standard errors). False when singular.
bool solve_normal_equations(std::vector<std::vector<double>> a, std::vector<double> b,
                            std::vector<double>& x, double& inverse_00) {
  const std::size_t n = b.size();
  // augment with e_0 to get the first column of a^-1
  std::vector<double> e(n, 0.0);
  e[0] = 1.0;
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < n; ++r) {
      if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
    }
    if (!(std::abs(a[piv][c]) > 1e-300)) return false;
    std::swap(a[c], a[piv]);
    std::swap(b[c], b[piv]);
    std::swap(e[c], e[piv]);
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = a[r][c] / a[c][c];
      for (std::size_t k = c; k < n; ++k) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
      e[r] -= f * e[c];
    }
  }
  x.assign(n, 0.0);
  std::vector<double> y(n, 0.0);
  for (std::size_t c = n; c-- > 0;) {
    double v = b[c], w = e[c];
    for (std::size_t k = c + 1; k < n; ++k) {
      v -= a[c][k] * x[k];
      w -= a[c][k] * y[k];
    }
    x[c] = v / a[c][c];
    y[c] = w / a[c][c];
    if (!std::isfinite(x[c]) || !std::isfinite(y[c])) return false;
  }
  inverse_00 = y[0];
  return true;
}

}  // namespace

std::optional<double> estimate_roll_mode_time_constant_s(const Trace& trace) {
  const auto& t = trace.time();
  const auto& chans = trace.channels();
  const Channel* p = find_channel(chans, channels::roll_rate);
  if (!p || t.size() < 20) return std::nullopt;
  auto canonical = [&](const Channel& c,
                       std::string_view unit) -> std::optional<std::vector<double>> {
    const auto f = conversion_factor(c.unit, unit);
    if (!f) return std::nullopt;
    std::vector<double> v(c.values);
    for (auto& x : v) x *= *f;
    return v;
  };
  const auto pv = canonical(*p, "deg/s");
  if (!pv) return std::nullopt;
  std::vector<std::vector<double>> regressors{*pv};
  const std::pair<std::string_view, std::string_view> others[] = {{channels::sideslip, "deg"},
                                                                  {channels::yaw_rate, "deg/s"},
                                                                  {channels::aileron, "deg"},
                                                                  {channels::rudder, "deg"}};
  for (const auto& [name, unit] : others) {
    if (const Channel* c = find_channel(chans, name)) {
      if (auto v = canonical(*c, unit)) regressors.push_back(std::move(*v));
    }
  }
  // Integral form: p[k] - p[k0] = L_p I_p[k] + sum L_j I_j[k] + c (t[k] - t[k0]) + d, I =
  // trapezoidal integrals from k0 (the integrals carry little of the sensors' noise, so the
  // regressors' noise does not bias L_p; an input edge between samples costs one sample).
  // Over the longest run of samples with every regressor finite.
  const std::size_t nreg = regressors.size();
  std::size_t best_from = 0, best_len = 0;
  for (std::size_t i = 0; i < t.size();) {
    auto finite_at = [&](std::size_t k) {
      for (const auto& r : regressors) {
        if (!std::isfinite(r[k])) return false;
      }
      return true;
    };
    if (!finite_at(i)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < t.size() && finite_at(j)) ++j;
    if (j - i > best_len) best_from = i, best_len = j - i;
    i = j;
  }
  const std::size_t m = nreg + 2;  // + ramp (constant in p-dot) + intercept
  if (best_len < 10 * m) return std::nullopt;
  std::vector<std::vector<double>> ata(m, std::vector<double>(m, 0.0));
  std::vector<double> atb(m, 0.0), row(m, 0.0), integral(nreg, 0.0);
  double yy = 0.0;
  const std::size_t k0 = best_from;
  // The integrals at every sample, the normal equations from at most ~50000 rows (adjacent
  // rows of the integral form carry almost the same information; a 1-h 100-Hz record costs
  // milliseconds).
  const std::size_t stride = std::max<std::size_t>(1, best_len / 50000);
  std::size_t n = 0;
  for (std::size_t k = k0; k < k0 + best_len; ++k) {
    if (k > k0) {
      const double h = t[k] - t[k - 1];
      for (std::size_t j = 0; j < nreg; ++j) {
        integral[j] += 0.5 * h * (regressors[j][k] + regressors[j][k - 1]);
      }
    }
    if ((k - k0) % stride != 0) continue;
    ++n;
    const double y = (*pv)[k] - (*pv)[k0];
    for (std::size_t j = 0; j < nreg; ++j) row[j] = integral[j];
    row[nreg] = t[k] - t[k0];
    row[nreg + 1] = 1.0;
    for (std::size_t j = 0; j < m; ++j) {
      atb[j] += row[j] * y;
      for (std::size_t q = 0; q < m; ++q) ata[j][q] += row[j] * row[q];
    }
    yy += y * y;
  }
  // scale the columns (integrals grow with the record) for the elimination
  std::vector<double> scale(m, 1.0);
  for (std::size_t j = 0; j < m; ++j) scale[j] = ata[j][j] > 0.0 ? 1.0 / std::sqrt(ata[j][j]) : 1.0;
  for (std::size_t j = 0; j < m; ++j) {
    atb[j] *= scale[j];
    for (std::size_t q = 0; q < m; ++q) ata[j][q] *= scale[j] * scale[q];
  }
  std::vector<double> x;
  double inv00 = kNaN;
  if (!solve_normal_equations(ata, atb, x, inv00)) return std::nullopt;
  double rss = yy;
  for (std::size_t j = 0; j < m; ++j) rss -= x[j] * atb[j];
  const double s2 = std::max(rss, 0.0) / static_cast<double>(n - m);
  const double lp = x[0] * scale[0];
  const double se = std::sqrt(std::max(s2 * inv00, 0.0)) * scale[0];
  if (!(lp < 0.0) || !(se < 0.25 * std::abs(lp))) return std::nullopt;
  return -1.0 / lp;
}

ConditionedTrace condition_trace(const Trace& trace, const ConditioningOptions& o) {
  check_max_samples(o.max_samples);
  if (o.resample_dt_s && !(std::isnormal(*o.resample_dt_s) && *o.resample_dt_s > 0.0)) {
    throw std::invalid_argument(fmt::format(
        "ConditioningOptions::resample_dt_s must be a finite positive (normal) time, got {}",
        *o.resample_dt_s));
  }
  ConditionedTrace out;
  auto& rep = out.report;
  rep.sampling = sampling_summary(trace.time(), o.gap_factor);
  if (trace.size() < 2 || std::isnan(rep.sampling.median_dt_s)) {
    rep.notes.push_back("not conditioned: fewer than 2 samples or time not strictly increasing");
    out.trace = trace;
    return out;
  }
  const std::string source = source_of(trace);
  if (!std::isnormal(rep.sampling.median_dt_s)) {
    // Every later step divides by dt (filter design, block lengths, grid sizes).
    throw InputError({source, 0, 0, "time"},
                     fmt::format("{} samples spanning {:.6g} s: the median spacing {:.6g} s is "
                                 "subnormal (below 2.2e-308 s)",
                                 trace.size(), trace.time().back() - trace.time().front(),
                                 rep.sampling.median_dt_s));
  }
  // 1-2. Resampling.
  const double dt = o.resample_dt_s.value_or(rep.sampling.median_dt_s);
  Trace work;
  const bool resample = o.resample_dt_s.has_value() ||
                        rep.sampling.relative_jitter > o.jitter_tolerance ||
                        !rep.sampling.gaps.empty();
  if (resample) {
    // The grid size is checked before anything is allocated (resampled_sample_count).
    (void)resampled_sample_count(trace.time().front(), trace.time().back(), dt, trace.size(),
                                 o.max_samples, source, o.resample_dt_s ? "requested" : "median");
    work = resample_uniform(trace, dt, rep.sampling.gaps, o.max_samples);
    rep.resampled = true;
    rep.resampled_from_dt_s = rep.sampling.median_dt_s;
    rep.resampled_to_dt_s = dt;
    rep.resampling_method = "linear interpolation onto t0 + k dt; NaN inside gaps";
    if (!rep.sampling.gaps.empty()) {
      rep.notes.push_back(
          fmt::format("{} gap(s) longer than {} x median dt: left as NaN, "
                      "maneuvers spanning them are indeterminate",
                      rep.sampling.gaps.size(), o.gap_factor));
    }
  }
  const Trace& src = resample ? work : trace;
  std::vector<Channel> chans = src.channels();
  const auto& time = src.time();

  // 3. Spikes.
  if (o.despike) {
    for (auto& c : chans) {
      if (!is_physical(c.unit)) continue;
      auto r = hampel_filter(c.values, time, o.hampel_half_width, o.hampel_n_sigma,
                             floor_in_unit(c.unit, o.hampel_min_deviation));
      if (r.replaced > 0) {
        r.channel = c.name;
        rep.spikes.push_back(std::move(r));
      }
    }
  }
  // 4. Trim, from the quiet data before the first input.
  if (o.remove_trim) {
    rep.trim_window = o.trim_window;
    if (!rep.trim_window) {
      rep.trim_window = quiet_window_of(time, chans, 0.25, 10.0);
    }
    if (rep.trim_window) {
      remove_trim_in_place(chans, time, rep.trim_window->start_s, rep.trim_window->end_s,
                           o.trim_channels, rep.biases);
    } else {
      rep.notes.push_back("no trim removed: no quiet data (>= 0.5 s) before a control input");
    }
  }
  // 5. Low-pass: fc from the fastest mode a reading needs; only channels whose noise calls
  // for it.
  std::string lowpass_list;
  if (o.lowpass) {
    const double dt_now = resample ? dt : rep.sampling.median_dt_s;
    std::optional<double> wd = o.dutch_roll_frequency_rad_s;
    if (wd) {
      rep.dutch_roll_frequency_source = "given";
    } else {
      for (std::string_view name : {channels::sideslip, channels::yaw_rate}) {
        const Channel* c = find_channel(chans, name);
        if (!c) continue;
        wd = estimate_oscillation_frequency_rad_s(c->values, dt_now);
        if (wd) {
          rep.dutch_roll_frequency_source =
              fmt::format("estimated from {} (periodogram peak)", name);
          break;
        }
      }
    }
    if (wd) {
      rep.dutch_roll_frequency_rad_s = *wd;
    } else {
      rep.dutch_roll_frequency_source = "none";
    }
    std::optional<double> tau = o.roll_mode_time_constant_s;
    if (tau) {
      rep.roll_mode_source = "given";
    } else {
      // on the uniform grid, despiked and trimmed (the trim only moves the constant)
      tau = estimate_roll_mode_time_constant_s(Trace(time, chans));
      if (tau) {
        rep.roll_mode_source = "estimated (roll equation, tau_R = -1/L_p)";
      } else {
        tau = o.fallback_roll_mode_time_constant_s;
        rep.roll_mode_source = "assumed (no estimate from the data: fallback)";
        rep.notes.push_back(fmt::format(
            "no roll-mode estimate from the data: tau_R = {:g} s assumed for the cut-off", *tau));
      }
    }
    rep.roll_mode_time_constant_s = *tau;
    const double f_roll = *tau > 0.0 ? 1.0 / (2.0 * kPi * *tau) : kNaN;
    const double f_dutch = wd ? *wd / (2.0 * kPi) : kNaN;
    const bool roll_fastest = !(f_dutch > f_roll);
    const double f_fast = roll_fastest ? f_roll : f_dutch;
    const double fc = o.cutoff_to_mode_ratio * f_fast;
    rep.filter_cutoff_hz = fc;
    rep.cutoff_reason =
        roll_fastest ? fmt::format(
                           "fc = {:g} x the roll-mode corner 1/(2 pi tau_R) = {:.4g} Hz (tau_R "
                           "{:.4g} s, {}){}",
                           o.cutoff_to_mode_ratio, f_roll, *tau, rep.roll_mode_source,
                           wd ? fmt::format("; the Dutch roll ({:.4g} Hz) is slower", f_dutch)
                              : std::string("; no Dutch-roll frequency"))
                     : fmt::format(
                           "fc = {:g} x the Dutch-roll frequency {:.4g} Hz ({}); the roll mode "
                           "({:.4g} Hz, tau_R {:.4g} s, {}) is slower",
                           o.cutoff_to_mode_ratio, f_dutch, rep.dutch_roll_frequency_source, f_roll,
                           *tau, rep.roll_mode_source);
    const double r4 = std::pow(1.0 / o.cutoff_to_mode_ratio, 4);
    rep.filter = fmt::format(
        "2nd-order Butterworth low-pass, forward-backward (zero phase), fc = {:.4g} Hz; error "
        "on the fastest mode <= {:.2g} in amplitude and phase, zero group delay",
        fc, r4 / (1.0 - r4));
    const bool too_fast = !(fc < 0.4 * 0.5 / dt_now);
    for (auto& c : chans) {
      if (std::find(o.lowpass_channels.begin(), o.lowpass_channels.end(), c.name) ==
          o.lowpass_channels.end()) {
        continue;
      }
      ChannelNoise cn{c.name, c.unit, estimate_noise_sigma(c.values), robust_amplitude(c.values),
                      false,  {}};
      if (!(cn.amplitude > 0.0) || !std::isfinite(cn.noise_sigma)) {
        cn.reason = "flat or too few samples: not filtered";
      } else if (!(cn.noise_sigma > o.noise_to_signal_threshold * cn.amplitude)) {
        cn.reason = fmt::format("noise {:.3g} <= {:g} x amplitude {:.4g}: not filtered",
                                cn.noise_sigma, o.noise_to_signal_threshold, cn.amplitude);
      } else if (too_fast) {
        cn.reason = fmt::format(
            "noise {:.3g} > {:g} x amplitude {:.4g}, but fc {:.4g} Hz >= "
            "0.4 x Nyquist: not filtered",
            cn.noise_sigma, o.noise_to_signal_threshold, cn.amplitude, fc);
        rep.notes.push_back(
            fmt::format("{} not low-passed: fc {:.4g} Hz >= 0.4 x Nyquist "
                        "(the readings carry its noise)",
                        c.name, fc));
      } else if (lowpass_zero_phase(c.values, dt_now, fc)) {
        cn.filtered = true;
        cn.reason = fmt::format("noise {:.3g} > {:g} x amplitude {:.4g}: low-passed",
                                cn.noise_sigma, o.noise_to_signal_threshold, cn.amplitude);
        rep.filtered = true;
        rep.filtered_channels.push_back(c.name);
        lowpass_list += (lowpass_list.empty() ? "" : ",") + c.name;
      } else {
        cn.reason = "filter refused (invalid inputs): not filtered";
      }
      rep.channel_noise.push_back(std::move(cn));
    }
  }
  auto meta = src.metadata();
  meta["conditioned"] = "yes";
  if (rep.filtered) {
    meta["lowpass_cutoff_hz"] = fmt::format("{:.9g}", rep.filter_cutoff_hz);
    meta["lowpass_channels"] = lowpass_list;
  }
  out.trace = Trace(time, std::move(chans), std::move(meta));
  return out;
}

}  // namespace fqcheck::flighttest
