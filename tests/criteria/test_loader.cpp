// Loading the shipped criteria files (values checked against criteria.md) and the failure
// paths: each error names file:line:column and the key.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include <string>

#include "fqcheck/core/error.hpp"
#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/io/case_file.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::criteria;

namespace {
std::string shipped(const char* name) {
  return std::string(FQCHECK_SOURCE_DIR) + "/criteria/" + name;
}

Conditions at(int level, AircraftClass c, Category k, std::optional<SpeedRange> s = {}) {
  return Conditions{level, c, k, std::nullopt, s, std::nullopt};
}

// A minimal valid file; line numbers of the keys are used by the failure tests.
const std::string kBase =
    "schema = \"fqcheck-criteria/1\"\n"       // 1
    "id = \"t\"\n"                            // 2
    "spec = \"TEST\"\n"                       // 3
    "title = \"t\"\n"                         // 4
    "source = \"s\"\n"                        // 5
    "levels = [1, 2]\n"                       // 6
    "\n"                                      // 7
    "[[requirement]]\n"                       // 8
    "id = \"r1\"\n"                           // 9
    "paragraph = \"3.3.1.2\"\n"               // 10
    "title = \"roll mode\"\n"                 // 11
    "text = \"t\"\n"                          // 12
    "source = \"s\"\n"                        // 13
    "kind = \"threshold\"\n"                  // 14
    "purposes = [\"roll_mode\"]\n"            // 15
    "metric = \"roll_mode_time_constant\"\n"  // 16
    "unit = \"s\"\n"                          // 17
    "comparator = \"<=\"\n"                   // 18
    "limit = 1.4\n";                          // 19

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  text.replace(pos, from.size(), to);
  return text;
}

// A curve requirement appended to a base without the threshold requirement's limit.
const std::string kCurveTail =
    "\n"
    "[curves.c]\n"  // +2
    "x_unit = \"deg\"\n"
    "y_unit = \"1\"\n"
    "points = [[0.0, 0.1], [-120.0, 0.1], [-200.0, 0.6], [-360.0, 0.1]]\n"  // +5
    "period = 360.0\n"
    "source = \"s\"\n"
    "\n"
    "[[requirement]]\n"  // +9
    "id = \"r2\"\n"
    "paragraph = \"3.3.2.2.1\"\n"
    "title = \"t\"\n"
    "text = \"t\"\n"
    "source = \"s\"\n"
    "kind = \"curve\"\n"
    "purposes = [\"small_roll\"]\n"
    "metric = \"roll_rate_oscillation_ratio\"\n"
    "unit = \"1\"\n"
    "phase_metric = \"sideslip_phase\"\n"
    "limits = [ { level = 1, curve = \"c\" } ]\n";  // +20

InputError load_error(const std::string& text) {
  try {
    parse_criteria(text, "test.toml");
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError for:\n" << text);
  throw;
}
}  // namespace

TEST_CASE("loader: the minimal file loads", "[loader]") {
  const auto c = parse_criteria(kBase, "test.toml");
  REQUIRE(c.requirements.size() == 1);
  const auto& t = std::get<ThresholdRule>(c.requirements[0].rule);
  CHECK(t.metric == "roll_mode_time_constant");
  CHECK(t.comparator == Comparator::at_most);
  CHECK(*select_limit(t.limits, t.comparator, at(2, AircraftClass::I, Category::A)) == 1.4);
  const auto c2 = parse_criteria(kBase + kCurveTail, "test.toml");
  const auto& curve = c2.curves.at("c");
  CHECK(curve.x.front() == -360.0);  // stored ascending
  CHECK(curve_value(curve, -160.0) == Approx(0.35));
}

