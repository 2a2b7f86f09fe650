#include "fqcheck/measure/phase.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "detail.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/measure/roll_mode.hpp"

namespace fqcheck::measure {

double wrap_phase_nonpositive_deg(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w > 0) w -= 360.0;
  if (w <= -360.0) w += 360.0;
  return w;
}

double wrap_phase_0_360_deg(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0) w += 360.0;
  if (w >= 360.0) w -= 360.0;
  return w;
}

namespace {

// Solve A x = b (n <= 4) by Gaussian elimination with partial pivoting.
template <std::size_t N>
bool solve(std::array<std::array<double, N>, N> a, std::array<double, N> b,
           std::array<double, N>& x) {
  for (std::size_t c = 0; c < N; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < N; ++r)
      if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
    if (!(std::abs(a[piv][c]) > 1e-300)) return false;
    std::swap(a[c], a[piv]);
    std::swap(b[c], b[piv]);
    for (std::size_t r = c + 1; r < N; ++r) {
      const double f = a[r][c] / a[c][c];
      for (std::size_t k = c; k < N; ++k) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
    }
  }
  for (std::size_t c = N; c-- > 0;) {
    double v = b[c];
    for (std::size_t k = c + 1; k < N; ++k) v -= a[c][k] * x[k];
    x[c] = v / a[c][c];
    if (!std::isfinite(x[c])) return false;
  }
  return true;
}

struct Line {
  double a = 0, b = 0, t_ref = 0;  // a + b (t - t_ref) [+ c e^{-decay (t - t_ref)}]
  double c = 0, decay_per_s = 0;
  // the damped sinusoid fitted with the line: amplitude at t_ref and the RMS of what the
  // whole fit (line + sinusoid [+ subsidence]) leaves; NaN when no sinusoid was fitted
  double oscillation_amplitude = NAN, fit_residual_rms = NAN;
  double at(double t) const {
    return a + b * (t - t_ref) + (c != 0.0 ? c * std::exp(-decay_per_s * (t - t_ref)) : 0.0);
  }
};

// Least-squares line over [from, to], jointly with a damped sinusoid when omega > 0. With
// roll_decay_per_s > 0 the trend also carries the roll subsidence c e^{-t/tau_R} (used for
// roll rate after a step, whose non-oscillatory part is far from straight within a few tau_R).
std::optional<Line> ramp_line(const Signal& s, double from, double to, double omega, double sigma,
                              double roll_decay_per_s = 0.0) {
  auto r = samples_in(s, from, to);
  if (!r || r->count() < 6) return std::nullopt;
  const double scale = std::max(to - from, 1e-9);
  if (omega > 0 && roll_decay_per_s > 0 && r->count() >= 8) {
    std::array<std::array<double, 5>, 5> m{};
    std::array<double, 5> rhs{}, x{};
    for (std::size_t i = r->first; i <= r->last; ++i) {
      const double tt = s.time_s[i] - from;
      const double env = std::exp(-sigma * tt);
      const std::array<double, 5> f = {1.0, tt / scale, env * std::cos(omega * tt),
                                       env * std::sin(omega * tt),
                                       std::exp(-roll_decay_per_s * tt)};
      for (int j = 0; j < 5; ++j) {
        rhs[j] += f[j] * s.values[i];
        for (int k = 0; k < 5; ++k) m[j][k] += f[j] * f[k];
      }
    }
    if (solve<5>(m, rhs, x)) {
      Line l{x[0], x[1] / scale, from};
      l.c = x[4];
      l.decay_per_s = roll_decay_per_s;
      double ss = 0;
      for (std::size_t i = r->first; i <= r->last; ++i) {
        const double tt = s.time_s[i] - from;
        const double env = std::exp(-sigma * tt);
        const double fit = x[0] + x[1] * tt / scale + x[2] * env * std::cos(omega * tt) +
                           x[3] * env * std::sin(omega * tt) +
                           x[4] * std::exp(-roll_decay_per_s * tt);
        ss += (s.values[i] - fit) * (s.values[i] - fit);
      }
      l.oscillation_amplitude = std::hypot(x[2], x[3]);
      l.fit_residual_rms = std::sqrt(ss / static_cast<double>(r->count()));
      return l;
    }
  }
  if (omega > 0) {
    std::array<std::array<double, 4>, 4> m{};
    std::array<double, 4> rhs{}, x{};
    for (std::size_t i = r->first; i <= r->last; ++i) {
      const double tt = s.time_s[i] - from;
      const double env = std::exp(-sigma * tt);
      const std::array<double, 4> f = {1.0, tt / scale, env * std::cos(omega * tt),
                                       env * std::sin(omega * tt)};
      for (int j = 0; j < 4; ++j) {
        rhs[j] += f[j] * s.values[i];
        for (int k = 0; k < 4; ++k) m[j][k] += f[j] * f[k];
      }
    }
    if (solve<4>(m, rhs, x)) {
      Line l{x[0], x[1] / scale, from};
      double ss = 0;
      for (std::size_t i = r->first; i <= r->last; ++i) {
        const double tt = s.time_s[i] - from;
        const double env = std::exp(-sigma * tt);
        const double fit = x[0] + x[1] * tt / scale + x[2] * env * std::cos(omega * tt) +
                           x[3] * env * std::sin(omega * tt);
        ss += (s.values[i] - fit) * (s.values[i] - fit);
      }
      l.oscillation_amplitude = std::hypot(x[2], x[3]);
      l.fit_residual_rms = std::sqrt(ss / static_cast<double>(r->count()));
      return l;
    }
  }
  std::array<std::array<double, 2>, 2> m{};
  std::array<double, 2> rhs{}, x{};
  for (std::size_t i = r->first; i <= r->last; ++i) {
    const double tt = (s.time_s[i] - from) / scale;
    m[0][0] += 1, m[0][1] += tt, m[1][1] += tt * tt;
    rhs[0] += s.values[i], rhs[1] += tt * s.values[i];
  }
  m[1][0] = m[0][1];
  if (!solve<2>(m, rhs, x)) return std::nullopt;
  return Line{x[0], x[1] / scale, from};
}

