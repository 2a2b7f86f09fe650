#include "fqcheck/measure/spiral.hpp"

#include <fmt/format.h>

#include <cmath>

#include "detail.hpp"
#include "fqcheck/measure/metrics.hpp"

namespace fqcheck::measure {
namespace {

SpiralResult both_fail(const std::string& why, const Provenance& p) {
  return {Measurement::indeterminate(std::string(metric::spiral_time_to_double), "s", why, p),
          Measurement::indeterminate(std::string(metric::spiral_time_to_half), "s", why, p)};
}

SpiralResult impl(const Trace& trace, const SpiralOptions& o) {
  Provenance prov = detail::base(
      "time from the release until |phi| reaches 2 |phi0| (double) or |phi0|/2 (half); read "
      "from the trace, or from an exponential trend fitted to ln|phi| when the record ends first",
      "thesis Ch. III Spiral Stability; MIL-F-8785C 3.3.1.3, Table VIII", o.channel);
  auto prep = prepare_signal(trace, o.channel, {Dimension::angle}, 3);
  if (!prep) return both_fail(prep.reason, prov);
  const Signal& s = *prep.signal;
  detail::param(prov, "release_s", o.release_s);
  auto phi0 = value_at(s, o.release_s);
  if (!phi0) {
    return both_fail(make_reason(reason::window_outside_record, "release outside the record"),
                     prov);
  }
  if (!(std::abs(*phi0) > 1e-6)) {
    return both_fail(make_reason(reason::no_response, "zero bank angle at release"), prov);
  }
  detail::param(prov, "phi0_deg", *phi0);
  detail::point(prov, "release", o.release_s, *phi0, s.channel);
  const double sg = *phi0 > 0 ? 1.0 : -1.0;
  const Signal u = detail::transformed(s, 0.0, sg);
  const double u0 = std::abs(*phi0);
  prov.window_start_s = o.release_s;
  prov.window_end_s = s.end_s();
  auto t_double = first_crossing(u, 2.0 * u0, o.release_s, s.end_s());
  auto t_half = first_crossing(u, 0.5 * u0, o.release_s, s.end_s());

  // trend fit (always computed when possible, for the parameters)
  double lambda = NAN, ln_a = NAN;
  const double fit_from = o.release_s + o.trend_fit_start_delay_s;
  if (auto r = samples_in(u, fit_from, u.end_s())) {
    double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
    double tfirst = NAN, tlast = NAN;
    for (std::size_t i = r->first; i <= r->last; ++i) {
      if (!(u.values[i] > 0.0)) continue;
      const double t = u.time_s[i] - o.release_s, y = std::log(u.values[i]);
      n += 1, st += t, sy += y, stt += t * t, sty += t * y;
      if (std::isnan(tfirst)) tfirst = u.time_s[i];
      tlast = u.time_s[i];
    }
    const double den = n * stt - st * st;
    if (n >= static_cast<double>(o.min_fit_samples) && tlast - tfirst >= o.min_fit_duration_s &&
        den > 0) {
      lambda = (n * sty - st * sy) / den;
      ln_a = (sy - lambda * st) / n;  // ln of the trend at the release time
      detail::param(prov, "trend_fit_start_s", tfirst);
      detail::param(prov, "trend_fit_end_s", tlast);
      detail::param(prov, "trend_lambda_1_s", lambda);
      detail::param(prov, "trend_at_release_deg", std::exp(ln_a));
      if (lambda != 0.0)
        detail::param(prov, "trend_ln2_over_abs_lambda_s", std::log(2.0) / std::abs(lambda));
    }
  }
  auto trend_time = [&](double level) { return (std::log(level) - ln_a) / lambda; };
  const double inf = std::numeric_limits<double>::infinity();
  SpiralResult res;
  auto measured = [&](std::string_view id, double v, Provenance p) {
    return Measurement::measured(std::string(id), v, "s", std::move(p));
  };
  Provenance pd = prov, ph = prov;
  // time to double
  if (t_double) {
    detail::point(pd, "2 phi0 reached", *t_double, sg * 2 * u0, s.channel);
    pd.notes.push_back("read directly from the trace");
    res.time_to_double = measured(metric::spiral_time_to_double, *t_double - o.release_s, pd);
  } else if (t_half || (std::isfinite(lambda) && lambda <= 0.0)) {
    pd.notes.push_back(t_half ? "convergent spiral: |phi| halves within the record, never doubles"
                              : "convergent trend (lambda <= 0): the bank angle never doubles");
    res.time_to_double = measured(metric::spiral_time_to_double, inf, pd);
  } else if (std::isfinite(lambda) && lambda > 0.0) {
    pd.notes.push_back(
        "extrapolated: the record ends before |phi| doubles; time at which the fitted "
        "exponential trend reaches 2 |phi0|");
    res.time_to_double = measured(metric::spiral_time_to_double, trend_time(2 * u0), pd);
  } else {
    res.time_to_double =
        detail::fail(metric::spiral_time_to_double, "s", reason::not_reached,
                     "no doubling in the record and too short for a trend fit", pd);
  }
  // time to half
  if (t_half) {
    detail::point(ph, "phi0/2 reached", *t_half, sg * 0.5 * u0, s.channel);
    ph.notes.push_back("read directly from the trace");
    res.time_to_half = measured(metric::spiral_time_to_half, *t_half - o.release_s, ph);
  } else if (t_double || (std::isfinite(lambda) && lambda >= 0.0)) {
    ph.notes.push_back("divergent or neutral spiral: the bank angle never halves");
    res.time_to_half = measured(metric::spiral_time_to_half, inf, ph);
  } else if (std::isfinite(lambda) && lambda < 0.0) {
    ph.notes.push_back(
        "extrapolated: the record ends before |phi| halves; time at which the fitted "
        "exponential trend reaches |phi0|/2");
    res.time_to_half = measured(metric::spiral_time_to_half, trend_time(0.5 * u0), ph);
  } else {
    res.time_to_half = detail::fail(metric::spiral_time_to_half, "s", reason::not_reached,
                                    "no halving in the record and too short for a trend fit", ph);
  }
  return res;
}
}  // namespace

SpiralResult measure_spiral(const Trace& trace, const SpiralOptions& options) {
  try {
    return impl(trace, options);
  } catch (const std::exception& e) {
    return both_fail(make_reason(reason::internal_error, e.what()), {});
  }
}

}  // namespace fqcheck::measure
