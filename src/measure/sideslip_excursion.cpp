#include "fqcheck/measure/sideslip_excursion.hpp"

#include <fmt/format.h>

#include <cmath>

#include "detail.hpp"
#include "fqcheck/measure/metrics.hpp"

namespace fqcheck::measure {
namespace {

struct WindowExtremes {
  double max_v = -INFINITY, max_t = NAN, min_v = INFINITY, min_t = NAN;
};

// Max and min of s over [a, b]: interpolated ends, samples inside, three-point parabola at
// an interior sample extremum (vertex kept inside the bracketing samples).
WindowExtremes extremes(const Signal& s, double a, double b) {
  WindowExtremes w;
  auto consider = [&](double t, double v) {
    if (v > w.max_v) w.max_v = v, w.max_t = t;
    if (v < w.min_v) w.min_v = v, w.min_t = t;
  };
  consider(a, *value_at(s, a));
  consider(b, *value_at(s, b));
  auto r = samples_in(s, a, b);
  if (!r) return w;
  for (std::size_t i = r->first; i <= r->last; ++i) {
    consider(s.time_s[i], s.values[i]);
    if (i == 0 || i + 1 >= s.size()) continue;
    const double t0 = s.time_s[i - 1], t1 = s.time_s[i], t2 = s.time_s[i + 1];
    const double v0 = s.values[i - 1], v1 = s.values[i], v2 = s.values[i + 1];
    const bool is_ext = (v1 > v0 && v1 >= v2) || (v1 < v0 && v1 <= v2);
    if (!is_ext) continue;
    // parabola through three points (divided differences)
    const double d01 = (v1 - v0) / (t1 - t0), d12 = (v2 - v1) / (t2 - t1);
    const double c = (d12 - d01) / (t2 - t0);
    if (c == 0) continue;
    const double bb = d01 - c * (t0 + t1);  // v = v0 + d01 (t - t0) + c (t - t0)(t - t1)
    const double tv = -bb / (2 * c);
    if (tv < t0 || tv > t2 || tv < a || tv > b) continue;
    consider(tv, v0 + d01 * (tv - t0) + c * (tv - t0) * (tv - t1));
  }
  return w;
}

Measurement dbeta_impl(const Trace& trace, const SideslipMaxChangeOptions& o) {
  constexpr std::string_view id = metric::sideslip_max_change;
  const bool spec = o.window == SideslipWindow::specification;
  const bool from_initial = o.amount == SideslipAmount::change_from_initial;
  Provenance prov = detail::base(
      fmt::format("{} of sideslip in {} after the step; magnitude, sense in parameter adverse",
                  from_initial ? "largest change from the value at the step" : "max - min",
                  spec ? "[t0, t0 + max(2 s, T_d/2)]" : "the fixed window [t0, t0 + 2 s]"),
      "thesis Ch. III Sideslip Requirement (Small Inputs), Figs 23-24; MIL-F-8785C 3.3.2.4.1, "
      "6.2.6 (Delta beta); Appendix D DBMAX (fixed 0-2 s, max - min)",
      o.channel);
  auto prep = prepare_signal(trace, o.channel, {Dimension::angle}, 2);
  if (!prep) return Measurement::indeterminate(std::string(id), "deg", prep.reason, prov);
  const Signal& s = *prep.signal;
  auto fail = [&](std::string_view c, std::string_view w) {
    return detail::fail(id, "deg", c, w, prov);
  };
  double len = o.fixed_window_s;
  if (!(len > 0) || !std::isfinite(len)) return fail(reason::invalid_option, "window length");
  if (spec) {
    if (!o.dutch_roll_period_s || !(*o.dutch_roll_period_s > 0) ||
        !std::isfinite(*o.dutch_roll_period_s)) {
      return fail(reason::missing_parameter,
                  "the specification window max(2 s, T_d/2) needs dutch_roll_period_s");
    }
    detail::param(prov, "dutch_roll_period_s", *o.dutch_roll_period_s);
    len = std::max(len, 0.5 * *o.dutch_roll_period_s);
  }
  const double a = o.input_start_s, b = o.input_start_s + len;
  prov.window_start_s = a;
  prov.window_end_s = b;
  detail::param(prov, "window_length_s", len);
  if (!(a >= s.start_s()) || !(b <= s.end_s() + 1e-9 * std::max(1.0, std::abs(b)))) {
    return fail(reason::window_outside_record,
                fmt::format("window [{:.4g}, {:.4g}] s not inside the record [{:.4g}, {:.4g}] s", a,
                            b, s.start_s(), s.end_s()));
  }
  const double bb = std::min(b, s.end_s());
  const double b0 = *value_at(s, a);
  const auto w = extremes(s, a, bb);
  detail::param(prov, "beta_initial_deg", b0);
  detail::point(prov, "step", a, b0, s.channel);
  detail::point(prov, "max", w.max_t, w.max_v, s.channel);
  detail::point(prov, "min", w.min_t, w.min_v, s.channel);
  const double up = w.max_v - b0, down = b0 - w.min_v;
  const double sense = up >= down ? 1.0 : -1.0;  // sign of the largest excursion
  const double value = from_initial ? std::max(up, down) : w.max_v - w.min_v;
  const bool adverse = sense * direction_sign(o.direction) > 0;
  detail::param(prov, "adverse", adverse ? 1.0 : 0.0);
  if (value == 0.0) {
    prov.notes.push_back("no sideslip change in the window");
  } else {
    prov.notes.push_back(adverse ? "adverse: the largest excursion is in the command direction"
                                 : "proverse: the largest excursion opposes the command");
  }
  if (!spec) prov.notes.push_back("fixed 2-s window of the digital program (DBMAX)");
  return Measurement::measured(std::string(id), value, "deg", prov);
}

Measurement bank_impl(const Trace& trace, const SmallInputBankChangeOptions& o) {
  constexpr std::string_view id = metric::small_input_bank_change;
  Provenance prov = detail::base(
      "largest bank change from the value at the step, in the command direction, within "
      "max(periods x T_d, minimum) of the step",
      "MIL-F-8785C 3.3.2.2.1 (1.7 T_d), 3.3.2.4.1 (max(T_d, 2 s)); thesis Ch. III", o.channel);
  detail::param(prov, "window_dutch_roll_periods", o.window_dutch_roll_periods);
  detail::param(prov, "window_minimum_s", o.window_minimum_s);
  if (!(o.window_dutch_roll_periods >= 0.0) || !(o.window_minimum_s >= 0.0) ||
      !(o.window_dutch_roll_periods > 0.0 || o.window_minimum_s > 0.0) ||
      !std::isfinite(o.window_dutch_roll_periods) || !std::isfinite(o.window_minimum_s)) {
    return detail::fail(id, "deg", reason::missing_parameter,
                        "the window needs periods >= 0 and minimum_s >= 0, not both 0", prov);
  }
  auto prep = prepare_signal(trace, o.channel, {Dimension::angle}, 2);
  if (!prep) return Measurement::indeterminate(std::string(id), "deg", prep.reason, prov);
  double len = o.window_minimum_s;
  if (o.window_dutch_roll_periods > 0.0) {
    if (!o.dutch_roll_period_s || !(*o.dutch_roll_period_s > 0) ||
        !std::isfinite(*o.dutch_roll_period_s)) {
      return detail::fail(id, "deg", reason::missing_parameter, "dutch_roll_period_s is required",
                          prov);
    }
    detail::param(prov, "dutch_roll_period_s", *o.dutch_roll_period_s);
    len = std::max(len, o.window_dutch_roll_periods * *o.dutch_roll_period_s);
  }
  const Signal& s = *prep.signal;
  const double a = o.input_start_s, b = a + len;
  prov.window_start_s = a;
  prov.window_end_s = b;
  detail::param(prov, "window_length_s", len);
  prov.notes.push_back(fmt::format("window max({:g} T_d, {:g} s) = {:.4g} s",
                                   o.window_dutch_roll_periods, o.window_minimum_s, len));
  if (!(a >= s.start_s()) || !(b <= s.end_s() + 1e-9 * std::max(1.0, std::abs(b)))) {
    return detail::fail(id, "deg", reason::window_outside_record,
                        "the window is not inside the record", prov);
  }
  const Signal u = detail::transformed(s, *value_at(s, a), direction_sign(o.direction));
  const auto w = extremes(u, a, std::min(b, s.end_s()));
  detail::point(prov, "largest bank change", w.max_t,
                w.max_v / direction_sign(o.direction) + *value_at(s, a), s.channel);
  return Measurement::measured(std::string(id), w.max_v, "deg", prov);
}

}  // namespace

Measurement measure_sideslip_max_change(const Trace& trace,
                                        const SideslipMaxChangeOptions& options) {
  return detail::guarded(metric::sideslip_max_change, "deg",
                         [&] { return dbeta_impl(trace, options); });
}

Measurement measure_small_input_bank_change(const Trace& trace,
                                            const SmallInputBankChangeOptions& options) {
  return detail::guarded(metric::small_input_bank_change, "deg",
                         [&] { return bank_impl(trace, options); });
}

}  // namespace fqcheck::measure
