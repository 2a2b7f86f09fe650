#include "fqcheck/criteria/engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/measure/preconditions.hpp"

namespace fqcheck::criteria {
namespace {
using measure::Measurement;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::string_view kRollPerformanceMetric = "roll_performance_ratio";

std::string registry_unit(const std::string& metric) {
  const auto info = measure::find_metric(metric);
  return info ? std::string(info->unit) : std::string();
}

std::string num(double v) {
  return fmt::format("{:.4g}", v);
}

// One cache per source over a grade() call: each distinct query is asked at most once.
class Cache {
 public:
  explicit Cache(MetricSource* source, std::string null_reason)
      : source_(source), null_reason_(std::move(null_reason)) {}
  bool available() const { return source_ != nullptr; }
  const Measurement& get(const MetricQuery& q) {
    for (const auto& [k, m] : done_) {
      if (k == q) return m;
    }
    Measurement m =
        source_ ? source_->measure(q)
                : Measurement::indeterminate(q.metric, registry_unit(q.metric), null_reason_);
    if (m.metric.empty()) m.metric = q.metric;
    if (m.ok() && std::isnan(m.value)) {
      m = Measurement::indeterminate(q.metric, m.unit, "the source returned NaN as measured",
                                     m.provenance);
    }
    done_.emplace_back(q, std::move(m));
    return done_.back().second;
  }

 private:
  MetricSource* source_;
  std::string null_reason_;
  std::deque<std::pair<MetricQuery, Measurement>> done_;  // stable references
};

struct LevelResult {
  VerdictStatus status = VerdictStatus::indeterminate;
  bool no_limit = false;
  std::string metric, unit;
  double value = kNaN, limit = kNaN, margin = kNaN;
  Comparator comparator = Comparator::at_least;
  std::string limit_description;
  std::vector<Check> checks;
  std::vector<std::string> notes;
  std::string reason;
  double uncertainty = kNaN;
  bool within_uncertainty = false;
};

// Sets check.uncertainty and within_uncertainty (|margin| <= U).
void set_uncertainty(Check& c, double u) {
  if (!(u > 0.0) || !std::isfinite(u)) return;
  c.uncertainty = u;
  c.within_uncertainty = std::isfinite(c.margin) && std::abs(c.margin) <= u;
}

// The status of deciding checks with uncertainties: fail if one fails beyond its
// uncertainty, else within uncertainty if one straddles its limit, else pass / fail nominal.
void grade_with_uncertainty(LevelResult& out) {
  bool clear_fail = false, straddle = false;
  const Check* which = nullptr;
  for (const auto& c : out.checks) {
    if (!c.decides) continue;
    if (!c.passed && !c.within_uncertainty) clear_fail = true;
    if (c.within_uncertainty && !which) {
      straddle = true;
      which = &c;
    }
  }
  if (clear_fail || !straddle) return;
  out.status = VerdictStatus::indeterminate;
  out.within_uncertainty = true;
  out.reason = fmt::format(
      "within uncertainty: {} = {} +- {} {} the limit {} (margin {} inside the uncertainty); "
      "neither a pass nor a fail can be stated",
      which->name, num(which->value), num(which->uncertainty),
      which->passed ? "just meets" : "just misses", num(which->limit), num(which->margin));
}

LevelResult no_limit_result(const Conditions& c, const std::string& what) {
  LevelResult r;
  r.status = VerdictStatus::not_applicable;
  r.no_limit = true;
  r.reason = fmt::format("no {} for {}", what, describe(c));
  return r;
}

LevelResult indeterminate(std::string reason) {
  LevelResult r;
  r.status = VerdictStatus::indeterminate;
  r.reason = std::move(reason);
  return r;
}

class Evaluator {
 public:
  Evaluator(const Criteria& crit, const GradingContext& ctx, const ManeuverSpec& spec,
            Cache& maneuver, Cache& condition, std::vector<Measurement>& used)
      : crit_(crit),
        ctx_(ctx),
        spec_(spec),
        maneuver_(maneuver),
        condition_(condition),
        used_(used) {}

  Conditions conditions(int level) const {
    return Conditions{
        level,       ctx_.aircraft_class, ctx_.category, ctx_.flight_phase, ctx_.speed_range,
        std::nullopt};
  }