Signal minus_line(const Signal& s, const Line& l) {
  Signal r = s;
  for (std::size_t i = 0; i < r.size(); ++i) r.values[i] -= l.at(r.time_s[i]);
  return r;
}

struct Component {
  bool ok = false;
  std::string reason;
  double t_peak = NAN;
  double value = NAN;
  Line line;
  double oscillation_amplitude = NAN, fit_residual_rms = NAN;
  std::size_t extrema_count = 0;
};

// Dutch-roll component of s over [from, to] and its first extremum of `kind`.
Component component_peak(const Signal& s, double from, double to, double omega, double sigma,
                         ExtremumKind kind, const ExtremumOptions& eo, double observability_ratio,
                         double roll_decay_per_s = 0.0) {
  Component c;
  auto line = ramp_line(s, from, to, omega, sigma, roll_decay_per_s);
  if (!line) {
    c.reason = make_reason(reason::too_few_samples, "fewer than 6 samples in the search window");
    return c;
  }
  c.line = *line;
  const Signal r = minus_line(s, *line);
  auto ex = find_extrema(r, 0.0, from, to, eo);
  // Observability (the thesis's '#'): the Dutch-roll component must show at least a peak and
  // a valley (half a cycle) and the damped sinusoid at the Dutch-roll frequency must stand
  // out of what the fit leaves (amplitude >= observability_ratio x residual RMS). A smooth
  // bow left by a non-oscillatory response has one extremum, or is not explained by the
  // sinusoid; its "peak" is no Dutch-roll phase.
  bool has_peak = false, has_valley = false;
  for (const auto& e : ex.extrema) {
    has_peak = has_peak || e.kind == ExtremumKind::peak;
    has_valley = has_valley || e.kind == ExtremumKind::valley;
  }
  c.oscillation_amplitude = line->oscillation_amplitude;
  c.fit_residual_rms = line->fit_residual_rms;
  c.extrema_count = ex.extrema.size();
  const bool explained =
      !(line->oscillation_amplitude < observability_ratio * line->fit_residual_rms);
  if (!(has_peak && has_valley) || !explained) {
    c.reason = make_reason(
        reason::not_observable,
        fmt::format("no Dutch-roll oscillation visible in {} after {:.4g} s ({} extrema of the "
                    "ramp-removed component; fitted Dutch-roll amplitude {:.3g} vs fit residual "
                    "RMS {:.3g}, {} needed)",
                    s.channel, from, ex.extrema.size(), line->oscillation_amplitude,
                    line->fit_residual_rms,
                    !(has_peak && has_valley) ? "a peak and a valley"
                                              : fmt::format("ratio >= {:g}", observability_ratio)));
    return c;
  }
  for (const auto& e : ex.extrema) {
    if (e.kind != kind) continue;
    if (e.clipped ||
        (eo.clip_min_samples >= 2 && flat_run_length(s, e.sample_index) >= eo.clip_min_samples)) {
      c.reason = make_reason(reason::clipped, "the Dutch-roll peak is flat-topped");
      return c;
    }
    c.ok = true;
    c.t_peak = e.time_s;
    c.value = e.value;
    return c;
  }
  c.reason =
      make_reason(reason::no_oscillation, fmt::format("no Dutch-roll {} of {} after {:.4g} s",
                                                      extremum_kind_name(kind), s.channel, from));
  return c;
}