TEST_CASE("loader: MIL-F-8785A as applied in the thesis", "[loader]") {
  const auto c = load_criteria(shipped("mil-f-8785a.toml"));
  CHECK(c.spec == "MIL-F-8785A");
  CHECK(c.levels == std::vector<int>{1});
  REQUIRE(c.requirements.size() == 7);
  const char* ids[] = {"8785A-3.3.1.1",   "8785A-3.3.1.2", "8785A-3.3.1.3",  "8785A-3.3.2.2",
                       "8785A-3.3.2.2.1", "8785A-3.3.2.4", "8785A-3.3.2.4.1"};
  for (std::size_t i = 0; i < 7; ++i) CHECK(c.requirements[i].id == ids[i]);
  // Table III Req. 1 with the documented omega_nd,min = 0.4 decision (criteria.md A.2)
  const auto& dr = std::get<DutchRollRule>(find_requirement(c, "8785A-3.3.1.1")->rule);
  const auto l = select_dutch_roll_limits(dr.limits, at(1, AircraftClass::III, Category::C));
  REQUIRE(l);
  CHECK(l->min_damping_ratio == 0.19);
  CHECK(*l->min_damping_frequency_product_rad_s == 0.35);
  CHECK(l->min_natural_frequency_rad_s == 0.4);
  CHECK_THAT(find_requirement(c, "8785A-3.3.1.1")->decision,
             Catch::Contains("0.60") && Catch::Contains("0.65"));
  CHECK_FALSE(dr.cap);
  CHECK_FALSE(dr.increment);
  // K = phi(2 s) / 30 deg (criteria.md A.3)
  const auto* rp =
      select_roll_performance(c.roll_performance, at(1, AircraftClass::III, Category::B));
  REQUIRE(rp);
  CHECK(rp->bank_deg == 30.0);
  CHECK(rp->time_s == 2.0);
  // Figs 22 / 24 = 8785C Figure 4 / 6 middle curves (criteria.md A.4)
  CHECK(curve_minimum(c.curves.at("fig4_middle")) == 0.10);
  CHECK(curve_maximum(c.curves.at("fig4_middle")) == 0.60);
  CHECK(curve_minimum(c.curves.at("fig6_middle")) == 3.0);
  CHECK(curve_maximum(c.curves.at("fig6_middle")) == 10.0);
  const auto& small = *find_requirement(c, "8785A-3.3.2.2.1");
  REQUIRE(small.applicability);
  CHECK(small.applicability->window_dutch_roll_periods == 1.7);
  const auto& large = std::get<ThresholdRule>(find_requirement(c, "8785A-3.3.2.4")->rule);
  CHECK(*large.divide_by == "roll_performance_ratio");
  CHECK(large.absolute_value);
  CHECK(c.test_plan.size() == 9);
}