  const Measurement& query(Cache& cache, MetricQuery q) {
    const auto& m = cache.get(q);
    const std::pair<const Cache*, MetricQuery> key{&cache, q};
    if (std::find(used_queries_.begin(), used_queries_.end(), key) == used_queries_.end()) {
      used_queries_.push_back(key);
      used_.push_back(m);
    }
    return m;
  }
  const Measurement& query(const std::string& metric) { return query(maneuver_, {metric, {}, {}}); }

  LevelResult evaluate(const Requirement& q, int level) {
    if (const auto* t = std::get_if<ThresholdRule>(&q.rule)) return threshold(*t, level);
    if (const auto* d = std::get_if<DutchRollRule>(&q.rule)) return dutch_roll(*d, level);
    if (const auto* c = std::get_if<CurveRule>(&q.rule)) return curve(*c, level);
    return indeterminate("not graded");
  }

 private:
  // value / k with the roll-performance requirement of this Level; nullopt + reason on error.
  std::optional<double> divide(const std::string& divisor, double value, int level,
                               LevelResult& out) {
    if (divisor != kRollPerformanceMetric) {
      const auto& d = query(divisor);
      if (!d.ok()) {
        out = indeterminate(fmt::format("{} indeterminate: {}", divisor, d.reason));
        return std::nullopt;
      }
      if (!(d.value > 0) || !std::isfinite(d.value)) {
        out = indeterminate(fmt::format("{} = {} is not a positive number", divisor, d.value));
        return std::nullopt;
      }
      return value / d.value;
    }
    const auto c = conditions(level);
    const auto* row = select_roll_performance(crit_.roll_performance, c);
    if (!row) {
      const bool needs_speed =
          !c.speed_range &&
          std::any_of(
              crit_.roll_performance.begin(), crit_.roll_performance.end(),
              [&](const RollPerformanceRow& r) { return matches_ignoring_speed_range(r.when, c); });
      out = indeterminate(
          needs_speed ? fmt::format("k: the roll-performance requirement for {} depends on the "
                                    "speed range (3.3.4.1 / 3.3.4.2); none given",
                                    describe(c))
                      : fmt::format("k: no roll-performance requirement for {}", describe(c)));
      return std::nullopt;
    }
    const auto& k =
        query(maneuver_, {divisor, RollPerformanceRequirement{row->bank_deg, row->time_s}, {}});
    if (!k.ok()) {
      out = indeterminate(fmt::format("k indeterminate: {}", k.reason));
      return std::nullopt;
    }
    if (!(k.value > 0) || !std::isfinite(k.value)) {
      out = indeterminate(
          fmt::format("k = {} is not positive: the ratio to k is undefined", k.value));
      return std::nullopt;
    }
    if (k.value > kMaxPlausibleRollPerformanceRatio) {
      out = indeterminate(fmt::format(
          "k = {} is implausible (more than {} times the required roll performance of {} deg in "
          "{} s: a divergent or wrongly scaled response); the ratio to k is not graded",
          num(k.value), num(kMaxPlausibleRollPerformanceRatio), num(row->bank_deg),
          num(row->time_s)));
      return std::nullopt;
    }
    notes_.push_back(fmt::format("k = {} for a roll performance of {} deg in {} s ({})",
                                 num(k.value), num(row->bank_deg), num(row->time_s), row->source));
    return value / k.value;
  }