struct Setup {
  std::string reason;  // empty when ok
  Provenance prov;
  std::optional<Signal> beta, p;
  double t_search = NAN, t_end = NAN, period = NAN, omega = NAN, sigma = 0, tau = NAN;
  ExtremumKind kind = ExtremumKind::peak;
};

Setup setup(const Trace& trace, const PhaseOptions& o, bool need_p, const char* definition,
            const char* source) {
  Setup st;
  st.prov = detail::base(definition, source, o.sideslip_channel);
  auto pb = prepare_signal(trace, o.sideslip_channel, {Dimension::angle}, 6);
  if (!pb) return st.reason = pb.reason, st;
  st.beta = *pb.signal;
  auto pp = prepare_signal(trace, o.roll_rate_channel, {Dimension::angular_rate}, 6);
  if (pp) st.p = *pp.signal;
  if (need_p && !pp) return st.reason = pp.reason, st;
  auto& prov = st.prov;
  st.kind = o.direction == RollDirection::right ? ExtremumKind::peak : ExtremumKind::valley;
  detail::param(prov, "input_start_s", o.input_start_s);
  detail::param(prov, "roll_mode_time_constants_to_skip", o.roll_mode_time_constants_to_skip);
  if (!std::isfinite(o.input_start_s) || !(o.roll_mode_time_constants_to_skip >= 0) ||
      (o.dutch_roll_period_s && !(*o.dutch_roll_period_s > 0)) ||
      (o.window_end_s && !std::isfinite(*o.window_end_s)) ||
      (o.roll_mode_time_constant_s && !(*o.roll_mode_time_constant_s >= 0))) {
    return st.reason = make_reason(reason::invalid_option,
                                   "input start and window end finite, T_d > 0, tau_R >= 0 "
                                   "needed"),
           st;
  }
  // The search window ends at the input removal when the step is taken off (window_end_s),
  // else at the end of the record.
  st.t_end = st.beta->end_s();
  if (o.window_end_s && *o.window_end_s < st.t_end) {
    st.t_end = *o.window_end_s;
    detail::param(prov, "window_end_s", st.t_end);
    prov.notes.push_back(fmt::format(
        "search window ends at the input removal ({:.4g} s): the response after it belongs to "
        "the removal, not to the step",
        st.t_end));
  }
  double tau = NAN;
  if (o.roll_mode_time_constant_s) {
    tau = *o.roll_mode_time_constant_s;
  } else {
    if (!st.p) {
      return st.reason = make_reason(reason::missing_parameter,
                                     "tau_R not given and no roll-rate channel to measure it"),
             st;
    }
    auto p0 = value_at(*st.p, o.input_start_s);
    const double d = direction_sign(o.direction);
    std::optional<double> peak;
    if (p0) {
      auto ex = find_extrema(detail::transformed(*st.p, *p0, d), 0.0, o.input_start_s,
                             std::min(st.t_end, st.p->end_s()), o.extrema);
      for (const auto& e : ex.extrema)
        if (e.kind == ExtremumKind::peak && e.deviation > 0) {
          peak = *p0 + d * e.value;
          break;
        }
    }
    if (!peak) {
      return st.reason = make_reason(reason::missing_parameter,
                                     "tau_R not given and no roll-rate peak to measure it"),
             st;
    }
    RollModeOptions ro;
    ro.channel = o.roll_rate_channel;
    ro.form = RollModeForm::rise_after_step;
    ro.input_start_s = o.input_start_s;
    ro.steady_value_canonical_unit = *peak;
    auto m = measure_roll_mode_time_constant(trace, ro);
    if (!m.ok()) return st.reason = m.reason, st;
    tau = m.value;
    prov.notes.push_back(
        "tau_R measured (rise form, 63.2 % of the first roll-rate peak taken as the steady "
        "roll rate)");
  }
  detail::param(prov, "roll_mode_time_constant_s", tau);
  st.tau = tau;
  st.t_search = o.input_start_s + o.roll_mode_time_constants_to_skip * tau;
  detail::param(prov, "search_start_s", st.t_search);
  prov.window_start_s = st.t_search;
  prov.window_end_s = st.t_end;
  if (!(st.t_search < st.t_end)) {
    return st.reason = make_reason(
               reason::window_outside_record,
               st.t_end < st.beta->end_s()
                   ? fmt::format("the search window starts ({:.4g} s) after the input removal "
                                 "({:.4g} s)",
                                 st.t_search, st.t_end)
                   : std::string("the search window starts after the record")),
           st;
  }
  // first pass: plain line, extrema of the residual -> period (if needed) and decay
  auto line0 = ramp_line(*st.beta, st.t_search, st.t_end, 0.0, 0.0);
  if (!line0) {
    return st.reason = make_reason(reason::too_few_samples,
                                   "fewer than 6 samples after the "
                                   "search start"),
           st;
  }
  auto ex0 = find_extrema(minus_line(*st.beta, *line0), 0.0, st.t_search, st.t_end, o.extrema);
  const auto& x = ex0.extrema;
  if (o.dutch_roll_period_s) {
    st.period = *o.dutch_roll_period_s;
  } else {
    if (x.size() >= 3) {
      double sum = 0;
      for (std::size_t i = 0; i + 2 < x.size(); ++i) sum += x[i + 2].time_s - x[i].time_s;
      st.period = sum / static_cast<double>(x.size() - 2);
    } else if (x.size() == 2) {
      st.period = 2 * (x[1].time_s - x[0].time_s);
      prov.notes.push_back("T_d from a half period (only two extrema)");
    } else {
      return st.reason = make_reason(reason::too_few_extrema,
                                     "T_d not given and fewer than two Dutch-roll extrema"),
             st;
    }
    prov.notes.push_back(
        "T_d measured: mean spacing of same-sign extrema of the ramp-removed "
        "sideslip");
  }
  st.omega = 2 * pi / st.period;
  if (o.dutch_roll_decay_rate_1_s && std::isfinite(*o.dutch_roll_decay_rate_1_s)) {
    st.sigma = *o.dutch_roll_decay_rate_1_s;
    prov.notes.push_back("decay rate of the fitted sinusoid given (zeta_d omega_nd)");
  } else if (x.size() >= 2) {
    double sl = 0;
    int n = 0;
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
      if (x[i].deviation != 0 && x[i + 1].deviation != 0) {
        sl += std::log(std::abs(x[i + 1].deviation) / std::abs(x[i].deviation));
        ++n;
      }
    }
    if (n > 0) st.sigma = -2.0 * (sl / n) / st.period;
    if (!std::isfinite(st.sigma)) st.sigma = 0;
  }
  detail::param(prov, "dutch_roll_period_s", st.period);
  detail::param(prov, "ramp_fit_decay_rate_1_s", st.sigma);
  return st;
}

