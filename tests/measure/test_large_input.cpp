#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/measure/large_input.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;

namespace {
const char* kC1 = "mc135_cruise1_aileron_step_1deg.csv";
const char* kC2 = "mc135_cruise2_aileron_step_1deg.csv";
const char* kPA = "mc135_power_approach_aileron_step_1deg.csv";
}  // namespace

TEST_CASE("published traces: P2/P1 matches the program's quick-check values", "[large_input]") {
  // mc135-airframe.md 6.5: C1 0.7979; PA 0.06419; C2 "about 0.71" = trace 0.61/0.8578 (the
  // print 0.7009 is judged damaged). Unflagged rows only; 2 %.
  struct Row {
    const char* file;
    double expected;
  };
  for (auto [file, expected] : {Row{kC1, 0.7979}, Row{kC2, 0.61 / 0.8578}, Row{kPA, 0.06419}}) {
    auto tr = test::published_column(file, "p_deg_s", "p", "deg/s");
    FirstMinimumOptions o;
    o.pre_input_value_canonical_unit = 0.0;  // trim; the t = 0 row of p is empty/flagged
    auto m = measure_roll_rate_first_minimum_ratio(tr, o);
    INFO(file << " " << m.reason);
    REQUIRE(m.ok());
    CHECK(m.unit == "%");
    CHECK(m.value == Approx(100 * expected).epsilon(0.02));
  }
}

TEST_CASE("first-minimum ratio on an analytic roll response", "[large_input]") {
  // p = 1 - e^{-t} + 0.3 e^{-0.1 t} sin(1.2 t): first peak and minimum found independently by
  // a dense scan of the function.
  auto f = [](double t) {
    return t < 0 ? 0.0 : 1 - std::exp(-t) + 0.3 * std::exp(-0.1 * t) * std::sin(1.2 * t);
  };
  double p1 = 0, p2 = 0;
  bool got1 = false;
  for (double t = 1e-3; t < 20; t += 1e-4) {
    const double a = f(t - 1e-4), b = f(t), c = f(t + 1e-4);
    if (!got1 && b > a && b >= c)
      p1 = b, got1 = true;
    else if (got1 && b < a && b <= c) {
      p2 = b;
      break;
    }
  }
  auto tr = test::make_trace(-1, 20, 20, {{"p", "deg/s", f}});
  auto m = measure_roll_rate_first_minimum_ratio(tr, {});
  REQUIRE(m.ok());
  CHECK(m.value == Approx(100 * p2 / p1).epsilon(1e-3));
  SECTION("left roll, mirrored") {
    auto tl = test::make_trace(
        -1, 20, 20, {{"p", "rad/s", [&](double t) { return -f(t) / 57.29577951308232; }}});
    FirstMinimumOptions o;
    o.direction = RollDirection::left;
    auto ml = measure_roll_rate_first_minimum_ratio(tl, o);
    REQUIRE(ml.ok());
    CHECK(ml.value == Approx(m.value).epsilon(1e-6));
  }
  SECTION("input removed before the minimum: p at removal") {
    FirstMinimumOptions o;
    o.input_removal_s = 3.0;
    auto mr = measure_roll_rate_first_minimum_ratio(tr, o);
    REQUIRE(mr.ok());
    CHECK(mr.value == Approx(100 * f(3.0) / p1).epsilon(2e-3));
    bool noted = false;
    for (auto& n : mr.provenance.notes) noted = noted || n.find("removal") != std::string::npos;
    CHECK(noted);
  }
}

TEST_CASE("first minimum of the opposite sign is reported signed", "[large_input]") {
  auto f = [](double t) {
    return t < 0 ? 0.0 : std::exp(-0.05 * t) * std::sin(t) + 0.2 * (1 - std::exp(-t));
  };
  auto tr = test::make_trace(-1, 15, 50, {{"p", "deg/s", f}});
  auto m = measure_roll_rate_first_minimum_ratio(tr, {});
  REQUIRE(m.ok());
  CHECK(m.value < 0);
  CHECK_FALSE(m.provenance.notes.empty());
}