  LevelResult threshold(const ThresholdRule& t, int level) {
    notes_.clear();
    auto c = conditions(level);
    const bool any_row = std::any_of(t.limits.begin(), t.limits.end(), [&](const auto& r) {
      for (auto d : {std::optional<SideslipDirection>{}, std::optional(SideslipDirection::adverse),
                     std::optional(SideslipDirection::proverse)}) {
        auto cd = c;
        cd.direction = d;
        if (matches(r.when, cd)) return true;
      }
      return false;
    });
    if (!any_row) return no_limit_result(c, "limit");
    const auto& m = query(t.metric);
    if (!m.ok()) return indeterminate(fmt::format("{} indeterminate: {}", t.metric, m.reason));
    LevelResult out;
    double v = m.value;
    if (t.divide_by) {
      auto d = divide(*t.divide_by, v, level, out);
      if (!d) return out;
      v = *d;
    }
    if (t.by_direction) {
      if (spec_.magnitude_deg == 0.0 || !std::isfinite(spec_.magnitude_deg)) {
        return indeterminate("the roll command's direction is unknown (magnitude 0)");
      }
      const double s = m.value * spec_.magnitude_deg;
      c.direction = s >= 0 ? SideslipDirection::adverse : SideslipDirection::proverse;
      notes_.push_back(fmt::format(
          "{} sideslip: {} = {} {} for a {} roll command ({} = sideslip towards the command)",
          sideslip_direction_name(*c.direction), t.metric, num(m.value), m.unit,
          spec_.magnitude_deg > 0 ? "right" : "left",
          sideslip_direction_name(SideslipDirection::adverse)));
    }
    if (t.absolute_value) v = std::abs(v);
    const auto limit = select_limit(t.limits, t.comparator, c);
    if (!limit) return no_limit_result(c, "limit");
    out.status = satisfies(v, t.comparator, *limit) ? VerdictStatus::pass : VerdictStatus::fail;
    out.metric = t.divide_by ? fmt::format("{} / {}", t.metric, *t.divide_by) : t.metric;
    if (t.absolute_value) out.metric = "|" + out.metric + "|";
    out.unit = t.unit;
    out.value = v;
    out.limit = *limit;
    out.comparator = t.comparator;
    out.margin = signed_margin(v, t.comparator, *limit);
    for (const auto& r : t.limits) {
      if (matches(r.when, c)) {
        out.limit_description += (out.limit_description.empty() ? "" : "; ") + describe(r.when) +
                                 (r.source.empty() ? "" : " (" + r.source + ")");
      }
    }
    out.checks.push_back({out.metric, out.metric, v, t.unit, t.comparator, *limit, out.margin,
                          out.status == VerdictStatus::pass, true});
    if (m.has_uncertainty()) {
      const double u = m.value != 0.0 ? m.uncertainty * std::abs(v / m.value) : m.uncertainty;
      set_uncertainty(out.checks.back(), u);
      out.uncertainty = out.checks.back().uncertainty;
      grade_with_uncertainty(out);
    }
    out.notes = notes_;
    return out;
  }

