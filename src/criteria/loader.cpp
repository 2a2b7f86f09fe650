#include "fqcheck/criteria/loader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "fqcheck/io/internal/toml_reader.hpp"
#include "fqcheck/io/test_plan.hpp"
#include "fqcheck/measure/metrics.hpp"

namespace fqcheck::criteria {
namespace {
using io::reading::element_path;
using io::reading::expect_finite_number;
using io::reading::expect_table;
using io::reading::location_of;
using io::reading::TableReader;

constexpr std::string_view kRollPerformanceMetric = "roll_performance_ratio";

struct LoadState {
  std::string file;
  std::vector<int> levels;
  const std::map<std::string, Curve>* curves = nullptr;
  bool has_roll_performance = false;
};

[[noreturn]] void fail_at(const toml::node& n, const std::string& file, const std::string& key,
                          const std::string& msg) {
  throw InputError(location_of(n, file, key), msg);
}

// --- selectors -----------------------------------------------------------------------------

int read_level(const toml::node& n, const LoadState& st, const std::string& key) {
  if (!n.is_integer()) {
    fail_at(n, st.file, key,
            fmt::format("expected an integer Level, got {}", io::reading::node_type_name(n)));
  }
  const auto l = n.as_integer()->get();
  if (std::find(st.levels.begin(), st.levels.end(), l) == st.levels.end()) {
    fail_at(n, st.file, key, fmt::format("Level {} is not one of the file's levels", l));
  }
  return static_cast<int>(l);
}

Selector read_selector(const TableReader& r, const LoadState& st) {
  Selector s;
  if (const auto* n = r.find("level")) {
    if (n->is_array()) {
      std::size_t i = 0;
      for (const auto& e : *n->as_array()) {
        s.levels.push_back(read_level(e, st, fmt::format("{}[{}]", r.key_path("level"), i++)));
      }
    } else {
      s.levels.push_back(read_level(*n, st, r.key_path("level")));
    }
  }
  auto is_all = [&](const std::vector<std::string>& v, std::string_view key) {
    if (std::find(v.begin(), v.end(), "all") == v.end()) return false;
    if (v.size() != 1) r.fail(*r.find(key), key, "'all' cannot be combined with other values");
    return true;
  };
  if (auto names = r.strings("class"); !names.empty() && !is_all(names, "class")) {
    for (const auto& name : names) {
      if (name == "II") {
        s.classes.push_back(AircraftClass::II_L);
        s.classes.push_back(AircraftClass::II_C);
        continue;
      }
      AircraftClass c;
      if (!parse_aircraft_class(name, c)) {
        r.fail(*r.find("class"), "class",
               fmt::format("unknown aircraft Class '{}' (known: I, II, II-L, II-C, III, IV, all)",
                           name));
      }
      s.classes.push_back(c);
    }
  }
  if (auto names = r.strings("category"); !names.empty() && !is_all(names, "category")) {
    for (const auto& name : names) {
      Category c;
      if (!parse_category(name, c)) {
        r.fail(*r.find("category"), "category",
               fmt::format("unknown flight-phase Category '{}' (known: A, B, C, all)", name));
      }
      s.categories.push_back(c);
    }
  }
  for (const auto& name : r.strings("flight_phase")) {
    if (!is_flight_phase_code(name)) {
      r.fail(*r.find("flight_phase"), "flight_phase",
             fmt::format("unknown flight phase '{}' (MIL-F-8785C 1.4 codes, e.g. CO, GA, CR, PA)",
                         name));
    }
    s.flight_phases.push_back(name);
  }
  for (const auto& name : r.strings("speed_range")) {
    SpeedRange sr;
    if (!parse_speed_range(name, sr)) {
      r.fail(*r.find("speed_range"), "speed_range",
             fmt::format("unknown speed range '{}' (known: VL, L, M, H)", name));
    }
    s.speed_ranges.push_back(sr);
  }
  if (auto d = r.optional_string("direction")) {
    if (*d == "adverse")
      s.direction = SideslipDirection::adverse;
    else if (*d == "proverse")
      s.direction = SideslipDirection::proverse;
    else
      r.fail(*r.find("direction"), "direction", "expected 'adverse' or 'proverse'");
  }
  return s;
}

// Curve and roll-performance rows must not overlap: enumerate every condition.
template <class Row>
void check_unambiguous(const std::vector<Row>& rows, const std::vector<const toml::node*>& nodes,
                       const LoadState& st, const std::string& path) {
  std::vector<std::optional<std::string>> phases{std::nullopt};
  for (const auto& row : rows) {
    for (const auto& p : row.when.flight_phases) phases.emplace_back(p);
  }
  std::vector<std::optional<SpeedRange>> speeds{std::nullopt};
  for (auto s : kAllSpeedRanges) speeds.emplace_back(s);
  const std::optional<SideslipDirection> directions[] = {std::nullopt, SideslipDirection::adverse,
                                                         SideslipDirection::proverse};
  for (int level : st.levels) {
    for (auto cls : kAllClasses) {
      for (auto cat : kAllCategories) {
        for (const auto& phase : phases) {
          for (const auto& speed : speeds) {
            for (const auto& dir : directions) {
              Conditions c{level, cls, cat, phase, speed, dir};
              std::optional<std::size_t> first;
              for (std::size_t i = 0; i < rows.size(); ++i) {
                if (!matches(rows[i].when, c)) continue;
                if (first) {
                  fail_at(*nodes[i], st.file, element_path(path, *nodes[i]->as_table(), i),
                          fmt::format("rows {} and {} both apply to {}", *first, i, describe(c)));
                }
                first = i;
              }
            }
          }
        }
      }
    }
  }
}

// --- metrics -------------------------------------------------------------------------------

std::string read_metric(const TableReader& r, std::string_view key) {
  auto id = r.string(key);
  if (!measure::find_metric(id)) {
    r.fail(
        *r.find(key), key,
        fmt::format("unknown metric '{}' (not in the metric registry, measure/metrics.hpp)", id));
  }
  return id;
}

std::optional<std::string> read_optional_metric(const TableReader& r, std::string_view key) {
  if (!r.has(key)) return std::nullopt;
  return read_metric(r, key);
}

// `unit` must be the registry unit of `metric` (a divisor must be dimensionless).
std::string read_unit(const TableReader& r, const std::string& metric,
                      const std::optional<std::string>& divisor) {
  auto unit = r.string("unit");
  const auto info = measure::find_metric(metric);
  if (info && unit != info->unit) {
    r.fail(*r.find("unit"), "unit",
           fmt::format("unit '{}' differs from the registry unit '{}' of metric '{}'", unit,
                       info->unit, metric));
  }
  if (divisor) {
    const auto d = measure::find_metric(*divisor);
    if (d && d->unit != "1") {
      r.fail(
          *r.find("divide_by"), "divide_by",
          fmt::format("the divisor must be dimensionless; '{}' has unit '{}'", *divisor, d->unit));
    }
  }
  return unit;
}

void check_divisor(const TableReader& r, const std::optional<std::string>& divisor,
                   const LoadState& st) {
  if (divisor && *divisor == kRollPerformanceMetric && !st.has_roll_performance) {
    r.fail(*r.find("divide_by"), "divide_by",
           "dividing by the roll-performance ratio k needs a [[roll_performance]] table");
  }
}

Comparator read_comparator(const TableReader& r) {
  const auto s = r.string("comparator");
  Comparator c;
  if (!parse_comparator(s, c)) {
    r.fail(*r.find("comparator"), "comparator",
           fmt::format("unknown comparator '{}' (known: >=, <=, >, <)", s));
  }
  return c;
}

// `limit = number` (all conditions) or `limits = [ { selector..., value, source }, ... ]`.
std::vector<ScalarLimitRow> read_scalar_limits(const TableReader& r, const LoadState& st) {
  const bool scalar = r.has("limit");
  const auto* rows = r.optional_array("limits");
  if (scalar && rows) r.fail(*r.find("limits"), "limits", "give either 'limit' or 'limits'");
  if (!scalar && !rows) r.missing("limits");
  std::vector<ScalarLimitRow> out;
  if (scalar) {
    const double v = r.number("limit");
    if (!std::isfinite(v)) {
      r.fail(*r.find("limit"), "limit",
             fmt::format("a limit must be a finite number, got {} (inf would always pass or "
                         "always fail)",
                         v));
    }
    out.push_back({Selector{}, v, ""});
    return out;
  }
  if (rows->empty()) r.fail(*r.find("limits"), "limits", "at least one limit row is needed");
  std::size_t i = 0;
  for (const auto& e : *rows) {
    const auto& t = expect_table(e, st.file, fmt::format("{}[{}]", r.key_path("limits"), i));
    TableReader row(t, st.file, element_path(r.key_path("limits"), t, i++),
                    {"level", "class", "category", "flight_phase", "speed_range", "direction",
                     "value", "source"});
    ScalarLimitRow l;
    l.when = read_selector(row, st);
    l.value = row.number("value");
    if (!std::isfinite(l.value)) {
      row.fail(*row.find("value"), "value",
               fmt::format("a limit must be a finite number, got {} (inf would always pass or "
                           "always fail)",
                           l.value));
    }
    l.source = row.optional_string("source").value_or("");
    out.push_back(std::move(l));
  }
  return out;
}

// --- curves --------------------------------------------------------------------------------

Curve read_curve(const std::string& name, const toml::table& t, const std::string& file) {
  const std::string path = "curves." + io::reading::key_segment(name);
  TableReader r(t, file, path,
                {"title", "x_unit", "y_unit", "points", "period", "uncertainty_x", "uncertainty_y",
                 "source", "note"});
  Curve c;
  c.name = name;
  c.title = r.optional_string("title").value_or(name);
  c.x_unit = r.string("x_unit");
  c.y_unit = r.string("y_unit");
  c.source = r.string("source");
  c.note = r.optional_string("note").value_or("");
  c.period = r.optional_finite_number("period");
  c.uncertainty_x = r.optional_finite_number("uncertainty_x").value_or(0.0);
  c.uncertainty_y = r.optional_finite_number("uncertainty_y").value_or(0.0);
  const auto& points = r.array("points");
  std::vector<const toml::node*> nodes;
  std::size_t i = 0;
  for (const auto& p : points) {
    const auto key = fmt::format("{}.points[{}]", path, i++);
    if (!p.is_array() || p.as_array()->size() != 2) {
      fail_at(p, file, key, "a curve point must be an array [x, y] of two numbers");
    }
    c.x.push_back(expect_finite_number(*p.as_array()->get(0), file, key + "[0]"));
    c.y.push_back(expect_finite_number(*p.as_array()->get(1), file, key + "[1]"));
    nodes.push_back(&p);
  }
  if (c.x.size() < 2) r.fail(points, "points", "a curve needs at least two points");
  // Accept the printed order (the figures' psi_beta axis runs 0 -> -360) or ascending x.
  const bool descending = c.x[1] < c.x[0];
  for (std::size_t k = 1; k < c.x.size(); ++k) {
    const bool ok = descending ? c.x[k] < c.x[k - 1] : c.x[k] > c.x[k - 1];
    if (!ok) {
      fail_at(*nodes[k], file, fmt::format("{}.points[{}]", path, k),
              fmt::format("curve x is not strictly monotonic: {} follows {}", c.x[k], c.x[k - 1]));
    }
  }
  if (descending) {
    std::reverse(c.x.begin(), c.x.end());
    std::reverse(c.y.begin(), c.y.end());
  }
  if (auto defect = curve_defect(c); !defect.empty()) r.fail(points, "points", defect);
  return c;
}

// --- requirements --------------------------------------------------------------------------

std::vector<ManeuverPurpose> read_purposes(const TableReader& r) {
  const auto names = r.strings("purposes");
  if (!r.has("purposes")) r.missing("purposes");
  if (names.empty()) r.fail(*r.find("purposes"), "purposes", "at least one purpose is needed");
  std::vector<ManeuverPurpose> out;
  for (const auto& n : names) {
    ManeuverPurpose p;
    if (!parse_maneuver_purpose(n, p)) {
      r.fail(*r.find("purposes"), "purposes",
             fmt::format("unknown maneuver purpose '{}' (known: dutch_roll, roll_mode, spiral, "
                         "large_roll, small_roll, excitation, custom)",
                         n));
    }
    out.push_back(p);
  }
  return out;
}

Applicability read_applicability(const TableReader& parent, const LoadState& st) {
  const auto& t = parent.subtable("applicability");
  TableReader r(t, st.file, parent.key_path("applicability"),
                {"metric", "max_deg", "window_dutch_roll_periods", "window_minimum_s", "text"});
  Applicability a;
  a.metric = read_metric(r, "metric");
  if (measure::find_metric(a.metric)->unit != "deg") {
    r.fail(*r.find("metric"), "metric", "the applicability metric must be in deg");
  }
  a.max_value = r.finite_number("max_deg");
  a.window_dutch_roll_periods = r.finite_number("window_dutch_roll_periods");
  a.window_minimum_s = r.optional_finite_number("window_minimum_s").value_or(0.0);
  if (!(a.window_dutch_roll_periods >= 0) || !(a.window_minimum_s >= 0) ||
      !(a.window_dutch_roll_periods > 0 || a.window_minimum_s > 0)) {
    r.fail_here("window_dutch_roll_periods", "the applicability window must be positive");
  }
  a.text = r.optional_string("text").value_or("");
  return a;
}

ThresholdRule read_threshold(const TableReader& r, const LoadState& st) {
  ThresholdRule t;
  t.metric = read_metric(r, "metric");
  t.divide_by = read_optional_metric(r, "divide_by");
  check_divisor(r, t.divide_by, st);
  t.unit = read_unit(r, t.metric, t.divide_by);
  t.comparator = read_comparator(r);
  t.absolute_value = r.boolean("absolute_value", false);
  t.limits = read_scalar_limits(r, st);
  const auto directed = std::count_if(t.limits.begin(), t.limits.end(),
                                      [](const auto& l) { return l.when.direction.has_value(); });
  if (directed != 0 && directed != static_cast<long>(t.limits.size())) {
    r.fail(*r.find("limits"), "limits",
           "either every limit row names a sideslip direction or none does");
  }
  t.by_direction = directed != 0;
  if (t.by_direction) t.absolute_value = true;
  return t;
}

DutchRollRule read_dutch_roll(const TableReader& r, const LoadState& st) {
  DutchRollRule d;
  d.damping_ratio_metric = read_metric(r, "damping_ratio_metric");
  d.natural_frequency_metric = read_metric(r, "natural_frequency_metric");
  d.bank_sideslip_ratio_metric = read_optional_metric(r, "bank_sideslip_ratio_metric");
  d.governing_damping = r.boolean("governing_damping", true);
  const auto& rows = r.array("limits");
  if (rows.empty()) r.fail(rows, "limits", "at least one limit row is needed");
  std::size_t i = 0;
  for (const auto& e : rows) {
    const auto& t = expect_table(e, st.file, fmt::format("{}[{}]", r.key_path("limits"), i));
    TableReader row(t, st.file, element_path(r.key_path("limits"), t, i++),
                    {"level", "class", "category", "flight_phase", "speed_range", "direction",
                     "min_damping_ratio", "min_damping_frequency_product_rad_s",
                     "min_natural_frequency_rad_s", "source"});
    DutchRollLimitRow l;
    l.when = read_selector(row, st);
    l.min_damping_ratio = row.number("min_damping_ratio");
    if (!(l.min_damping_ratio >= 0.0 && l.min_damping_ratio < 1.0)) {
      row.fail(
          *row.find("min_damping_ratio"), "min_damping_ratio",
          fmt::format("a minimum damping ratio must lie in [0, 1), got {}", l.min_damping_ratio));
    }
    l.min_damping_frequency_product_rad_s =
        row.optional_number("min_damping_frequency_product_rad_s");
    if (l.min_damping_frequency_product_rad_s &&
        !(*l.min_damping_frequency_product_rad_s >= 0.0 &&
          std::isfinite(*l.min_damping_frequency_product_rad_s))) {
      row.fail(*row.find("min_damping_frequency_product_rad_s"),
               "min_damping_frequency_product_rad_s",
               fmt::format("must be a finite number >= 0 rad/s, got {}",
                           *l.min_damping_frequency_product_rad_s));
    }
    l.min_natural_frequency_rad_s = row.number("min_natural_frequency_rad_s");
    if (!(l.min_natural_frequency_rad_s >= 0.0 && std::isfinite(l.min_natural_frequency_rad_s))) {
      row.fail(
          *row.find("min_natural_frequency_rad_s"), "min_natural_frequency_rad_s",
          fmt::format("must be a finite number >= 0 rad/s, got {}", l.min_natural_frequency_rad_s));
    }
    l.source = row.optional_string("source").value_or("");
    d.limits.push_back(std::move(l));
  }
  if (const auto* cap = r.optional_subtable("damping_ratio_cap")) {
    TableReader c(*cap, st.file, r.key_path("damping_ratio_cap"),
                  {"class", "max_required_damping_ratio", "source"});
    DampingRatioCap out;
    Selector s = read_selector(c, st);
    if (s.classes.empty()) c.missing("class");
    out.classes = s.classes;
    out.max_required_damping_ratio = c.finite_number("max_required_damping_ratio");
    out.source = c.optional_string("source").value_or("");
    d.cap = out;
  }
  if (const auto* inc = r.optional_subtable("frequency_increment")) {
    TableReader c(*inc, st.file, r.key_path("frequency_increment"),
                  {"threshold_rad2_s2", "coefficients", "source"});
    if (!d.bank_sideslip_ratio_metric) {
      r.fail(*r.find("frequency_increment"), "frequency_increment",
             "the omega^2 |phi/beta| increment needs bank_sideslip_ratio_metric");
    }
    FrequencyIncrement out;
    out.threshold_rad2_s2 = c.finite_number("threshold_rad2_s2");
    out.source = c.optional_string("source").value_or("");
    const auto& coeffs = c.array("coefficients");
    std::size_t k = 0;
    for (const auto& e : coeffs) {
      const auto& t =
          expect_table(e, st.file, fmt::format("{}[{}]", c.key_path("coefficients"), k));
      TableReader row(t, st.file, element_path(c.key_path("coefficients"), t, k++),
                      {"level", "value", "source"});
      ScalarLimitRow l;
      l.when = read_selector(row, st);
      l.value = row.finite_number("value");
      l.source = row.optional_string("source").value_or("");
      out.coefficient_rad_s.push_back(std::move(l));
    }
    d.increment = out;
  }
  return d;
}

CurveRule read_curve_rule(const TableReader& r, const LoadState& st) {
  CurveRule c;
  c.metric = read_metric(r, "metric");
  c.divide_by = read_optional_metric(r, "divide_by");
  check_divisor(r, c.divide_by, st);
  c.unit = read_unit(r, c.metric, c.divide_by);
  c.absolute_value = r.boolean("absolute_value", false);
  c.phase_metric = read_metric(r, "phase_metric");
  c.axis_phase_metric = read_optional_metric(r, "axis_phase_metric");
  const auto phase_unit = measure::find_metric(c.phase_metric)->unit;
  const auto& rows = r.array("limits");
  if (rows.empty()) r.fail(rows, "limits", "at least one limit row is needed");
  std::vector<const toml::node*> nodes;
  std::size_t i = 0;
  for (const auto& e : rows) {
    const auto& t = expect_table(e, st.file, fmt::format("{}[{}]", r.key_path("limits"), i));
    TableReader row(t, st.file, element_path(r.key_path("limits"), t, i++),
                    {"level", "class", "category", "flight_phase", "speed_range", "direction",
                     "curve", "source"});
    CurveLimitRow l;
    l.when = read_selector(row, st);
    l.curve = row.string("curve");
    const auto it = st.curves->find(l.curve);
    if (it == st.curves->end()) {
      row.fail(*row.find("curve"), "curve", fmt::format("unknown curve '{}'", l.curve));
    }
    if (it->second.y_unit != c.unit || it->second.x_unit != phase_unit) {
      row.fail(*row.find("curve"), "curve",
               fmt::format("curve '{}' has units x '{}', y '{}'; the requirement grades '{}' "
                           "against '{}' in '{}'",
                           l.curve, it->second.x_unit, it->second.y_unit, c.unit, c.phase_metric,
                           phase_unit));
    }
    l.source = row.optional_string("source").value_or("");
    c.limits.push_back(std::move(l));
    nodes.push_back(&e);
  }
  check_unambiguous(c.limits, nodes, st, r.key_path("limits"));
  return c;
}

NotGradedRule read_not_graded(const TableReader& r, const LoadState& st) {
  NotGradedRule n;
  n.reason = r.string("reason");
  n.unit = r.string("unit");
  n.comparator = read_comparator(r);
  n.limits = read_scalar_limits(r, st);
  return n;
}

Requirement read_requirement(const toml::table& t, const std::string& path, const LoadState& st) {
  const auto* kind_node = t.get("kind");
  if (!kind_node) {
    throw InputError(location_of(t, st.file, path + ".kind"), "missing required key 'kind'");
  }
  if (!kind_node->is_string()) {
    fail_at(*kind_node, st.file, path + ".kind",
            fmt::format("expected a string, got {}", io::reading::node_type_name(*kind_node)));
  }
  const std::string kind(kind_node->as_string()->get());
  Requirement q;
  auto common = [&](const TableReader& r) {
    q.id = r.string("id");
    q.paragraph = r.string("paragraph");
    q.title = r.string("title");
    q.text = r.string("text");
    q.source = r.string("source");
    q.decision = r.optional_string("decision").value_or("");
    q.purposes = read_purposes(r);
    if (r.has("applicability")) q.applicability = read_applicability(r, st);
    if (const auto b = r.optional_string("basis")) {
      if (*b == "modes") {
        q.basis = GradingBasis::modes;
      } else if (*b == "equivalent_system") {
        q.basis = GradingBasis::equivalent_system;
      } else if (*b != "time_history") {
        r.fail(*r.find("basis"), "basis",
               fmt::format("unknown grading basis '{}' (known: time_history, modes, "
                           "equivalent_system)",
                           *b));
      }
    }
    q.not_applicable_when_mode_absent = r.boolean("not_applicable_when_mode_absent", false);
  };
#define FQ_COMMON_KEYS                                                                           \
  "id", "paragraph", "title", "text", "source", "decision", "kind", "purposes", "applicability", \
      "basis", "not_applicable_when_mode_absent"
  if (kind == "threshold") {
    TableReader r(t, st.file, path,
                  {FQ_COMMON_KEYS, "metric", "unit", "comparator", "divide_by", "absolute_value",
                   "limit", "limits"});
    common(r);
    q.rule = read_threshold(r, st);
  } else if (kind == "dutch_roll") {
    TableReader r(t, st.file, path,
                  {FQ_COMMON_KEYS, "damping_ratio_metric", "natural_frequency_metric",
                   "bank_sideslip_ratio_metric", "governing_damping", "limits", "damping_ratio_cap",
                   "frequency_increment"});
    common(r);
    q.rule = read_dutch_roll(r, st);
  } else if (kind == "curve") {
    TableReader r(t, st.file, path,
                  {FQ_COMMON_KEYS, "metric", "unit", "divide_by", "absolute_value", "phase_metric",
                   "axis_phase_metric", "limits"});
    common(r);
    q.rule = read_curve_rule(r, st);
  } else if (kind == "not_graded") {
    TableReader r(t, st.file, path,
                  {FQ_COMMON_KEYS, "reason", "unit", "comparator", "limit", "limits"});
    common(r);
    q.rule = read_not_graded(r, st);
  } else {
    fail_at(*kind_node, st.file, path + ".kind",
            fmt::format("unknown requirement kind '{}' (known: threshold, dutch_roll, curve, "
                        "not_graded)",
                        kind));
  }
#undef FQ_COMMON_KEYS
  return q;
}

Criteria read_criteria(const toml::table& root, const std::string& file) {
  TableReader r(root, file, "",
                {"schema", "id", "spec", "title", "source", "levels", "notes", "roll_performance",
                 "curves", "requirement", "test_plan"});
  Criteria c;
  c.source_name = file;
  c.schema = r.string("schema");
  if (c.schema != kCriteriaSchema) {
    r.fail(*r.find("schema"), "schema",
           fmt::format("unsupported schema '{}' (expected '{}')", c.schema, kCriteriaSchema));
  }
  c.id = r.string("id");
  c.spec = r.string("spec");
  c.title = r.string("title");
  c.source = r.string("source");
  {
    const auto& levels = r.array("levels");
    std::size_t i = 0;
    for (const auto& e : levels) {
      const auto key = fmt::format("levels[{}]", i++);
      if (!e.is_integer()) {
        fail_at(e, file, key,
                fmt::format("expected an integer Level, got {}", io::reading::node_type_name(e)));
      }
      const auto l = e.as_integer()->get();
      if (l < 1 || l > 3 || (!c.levels.empty() && l <= c.levels.back())) {
        fail_at(e, file, key, "levels must be 1, 2 or 3, strictly ascending");
      }
      c.levels.push_back(static_cast<int>(l));
    }
    if (c.levels.empty()) r.fail(levels, "levels", "at least one Level is needed");
  }
  c.notes = r.strings("notes");

  LoadState st;
  st.file = file;
  st.levels = c.levels;
  if (const auto* curves = r.optional_subtable("curves")) {
    for (const auto& [k, v] : *curves) {
      const std::string name(k.str());
      c.curves.emplace(
          name, read_curve(name, expect_table(v, file, "curves." + io::reading::key_segment(name)),
                           file));
    }
  }
  st.curves = &c.curves;
  if (const auto* rows = r.optional_array("roll_performance")) {
    std::vector<const toml::node*> nodes;
    std::size_t i = 0;
    for (const auto& e : *rows) {
      const auto& t = expect_table(e, file, fmt::format("roll_performance[{}]", i));
      TableReader row(t, file, element_path("roll_performance", t, i++),
                      {"level", "class", "category", "flight_phase", "speed_range", "bank_deg",
                       "time_s", "source"});
      RollPerformanceRow p;
      p.when = read_selector(row, st);
      p.bank_deg = row.number("bank_deg");
      p.time_s = row.number("time_s");
      if (!(p.bank_deg > 0) || !std::isfinite(p.bank_deg)) {
        row.fail(*row.find("bank_deg"), "bank_deg", "must be a positive number");
      }
      if (!(p.time_s > 0) || !std::isfinite(p.time_s)) {
        row.fail(*row.find("time_s"), "time_s", "must be a positive number");
      }
      p.source = row.string("source");
      c.roll_performance.push_back(std::move(p));
      nodes.push_back(&e);
    }
    check_unambiguous(c.roll_performance, nodes, st, "roll_performance");
    st.has_roll_performance = !c.roll_performance.empty();
  }
  const auto& reqs = r.array("requirement");
  std::set<std::string> ids;
  std::size_t i = 0;
  for (const auto& e : reqs) {
    const auto& t = expect_table(e, file, fmt::format("requirement[{}]", i));
    const auto path = element_path("requirement", t, i++);
    auto q = read_requirement(t, path, st);
    if (!ids.insert(q.id).second) {
      fail_at(*e.as_table()->get("id"), file, path + ".id",
              fmt::format("duplicate requirement id '{}'", q.id));
    }
    c.requirements.push_back(std::move(q));
  }
  if (c.requirements.empty()) r.fail(reqs, "requirement", "at least one requirement is needed");
  if (const auto* plan = r.optional_array("test_plan")) {
    c.test_plan = io::parse_test_plan(*plan, file, "test_plan");
  }
  return c;
}
}  // namespace

Criteria parse_criteria(std::string_view text, std::string source_name) {
  return read_criteria(io::reading::parse_document(text, source_name), source_name);
}

Criteria load_criteria(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw InputError(SourceLocation{file.string(), 0, 0, ""}, "cannot open criteria file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_criteria(text.str(), file.string());
}

}  // namespace fqcheck::criteria