Measurement psi_impl(const Trace& trace, const PhaseOptions& o) {
  constexpr std::string_view id = metric::sideslip_phase;
  auto st = setup(trace, o, false,
                  "psi_beta = -(360/T_d) t_n + (n - 1) 360, wrapped into (-360, 0]; t_n = first "
                  "local maximum (right command; minimum for left) of the Dutch-roll component "
                  "(sideslip minus a ramp line) at least k tau_R after the input, from the input",
                  "thesis Ch. III eq 3-5, Fig 20; MIL-F-8785C 6.2.6 (t_n beta, psi_beta)");
  if (!st.reason.empty())
    return Measurement::indeterminate(std::string(id), "deg", st.reason, st.prov);
  auto c = component_peak(*st.beta, st.t_search, st.t_end, st.omega, st.sigma, st.kind, o.extrema,
                          o.observability_ratio);
  auto& prov = st.prov;
  detail::param(prov, fmt::format("dutch_roll_component_amplitude_{}", st.beta->unit),
                c.oscillation_amplitude);
  detail::param(prov, fmt::format("ramp_fit_residual_rms_{}", st.beta->unit), c.fit_residual_rms);
  if (!c.ok) return Measurement::indeterminate(std::string(id), "deg", c.reason, prov);
  detail::param(prov, "ramp_line_slope_deg_s", c.line.b);
  detail::param(prov, "ramp_line_at_search_start_deg", c.line.a);
  detail::point(prov, "t_n (Dutch-roll component peak)", c.t_peak, c.value + c.line.at(c.t_peak),
                st.beta->channel);
  const double tn = c.t_peak - o.input_start_s;
  const double raw = -360.0 * tn / st.period;
  const double psi = wrap_phase_nonpositive_deg(raw);
  detail::param(prov, "t_n_s", tn);
  detail::param(prov, "n", std::round((psi - raw) / 360.0) + 1.0);
  prov.notes.push_back(
      fmt::format("ramp line fitted by least squares over [{:.4g}, {:.4g}] s "
                  "jointly with a damped sinusoid at 2 pi/T_d",
                  st.t_search, st.t_end));
  return Measurement::measured(std::string(id), psi, "deg", prov);
}