  LevelResult dutch_roll(const DutchRollRule& d, int level) {
    notes_.clear();
    const auto c = conditions(level);
    const auto lim = select_dutch_roll_limits(d.limits, c);
    if (!lim) return no_limit_result(c, "Dutch-roll limit");
    const auto& zeta = query(d.damping_ratio_metric);
    const auto& omega = query(d.natural_frequency_metric);
    if (!zeta.ok()) {
      return indeterminate(
          fmt::format("{} indeterminate: {}", d.damping_ratio_metric, zeta.reason));
    }
    if (!omega.ok()) {
      return indeterminate(
          fmt::format("{} indeterminate: {}", d.natural_frequency_metric, omega.reason));
    }
    const double z = zeta.value, w = omega.value;
    std::optional<double> zw_min = lim->min_damping_frequency_product_rad_s;
    if (d.increment) {
      const auto coef = select_limit(d.increment->coefficient_rad_s, Comparator::at_least, c);
      if (coef && d.bank_sideslip_ratio_metric) {
        const auto& metric = *d.bank_sideslip_ratio_metric;
        if (!condition_.available()) {
          notes_.push_back(
              fmt::format("not checked: the omega_nd^2 |phi/beta|_d > {} increment of the minimum "
                          "zeta_d omega_nd (3.3.1.1): no configuration-level source of {}",
                          num(d.increment->threshold_rad2_s2), metric));
        } else {
          const auto& ratio = query(condition_, {metric, {}, {}});
          if (!ratio.ok()) {
            notes_.push_back(
                fmt::format("not checked: the omega_nd^2 |phi/beta|_d increment (3.3.1.1): {} "
                            "indeterminate: {}",
                            metric, ratio.reason));
          } else {
            const double x = w * w * std::abs(ratio.value);
            if (x > d.increment->threshold_rad2_s2) {
              const double inc = *coef * (x - d.increment->threshold_rad2_s2);
              zw_min = zw_min.value_or(0.0) + inc;
              notes_.push_back(fmt::format(
                  "omega_nd^2 |phi/beta|_d = {} (rad/s)^2 > {}: minimum zeta_d omega_nd raised "
                  "by {} x ({} - {}) = {} to {} rad/s",
                  num(x), num(d.increment->threshold_rad2_s2), num(*coef), num(x),
                  num(d.increment->threshold_rad2_s2), num(inc), num(*zw_min)));
            } else {
              notes_.push_back(
                  fmt::format("omega_nd^2 |phi/beta|_d = {} (rad/s)^2 <= {}: no increment", num(x),
                              num(d.increment->threshold_rad2_s2)));
            }
          }
        }
      }
    }
    double required = lim->min_damping_ratio;
    std::string required_text = fmt::format("min zeta_d {}", num(lim->min_damping_ratio));
    if (d.governing_damping && zw_min) {
      const double from_product = w > 0 ? *zw_min / w : kInf;
      if (from_product > required) {
        required = from_product;
        required_text =
            fmt::format("min zeta_d omega_nd / omega_nd = {} / {}", num(*zw_min), num(w));
      }
    }
    bool capped = false;
    if (d.cap &&
        std::find(d.cap->classes.begin(), d.cap->classes.end(), ctx_.aircraft_class) !=
            d.cap->classes.end() &&
        required > d.cap->max_required_damping_ratio) {
      capped = true;
      notes_.push_back(fmt::format("governing zeta_d {} capped at {} for Class {} ({})",
                                   num(required), num(d.cap->max_required_damping_ratio),
                                   aircraft_class_name(ctx_.aircraft_class), d.cap->source));
      required = d.cap->max_required_damping_ratio;
      required_text = fmt::format("Class {} cap", aircraft_class_name(ctx_.aircraft_class));
    }
    LevelResult out;
    auto check = [](std::string name, std::string metric, double v, std::string unit, double limit,
                    bool decides) {
      return Check{std::move(name),
                   std::move(metric),
                   v,
                   std::move(unit),
                   Comparator::at_least,
                   limit,
                   signed_margin(v, Comparator::at_least, limit),
                   satisfies(v, Comparator::at_least, limit),
                   decides};
    };
    const bool gov = d.governing_damping;
    out.checks.push_back(check(gov ? "damping ratio (governing)" : "damping ratio",
                               d.damping_ratio_metric, z, "1", required, true));
    out.checks.push_back(check("natural frequency", d.natural_frequency_metric, w, "rad/s",
                               lim->min_natural_frequency_rad_s, true));
    if (gov) {
      out.checks.push_back(check("damping ratio (table minimum)", d.damping_ratio_metric, z, "1",
                                 lim->min_damping_ratio, false));
    }
    if (zw_min) {
      out.checks.push_back(
          check("damping-frequency product", "zeta_d * omega_nd", z * w, "rad/s", *zw_min, !gov));
    }
    if (zeta.has_uncertainty() || omega.has_uncertainty()) {
      const double uz = zeta.has_uncertainty() ? zeta.uncertainty : 0.0;
      const double uw = omega.has_uncertainty() ? omega.uncertainty : 0.0;
      std::size_t k = 0;
      // damping ratio (governing): the limit zw_min / w moves with w
      const double u_required =
          gov && required_text.rfind("min zeta_d omega_nd", 0) == 0 && w > 0 && zw_min
              ? *zw_min * uw / (w * w)
              : 0.0;
      set_uncertainty(out.checks[k++], std::hypot(uz, u_required));
      set_uncertainty(out.checks[k++], uw);
      if (gov) set_uncertainty(out.checks[k++], uz);
      if (zw_min) set_uncertainty(out.checks[k++], std::hypot(w * uz, z * uw));
    }
    bool pass = true;
    for (const auto& ch : out.checks) pass = pass && (ch.passed || !ch.decides);
    // Primary: the first deciding check that fails, else the governing damping check.
    const Check* primary = &out.checks.front();
    for (const auto& ch : out.checks) {
      if (ch.decides && !ch.passed) {
        primary = &ch;
        break;
      }
    }
    if (capped && zw_min && !out.checks.back().passed && out.checks.front().passed) {
      notes_.push_back(
          "zeta_d omega_nd is below its minimum but the capped governing zeta_d is "
          "met");
    }
    out.status = pass ? VerdictStatus::pass : VerdictStatus::fail;
    out.metric = primary->metric;
    out.unit = primary->unit;
    out.value = primary->value;
    out.limit = primary->limit;
    out.comparator = primary->comparator;
    out.margin = primary->margin;
    out.uncertainty = primary->uncertainty;
    out.limit_description =
        fmt::format("governing zeta_d = {} ({}); min omega_nd {} rad/s; {}", num(required),
                    required_text, num(lim->min_natural_frequency_rad_s), lim->source);
    grade_with_uncertainty(out);
    if (out.within_uncertainty) {
      for (const auto& ch : out.checks) {
        if (ch.decides && ch.within_uncertainty) {
          out.metric = ch.metric;
          out.unit = ch.unit;
          out.value = ch.value;
          out.limit = ch.limit;
          out.margin = ch.margin;
          out.uncertainty = ch.uncertainty;
          break;
        }
      }
    }
    out.notes = notes_;
    return out;
  }