TEST_CASE("loader: MIL-F-8785C tables by Level - Class and Category", "[loader]") {
  const auto c = load_criteria(shipped("mil-f-8785c.toml"));
  CHECK(c.levels == std::vector<int>{1, 2, 3});
  REQUIRE(c.requirements.size() == 9);
  CHECK(c.curves.size() == 9);
  using AC = AircraftClass;
  using K = Category;
  // Table VII (criteria.md B.3)
  const auto& tau = std::get<ThresholdRule>(find_requirement(c, "8785C-3.3.1.2")->rule);
  struct TauRow {
    int level;
    AC cls;
    K cat;
    double limit;
  };
  const TauRow taus[] = {{1, AC::I, K::A, 1.0},    {1, AC::IV, K::A, 1.0},
                         {1, AC::II_L, K::A, 1.4}, {1, AC::III, K::B, 1.4},
                         {1, AC::II_C, K::C, 1.0}, {1, AC::II_L, K::C, 1.4},
                         {2, AC::IV, K::C, 1.4},   {2, AC::III, K::C, 3.0},
                         {2, AC::I, K::B, 3.0},    {3, AC::IV, K::A, 10.0}};
  for (const auto& r : taus) {
    CAPTURE(r.level, aircraft_class_name(r.cls), category_name(r.cat));
    CHECK(*select_limit(tau.limits, tau.comparator, at(r.level, r.cls, r.cat)) == r.limit);
  }
  // Table VIII
  const auto& spiral = std::get<ThresholdRule>(find_requirement(c, "8785C-3.3.1.3")->rule);
  CHECK(spiral.comparator == Comparator::greater_than);
  CHECK(*select_limit(spiral.limits, spiral.comparator, at(1, AC::III, K::B)) == 20.0);
  CHECK(*select_limit(spiral.limits, spiral.comparator, at(1, AC::III, K::C)) == 12.0);
  CHECK(*select_limit(spiral.limits, spiral.comparator, at(2, AC::III, K::B)) == 8.0);
  CHECK(*select_limit(spiral.limits, spiral.comparator, at(3, AC::I, K::A)) == 4.0);
  // Table VI (criteria.md B.2)
  const auto& dr = std::get<DutchRollRule>(find_requirement(c, "8785C-3.3.1.1")->rule);
  auto l = select_dutch_roll_limits(dr.limits, at(1, AC::III, K::C));
  REQUIRE(l);
  CHECK(*l->min_damping_frequency_product_rad_s == 0.10);
  l = select_dutch_roll_limits(dr.limits, at(1, AC::IV, K::C));
  CHECK(l->min_natural_frequency_rad_s == 1.0);
  l = select_dutch_roll_limits(dr.limits, at(3, AC::IV, K::C));
  CHECK(l->min_damping_ratio == 0.0);
  CHECK_FALSE(l->min_damping_frequency_product_rad_s);
  REQUIRE(dr.cap);
  CHECK(dr.cap->classes == std::vector<AC>{AC::III});
  CHECK(dr.cap->max_required_damping_ratio == 0.7);
  REQUIRE(dr.increment);
  CHECK(*select_limit(dr.increment->coefficient_rad_s, Comparator::at_least, at(2, AC::I, K::A)) ==
        0.009);
  // 3.3.2.4 adverse / proverse
  const auto& beta = std::get<ThresholdRule>(find_requirement(c, "8785C-3.3.2.4")->rule);
  CHECK(beta.by_direction);
  auto dir = at(1, AC::III, K::B);
  dir.direction = SideslipDirection::adverse;
  CHECK(*select_limit(beta.limits, beta.comparator, dir) == 10.0);
  dir.direction = SideslipDirection::proverse;
  CHECK(*select_limit(beta.limits, beta.comparator, dir) == 3.0);
  dir.category = K::A;
  CHECK(*select_limit(beta.limits, beta.comparator, dir) == 2.0);
  dir.level = 3;
  CHECK_FALSE(select_limit(beta.limits, beta.comparator, dir));
  // Figure boundaries
  const auto& fig4 = std::get<CurveRule>(find_requirement(c, "8785C-3.3.2.2.1")->rule);
  CHECK(select_curve(fig4.limits, at(1, AC::III, K::B))->curve == "fig4_middle");
  CHECK(select_curve(fig4.limits, at(1, AC::III, K::C))->curve == "fig4_bottom");
  CHECK(select_curve(fig4.limits, at(2, AC::III, K::C))->curve == "fig4_middle");
  CHECK(select_curve(fig4.limits, at(2, AC::III, K::B))->curve == "fig4_top");
  CHECK(select_curve(fig4.limits, at(3, AC::III, K::B)) == nullptr);
  const auto& fig6 = std::get<CurveRule>(find_requirement(c, "8785C-3.3.2.4.1")->rule);
  CHECK(select_curve(fig6.limits, at(1, AC::I, K::A))->curve == "fig6_bottom");
  CHECK(select_curve(fig6.limits, at(2, AC::I, K::A))->curve == "fig6_top");
  CHECK(curve_value(c.curves.at("fig6_top"), -235.0) == 15.0);
  CHECK(curve_value(c.curves.at("fig5_middle"), -65.0) == Approx(0.35));
  // Roll performance, Tables IXa, IXb, IXf (criteria.md B.13)
  struct RpRow {
    int level;
    AC cls;
    K cat;
    std::optional<SpeedRange> speed;
    double bank, time;
  };
  const RpRow rps[] = {
      {1, AC::III, K::B, SpeedRange::M, 30, 2.0}, {1, AC::III, K::B, SpeedRange::L, 30, 2.3},
      {2, AC::III, K::B, SpeedRange::M, 30, 3.3}, {1, AC::III, K::C, std::nullopt, 30, 2.5},
      {3, AC::III, K::A, std::nullopt, 30, 3.0},  {1, AC::III, K::A, SpeedRange::M, 30, 1.5},
      {1, AC::IV, K::B, SpeedRange::L, 90, 1.7},  {1, AC::IV, K::A, SpeedRange::M, 90, 1.3},
      {3, AC::IV, K::B, SpeedRange::VL, 90, 3.7}, {1, AC::II_C, K::C, std::nullopt, 25, 1.0},
      {2, AC::II_L, K::B, std::nullopt, 45, 2.8}, {1, AC::I, K::A, std::nullopt, 60, 1.3},
  };
  for (const auto& r : rps) {
    CAPTURE(r.level, aircraft_class_name(r.cls), category_name(r.cat));
    const auto* row =
        select_roll_performance(c.roll_performance, at(r.level, r.cls, r.cat, r.speed));
    REQUIRE(row);
    CHECK(row->bank_deg == r.bank);
    CHECK(row->time_s == r.time);
  }
  CHECK(select_roll_performance(c.roll_performance, at(1, AC::III, K::B)) ==
        nullptr);  // needs speed
  const auto* rs = find_requirement(c, "8785C-3.3.1.4");
  CHECK(std::holds_alternative<ThresholdRule>(rs->rule));
  // The modal requirements: the linear model's modes, or on recorded data the fitted
  // equivalent system's (criteria/criteria.hpp, docs/grading-basis.md).
  CHECK(rs->basis == GradingBasis::equivalent_system);
  CHECK(rs->not_applicable_when_mode_absent);
  for (const char* id : {"8785C-3.3.1.1", "8785C-3.3.1.2", "8785C-3.3.1.3"})
    CHECK(find_requirement(c, id)->basis == GradingBasis::equivalent_system);
  for (const char* id :
       {"8785C-3.3.2.2", "8785C-3.3.2.2.1", "8785C-3.3.2.3", "8785C-3.3.2.4", "8785C-3.3.2.4.1"})
    CHECK(find_requirement(c, id)->basis == GradingBasis::time_history);
  CHECK(c.test_plan.size() == 9);
}

