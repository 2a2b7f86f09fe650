// Test-plan parsing: the shipped plans equal fqcheck::default_test_plan(); failure paths.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "fqcheck/core/error.hpp"
#include "fqcheck/io/test_plan.hpp"

using namespace fqcheck;
using namespace fqcheck::io;

namespace {
std::vector<ManeuverSpec> parse(const std::string& text) {
  auto root = toml::parse(std::string_view(text), std::string_view("plan.toml"));
  return parse_test_plan(*root["test_plan"].as_array(), "plan.toml");
}

InputError parse_error(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError for:\n" << text);
  throw;  // unreachable
}

bool same_number(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}
}  // namespace

TEST_CASE("test plan: shipped criteria files hold the default plan", "[test_plan]") {
  const auto expected = default_test_plan();
  for (const char* file : {"/criteria/mil-f-8785a.toml", "/criteria/mil-f-8785c.toml"}) {
    const std::string path = std::string(FQCHECK_SOURCE_DIR) + file;
    CAPTURE(path);
    auto root = toml::parse_file(path);
    const auto plan = parse_test_plan(*root["test_plan"].as_array(), path);
    REQUIRE(plan.size() == expected.size());
    for (std::size_t i = 0; i < plan.size(); ++i) {
      const auto& a = plan[i];
      const auto& b = expected[i];
      CAPTURE(b.id);
      CHECK(a.id == b.id);
      CHECK(a.kind == b.kind);
      CHECK(a.purpose == b.purpose);
      CHECK(same_number(a.magnitude_deg, b.magnitude_deg));
      CHECK(same_number(a.start_s, b.start_s));
      CHECK(same_number(a.hold_s, b.hold_s));
      CHECK(same_number(a.second_hold_s, b.second_hold_s));
      CHECK(same_number(a.initial_bank_deg, b.initial_bank_deg));
      CHECK(same_number(a.stop_bank_change_deg, b.stop_bank_change_deg));
      CHECK(same_number(a.duration_s, b.duration_s));
      CHECK(a.note == b.note);
    }
  }
}

TEST_CASE("test plan: defaults and TOML inf", "[test_plan]") {
  const auto plan = parse(R"(
[[test_plan]]
id = "s"
kind = "aileron_step"
purpose = "small_roll"
magnitude_deg = 1
hold_s = inf
duration_s = 10
)");
  REQUIRE(plan.size() == 1);
  CHECK(plan[0].kind == ManeuverKind::aileron_step);
  CHECK(std::isinf(plan[0].hold_s));
  CHECK(std::isnan(plan[0].stop_bank_change_deg));
  CHECK(plan[0].initial_bank_deg == 0.0);
  CHECK(plan[0].magnitude_deg == 1.0);
}

TEST_CASE("test plan: failures name line - column and key", "[test_plan]") {
  struct Row {
    const char* what;
    std::string text;
    long line;
    std::string key;
    const char* message;
  };
  const std::string head = "[[test_plan]]\nid = \"a\"\n";
  const Row rows[] = {
      {"unknown kind",
       head +
           "kind = \"aileron-kick\"\npurpose = \"small_roll\"\nmagnitude_deg = 1\nduration_s = 5\n",
       3, "test_plan.a.kind", "unknown maneuver kind"},
      {"unknown purpose",
       head + "kind = \"aileron-step\"\npurpose = \"roll\"\nmagnitude_deg = 1\nduration_s = 5\n", 4,
       "test_plan.a.purpose", "unknown maneuver purpose"},
      {"unknown key",
       head + "kind = \"aileron-step\"\npurpose = \"small_roll\"\nmagnitude = 1\nduration_s = 5\n",
       5, "test_plan.a.magnitude", "unknown key 'magnitude' (known keys: id, kind, purpose, "},
      {"wrong type",
       head + "kind = \"aileron-step\"\npurpose = \"small_roll\"\nmagnitude_deg = "
              "\"1\"\nduration_s = 5\n",
       5, "test_plan.a.magnitude_deg", "expected a number, got a string"},
      {"NaN start",
       head + "kind = \"aileron-step\"\npurpose = \"small_roll\"\nmagnitude_deg = 1\nstart_s = "
              "nan\nduration_s = 5\n",
       6, "test_plan.a.start_s", "expected a finite number, got nan"},
      {"NaN hold",
       head + "kind = \"aileron-step\"\npurpose = \"small_roll\"\nmagnitude_deg = 1\nhold_s = "
              "nan\nduration_s = 5\n",
       6, "test_plan.a.hold_s", "expected a number or inf, got nan"},
      {"infinite duration",
       head + "kind = \"aileron-step\"\npurpose = \"small_roll\"\nmagnitude_deg = 1\nduration_s = "
              "inf\n",
       6, "test_plan.a.duration_s", "expected a finite number, got inf"},
      {"missing duration",
       head + "kind = \"aileron-step\"\npurpose = \"small_roll\"\nmagnitude_deg = 1\n", 1,
       "test_plan.a.duration_s", "missing required key 'duration_s'"},
      {"doublet without second hold",
       head + "kind = \"rudder-doublet\"\npurpose = \"dutch_roll\"\nmagnitude_deg = 5\nhold_s = "
              "1\nduration_s = 5\n",
       1, "test_plan.a.second_hold_s", "missing required key"},
      {"pulse held forever",
       head + "kind = \"aileron-pulse\"\npurpose = \"roll_mode\"\nmagnitude_deg = 5\nhold_s = "
              "inf\nduration_s = 5\n",
       6, "test_plan.a.hold_s", "finite hold"},
      {"release with magnitude",
       head + "kind = \"bank-release\"\npurpose = \"spiral\"\nmagnitude_deg = 5\ninitial_bank_deg "
              "= 20\nduration_s = 5\n",
       5, "test_plan.a.magnitude_deg", "no control magnitude"},
      {"duplicate id",
       head +
           "kind = \"aileron-step\"\npurpose = \"small_roll\"\nmagnitude_deg = 1\nduration_s = "
           "5\n" +
           head +
           "kind = \"aileron-step\"\npurpose = \"small_roll\"\nmagnitude_deg = 1\nduration_s = 5\n",
       8, "test_plan.a.id", "duplicate maneuver id"},
      {"unsafe id",
       "[[test_plan]]\nid = \"a/b\"\nkind = \"aileron-step\"\npurpose = \"small_roll\"\n"
       "magnitude_deg = 1\nduration_s = 5\n",
       2, "test_plan[0].id", "invalid maneuver id"},
  };
  for (const auto& r : rows) {
    CAPTURE(r.what);
    const auto e = parse_error(r.text);
    CHECK(e.where().file == "plan.toml");
    CHECK(e.where().line == r.line);
    CHECK(e.where().column >= 1);
    CHECK(e.where().key == r.key);
    CHECK_THAT(e.message(), Catch::Contains(r.message));
  }
}
