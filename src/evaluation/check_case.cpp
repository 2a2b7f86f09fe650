#include "fqcheck/evaluation/check_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "fqcheck/evaluation/model_cross_check.hpp"
#include "fqcheck/evaluation/model_metrics.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/measure/preconditions.hpp"

namespace fqcheck::evaluation {

namespace mm = fqcheck::measure;

bool CheckResult::gated_pass() const {
  for (const auto& c : cases) {
    for (const auto& cond : c.conditions) {
      for (const auto& cfg : cond.configurations) {
        if (!cfg.gated) continue;
        for (const auto& v : cfg.verdicts) {
          if (!v.aggregate || v.waiver) continue;
          if (v.status == criteria::VerdictStatus::fail ||
              v.status == criteria::VerdictStatus::indeterminate) {
            return false;
          }
        }
      }
    }
  }
  return true;
}

std::size_t CheckResult::gated_model_disagreements() const {
  std::size_t n = 0;
  for (const auto& c : cases)
    for (const auto& cond : c.conditions)
      for (const auto& cfg : cond.configurations)
        if (cfg.gated)
          for (const auto& v : cfg.verdicts)
            n += v.aggregate && !v.waiver && v.model_disagreement ? 1 : 0;
  return n;
}

std::optional<criteria::RollPerformanceRequirement> roll_performance_for(
    const criteria::Criteria& cr, AircraftClass c, FlightPhaseCategory cat, int level,
    std::optional<std::string> flight_phase, std::optional<SpeedRange> speed_range) {
  criteria::Conditions at;
  at.level = level;
  at.aircraft_class = c;
  at.category = cat;
  at.flight_phase = std::move(flight_phase);
  at.speed_range = speed_range;
  if (const auto* row = criteria::select_roll_performance(cr.roll_performance, at)) {
    return criteria::RollPerformanceRequirement{row->bank_deg, row->time_s};
  }
  return std::nullopt;
}

namespace {

// T_d, zeta_d, tau_R still missing in `ctx`: from the eigenvalues.
void complete_from_model(MeasurementContext& ctx, const modal::ModalAnalysis& modes) {
  if (const auto* dr = modal::find_mode(modes, modal::ModeKind::dutch_roll)) {
    if (!ctx.dutch_roll_period_s && dr->period_s) {
      ctx.dutch_roll_period_s = ContextValue{*dr->period_s, "eigenvalue of the Dutch-roll mode"};
    }
    if (!ctx.dutch_roll_damping_ratio && dr->damping_ratio) {
      ctx.dutch_roll_damping_ratio =
          ContextValue{*dr->damping_ratio, "eigenvalue of the Dutch-roll mode"};
    }
  }
  if (const auto* roll = modal::find_mode(modes, modal::ModeKind::roll)) {
    if (!ctx.roll_mode_time_constant_s && roll->time_constant_s) {
      ctx.roll_mode_time_constant_s =
          ContextValue{*roll->time_constant_s, "eigenvalue of the roll mode"};
    }
  }
}

mm::Measurement phi_beta_measurement(const modal::ModalAnalysis& modes) {
  const auto* dr = modal::find_mode(modes, modal::ModeKind::dutch_roll);
  if (!dr || !dr->phi_to_beta_ratio) {
    return mm::Measurement::indeterminate(std::string(mm::metric::dutch_roll_bank_sideslip_ratio),
                                          "1", "no Dutch-roll mode identified in the model");
  }
  mm::Provenance p;
  p.definition = "|v_phi| / |v_beta| of the Dutch-roll right eigenvector (both in rad)";
  p.source = "MIL-F-8785C 6.2.6 (|phi/beta|_d), 3.3.1.1";
  p.parameters = {{"natural_frequency_rad_s", dr->natural_frequency_rad_s},
                  {"eigenvalue_re_per_s", dr->real_part_per_s},
                  {"eigenvalue_im_rad_s", dr->imaginary_part_rad_s}};
  return mm::Measurement::measured(std::string(mm::metric::dutch_roll_bank_sideslip_ratio),
                                   *dr->phi_to_beta_ratio, "1", std::move(p));
}

// A mode whose divergence is beyond what any time-history requirement is defined for:
// doubling faster than 4 s (8785C Table VIII Level 3 for the spiral, the fastest divergence
// the lateral-directional requirements tolerate). The Dutch roll and the spiral are graded by
// their own requirements (3.3.1.1, 3.3.1.3) however unstable; readings on a response that
// doubles in under 4 s (a trace that is NaN after 21 s) are not readings of the requirements'
// maneuvers and must never pass.
std::optional<std::string> beyond_scope_divergence(const modal::ModalAnalysis& modes) {
  constexpr double kFastestToleratedDoubling_s = 4.0;
  for (const auto& m : modes.modes) {
    if (!(m.real_part_per_s > 0.0)) continue;
    const double t2 = std::log(2.0) / m.real_part_per_s;
    if (t2 < kFastestToleratedDoubling_s) {
      return fmt::format(
          "{}: the linear model has a {} mode lambda = {:.4g}{} 1/s that doubles in {:.3g} s "
          "(faster than the {} s of 8785C Table VIII Level 3): the response diverges and no "
          "time-history reading of it is graded",
          measure::reason::divergent_response, modal::mode_kind_name(m.kind), m.real_part_per_s,
          m.oscillatory ? fmt::format(" +- j{:.4g}", m.imaginary_part_rad_s) : std::string(), t2,
          kFastestToleratedDoubling_s);
    }
  }
  return std::nullopt;
}

}  // namespace

void mark_model_disagreements(ConfigurationResult& cfg) {
  auto disagreements_for = [&](const criteria::Verdict& v) {
    std::vector<const CrossCheck*> out;
    for (const auto& mr : cfg.maneuvers) {
      const bool modal = v.governing_maneuver_id == criteria::kLinearModelManeuverId ||
                         v.governing_maneuver_id == kEquivalentSystemManeuverId;
      if (!modal && mr.spec.id != v.governing_maneuver_id) continue;
      for (const auto& c : mr.cross_checks) {
        if (c.outcome != CrossCheckOutcome::disagree) continue;
        for (const auto& m : v.measurements) {
          if (m.metric == c.metric) {
            out.push_back(&c);
            break;
          }
        }
      }
    }
    return out;
  };
  for (auto& v : cfg.verdicts) {
    for (const auto* c : disagreements_for(v)) {
      v.model_disagreement = true;
      v.notes.push_back(
          fmt::format("model cross-check disagrees: {} on {} reads {} ({}), the {} gives {}{} "
                      "(tolerance {}){}",
                      c->metric, c->maneuver_id, fmt::format("{:.4g}", c->reading),
                      c->reading_status, c->counterpart, fmt::format("{:.4g}", c->model),
                      c->model_low != c->model_high
                          ? fmt::format(" (range {:.4g}...{:.4g})", c->model_low, c->model_high)
                          : std::string(),
                      c->tolerance, c->note.empty() ? "" : "; " + c->note));
    }
  }
}

ManeuverSpec record_for_modes(const ManeuverSpec& spec, const modal::ModalAnalysis& modes) {
  ManeuverSpec out = spec;
  if (spec.purpose != ManeuverPurpose::spiral || !modes.spiral) return out;
  const auto& s = modes.modes[*modes.spiral];
  if (!(std::abs(s.real_part_per_s) > 0.0)) return out;
  // The spiral trend is fitted after the faster modes have decayed; its sign and slope need
  // a record of the order of the spiral's own time constant. Two time constants after the
  // release, at most kMaxSpiralRecord_s.
  constexpr double kMaxSpiralRecord_s = 600.0;
  const double wanted = spec.start_s + 2.0 / std::abs(s.real_part_per_s);
  const double extended = std::min(std::max(spec.duration_s, wanted), kMaxSpiralRecord_s);
  if (extended > spec.duration_s) {
    out.duration_s = extended;
    out.note += fmt::format(
        "{}record extended from {:.4g} s to {:.4g} s: two time constants of the spiral root "
        "{:.4g} 1/s (at most {:.4g} s)",
        out.note.empty() ? "" : "; ", spec.duration_s, extended, s.real_part_per_s,
        kMaxSpiralRecord_s);
  }
  return out;
}

void measure_and_grade(ConfigurationResult& cfg, const MeasurementContext& first_pass,
                       const std::function<void(MeasurementContext&)>& complete,
                       const SourceFactory& make_source,
                       std::optional<criteria::RollPerformanceRequirement> rp,
                       const criteria::Criteria* cr, const criteria::GradingContext& grading,
                       criteria::MetricSource* condition_source,
                       criteria::MetricSource* model_source) {
  auto& maneuvers = cfg.maneuvers;
  std::vector<std::unique_ptr<ManeuverMetricSource>> sources(maneuvers.size());
  auto measure_standard = [&](std::size_t i, const MeasurementContext& ctx) {
    sources[i] = make_source(i, ctx);
    for (const auto& q : standard_queries(maneuvers[i].spec.purpose, rp)) {
      (void)sources[i]->measure(q);
    }
  };
  auto in_first_pass = [&](std::size_t i) {
    const auto p = maneuvers[i].spec.purpose;
    return p == ManeuverPurpose::dutch_roll || p == ManeuverPurpose::roll_mode;
  };
  for (std::size_t i = 0; i < maneuvers.size(); ++i) {
    if (in_first_pass(i)) measure_standard(i, first_pass);
  }
  MeasurementContext ctx;
  for (std::size_t i = 0; i < maneuvers.size(); ++i) {
    if (in_first_pass(i)) add_trace_context(ctx, sources[i]->taken(), maneuvers[i].spec.id);
  }
  if (complete) complete(ctx);
  cfg.context = ctx;
  for (std::size_t i = 0; i < maneuvers.size(); ++i) {
    if (!in_first_pass(i)) measure_standard(i, ctx);
  }
  if (cr) {
    std::vector<criteria::ManeuverInput> inputs;
    for (std::size_t i = 0; i < maneuvers.size(); ++i) {
      inputs.push_back({maneuvers[i].spec, sources[i].get()});
    }
    cfg.verdicts = criteria::grade(*cr, grading, inputs, condition_source, model_source);
  }
  for (std::size_t i = 0; i < maneuvers.size(); ++i)
    maneuvers[i].measurements = sources[i]->taken();
}

ManeuverSpec size_for_airplane(const ManeuverSpec& spec, const modal::ModalAnalysis& modes,
                               const CaseFile& c, std::string_view condition_id,
                               std::string_view configuration_id) {
  if (!spec.sized_to_airplane()) return spec;
  ManeuverSpec out = spec;
  std::vector<std::string> chosen;
  auto refuse = [&](std::string_view key, const std::string& why) {
    throw InputError(
        {c.path, 0, 0, fmt::format("test_plan.{}.{}", spec.id, key)},
        fmt::format("condition '{}', configuration '{}': {}", condition_id, configuration_id, why));
  };
  if (!std::isnan(spec.magnitude_fraction_of_travel)) {
    const bool aileron = control_axis(spec.kind) == ControlAxis::aileron;
    const auto travel = aileron ? c.aileron_travel_deg : c.rudder_travel_deg;
    if (!travel) {
      refuse("magnitude_fraction_of_travel",
             fmt::format("the case gives no [aircraft] {}_travel_deg",
                         aileron ? "aileron" : "rudder"));
    }
    out.magnitude_deg = spec.magnitude_fraction_of_travel * *travel;
    chosen.push_back(fmt::format("magnitude {:.4g} deg = {:g} x the {} travel of {:g} deg",
                                 out.magnitude_deg, spec.magnitude_fraction_of_travel,
                                 aileron ? "aileron" : "rudder", *travel));
  }
  if (!std::isnan(spec.hold_roll_time_constants)) {
    const auto* roll = modal::find_mode(modes, modal::ModeKind::roll);
    if (!roll || roll->oscillatory || !(roll->real_part_per_s < 0.0)) {
      refuse("hold_roll_time_constants",
             "the linear model has no stable real roll-mode root to size the pulse by");
    }
    const double tau_r = -1.0 / roll->real_part_per_s;
    out.hold_s = std::min(spec.hold_roll_time_constants * tau_r, kMaxManeuverTime_s);
    chosen.push_back(fmt::format("hold {:.4g} s = {:g} tau_R (tau_R = {:.4g} s, roll root)",
                                 out.hold_s, spec.hold_roll_time_constants, tau_r));
  }
  if (!std::isnan(spec.duration_dutch_roll_periods)) {
    const auto* dr = modal::find_mode(modes, modal::ModeKind::dutch_roll);
    double input_end = out.start_s;
    switch (out.kind) {
      case ManeuverKind::rudder_doublet:
      case ManeuverKind::aileron_doublet:
        input_end += out.hold_s + out.second_hold_s;
        break;
      case ManeuverKind::rudder_pulse:
      case ManeuverKind::aileron_pulse:
        input_end += out.hold_s;
        break;
      default:
        break;  // a held or stop-rule step, a release: from the start
    }
    if (dr && dr->period_s && *dr->period_s > 0.0) {
      const double wanted = input_end + spec.duration_dutch_roll_periods * *dr->period_s;
      out.duration_s = std::min(std::max(spec.duration_s, wanted), kMaxManeuverTime_s);
      chosen.push_back(fmt::format(
          "record {:.4g} s = max({:g} s, end of input {:.4g} s + {:g} T_d, T_d = {:.4g} s of the "
          "Dutch-roll pair){}",
          out.duration_s, spec.duration_s, input_end, spec.duration_dutch_roll_periods,
          *dr->period_s, wanted > kMaxManeuverTime_s ? " (capped)" : ""));
    } else if (spec.duration_s > spec.start_s) {
      chosen.push_back(fmt::format(
          "record {:g} s: the linear model has no oscillatory Dutch-roll pair to size it by",
          spec.duration_s));
    } else {
      refuse("duration_dutch_roll_periods",
             "the linear model has no oscillatory Dutch-roll pair to size the record by, and "
             "the entry gives no duration_s");
    }
  }
  std::string joined;
  for (const auto& x : chosen) joined += (joined.empty() ? "" : "; ") + x;
  out.note += (out.note.empty() ? "sized to the airplane: " : "; sized to the airplane: ") + joined;
  return out;
}

const Waiver* find_waiver(const CaseFile& c, const criteria::Verdict& v,
                          std::string_view condition_id, std::string_view configuration_id) {
  for (const auto& w : c.waivers) {
    if (w.applies_to(v.requirement_id, v.paragraph, condition_id, configuration_id)) return &w;
  }
  return nullptr;
}

void check_waivers(const CaseFile& c, const criteria::Criteria& cr) {
  for (const auto& w : c.waivers) {
    const bool known = std::any_of(
        cr.requirements.begin(), cr.requirements.end(),
        [&](const auto& q) { return q.id == w.requirement || q.paragraph == w.requirement; });
    if (!known) {
      std::string names;
      for (const auto& q : cr.requirements) names += (names.empty() ? "" : ", ") + q.paragraph;
      auto where = w.where;
      where.key += ".requirement";
      throw InputError(where, fmt::format("'{}' is not a requirement of {} (paragraphs: {})",
                                          w.requirement, cr.spec, names));
    }
  }
}

namespace {
// basis = equivalent_system on a simulated airplane: the linear model's modes, as basis =
// modes (criteria/criteria.hpp); the copy is made only when a requirement names it.
const criteria::Criteria& resolve_equivalent_system_basis(const criteria::Criteria& cr,
                                                          std::optional<criteria::Criteria>& copy) {
  const bool any = std::any_of(cr.requirements.begin(), cr.requirements.end(), [](const auto& q) {
    return q.basis == criteria::GradingBasis::equivalent_system;
  });
  if (!any) return cr;
  copy = cr;
  for (auto& q : copy->requirements)
    if (q.basis == criteria::GradingBasis::equivalent_system)
      q.basis = criteria::GradingBasis::modes;
  return *copy;
}
}  // namespace

CaseResult check_case(const CaseFile& c, const criteria::Criteria& criteria_as_given,
                      const CheckOptions& opt) {
  std::optional<criteria::Criteria> resolved;
  const criteria::Criteria& cr = resolve_equivalent_system_basis(criteria_as_given, resolved);
  CaseResult out;
  out.case_file = c;
  const auto& plan = c.test_plan ? *c.test_plan : cr.test_plan;
  check_waivers(c, cr);
  auto in_scope = [](const std::vector<std::string>& scope, const std::string& id) {
    return scope.empty() || std::find(scope.begin(), scope.end(), id) != scope.end();
  };
  for (const auto& cond : c.conditions) {
    if (!in_scope(opt.conditions, cond.condition.id)) continue;
    ConditionResult cres;
    cres.condition = cond.condition;
    criteria::GradingContext gctx;
    gctx.aircraft_class = c.aircraft_class;
    gctx.category = cond.condition.category;
    if (!cond.condition.flight_phase.empty()) gctx.flight_phase = cond.condition.flight_phase;
    gctx.speed_range = cond.condition.speed_range;
    gctx.level = opt.level;
    const auto rp = roll_performance_for(cr, c.aircraft_class, cond.condition.category, opt.level,
                                         gctx.flight_phase, gctx.speed_range);
    for (const auto& cfg : c.configurations) {
      if (!in_scope(opt.configurations, cfg.id)) continue;
      ConfigurationResult r;
      r.id = cfg.id;
      r.name = cfg.name;
      r.gated =
          opt.gate.empty() || std::find(opt.gate.begin(), opt.gate.end(), cfg.id) != opt.gate.end();
      const auto system = build_system(c, cond.condition.id, cfg.id, opt.parameter_overrides);
      const StateSpace linear = system.linear();
      r.modes = modal::analyze_modes(linear);
      // 1. Simulate and take the standard measurements of each maneuver (doublet and pulse
      //    first: they supply T_d, zeta_d, tau_R to the others).
      for (const auto& m : plan) {
        ManeuverResult mr;
        mr.spec =
            record_for_modes(size_for_airplane(m, r.modes, c, cond.condition.id, cfg.id), r.modes);
        mr.simulation = simulate(system, mr.spec, opt.simulation);
        mr.timing = maneuver_timing(mr.spec, mr.simulation.input_removed_s);
        r.maneuvers.push_back(std::move(mr));
      }
      FixedMetricSource condition_source;
      condition_source.set(phi_beta_measurement(r.modes));
      const auto& modes = r.modes;
      MeasurementContext from_model;
      complete_from_model(from_model, modes);
      ModelMetricSource model_source(r.modes, linear);
      const auto divergence = beyond_scope_divergence(r.modes);
      measure_and_grade(
          r, from_model, [&](MeasurementContext& ctx) { complete_from_model(ctx, modes); },
          [&](std::size_t i,
              const MeasurementContext& ctx) -> std::unique_ptr<ManeuverMetricSource> {
            const auto& mr = r.maneuvers[i];
            if (divergence) return std::make_unique<UnavailableMetricSource>(*divergence);
            return std::make_unique<TraceMetricSource>(mr.simulation.trace, mr.spec, mr.timing,
                                                       ctx);
          },
          rp, &cr, gctx, &condition_source, &model_source);
      for (auto& mr : r.maneuvers) {
        mr.cross_checks = cross_check_readings(mr.simulation.trace, mr.spec, mr.timing,
                                               mr.simulation.clipped, mr.measurements, r.modes);
      }
      mark_model_disagreements(r);
      for (auto& v : r.verdicts) {
        if (const auto* w = find_waiver(c, v, cond.condition.id, cfg.id)) {
          v.waiver = *w;
          v.notes.push_back(
              fmt::format("waived: {} ({}); the verdict stays {} and is left out "
                          "of the gate",
                          w->reason, w->reference, criteria::verdict_status_name(v.status)));
        }
      }
      cres.configurations.push_back(std::move(r));
    }
    out.conditions.push_back(std::move(cres));
  }
  return out;
}

}  // namespace fqcheck::evaluation