Measurement angle_impl(const Trace& trace, const PhaseOptions& o) {
  constexpr std::string_view id = metric::roll_rate_sideslip_phase;
  auto st = setup(trace, o, true,
                  "angle p/beta = (t_beta - t_p)/T_d * 360, wrapped into [0, 360); t_beta, t_p = "
                  "first same-kind extrema of the ramp-removed sideslip and roll rate at least k "
                  "tau_R after the input; positive when p leads",
                  "thesis Ch. III eq 3-6, Fig 21; MIL-F-8785C 6.2.6 (angle p/beta), Figures 4-5");
  if (!st.reason.empty())
    return Measurement::indeterminate(std::string(id), "deg", st.reason, st.prov);
  auto& prov = st.prov;
  auto cb = component_peak(*st.beta, st.t_search, st.t_end, st.omega, st.sigma, st.kind, o.extrema,
                           o.observability_ratio);
  detail::param(prov, fmt::format("dutch_roll_component_amplitude_{}", st.beta->unit),
                cb.oscillation_amplitude);
  detail::param(prov, fmt::format("ramp_fit_residual_rms_{}", st.beta->unit), cb.fit_residual_rms);
  if (!cb.ok) return Measurement::indeterminate(std::string(id), "deg", cb.reason, prov);
  // Roll rate: its trend after a step still carries the roll subsidence; it is fitted with
  // the line (e^{-t/tau_R}), so that the Dutch-roll component's peak is not shifted by it.
  const bool subsidence = o.remove_roll_subsidence_from_p && st.tau > 0;
  auto cp = component_peak(*st.p, st.t_search, st.t_end, st.omega, st.sigma, st.kind, o.extrema,
                           o.observability_ratio, subsidence ? 1.0 / st.tau : 0.0);
  if (subsidence) {
    prov.notes.push_back("roll-rate trend fitted as line + c e^{-t/tau_R} (roll subsidence)");
  }
  if (!cp.ok) return Measurement::indeterminate(std::string(id), "deg", cp.reason, prov);
  detail::point(prov, "t_beta", cb.t_peak, cb.value + cb.line.at(cb.t_peak), st.beta->channel);
  detail::point(prov, "t_p", cp.t_peak, cp.value + cp.line.at(cp.t_peak), st.p->channel);
  detail::param(prov, "ramp_line_slope_beta_deg_s", cb.line.b);
  detail::param(prov, "ramp_line_slope_p_deg_s2", cp.line.b);
  const double angle = wrap_phase_0_360_deg((cb.t_peak - cp.t_peak) / st.period * 360.0);
  prov.notes.push_back("ramp removal on both sideslip and roll rate (own lines, same window)");
  if (std::abs(angle - 45.0) < 1.0 || std::abs(angle - 225.0) < 1.0) {
    prov.notes.push_back("within 1 deg of a 45/225-deg boundary of the Figure 4/5 axis rule");
  }
  return Measurement::measured(std::string(id), angle, "deg", prov);
}

}  // namespace

Measurement measure_sideslip_phase(const Trace& trace, const PhaseOptions& options) {
  return detail::guarded(metric::sideslip_phase, "deg", [&] { return psi_impl(trace, options); });
}

Measurement measure_roll_rate_sideslip_phase(const Trace& trace, const PhaseOptions& options) {
  return detail::guarded(metric::roll_rate_sideslip_phase, "deg",
                         [&] { return angle_impl(trace, options); });
}

}  // namespace fqcheck::measure