  LevelResult curve(const CurveRule& r, int level) {
    notes_.clear();
    const auto c = conditions(level);
    const auto* row = select_curve(r.limits, c);
    if (!row) return no_limit_result(c, "limit curve");
    const Curve& cv = crit_.curves.at(row->curve);
    const auto& m = query(r.metric);
    if (!m.ok()) return indeterminate(fmt::format("{} indeterminate: {}", r.metric, m.reason));
    LevelResult out;
    double y = m.value;
    if (r.divide_by) {
      auto d = divide(*r.divide_by, y, level, out);
      if (!d) return out;
      y = *d;
    }
    if (r.absolute_value) y = std::abs(y);
    out.metric = r.divide_by ? fmt::format("{} / {}", r.metric, *r.divide_by) : r.metric;
    if (r.absolute_value) out.metric = "|" + out.metric + "|";
    out.unit = r.unit;
    out.value = y;
    out.comparator = Comparator::at_most;
    const double ymin = curve_minimum(cv), ymax = curve_maximum(cv);
    const double uy = cv.uncertainty_y;
    const bool band = ctx_.band_policy == CurveBandPolicy::indeterminate_within_band;
    const bool below = band ? y < ymin - uy : y <= ymin;
    const bool above = band ? y > ymax + uy : y > ymax;
    const std::string curve_text = fmt::format("curve {} ({})", cv.name, cv.title);
    if (below || above) {
      out.limit = below ? ymin : ymax;
      out.margin = out.limit - y;
      out.status = below ? VerdictStatus::pass : VerdictStatus::fail;
      out.limit_description =
          fmt::format("{}: {} {} for every {}", curve_text, below ? "minimum" : "maximum",
                      num(out.limit), r.phase_metric);
      notes_.push_back(fmt::format(
          "measurement of {} not necessary: {} = {} {} the curve {} {}, so it {} for every {}",
          r.phase_metric, out.metric, num(y), below ? "<=" : ">", below ? "minimum" : "maximum",
          num(out.limit), below ? "passes" : "fails", r.phase_metric));
      if (!band && uy > 0 && std::abs(y - out.limit) <= uy) {
        notes_.push_back(fmt::format("within the curve's reading uncertainty (+-{}) of its {}",
                                     num(uy), below ? "minimum" : "maximum"));
      }
    } else {
      const auto& psi = query(r.phase_metric);
      if (!psi.ok()) {
        return indeterminate(fmt::format(
            "{} = {} lies between the curve minimum {} and maximum {}, so {} is needed; it is "
            "indeterminate: {}",
            out.metric, num(y), num(ymin), num(ymax), r.phase_metric, psi.reason));
      }
      double x = wrap_phase_lag_deg(psi.value);
      std::string axis_text;
      if (r.axis_phase_metric) {
        const auto& a = query(r.axis_phase_metric.value());
        if (!a.ok()) {
          return indeterminate(
              fmt::format("{} is needed for the figure's psi_beta scale; it is "
                          "indeterminate: {}",
                          *r.axis_phase_metric, a.reason));
        }
        x = figure4_abscissa_deg(psi.value, a.value);
        const double lead = wrap_phase_lead_deg(a.value);
        const bool upper = lead >= kUpperScaleLeadMinDeg && lead <= kUpperScaleLeadMaxDeg;
        axis_text = upper ? fmt::format(", upper scale ({} = {} deg in [45, 225])",
                                        *r.axis_phase_metric, num(lead))
                          : fmt::format(
                                ", lower scale ({} = {} deg outside [45, 225]: x = "
                                "psi_beta + 180)",
                                *r.axis_phase_metric, num(lead));
      }
      out.limit = curve_value(cv, x);
      if (std::isnan(out.limit)) {
        return indeterminate(
            fmt::format("{} = {} is outside the domain of {}", r.phase_metric, num(x), curve_text));
      }
      out.margin = out.limit - y;
      out.status = y <= out.limit ? VerdictStatus::pass : VerdictStatus::fail;
      out.limit_description = fmt::format("{} at x = {} deg{}", curve_text, num(x), axis_text);
      if (within_uncertainty_band(cv, x, y)) {
        const auto text =
            fmt::format("{} = {} is within the reading uncertainty of {} (+-{} deg, +-{})",
                        out.metric, num(y), cv.name, num(cv.uncertainty_x), num(cv.uncertainty_y));
        if (band) {
          auto res = indeterminate(text + "; band policy: indeterminate");
          res.metric = out.metric;
          res.unit = out.unit;
          res.value = y;
          res.limit = out.limit;
          res.margin = out.margin;
          res.comparator = out.comparator;
          res.limit_description = out.limit_description;
          res.notes = notes_;
          return res;
        }
        notes_.push_back(text + "; graded on the nominal curve");
      }
    }
    out.checks.push_back({out.metric, out.metric, y, r.unit, Comparator::at_most, out.limit,
                          out.margin, out.status == VerdictStatus::pass, true});
    if (m.has_uncertainty()) {
      const double u = m.value != 0.0 ? m.uncertainty * std::abs(y / m.value) : m.uncertainty;
      set_uncertainty(out.checks.back(), u);
      out.uncertainty = out.checks.back().uncertainty;
      grade_with_uncertainty(out);
    }
    out.notes = notes_;
    return out;
  }

