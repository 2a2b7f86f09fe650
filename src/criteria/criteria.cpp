#include "fqcheck/criteria/criteria.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace fqcheck::criteria {

std::string_view grading_basis_name(GradingBasis b) {
  switch (b) {
    case GradingBasis::modes:
      return "modes";
    case GradingBasis::equivalent_system:
      return "equivalent_system";
    case GradingBasis::time_history:
      break;
  }
  return "time_history";
}
namespace {
template <class T>
bool contains_or_empty(const std::vector<T>& set, const T& v) {
  return set.empty() || std::find(set.begin(), set.end(), v) != set.end();
}

bool matches_except_speed(const Selector& s, const Conditions& c) {
  if (!contains_or_empty(s.levels, c.level)) return false;
  if (!contains_or_empty(s.classes, c.aircraft_class)) return false;
  if (!contains_or_empty(s.categories, c.category)) return false;
  if (!s.flight_phases.empty()) {
    if (!c.flight_phase) return false;
    if (!contains_or_empty(s.flight_phases, *c.flight_phase)) return false;
  }
  if (s.direction && (!c.direction || *s.direction != *c.direction)) return false;
  return true;
}
}  // namespace

bool parse_aircraft_class(std::string_view name, AircraftClass& out) {
  if (name == "II") return false;  // both II-L and II-C: the loader expands it
  const auto c = fqcheck::parse_aircraft_class(name);
  if (c) out = *c;
  return c.has_value();
}

// Exact names only: a criteria file's "II" (both II-L and II-C) is expanded by the loader.
bool parse_category(std::string_view name, Category& out) {
  const auto c = fqcheck::parse_category(name);
  if (c) out = *c;
  return c.has_value();
}

bool parse_speed_range(std::string_view name, SpeedRange& out) {
  const auto s = fqcheck::parse_speed_range(name);
  if (s) out = *s;
  return s.has_value();
}

std::string_view sideslip_direction_name(SideslipDirection d) {
  return d == SideslipDirection::adverse ? "adverse" : "proverse";
}

std::string_view comparator_symbol(Comparator c) {
  switch (c) {
    case Comparator::at_least:
      return ">=";
    case Comparator::at_most:
      return "<=";
    case Comparator::greater_than:
      return ">";
    case Comparator::less_than:
      return "<";
  }
  return "?";
}

bool parse_comparator(std::string_view s, Comparator& out) {
  if (s == ">=")
    out = Comparator::at_least;
  else if (s == "<=")
    out = Comparator::at_most;
  else if (s == ">")
    out = Comparator::greater_than;
  else if (s == "<")
    out = Comparator::less_than;
  else
    return false;
  return true;
}

bool satisfies(double v, Comparator c, double limit) {
  if (std::isnan(v) || std::isnan(limit)) return false;
  switch (c) {
    case Comparator::at_least:
      return v >= limit;
    case Comparator::at_most:
      return v <= limit;
    case Comparator::greater_than:
      return v > limit;
    case Comparator::less_than:
      return v < limit;
  }
  return false;
}

double signed_margin(double v, Comparator c, double limit) {
  switch (c) {
    case Comparator::at_least:
    case Comparator::greater_than:
      return v - limit;
    case Comparator::at_most:
    case Comparator::less_than:
      return limit - v;
  }
  return std::nan("");
}

double more_demanding(Comparator c, double a, double b) {
  switch (c) {
    case Comparator::at_least:
    case Comparator::greater_than:
      return std::max(a, b);
    case Comparator::at_most:
    case Comparator::less_than:
      return std::min(a, b);
  }
  return a;
}

bool matches(const Selector& s, const Conditions& c) {
  if (!matches_except_speed(s, c)) return false;
  if (!s.speed_ranges.empty()) {
    if (!c.speed_range) return false;
    if (!contains_or_empty(s.speed_ranges, *c.speed_range)) return false;
  }
  return true;
}