TEST_CASE("loader: failures name file:line:column and the key", "[loader]") {
  struct Row {
    const char* what;
    std::string text;
    long line;
    long column;  // 0 = not checked
    std::string key;
    const char* message;
  };
  const std::string no_limit = replace(kBase, "limit = 1.4\n", "");
  const Row rows[] = {
      {"syntax error", replace(kBase, "limit = 1.4", "limit = 1.4.5"), 19, 0, "",
       "TOML syntax error: "},
      {"unknown metric", replace(kBase, "\"roll_mode_time_constant\"", "\"roll_time\""), 16, 10,
       "requirement.r1.metric", "unknown metric 'roll_time'"},
      {"unknown purpose", replace(kBase, "[\"roll_mode\"]", "[\"roll\"]"), 15, 12,
       "requirement.r1.purposes", "unknown maneuver purpose 'roll'"},
      {"missing limit", no_limit, 8, 0, "requirement.r1.limits", "missing required key 'limits'"},
      {"wrong type", replace(kBase, "limit = 1.4", "limit = \"1.4\""), 19, 9,
       "requirement.r1.limit", "expected a number, got a string"},
      {"unknown key", kBase + "limt = 2.0\n", 20, 1, "requirement.r1.limt",
       "unknown key 'limt' (known keys: id, paragraph, title, "},
      {"unknown top-level key", "color = 1\n" + kBase, 1, 1, "color",
       "unknown key 'color' (known keys: schema, id, "},
      {"id that needs quoting",
       replace(kBase, "id = \"r1\"", "id = \"8785C-3.3.1.2\"") + "limt = 2\n", 20, 1,
       "requirement.\"8785C-3.3.1.2\".limt", "unknown key 'limt'"},
      {"requirement without an id", replace(kBase, "id = \"r1\"\n", ""), 8, 0, "requirement[0].id",
       "missing required key 'id'"},
      {"unit differs from registry", replace(kBase, "unit = \"s\"", "unit = \"ms\""), 17, 8,
       "requirement.r1.unit", "registry unit 's'"},
      {"bad comparator", replace(kBase, "\"<=\"", "\"=<\""), 18, 14, "requirement.r1.comparator",
       "unknown comparator"},
      {"undeclared Level", replace(kBase, "limit = 1.4", "limits = [ { level = 3, value = 1.0 } ]"),
       19, 22, "requirement.r1.limits[0].level", "Level 3"},
      {"unknown Class",
       replace(kBase, "limit = 1.4", "limits = [ { class = \"V\", value = 1.0 } ]"), 19, 0,
       "requirement.r1.limits[0].class", "unknown aircraft Class 'V'"},
      {"infinite limit", replace(kBase, "limit = 1.4", "limit = inf"), 19, 0,
       "requirement.r1.limit", "finite number"},
      {"infinite limit row", replace(kBase, "limit = 1.4", "limits = [ { value = -inf } ]"), 19, 0,
       "requirement.r1.limits[0].value", "finite number"},
      {"unknown basis", replace(kBase, "limit = 1.4", "limit = 1.4\nbasis = \"vibes\""), 20, 0,
       "requirement.r1.basis", "unknown grading basis 'vibes'"},
      {"unknown kind", replace(kBase, "\"threshold\"", "\"band\""), 14, 8, "requirement.r1.kind",
       "unknown requirement kind"},
      {"missing kind", replace(kBase, "kind = \"threshold\"\n", ""), 8, 0, "requirement.r1.kind",
       "missing required key 'kind'"},
      {"bad schema", replace(kBase, "fqcheck-criteria/1", "fqcheck-criteria/9"), 1, 10, "schema",
       "unsupported schema"},
      {"duplicate id", kBase + "\n" + kBase.substr(kBase.find("[[requirement]]")), 22, 6,
       "requirement.r1.id", "duplicate requirement id"},
      {"non-monotonic curve x",
       no_limit + "limit = 1.4\n" + replace(kCurveTail, "[-200.0, 0.6]", "[-100.0, 0.6]"), 24, 38,
       "curves.c.points[2]", "not strictly monotonic"},
      {"NaN curve point",
       no_limit + "limit = 1.4\n" + replace(kCurveTail, "[-200.0, 0.6]", "[-200.0, nan]"), 24, 47,
       "curves.c.points[2][1]", "expected a finite number, got nan"},
      {"periodic curve not continuous",
       no_limit + "limit = 1.4\n" + replace(kCurveTail, "[-360.0, 0.1]", "[-360.0, 0.2]"), 24, 10,
       "curves.c.points", "continuous"},
      {"unknown curve",
       no_limit + "limit = 1.4\n" + replace(kCurveTail, "curve = \"c\"", "curve = \"d\""), 39, 0,
       "requirement.r2.limits[0].curve", "unknown curve 'd'"},
      {"overlapping curve rows",
       no_limit + "limit = 1.4\n" +
           replace(kCurveTail, "{ level = 1, curve = \"c\" }",
                   "{ level = 1, curve = \"c\" }, { category = \"B\", curve = \"c\" }"),
       39, 0, "requirement.r2.limits[1]", "both apply"},
      {"k without roll performance", kBase + "divide_by = \"roll_performance_ratio\"\n", 20, 13,
       "requirement.r1.divide_by", "[[roll_performance]]"},
  };
  for (const auto& r : rows) {
    CAPTURE(r.what);
    const auto e = load_error(r.text);
    CHECK(e.where().file == "test.toml");
    CHECK(e.where().line == r.line);
    CHECK(e.where().column >= 1);
    if (r.column) CHECK(e.where().column == r.column);
    CHECK(e.where().key == r.key);
    CHECK_THAT(e.message(), Catch::Contains(r.message));
    // the formatted message carries all of it
    CHECK_THAT(std::string(e.what()),
               Catch::StartsWith("test.toml:" + std::to_string(r.line) + ":"));
  }
}