TEST_CASE("first-minimum failure paths", "[large_input]") {
  auto mono =
      test::make_trace(0, 10, 10, {{"p", "deg/s", [](double t) { return 1 - std::exp(-t); }}});
  CHECK(reason_code(measure_roll_rate_first_minimum_ratio(mono, {}).reason) == reason::not_reached);
  auto flat = test::make_trace(0, 10, 10, {{"p", "deg/s", [](double) { return 0.0; }}});
  CHECK(reason_code(measure_roll_rate_first_minimum_ratio(flat, {}).reason) == reason::no_response);
  FirstMinimumOptions o;
  o.input_start_s = 50;
  auto osc = test::make_trace(0, 10, 10, {{"p", "deg/s", [](double t) { return std::sin(t); }}});
  CHECK(reason_code(measure_roll_rate_first_minimum_ratio(osc, o).reason) ==
        reason::window_outside_record);
}

TEST_CASE("sideslip at the 90-deg bank change", "[large_input]") {
  // phi = -45 + 30 t (from -45 deg), beta = 0.2 + 0.5 t: 90 deg change at t = 3 s,
  // Delta beta = 1.5 deg, adverse for a right roll.
  auto tr = test::make_trace(0, 5, 7,
                             {{"phi", "deg", [](double t) { return -45 + 30 * t; }},
                              {"beta", "deg", [](double t) { return 0.2 + 0.5 * t; }}});
  auto m = measure_sideslip_at_bank_change(tr, {});
  REQUIRE(m.ok());
  CHECK(m.value == Approx(1.5).epsilon(1e-9));
  CHECK(m.provenance.points.at(0).time_s == Approx(3.0));
  bool adverse = false;
  for (auto& [k, v] : m.provenance.parameters)
    if (k == "adverse") adverse = v == 1.0;
  CHECK(adverse);
  SECTION("left roll with right sideslip is proverse") {
    auto tl = test::make_trace(0, 5, 7,
                               {{"phi", "deg", [](double t) { return 45 - 30 * t; }},
                                {"beta", "deg", [](double t) { return 0.5 * t; }}});
    SideslipAtBankChangeOptions o;
    o.direction = RollDirection::left;
    auto ml = measure_sideslip_at_bank_change(tl, o);
    REQUIRE(ml.ok());
    CHECK(ml.value == Approx(1.5));
    for (auto& [k, v] : ml.provenance.parameters)
      if (k == "adverse") CHECK(v == 0.0);
  }
  SECTION("not reached") {
    auto ts = test::make_trace(0, 2, 10,
                               {{"phi", "deg", [](double t) { return 30 * t; }},
                                {"beta", "deg", [](double t) { return t; }}});
    CHECK(reason_code(measure_sideslip_at_bank_change(ts, {}).reason) == reason::not_reached);
  }
  SECTION("missing bank channel") {
    auto tb = test::make_trace(0, 2, 10, {{"beta", "deg", [](double t) { return t; }}});
    CHECK(reason_code(measure_sideslip_at_bank_change(tb, {}).reason) == reason::missing_channel);
  }
}

TEST_CASE("bank angle at time and k", "[large_input]") {
  // phi = 10 (t - 1)^2 after an input at 1 s, sampled at 3 Hz: phi(1 + 2 s) = 40 deg between
  // samples 2.9999/3.3333 (linear interpolation error bounded by the curvature: 0.28 deg)
  auto tr = test::make_trace(
      0, 5, 100, {{"phi", "deg", [](double t) { return t < 1 ? 0.0 : 10 * (t - 1) * (t - 1); }}});
  BankAngleAtTimeOptions o;
  o.input_start_s = 1.0;
  o.time_after_input_s = 2.0;
  o.required_bank_change_deg = 30.0;
  auto r = measure_bank_angle_at_time(tr, o);
  REQUIRE(r.bank_angle_at_time.ok());
  CHECK(r.bank_angle_at_time.value == Approx(40.0).margin(1e-3));
  CHECK(r.roll_performance_ratio.value == Approx(40.0 / 30.0).margin(1e-4));
  o.required_bank_change_deg = NAN;
  CHECK(reason_code(measure_bank_angle_at_time(tr, o).roll_performance_ratio.reason) ==
        reason::missing_parameter);
  o.time_after_input_s = 10;
  CHECK(reason_code(measure_bank_angle_at_time(tr, o).bank_angle_at_time.reason) ==
        reason::window_outside_record);
}