bool matches_ignoring_speed_range(const Selector& s, const Conditions& c) {
  return matches_except_speed(s, c);
}

std::string describe(const Selector& s) {
  std::vector<std::string> parts;
  auto join = [](const auto& items, auto name) {
    std::string out;
    for (const auto& i : items) out += (out.empty() ? "" : "/") + std::string(name(i));
    return out;
  };
  if (!s.levels.empty()) {
    parts.push_back("Level " + join(s.levels, [](int l) { return std::to_string(l); }));
  }
  if (!s.categories.empty()) parts.push_back("Category " + join(s.categories, category_name));
  if (!s.classes.empty()) parts.push_back("Class " + join(s.classes, aircraft_class_name));
  if (!s.flight_phases.empty()) {
    parts.push_back("flight phase " +
                    join(s.flight_phases, [](const std::string& p) { return p; }));
  }
  if (!s.speed_ranges.empty()) parts.push_back("speed " + join(s.speed_ranges, speed_range_name));
  if (s.direction) parts.push_back(std::string(sideslip_direction_name(*s.direction)));
  if (parts.empty()) return "all conditions";
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : ", ") + p;
  return out;
}

std::string describe(const Conditions& c) {
  std::string out = fmt::format("Level {}, Class {}, Category {}", c.level,
                                aircraft_class_name(c.aircraft_class), category_name(c.category));
  if (c.flight_phase) out += ", flight phase " + *c.flight_phase;
  if (c.speed_range) out += fmt::format(", speed range {}", speed_range_name(*c.speed_range));
  return out;
}

std::optional<double> select_limit(const std::vector<ScalarLimitRow>& rows, Comparator c,
                                   const Conditions& at) {
  std::optional<double> out;
  for (const auto& r : rows) {
    if (!matches(r.when, at)) continue;
    out = out ? more_demanding(c, *out, r.value) : r.value;
  }
  return out;
}

std::optional<DutchRollLimitRow> select_dutch_roll_limits(
    const std::vector<DutchRollLimitRow>& rows, const Conditions& at) {
  std::optional<DutchRollLimitRow> out;
  for (const auto& r : rows) {
    if (!matches(r.when, at)) continue;
    if (!out) {
      out = r;
      continue;
    }
    out->min_damping_ratio = std::max(out->min_damping_ratio, r.min_damping_ratio);
    out->min_natural_frequency_rad_s =
        std::max(out->min_natural_frequency_rad_s, r.min_natural_frequency_rad_s);
    if (r.min_damping_frequency_product_rad_s) {
      out->min_damping_frequency_product_rad_s =
          out->min_damping_frequency_product_rad_s
              ? std::max(*out->min_damping_frequency_product_rad_s,
                         *r.min_damping_frequency_product_rad_s)
              : *r.min_damping_frequency_product_rad_s;
    }
    out->source += "; " + r.source;
  }
  return out;
}

const CurveLimitRow* select_curve(const std::vector<CurveLimitRow>& rows, const Conditions& at) {
  for (const auto& r : rows) {
    if (matches(r.when, at)) return &r;
  }
  return nullptr;
}

const RollPerformanceRow* select_roll_performance(const std::vector<RollPerformanceRow>& rows,
                                                  const Conditions& at) {
  for (const auto& r : rows) {
    if (matches(r.when, at)) return &r;
  }
  return nullptr;
}

std::string_view rule_kind_name(const Rule& r) {
  struct V {
    std::string_view operator()(const ThresholdRule&) const { return "threshold"; }
    std::string_view operator()(const DutchRollRule&) const { return "dutch_roll"; }
    std::string_view operator()(const CurveRule&) const { return "curve"; }
    std::string_view operator()(const NotGradedRule&) const { return "not_graded"; }
  };
  return std::visit(V{}, r);
}

const Requirement* find_requirement(const Criteria& c, std::string_view id) {
  for (const auto& r : c.requirements) {
    if (r.id == id) return &r;
  }
  return nullptr;
}

}  // namespace fqcheck::criteria
