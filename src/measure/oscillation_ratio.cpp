#include "fqcheck/measure/oscillation_ratio.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <vector>

#include "detail.hpp"
#include "fqcheck/measure/dutch_roll.hpp"
#include "fqcheck/measure/metrics.hpp"

namespace fqcheck::measure {
namespace {

// Sample i is a glitch when its second difference has the opposite sign of both neighbours'
// (a spike, not a smooth extremum, whose neighbours curve the same way) and exceeds
// `threshold` in size; it is replaced by the mean of its neighbours. Returns the count.
std::size_t remove_single_sample_glitches(Signal& u, double threshold) {
  std::size_t count = 0;
  auto& v = u.values;
  auto d2 = [&](std::size_t i) { return v[i - 1] - 2.0 * v[i] + v[i + 1]; };
  for (std::size_t i = 2; i + 2 < v.size(); ++i) {
    const double a = d2(i - 1), b = d2(i), c = d2(i + 1);
    if (std::abs(b) > threshold && a * b < 0.0 && c * b < 0.0) {
      v[i] = 0.5 * (v[i - 1] + v[i + 1]);
      ++count;
    }
  }
  return count;
}

// The cut-off (Hz) the trace's metadata gives for `channel` (flighttest::condition_trace
// writes "lowpass_cutoff_hz" and the comma-separated "lowpass_channels"); NaN when the
// channel was not low-passed.
double lowpass_cutoff_of(const Trace& trace, const std::string& channel) {
  const auto& meta = trace.metadata();
  const auto fc = meta.find("lowpass_cutoff_hz");
  const auto chans = meta.find("lowpass_channels");
  if (fc == meta.end() || chans == meta.end()) return NAN;
  bool listed = false;
  std::size_t from = 0;
  const std::string& list = chans->second;
  while (from <= list.size()) {
    const std::size_t comma = std::min(list.find(',', from), list.size());
    if (list.compare(from, comma - from, channel) == 0 && comma - from == channel.size()) {
      listed = true;
    }
    from = comma + 1;
  }
  if (!listed) return NAN;
  char* end = nullptr;
  const double v = std::strtod(fc->second.c_str(), &end);
  return end != fc->second.c_str() && v > 0.0 && std::isfinite(v) ? v : NAN;
}

struct PreInputValue {
  std::optional<double> value;
  std::string note;
  double window_start_s = NAN, window_end_s = NAN;
};

// See oscillation_ratio.hpp: the mean over the data before the input, ending a guard before
// it (1 / fc when the channel was low-passed), else the value at the input start.
PreInputValue pre_input_value(const Trace& trace, const Signal& s,
                              const OscillationRatioOptions& o) {
  PreInputValue out;
  const double fc = lowpass_cutoff_of(trace, s.channel);
  const double guard =
      std::isfinite(fc) ? std::max(o.pre_input_guard_s, 1.0 / fc) : o.pre_input_guard_s;
  const double t1 = o.input_start_s - guard;
  const double t0 = t1 - o.pre_input_window_s;
  double sum = 0.0, first = NAN, last = NAN;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t = s.time_s[i];
    if (t < t0 || t > t1 || !std::isfinite(s.values[i])) continue;
    sum += s.values[i];
    ++n;
    if (std::isnan(first)) first = t;
    last = t;
  }
  if (n >= 3 && last - first >= o.min_pre_input_window_s) {
    out.value = sum / static_cast<double>(n);
    out.window_start_s = first;
    out.window_end_s = last;
    out.note = fmt::format(
        "pre-input value = mean of {} samples over [{:.4g}, {:.4g}] s, ending {:.3g} s before "
        "the input{}",
        n, first, last, guard,
        std::isfinite(fc) ? fmt::format(" (1 / fc of the {:.4g}-Hz zero-phase low-pass that "
                                        "lifts the trace before the input)",
                                        fc)
                          : std::string());
    return out;
  }
  out.value = value_at(s, o.input_start_s);
  out.note = std::isfinite(fc)
                 ? fmt::format(
                       "pre-input value = the low-passed trace at the input start: too "
                       "little data before the input (needs {:.3g} s ending {:.3g} s "
                       "before it); the zero-phase {:.4g}-Hz filter lifts it",
                       o.min_pre_input_window_s, guard, fc)
                 : std::string();  // the trace at the input start, as for a simulated trace
  return out;
}

Measurement ratio_impl(const Trace& trace, const OscillationRatioOptions& o, bool bank) {
  const std::string_view id =
      bank ? metric::bank_oscillation_ratio : metric::roll_rate_oscillation_ratio;
  const std::string channel =
      o.channel.empty() ? std::string(bank ? channels::bank : channels::roll_rate) : o.channel;
  Provenance prov = detail::base(
      bank ? "phi_osc/phi_av = (x1 - x2)/(x1 + x2) if zeta > 0.2, else (x1 + x3 - 2 x2)/(x1 + x3 "
             "+ 2 x2); x = bank change from the pre-input value at its first peak, the "
             "following minimum and the following peak after the impulse"
           : "p_osc/p_av = (x1 - x2)/(x1 + x2) if zeta > 0.2, else (x1 + x3 - 2 x2)/(x1 + x3 + "
             "2 x2); x = roll rate from the pre-input value at its first peak, the following "
             "minimum and the following peak",
      bank ? "MIL-F-8785C 3.3.2.3, 6.2.6 (phi_osc/phi_av), Figure 5"
           : "thesis Ch. III eq 3-4, Fig 19; MIL-F-8785C 3.3.2.2.1, 6.2.6 (p_osc/p_av), Figure 4",
      channel);
  auto prep =
      prepare_signal(trace, channel, {bank ? Dimension::angle : Dimension::angular_rate}, 3);
  if (!prep) return Measurement::indeterminate(std::string(id), "1", prep.reason, prov);
  const Signal& s = *prep.signal;
  auto fail = [&](std::string_view c, std::string_view w) {
    return detail::fail(id, "1", c, w, prov);
  };
  if (o.damping_ratio && !std::isfinite(*o.damping_ratio)) {
    return fail(reason::invalid_option, "damping_ratio must be finite");
  }
  if (!(o.pre_input_guard_s >= 0.0) || !(o.pre_input_window_s > 0.0) ||
      !(o.min_pre_input_window_s >= 0.0) || !std::isfinite(o.pre_input_guard_s) ||
      !std::isfinite(o.pre_input_window_s)) {
    return fail(reason::invalid_option,
                "pre_input_guard_s >= 0, pre_input_window_s > 0 and min_pre_input_window_s >= 0 "
                "needed");
  }
  std::optional<double> x0 = o.pre_input_value_canonical_unit;
  if (!x0) {
    const PreInputValue pre = pre_input_value(trace, s, o);
    x0 = pre.value;
    if (!pre.note.empty()) prov.notes.push_back(pre.note);
    if (std::isfinite(pre.window_start_s)) {
      detail::param(prov, "pre_input_window_start_s", pre.window_start_s);
      detail::param(prov, "pre_input_window_end_s", pre.window_end_s);
    }
  }
  if (!x0 || !std::isfinite(*x0)) {
    return fail(reason::window_outside_record, "input start outside the record");
  }
  const double d = direction_sign(o.direction);
  detail::param(prov, "input_start_s", o.input_start_s);
  detail::param(prov, fmt::format("pre_input_value_{}", s.unit), *x0);
  const Signal u = detail::transformed(s, *x0, d);
  prov.window_start_s = o.input_start_s;
  prov.window_end_s = s.end_s();
  auto ex = find_extrema(u, 0.0, o.input_start_s, s.end_s(), o.extrema);
  detail::param(prov, fmt::format("hysteresis_{}", s.unit), ex.hysteresis);
  if (!(ex.largest_excursion > 1e-9)) return fail(reason::no_response, "no response to the input");
  if (bank) {
    // phi-dot minima (staircase indicator)
    Signal rate = u;
    for (std::size_t i = 0; i + 1 < u.size(); ++i) {
      rate.values[i] = (u.values[i + 1] - u.values[i]) / (u.time_s[i + 1] - u.time_s[i]);
    }
    if (u.size() >= 2) rate.values.back() = rate.values[u.size() - 2];
    auto rex = find_extrema(rate, 0.0, o.input_start_s, s.end_s(), o.extrema);
    double minima = 0;
    for (const auto& e : rex.extrema) minima += e.kind == ExtremumKind::valley ? 1 : 0;
    detail::param(prov, "bank_rate_minima", minima);
  }
  std::size_t i1 = 0;
  while (i1 < ex.extrema.size() &&
         !(ex.extrema[i1].kind == ExtremumKind::peak && ex.extrema[i1].deviation > 0)) {
    ++i1;
  }
  // Record needed to call a monotonic response "no oscillation": one Dutch-roll period
  // after the input start (no peak) or after the first peak (no minimum): a Dutch-roll
  // oscillation present in the response would have reversed it within that time.
  const double span_needed = o.dutch_roll_period_s ? *o.dutch_roll_period_s : NAN;
  if (o.dutch_roll_period_s) detail::param(prov, "dutch_roll_period_s", *o.dutch_roll_period_s);
  auto record_supports = [&](double from_s, const char* what) -> std::optional<Measurement> {
    const double has = s.end_s() - from_s;
    if (!std::isfinite(span_needed)) {
      return fail(reason::record_too_short,
                  fmt::format("{}, and no Dutch-roll period given to tell whether the {:.3g}-s "
                              "record after it is long enough to show an oscillation",
                              what, has));
    }
    if (has < span_needed) {
      return fail(reason::record_too_short,
                  fmt::format("{}: needs {:.3g} s (one Dutch-roll period) of record after "
                              "{:.4g} s to rule an oscillation out, has {:.3g} s",
                              what, span_needed, from_s, has));
    }
    return std::nullopt;
  };
  if (i1 == ex.extrema.size()) {
    if (auto bad = record_supports(o.input_start_s, "no peak after the input")) return *bad;
    prov.notes.push_back(bank ? "no oscillation: the bank angle has no peak after the input "
                                "(monotonic); a wobble of the bank rate without a sign change is "
                                "not counted (see bank_rate_minima)"
                              : "no oscillation: the roll rate has no peak after the input "
                                "(monotonic), no Dutch roll visible in p");
    return Measurement::measured(std::string(id), 0.0, "1", prov);
  }
  // The minimum and second peak after the first peak: every reversal larger than the noise
  // counts (a hysteresis tied to the measured noise of the trace, not to the mean level,
  // so that a genuine shallow minimum of a well-damped oscillation is kept).
  const double sigma = noise_level(u, o.input_start_s, s.end_s());
  const double h_osc = std::max(o.noise_hysteresis_sigmas * sigma, 1e-6 * ex.largest_excursion);
  detail::param(prov, fmt::format("noise_sigma_{}", s.unit), sigma);
  detail::param(prov, fmt::format("oscillation_hysteresis_{}", s.unit), h_osc);
  ExtremumOptions after_opts = o.extrema;
  after_opts.hysteresis_canonical_unit = h_osc;
  const Extremum first_peak = ex.extrema[i1];
  // A reversal must be carried by more than one sample: single-sample glitches (e.g. the
  // OCR-damaged 2.8-s sample of the published Cruise 2 trace) are replaced by the mean of
  // their neighbours before the search (glitches_removed in the parameters).
  Signal clean = u;
  const double removed = static_cast<double>(remove_single_sample_glitches(clean, 10.0 * sigma));
  if (removed > 0) detail::param(prov, "glitches_removed", removed);
  auto ex2 = find_extrema(clean, 0.0, first_peak.time_s, s.end_s(), after_opts);
  std::vector<Extremum> chain{first_peak};
  for (const auto& e2 : ex2.extrema) {
    if (chain.size() == 3) break;
    const bool want_valley = chain.size() == 1;
    if ((e2.kind == ExtremumKind::valley) == want_valley) chain.push_back(e2);
  }
  const Extremum* e[3] = {&chain[0], chain.size() > 1 ? &chain[1] : nullptr,
                          chain.size() > 2 ? &chain[2] : nullptr};
  const char* names[3] = {"x1 (first peak)", "x2 (first minimum)", "x3 (second peak)"};
  for (int k = 0; k < 3; ++k) {
    if (!e[k]) break;
    if (e[k]->clipped) return fail(reason::clipped, fmt::format("{} is flat-topped", names[k]));
    detail::point(prov, names[k], e[k]->time_s, e[k]->value / d + *x0, s.channel);
    if (!e[k]->confirmed) {
      prov.notes.push_back(fmt::format("{} is the last extremum of the record", names[k]));
    }
  }
  if (!e[1]) {
    if (auto bad = record_supports(first_peak.time_s, "no minimum after the first peak"))
      return *bad;
    prov.notes.push_back(fmt::format(
        "no oscillation: {} peaks at {:.4g} s and then changes monotonically to the end of the "
        "record ({:.3g} s, more than one Dutch-roll period): no reversal larger than the noise "
        "hysteresis",
        bank ? "the bank angle" : "the roll rate", first_peak.time_s,
        s.end_s() - first_peak.time_s));
    detail::param(prov, "upper_bound", h_osc / std::max(first_peak.value, 1e-300));
    return Measurement::measured(std::string(id), 0.0, "1", prov);
  }
  const double x1 = e[0]->value, x2 = e[1]->value;
  const double x3 = e[2] ? e[2]->value : NAN;
  double zeta = NAN;
  if (o.damping_ratio) {
    zeta = *o.damping_ratio;
    prov.notes.push_back("formula chosen by the damping ratio given by the caller");
  } else {
    if (!e[2]) {
      return fail(reason::not_reached,
                  "third extremum not in the record and no damping ratio given to choose the "
                  "formula");
    }
    const double tpr = (x3 - x2) / (x1 - x2);
    zeta = damping_ratio_from_transient_peak_ratio(tpr);
    detail::param(prov, "swing_ratio", tpr);
    prov.notes.push_back(
        "formula chosen by zeta measured from the trace's own oscillation: swing ratio "
        "(x3 - x2)/(x1 - x2) as the half-cycle TPR");
    if (!std::isfinite(zeta)) return fail(reason::no_oscillation, "swing ratio not positive");
  }
  detail::param(prov, "damping_ratio", zeta);
  detail::param(prov, "formula_threshold_damping_ratio", o.formula_threshold_damping_ratio);
  detail::param(prov, fmt::format("x1_{}", s.unit), x1);
  detail::param(prov, fmt::format("x2_{}", s.unit), x2);
  if (e[2]) detail::param(prov, fmt::format("x3_{}", s.unit), x3);
  double value = NAN;
  if (zeta > o.formula_threshold_damping_ratio) {
    prov.notes.push_back("two-peak formula (zeta > threshold)");
    value = (x1 - x2) / (x1 + x2);
  } else {
    if (!e[2]) return fail(reason::not_reached, "third extremum (x3) not in the record");
    prov.notes.push_back("three-peak formula (zeta <= threshold)");
    value = (x1 + x3 - 2 * x2) / (x1 + x3 + 2 * x2);
  }
  if (x2 < 0) prov.notes.push_back("the minimum x2 is of the opposite sign to x1");
  if (!std::isfinite(value)) return fail(reason::no_oscillation, "denominator is zero");
  return Measurement::measured(std::string(id), value, "1", prov);
}

}  // namespace

Measurement measure_roll_rate_oscillation_ratio(const Trace& trace,
                                                const OscillationRatioOptions& options) {
  return detail::guarded(metric::roll_rate_oscillation_ratio, "1",
                         [&] { return ratio_impl(trace, options, false); });
}

Measurement measure_bank_oscillation_ratio(const Trace& trace,
                                           const OscillationRatioOptions& options) {
  return detail::guarded(metric::bank_oscillation_ratio, "1",
                         [&] { return ratio_impl(trace, options, true); });
}

}  // namespace fqcheck::measure