TEST_CASE("loader: a missing file is an InputError", "[loader]") {
  CHECK_THROWS_AS(load_criteria("/nonexistent/criteria.toml"), InputError);
}

TEST_CASE("case and criteria files word the same mistakes alike", "[loader][case]") {
  // One reader for every file kind (io/internal/toml_reader.hpp): the same mistake in a case
  // file and in a criteria file gets the same message, an id-style key path and the mistake's
  // line:column.
  std::ifstream in(fqcheck::testing::data_path("cases/example_dimensional.toml"));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string case_text = ss.str();
  REQUIRE_NOTHROW(parse_case(case_text, "c.toml"));
  struct Site {
    std::string text, key;
    long line, column;  // column 0: a table's position, not checked
  };
  struct Row {
    const char* mistake;
    Site in_case, in_criteria;
    std::string message;  // both messages start with it
  };
  const std::string no_limit = replace(kBase, "limit = 1.4\n", "");
  const Row rows[] = {
      {"unknown key",
       {replace(case_text, "category = \"B\"", "category = \"B\"\ncolour = 1"),
        "condition.cruise.colour", 10, 1},
       {kBase + "colour = 1\n", "requirement.r1.colour", 20, 1},
       "unknown key 'colour' (known keys: id, "},
      {"missing key",
       {replace(case_text, "unit = \"per_rad\"\n", ""), "condition.cruise.derivatives.unit", 13, 0},
       {replace(kBase, "unit = \"s\"\n", ""), "requirement.r1.unit", 8, 0},
       "missing required key 'unit'"},
      {"string for a number",
       {replace(case_text, "true_airspeed_ft_s = 726.5", "true_airspeed_ft_s = \"726.5\""),
        "condition.cruise.true_airspeed_ft_s", 10, 22},
       {replace(kBase, "limit = 1.4", "limit = \"1.4\""), "requirement.r1.limit", 19, 9},
       "expected a number, got a string"},
      {"integer for a string",
       {replace(case_text, "category = \"B\"", "category = 2"), "condition.cruise.category", 9, 12},
       {replace(kBase, "title = \"roll mode\"", "title = 2"), "requirement.r1.title", 11, 9},
       "expected a string, got an integer"},
      {"NaN",
       {replace(case_text, "Y_p = -1.3365", "Y_p = nan"), "condition.cruise.derivatives.Y_p", 18,
        7},
       {no_limit + "limit = 1.4\n" + replace(kCurveTail, "[-200.0, 0.6]", "[-200.0, nan]"),
        "curves.c.points[2][1]", 24, 47},
       "expected a finite number, got nan"},
      {"element without its id",
       {replace(case_text, "id = \"cruise\"\n", ""), "condition[0].id", 7, 0},
       {replace(kBase, "id = \"r1\"\n", ""), "requirement[0].id", 8, 0},
       "missing required key 'id'"},
      {"TOML syntax",
       {replace(case_text, "true_airspeed_ft_s = 726.5", "true_airspeed_ft_s = 726.5.5"), "", 10,
        0},
       {replace(kBase, "limit = 1.4", "limit = 1.4.5"), "", 19, 0},
       "TOML syntax error: "},
  };
  for (const auto& r : rows) {
    CAPTURE(r.mistake);
    std::string messages[2];
    for (int kind = 0; kind < 2; ++kind) {
      const Site& site = kind == 0 ? r.in_case : r.in_criteria;
      const std::string file = kind == 0 ? "c.toml" : "test.toml";
      CAPTURE(file);
      try {
        if (kind == 0) {
          (void)parse_case(site.text, file);
        } else {
          (void)parse_criteria(site.text, file);
        }
        FAIL("accepted");
      } catch (const InputError& e) {
        CHECK(e.where().file == file);
        CHECK(e.where().key == site.key);
        CHECK(e.where().line == site.line);
        CHECK(e.where().column >= 1);
        if (site.column) CHECK(e.where().column == site.column);
        CHECK_THAT(e.message(), Catch::StartsWith(r.message));
        messages[kind] = e.message();
      }
    }
    // Word for word the same up to the list of known keys (which differs by table).
    CHECK(messages[0].substr(0, messages[0].find(" (known keys:")) ==
          messages[1].substr(0, messages[1].find(" (known keys:")));
  }
}
