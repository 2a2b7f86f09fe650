#include "fqcheck/measure/settling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "detail.hpp"
#include "fqcheck/measure/metrics.hpp"

namespace fqcheck::measure {
namespace {

Measurement settle_impl(const Trace& trace, const TimeToSteadyStateOptions& o) {
  constexpr std::string_view id = metric::time_to_steady_state;
  const bool last_exit = o.rule == SettlingRule::last_exit;
  Provenance prov = detail::base(
      last_exit ? "time after which |x - x_ss| stays within the band (last exit), from the "
                  "time origin"
                : "first time after the largest excursion with |x - x_ss| within the band, "
                  "from the time origin",
      "thesis Ch. IV, Tables IV and XI (no band given there)", o.channel);
  auto prep = prepare_signal(trace, o.channel, {Dimension::angle, Dimension::angular_rate}, 3);
  if (!prep) return Measurement::indeterminate(std::string(id), "s", prep.reason, prov);
  const Signal& s = *prep.signal;
  auto fail = [&](std::string_view c, std::string_view w) {
    return detail::fail(id, "s", c, w, prov);
  };
  const double from = o.search_from_s.value_or(o.time_origin_s);
  if (!std::isfinite(from) || !std::isfinite(o.time_origin_s) ||
      !std::isfinite(o.steady_value_canonical_unit) ||
      !(o.band_absolute_canonical_unit ? *o.band_absolute_canonical_unit > 0
                                       : (o.band_fraction > 0 && o.band_fraction < 1))) {
    return fail(reason::invalid_option, "finite times, band > 0 (fraction < 1) needed");
  }
  auto r = samples_in(s, from, s.end_s());
  if (!r || r->count() < 2) return fail(reason::window_outside_record, "nothing after the start");
  prov.window_start_s = from;
  prov.window_end_s = s.end_s();
  double emax = 0;
  std::size_t imax = r->first;
  for (std::size_t i = r->first; i <= r->last; ++i) {
    const double d = std::abs(s.values[i] - o.steady_value_canonical_unit);
    if (d > emax) emax = d, imax = i;
  }
  if (!(emax > 1e-12)) return fail(reason::no_response, "the signal never leaves the steady value");
  const double band = o.band_absolute_canonical_unit.value_or(o.band_fraction * emax);
  detail::param(prov, fmt::format("band_half_width_{}", s.unit), band);
  detail::param(prov, fmt::format("steady_value_{}", s.unit), o.steady_value_canonical_unit);
  detail::param(prov, fmt::format("largest_excursion_{}", s.unit), emax);
  detail::point(prov, "largest excursion", s.time_s[imax], s.values[imax], s.channel);
  auto dev = [&](std::size_t i) { return std::abs(s.values[i] - o.steady_value_canonical_unit); };
  auto entry_time = [&](std::size_t out) {  // crossing into the band between out and out+1
    const double d0 = dev(out), d1 = dev(out + 1);
    const double f = d0 > d1 ? (d0 - band) / (d0 - d1) : 1.0;
    return s.time_s[out] + std::clamp(f, 0.0, 1.0) * (s.time_s[out + 1] - s.time_s[out]);
  };
  double t_ss = NAN;
  if (last_exit) {
    std::size_t last_out = r->last + 1;
    for (std::size_t i = r->last + 1; i-- > r->first;) {
      if (dev(i) > band) {
        last_out = i;
        break;
      }
    }
    if (last_out == r->last) {
      return fail(reason::not_settled, "outside the band at the end of the record");
    }
    if (last_out > r->last) {
      t_ss = s.time_s[r->first];
    } else {
      t_ss = entry_time(last_out);
    }
    prov.notes.push_back(fmt::format("{} band, last exit rule",
                                     o.band_absolute_canonical_unit ? "absolute" : "relative"));
  } else {
    for (std::size_t i = imax; i < r->last; ++i) {
      if (dev(i + 1) <= band) {
        t_ss = entry_time(i);
        break;
      }
    }
    if (std::isnan(t_ss)) return fail(reason::not_settled, "never enters the band");
    prov.notes.push_back(
        "first entry rule (first time within the band after the largest "
        "excursion)");
  }
  detail::point(prov, "steady state reached", t_ss, *value_at(s, t_ss), s.channel);
  return Measurement::measured(std::string(id), t_ss - o.time_origin_s, "s", prov);
}

Measurement deflection(const Trace& trace, const std::string& ch, std::string_view id, double from,
                       double to) {
  Provenance prov = detail::base("largest |deflection| over the window",
                                 "thesis Ch. IV, Tables IV-XIV (rudder deflection columns)", ch);
  auto prep = prepare_signal(trace, ch, {Dimension::angle}, 2);
  if (!prep) return Measurement::indeterminate(std::string(id), "deg", prep.reason, prov);
  const Signal& s = *prep.signal;
  if (std::isnan(from) || std::isnan(to)) {
    return detail::fail(id, "deg", reason::invalid_option, "window bounds are NaN", prov);
  }
  auto r = samples_in(s, from, to);
  if (!r) return detail::fail(id, "deg", reason::window_outside_record, "no samples", prov);
  prov.window_start_s = s.time_s[r->first];
  prov.window_end_s = s.time_s[r->last];
  std::size_t im = r->first;
  for (std::size_t i = r->first; i <= r->last; ++i)
    if (std::abs(s.values[i]) > std::abs(s.values[im])) im = i;
  detail::point(prov, "largest deflection", s.time_s[im], s.values[im], ch);
  prov.notes.push_back("sample maximum (no interpolation between samples)");
  return Measurement::measured(std::string(id), std::abs(s.values[im]), "deg", prov);
}

}  // namespace

Measurement measure_time_to_steady_state(const Trace& trace,
                                         const TimeToSteadyStateOptions& options) {
  return detail::guarded(metric::time_to_steady_state, "s",
                         [&] { return settle_impl(trace, options); });
}

MaxControlDeflectionResult measure_max_control_deflection(const Trace& trace,
                                                          const MaxControlDeflectionOptions& o) {
  return {detail::guarded(metric::max_rudder_deflection, "deg",
                          [&] {
                            return deflection(trace, o.rudder_channel,
                                              metric::max_rudder_deflection, o.from_s, o.to_s);
                          }),
          detail::guarded(metric::max_augmentation_rudder_deflection, "deg", [&] {
            return deflection(trace, o.augmentation_channel,
                              metric::max_augmentation_rudder_deflection, o.from_s, o.to_s);
          })};
}

}  // namespace fqcheck::measure