  const Criteria& crit_;
  const GradingContext& ctx_;
  const ManeuverSpec& spec_;
  Cache& maneuver_;
  Cache& condition_;
  std::vector<Measurement>& used_;
  std::vector<std::pair<const Cache*, MetricQuery>> used_queries_;
  std::vector<std::string> notes_;
};

int rank(VerdictStatus s) {
  switch (s) {
    case VerdictStatus::not_applicable:
      return 0;
    case VerdictStatus::pass:
      return 1;
    case VerdictStatus::indeterminate:
      return 2;
    case VerdictStatus::fail:
      return 3;
  }
  return 2;
}

Verdict blank_verdict(const Criteria& crit, const Requirement& q, const GradingContext& ctx) {
  Verdict v;
  v.requirement_id = q.id;
  v.spec = crit.spec;
  v.paragraph = q.paragraph;
  v.title = q.title;
  v.level_evaluated = ctx.level;
  v.aircraft_class = ctx.aircraft_class;
  v.category = ctx.category;
  return v;
}

void copy_result(const LevelResult& r, Verdict& v) {
  v.status = r.status;
  v.metric = r.metric;
  v.unit = r.unit;
  v.value = r.value;
  v.limit = r.limit;
  v.comparator = r.comparator;
  v.margin = r.margin;
  v.limit_description = r.limit_description;
  v.checks = r.checks;
  v.notes.insert(v.notes.end(), r.notes.begin(), r.notes.end());
  v.reason = r.reason;
  v.uncertainty = r.uncertainty;
  v.within_uncertainty = r.within_uncertainty;
}

Verdict grade_one(const Criteria& crit, const Requirement& q, const GradingContext& ctx,
                  const ManeuverInput& in, Cache& maneuver, Cache& condition) {
  Verdict v = blank_verdict(crit, q, ctx);
  v.maneuver_id = in.spec.id;
  v.governing_maneuver_id = in.spec.id;
  Evaluator ev(crit, ctx, in.spec, maneuver, condition, v.measurements);
  if (std::find(crit.levels.begin(), crit.levels.end(), ctx.level) == crit.levels.end()) {
    v.status = VerdictStatus::not_applicable;
    v.reason = fmt::format("Level {} is not defined by these criteria ({})", ctx.level, crit.id);
    return v;
  }
  if (q.applicability) {
    const auto& a = *q.applicability;
    const auto& m =
        ev.query(maneuver,
                 {a.metric, {}, BankChangeWindow{a.window_dutch_roll_periods, a.window_minimum_s}});
    if (m.ok() && m.value > a.max_value) {
      v.status = VerdictStatus::not_applicable;
      v.metric = a.metric;
      v.unit = "deg";
      v.value = m.value;
      v.limit = a.max_value;
      v.comparator = Comparator::at_most;
      v.margin = a.max_value - m.value;
      v.reason = fmt::format(
          "not applicable: the input causes a bank change of {} deg within "
          "the applicability window, more than {} deg ({})",
          num(m.value), num(a.max_value), a.text);
      return v;
    }
    if (!m.ok()) {
      v.notes.push_back(
          fmt::format("applicability not established ({} indeterminate: {}); "
                      "graded as applicable (the conservative reading; the thesis also did so)",
                      a.metric, m.reason));
    } else {
      v.notes.push_back(fmt::format("applicable: bank change {} deg <= {} deg ({})", num(m.value),
                                    num(a.max_value), a.text));
    }
  }
  const auto main = ev.evaluate(q, ctx.level);
  copy_result(main, v);
  if (main.status == VerdictStatus::indeterminate && q.not_applicable_when_mode_absent) {
    for (const auto& m : v.measurements) {
      if (!m.ok() && measure::reason_code(m.reason) == measure::reason::mode_absent) {
        v.status = VerdictStatus::not_applicable;
        v.reason = "not applicable: " + m.reason;
        return v;
      }
    }
  }
  if (main.status == VerdictStatus::not_applicable) return v;
  // Level achieved: best Level with limits that is met.
  std::vector<int> skipped;
  std::string unsure;  // Levels within uncertainty so far
  for (int level : crit.levels) {
    const auto r = level == ctx.level ? main : ev.evaluate(q, level);
    if (r.no_limit) {
      skipped.push_back(level);
      continue;
    }
    if (r.within_uncertainty) {
      unsure += fmt::format("{}{}", unsure.empty() ? "" : ", ", level);
      if (level == crit.levels.back()) {
        v.notes.push_back(fmt::format(
            "Level achieved unknown: Level(s) {} within uncertainty, no Level met beyond it",
            unsure));
      }
      continue;
    }
    if (r.status == VerdictStatus::pass) {
      if (unsure.empty()) {
        v.level_achieved = level;
      } else {
        v.notes.push_back(
            fmt::format("Level achieved unknown: Level {} is met, Level(s) {} within uncertainty",
                        level, unsure));
      }
      break;
    }
    if (r.status == VerdictStatus::indeterminate) {
      v.notes.push_back(
          fmt::format("Level achieved unknown: Level {} indeterminate ({})", level, r.reason));
      break;
    }
    if (level == crit.levels.back()) {
      std::string s;
      for (int l : skipped) s += fmt::format(" {}", l);
      v.notes.push_back(
          fmt::format("no Level with limits is met{}",
                      skipped.empty() ? "" : fmt::format(" (no limits at Level{})", s)));
    }
  }
  return v;
}

Verdict aggregate(const Criteria& crit, const Requirement& q, const GradingContext& ctx,
                  const std::vector<Verdict>& per) {
  Verdict v = blank_verdict(crit, q, ctx);
  v.aggregate = true;
  const Verdict* worst = nullptr;
  for (const auto& p : per) {
    if (!worst || rank(p.status) > rank(worst->status) ||
        (rank(p.status) == rank(worst->status) && p.margin < worst->margin)) {
      worst = &p;
    }
  }
  if (!worst) return v;
  v.status = worst->status;
  v.metric = worst->metric;
  v.unit = worst->unit;
  v.value = worst->value;
  v.limit = worst->limit;
  v.comparator = worst->comparator;
  v.margin = worst->margin;
  v.limit_description = worst->limit_description;
  v.checks = worst->checks;
  v.measurements = worst->measurements;
  v.reason = worst->reason;
  v.uncertainty = worst->uncertainty;
  v.within_uncertainty = worst->within_uncertainty;
  v.basis = worst->basis;
  v.governing_maneuver_id = worst->maneuver_id;
  std::string list;
  bool all_levels = true;
  std::optional<int> level;
  for (const auto& p : per) {
    list += fmt::format("{}{}: {}", list.empty() ? "" : ", ", p.maneuver_id,
                        verdict_status_name(p.status));
    if (p.status == VerdictStatus::not_applicable) continue;
    if (!p.level_achieved)
      all_levels = false;
    else
      level = std::max(level.value_or(0), *p.level_achieved);
  }
  if (all_levels) v.level_achieved = level;
  v.notes.push_back(fmt::format("worst of {} maneuver(s) ({}); governing: {}", per.size(), list,
                                worst->maneuver_id));
  v.notes.insert(v.notes.end(), worst->notes.begin(), worst->notes.end());
  return v;
}

std::string purposes_text(const Requirement& q) {
  std::string s;
  for (auto p : q.purposes) s += (s.empty() ? "" : ", ") + std::string(maneuver_purpose_name(p));
  return s;
}
}  // namespace

std::string_view verdict_status_name(VerdictStatus s) {
  switch (s) {
    case VerdictStatus::pass:
      return "pass";
    case VerdictStatus::fail:
      return "fail";
    case VerdictStatus::indeterminate:
      return "indeterminate";
    case VerdictStatus::not_applicable:
      return "not_applicable";
  }
  return "indeterminate";
}

std::vector<Verdict> grade(const Criteria& criteria, const GradingContext& context,
                           std::span<const ManeuverInput> maneuvers, MetricSource* condition_source,
                           MetricSource* model_source) {
  Cache model(model_source, "no linear model");
  ManeuverSpec model_spec;
  model_spec.id = std::string(kLinearModelManeuverId);
  model_spec.purpose = ManeuverPurpose::custom;
  std::vector<Cache> caches;
  caches.reserve(maneuvers.size());
  for (const auto& m : maneuvers)
    caches.emplace_back(m.source, "no metric source for maneuver " + m.spec.id);
  Cache condition(condition_source, "no configuration-level metric source");
  std::vector<Verdict> out;
  for (const auto& q : criteria.requirements) {
    if (const auto* ng = std::get_if<NotGradedRule>(&q.rule)) {
      Verdict v = blank_verdict(criteria, q, context);
      v.aggregate = true;
      v.status = VerdictStatus::indeterminate;
      v.unit = ng->unit;
      v.comparator = ng->comparator;
      const Conditions c{context.level,        context.aircraft_class, context.category,
                         context.flight_phase, context.speed_range,    std::nullopt};
      if (auto l = select_limit(ng->limits, ng->comparator, c)) v.limit = *l;
      v.reason = "not graded: " + ng->reason;
      out.push_back(std::move(v));
      continue;
    }
    // equivalent_system with a linear model at hand (a simulated airplane): the model's modes
    // are the system itself; recorded data resolve it before grading (evaluation/recorded).
    const bool on_modes =
        q.basis == GradingBasis::modes || q.basis == GradingBasis::equivalent_system;
    if (on_modes && model_source) {
      Verdict v = grade_one(criteria, q, context, {model_spec, model_source}, model, condition);
      v.basis = "modes";
      v.notes.insert(v.notes.begin(),
                     "graded on the modes of the linear model (basis = modes); the maneuver "
                     "readings are shown beside as cross-checks");
      Verdict agg = v;
      agg.aggregate = true;
      agg.maneuver_id.clear();
      out.push_back(std::move(v));
      out.push_back(std::move(agg));
      continue;
    }
    std::vector<Verdict> per;
    for (std::size_t i = 0; i < maneuvers.size(); ++i) {
      const auto& m = maneuvers[i];
      if (std::find(q.purposes.begin(), q.purposes.end(), m.spec.purpose) == q.purposes.end()) {
        continue;
      }
      per.push_back(grade_one(criteria, q, context, m, caches[i], condition));
      if (on_modes) {
        per.back().basis = "time_history (modes unavailable)";
        per.back().notes.insert(per.back().notes.begin(),
                                "basis = modes, but no linear model is available (recorded "
                                "data): graded on the time-history reading instead");
      }
    }
    if (per.empty()) {
      Verdict v = blank_verdict(criteria, q, context);
      v.aggregate = true;
      v.status = VerdictStatus::indeterminate;
      v.reason = fmt::format("no maneuver in the plan is flown for {} (purpose: {})", q.id,
                             purposes_text(q));
      out.push_back(std::move(v));
      continue;
    }
    auto agg = aggregate(criteria, q, context, per);
    for (auto& p : per) out.push_back(std::move(p));
    out.push_back(std::move(agg));
  }
  return out;
}

}  // namespace fqcheck::criteria
