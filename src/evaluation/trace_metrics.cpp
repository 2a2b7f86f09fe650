#include "fqcheck/evaluation/trace_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "fqcheck/core/units.hpp"
#include "fqcheck/measure/dutch_roll.hpp"
#include "fqcheck/measure/large_input.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/measure/oscillation_ratio.hpp"
#include "fqcheck/measure/phase.hpp"
#include "fqcheck/measure/roll_mode.hpp"
#include "fqcheck/measure/settling.hpp"
#include "fqcheck/measure/sideslip_excursion.hpp"
#include "fqcheck/measure/spiral.hpp"

namespace fqcheck::evaluation {

namespace mm = fqcheck::measure;
using criteria::MetricQuery;
using mm::Measurement;

ManeuverTiming maneuver_timing(const ManeuverSpec& s, double input_removed_s) {
  ManeuverTiming t;
  t.input_start_s = s.start_s;
  switch (s.kind) {
    case ManeuverKind::rudder_doublet:
    case ManeuverKind::aileron_doublet:
      t.input_end_s = s.start_s + s.hold_s + s.second_hold_s;
      break;
    case ManeuverKind::rudder_pulse:
    case ManeuverKind::aileron_pulse:
      t.input_end_s = s.start_s + s.hold_s;
      break;
    case ManeuverKind::rudder_step:
    case ManeuverKind::aileron_step:
      t.input_end_s = std::isfinite(input_removed_s) ? input_removed_s
                      : std::isfinite(s.hold_s)      ? s.start_s + s.hold_s
                                                     : std::numeric_limits<double>::quiet_NaN();
      break;
    case ManeuverKind::bank_release:
      t.input_end_s = s.start_s;
      break;
  }
  return t;
}

TraceMetricSource::TraceMetricSource(const Trace& trace, ManeuverSpec spec, ManeuverTiming timing,
                                     MeasurementContext context)
    : trace_(trace), spec_(std::move(spec)), timing_(timing), context_(std::move(context)) {}

Measurement TraceMetricSource::measure(const MetricQuery& q) {
  for (const auto& [k, v] : cache_) {
    if (k == q) return v;
  }
  Measurement m = compute(q);
  cache_.emplace_back(q, m);
  taken_.push_back(m);
  return m;
}

namespace {
void note_context(Measurement& m, const char* what, const std::optional<ContextValue>& v) {
  if (v)
    m.provenance.notes.push_back(fmt::format("{} = {:.6g} from {}", what, v->value, v->source));
}
std::optional<double> value_of(const std::optional<ContextValue>& v) {
  return v ? std::optional<double>(v->value) : std::nullopt;
}
// zeta_d omega_nd from the context's T_d and zeta_d (omega_d = 2 pi / T_d).
std::optional<double> decay_rate_of(const MeasurementContext& c) {
  if (!c.dutch_roll_period_s || !c.dutch_roll_damping_ratio) return std::nullopt;
  const double z = c.dutch_roll_damping_ratio->value;
  if (!(z > -1.0 && z < 1.0) || !(c.dutch_roll_period_s->value > 0.0)) return std::nullopt;
  return z * (2.0 * pi / c.dutch_roll_period_s->value) / std::sqrt(1.0 - z * z);
}
mm::RollDirection direction_of(const ManeuverSpec& s) {
  return s.magnitude_deg < 0.0 ? mm::RollDirection::left : mm::RollDirection::right;
}
}  // namespace

Measurement TraceMetricSource::compute(const MetricQuery& q) {
  namespace id = mm::metric;
  const auto& metric = q.metric;
  const auto info = mm::find_metric(metric);
  const std::string unit = info ? std::string(info->unit) : "1";
  const double t0 = timing_.input_start_s;
  const double t_end = timing_.input_end_s;
  const auto dir = direction_of(spec_);

  if (metric == id::dutch_roll_damping_ratio || metric == id::dutch_roll_natural_frequency ||
      metric == id::dutch_roll_damping_frequency_product || metric == id::dutch_roll_period) {
    // fqcheck's reading of Ch. III (docs/measurements.md, "Dutch roll in a check"): peaks
    // numbered from the input end (No. 1 = first extremum after it, the thesis's rule), the
    // smallest-peak threshold relative to the whole free response, TPR from peak-to-peak
    // swings; pairs starting less than two roll-mode time constants after the input end are
    // listed but not used for the least favourable values (the roll subsidence still moves
    // those extrema), unless no later pair exists. A well-damped oscillation may leave too
    // few extrema for swings: then the thesis's deviations about zero (eq 3-1). The
    // provenance says which rung was used.
    const double end = std::isfinite(t_end) ? t_end : t0;
    struct Rung {
      double skip_before_s;
      mm::TprAmplitude amplitude;
      const char* description;
    };
    const double skip = context_.roll_mode_time_constant_s
                            ? end + 2.0 * context_.roll_mode_time_constant_s->value
                            : -std::numeric_limits<double>::infinity();
    const std::vector<Rung> ladder = {
        {skip, mm::TprAmplitude::peak_to_peak_swing,
         context_.roll_mode_time_constant_s
             ? "peak-to-peak swings, pairs from the input end + 2 tau_R"
             : "peak-to-peak swings from the input end"},
        {-std::numeric_limits<double>::infinity(), mm::TprAmplitude::deviation_from_reference,
         "deviations about zero from the input end (eq 3-1)"}};
    mm::DutchRollResult r;
    std::string tried;
    // Recorded data (analyze_recorded marks every maneuver window with "segment"): the
    // noise-aware reading (measure/dutch_roll.hpp) with the trim segment before the input
    // start; its value carries an uncertainty. Simulated traces keep the ladder below.
    const bool recorded = trace_.metadata().count("segment") > 0;
    if (recorded) {
      mm::DutchRollOptions o;
      o.noise_aware = true;
      o.input_end_s = end;
      o.trim_end_s = t0;
      o.least_favourable_from_s = skip;
      r = mm::measure_dutch_roll(trace_, o);
      for (auto* m :
           {&r.damping_ratio, &r.natural_frequency, &r.damping_frequency_product, &r.period}) {
        m->provenance.notes.push_back(fmt::format(
            "recorded data: noise-aware reading, trim segment before {:.4g} s, extrema after the "
            "input end {:.4g} s",
            t0, end));
        note_context(*m, "tau_R", context_.roll_mode_time_constant_s);
      }
    }
    for (const auto& rung : ladder) {
      if (recorded) break;
      mm::DutchRollOptions o;
      o.input_end_s = end;
      o.least_favourable_from_s = rung.skip_before_s;
      o.amplitude = rung.amplitude;
      r = mm::measure_dutch_roll(trace_, o);
      if (r.damping_ratio.ok()) {
        for (auto* m :
             {&r.damping_ratio, &r.natural_frequency, &r.damping_frequency_product, &r.period}) {
          m->provenance.notes.push_back(fmt::format(
              "evaluated with {} (extrema before the input end {:.4g} s discounted){}",
              rung.description, end, tried.empty() ? "" : "; not enough extrema for: " + tried));
          note_context(*m, "tau_R", context_.roll_mode_time_constant_s);
        }
        break;
      }
      tried += (tried.empty() ? "" : ", ") + std::string(rung.description);
    }
    if (metric == id::dutch_roll_damping_ratio) return r.damping_ratio;
    if (metric == id::dutch_roll_natural_frequency) return r.natural_frequency;
    if (metric == id::dutch_roll_damping_frequency_product) return r.damping_frequency_product;
    return r.period;
  }
  if (metric == id::time_to_steady_state) {
    mm::TimeToSteadyStateOptions o;
    o.time_origin_s = std::isfinite(t_end) ? t_end : t0;
    return mm::measure_time_to_steady_state(trace_, o);
  }
  if (metric == id::max_rudder_deflection || metric == id::max_augmentation_rudder_deflection) {
    const auto r = mm::measure_max_control_deflection(trace_, {});
    return metric == id::max_rudder_deflection ? r.rudder : r.augmentation;
  }
  if (metric == id::roll_mode_time_constant) {
    mm::RollModeOptions o;
    if (std::isfinite(t_end) && t_end > t0) {
      o.input_removal_s = t_end;
    } else {
      o.form = mm::RollModeForm::rise_after_step;
      o.input_start_s = t0;
    }
    return mm::measure_roll_mode_time_constant(trace_, o);
  }
  if (metric == id::spiral_time_to_double || metric == id::spiral_time_to_half) {
    mm::SpiralOptions o;
    o.release_s = std::isfinite(t_end) ? t_end : t0;
    // the roll subsidence and the Dutch-roll wobble are fitted with the spiral trend
    if (context_.roll_mode_time_constant_s) {
      o.trend_fit_start_delay_s =
          std::max(o.trend_fit_start_delay_s, 2.0 * context_.roll_mode_time_constant_s->value);
      o.roll_mode_time_constant_s = context_.roll_mode_time_constant_s->value;
    }
    o.dutch_roll_period_s = value_of(context_.dutch_roll_period_s);
    o.dutch_roll_decay_rate_1_s = decay_rate_of(context_);
    const auto r = mm::measure_spiral(trace_, o);
    return metric == id::spiral_time_to_double ? r.time_to_double : r.time_to_half;
  }
  if (metric == id::roll_rate_first_minimum_ratio) {
    mm::FirstMinimumOptions o;
    o.input_start_s = t0;
    if (std::isfinite(t_end)) o.input_removal_s = t_end;
    o.direction = dir;
    return mm::measure_roll_rate_first_minimum_ratio(trace_, o);
  }
  if (metric == id::sideslip_at_90deg_bank_change) {
    mm::SideslipAtBankChangeOptions o;
    o.input_start_s = t0;
    o.direction = dir;
    return mm::measure_sideslip_at_bank_change(trace_, o);
  }
  if (metric == id::bank_angle_at_time || metric == id::roll_performance_ratio) {
    if (!q.roll_performance) {
      return Measurement::indeterminate(metric, unit,
                                        "no roll-performance requirement (bank in time) given");
    }
    mm::BankAngleAtTimeOptions o;
    o.input_start_s = t0;
    o.time_after_input_s = q.roll_performance->time_s;
    o.required_bank_change_deg = q.roll_performance->bank_deg;
    o.direction = dir;
    const auto r = mm::measure_bank_angle_at_time(trace_, o);
    return metric == id::bank_angle_at_time ? r.bank_angle_at_time : r.roll_performance_ratio;
  }
  if (metric == id::roll_rate_oscillation_ratio || metric == id::bank_oscillation_ratio) {
    mm::OscillationRatioOptions o;
    o.input_start_s = t0;
    o.extrema.parabola_half_width_s = context_.peak_fit_half_width_s;
    o.damping_ratio = value_of(context_.dutch_roll_damping_ratio);
    o.dutch_roll_period_s = value_of(context_.dutch_roll_period_s);
    o.direction = dir;
    auto m = metric == id::roll_rate_oscillation_ratio
                 ? mm::measure_roll_rate_oscillation_ratio(trace_, o)
                 : mm::measure_bank_oscillation_ratio(trace_, o);
    note_context(m, "zeta_d (formula choice)", context_.dutch_roll_damping_ratio);
    return m;
  }
  if (metric == id::sideslip_phase || metric == id::roll_rate_sideslip_phase) {
    mm::PhaseOptions o;
    o.input_start_s = t0;
    o.extrema.parabola_half_width_s = context_.peak_fit_half_width_s;
    o.dutch_roll_period_s = value_of(context_.dutch_roll_period_s);
    o.roll_mode_time_constant_s = value_of(context_.roll_mode_time_constant_s);
    o.remove_roll_subsidence_from_p = true;
    o.dutch_roll_decay_rate_1_s = decay_rate_of(context_);
    o.direction = dir;
    // A step that is taken off: the phase fit ends at its removal (phase.hpp), after which
    // the response is another one. Not for a pulse: its free response after the input is the
    // response 3.3.2.3 grades.
    const bool step =
        spec_.kind == ManeuverKind::aileron_step || spec_.kind == ManeuverKind::rudder_step;
    if (step && std::isfinite(t_end) && t_end > t0) o.window_end_s = t_end;
    auto m = metric == id::sideslip_phase ? mm::measure_sideslip_phase(trace_, o)
                                          : mm::measure_roll_rate_sideslip_phase(trace_, o);
    note_context(m, "T_d", context_.dutch_roll_period_s);
    note_context(m, "tau_R", context_.roll_mode_time_constant_s);
    return m;
  }
  if (metric == id::sideslip_max_change) {
    mm::SideslipMaxChangeOptions o;
    o.input_start_s = t0;
    o.dutch_roll_period_s = value_of(context_.dutch_roll_period_s);
    o.direction = dir;
    auto m = mm::measure_sideslip_max_change(trace_, o);
    note_context(m, "T_d (window max(2 s, T_d/2))", context_.dutch_roll_period_s);
    return m;
  }
  if (metric == id::small_input_bank_change) {
    mm::SmallInputBankChangeOptions o;
    o.input_start_s = t0;
    o.dutch_roll_period_s = value_of(context_.dutch_roll_period_s);
    o.direction = dir;
    // The window is the criteria's (applicability window_dutch_roll_periods /
    // window_minimum_s); without one, 8785C 3.3.2.2.1's 1.7 T_d.
    if (q.bank_change_window) {
      o.window_dutch_roll_periods = q.bank_change_window->dutch_roll_periods;
      o.window_minimum_s = q.bank_change_window->minimum_s;
    }
    auto m = mm::measure_small_input_bank_change(trace_, o);
    if (o.window_dutch_roll_periods > 0.0) note_context(m, "T_d", context_.dutch_roll_period_s);
    return m;
  }
  return Measurement::indeterminate(
      metric, unit,
      fmt::format("metric '{}' is not measured on a {} maneuver trace", metric,
                  maneuver_kind_name(spec_.kind)));
}

ContextValue representative_dutch_roll_period(const Measurement& period,
                                              const std::string& source) {
  // The noise-aware reading already is a fit over every usable extremum.
  if (period.has_uncertainty()) {
    return {period.value,
            fmt::format("{} (fitted period, +- {:.3g} s)", source, period.uncertainty)};
  }
  for (const auto& t : period.provenance.tables) {
    if (t.name != "peak pairs") continue;
    std::size_t col = t.columns.size(), half = t.columns.size();
    for (std::size_t i = 0; i < t.columns.size(); ++i) {
      if (t.columns[i] == "period_s") col = i;
      if (t.columns[i] == "half_period_estimate") half = i;
    }
    if (col == t.columns.size()) break;
    double sum = 0.0;
    std::size_t n = 0;
    for (const auto& row : t.rows) {
      if (half < row.size() && row[half] != 0.0) continue;
      if (col < row.size() && std::isfinite(row[col])) {
        sum += row[col];
        ++n;
      }
    }
    if (n > 0) {
      return {sum / static_cast<double>(n),
              fmt::format("{} (mean period of {} peak pair(s))", source, n)};
    }
  }
  return {period.value, source};
}

void add_trace_context(MeasurementContext& ctx, const std::vector<Measurement>& taken,
                       const std::string& maneuver_id) {
  const std::string src = "trace: " + maneuver_id;
  for (const auto& x : taken) {
    if (!x.ok() || !std::isfinite(x.value)) continue;
    if (x.metric == mm::metric::dutch_roll_period && !ctx.dutch_roll_period_s) {
      ctx.dutch_roll_period_s = representative_dutch_roll_period(x, src);
    }
    if (x.metric == mm::metric::dutch_roll_damping_ratio && !ctx.dutch_roll_damping_ratio) {
      ctx.dutch_roll_damping_ratio = ContextValue{x.value, src};
    }
    if (x.metric == mm::metric::roll_mode_time_constant && !ctx.roll_mode_time_constant_s) {
      ctx.roll_mode_time_constant_s = ContextValue{x.value, src};
    }
  }
}

Measurement UnavailableMetricSource::measure(const MetricQuery& q) {
  const auto info = mm::find_metric(q.metric);
  auto m = Measurement::indeterminate(q.metric, info ? std::string(info->unit) : "1",
                                      "maneuver not usable: " + reason_);
  taken_.push_back(m);
  return m;
}

void FixedMetricSource::set(Measurement m) {
  values_[m.metric] = std::move(m);
}

Measurement FixedMetricSource::measure(const MetricQuery& q) {
  if (auto it = values_.find(q.metric); it != values_.end()) return it->second;
  const auto info = mm::find_metric(q.metric);
  return Measurement::indeterminate(q.metric, info ? std::string(info->unit) : "1",
                                    "not available at configuration level");
}

std::vector<MetricQuery> standard_queries(ManeuverPurpose purpose,
                                          std::optional<criteria::RollPerformanceRequirement> rp) {
  namespace id = mm::metric;
  auto q = [](std::string_view m) {
    return MetricQuery{std::string(m), std::nullopt, std::nullopt};
  };
  auto k = [&](std::string_view m) { return MetricQuery{std::string(m), rp, std::nullopt}; };
  switch (purpose) {
    case ManeuverPurpose::dutch_roll:
      return {q(id::dutch_roll_damping_ratio),
              q(id::dutch_roll_natural_frequency),
              q(id::dutch_roll_damping_frequency_product),
              q(id::dutch_roll_period),
              q(id::time_to_steady_state),
              q(id::max_rudder_deflection),
              q(id::max_augmentation_rudder_deflection)};
    case ManeuverPurpose::roll_mode:
      return {q(id::roll_mode_time_constant)};
    case ManeuverPurpose::spiral:
      return {q(id::spiral_time_to_double), q(id::spiral_time_to_half)};
    case ManeuverPurpose::large_roll:
      return {q(id::roll_rate_first_minimum_ratio), k(id::bank_angle_at_time),
              k(id::roll_performance_ratio),        q(id::sideslip_at_90deg_bank_change),
              q(id::max_rudder_deflection),         q(id::max_augmentation_rudder_deflection)};
    case ManeuverPurpose::small_roll:
      return {q(id::roll_rate_oscillation_ratio),
              q(id::sideslip_phase),
              q(id::roll_rate_sideslip_phase),
              k(id::bank_angle_at_time),
              k(id::roll_performance_ratio),
              q(id::sideslip_max_change),
              {std::string(id::small_input_bank_change), std::nullopt,
               criteria::BankChangeWindow{1.7, 0.0}},
              q(id::max_rudder_deflection),
              q(id::max_augmentation_rudder_deflection)};
    case ManeuverPurpose::excitation:
    case ManeuverPurpose::custom:
      return {q(id::max_rudder_deflection), q(id::max_augmentation_rudder_deflection)};
  }
  return {};
}

}  // namespace fqcheck::evaluation
