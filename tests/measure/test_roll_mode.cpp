#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/measure/roll_mode.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;

TEST_CASE("first-order decay after removal: tau within 1 %", "[roll_mode]") {
  for (double tau : {0.5, 0.88, 1.1, 1.61, 3.0}) {
    for (double rate : {20.0, 100.0}) {
      for (auto origin : {DecayOrigin::peak_after_removal, DecayOrigin::at_removal}) {
        // 5-deg/s... step response for 2 s then decay (removal between samples: 2.013 s)
        const double tr_s = 2.013, k = 5 * (1 - std::exp(-tr_s / tau));
        auto f = [&](double t) {
          if (t < 0) return 0.0;
          if (t < tr_s) return 5 * (1 - std::exp(-t / tau));
          return k * std::exp(-(t - tr_s) / tau);
        };
        auto tr = test::make_trace(-0.5, 12, rate, {{"p", "deg/s", f}});
        RollModeOptions o;
        o.input_removal_s = tr_s;
        o.origin = origin;
        auto m = measure_roll_mode_time_constant(tr, o);
        INFO("tau " << tau << " rate " << rate << " " << m.reason);
        REQUIRE(m.ok());
        CHECK(m.value == Approx(tau).epsilon(0.01));
      }
    }
  }
}

TEST_CASE("rise form: 63.2 % of the steady roll rate", "[roll_mode]") {
  for (double tau : {0.5, 1.1, 2.0}) {
    auto f = [&](double t) { return t < 1 ? 0.3 : 0.3 - 4 * (1 - std::exp(-(t - 1) / tau)); };
    auto tr = test::make_trace(
        0, 1 + 12 * tau, 50, {{"p", "rad/s", [&](double t) { return f(t) / 57.29577951308232; }}});
    RollModeOptions o;
    o.form = RollModeForm::rise_after_step;
    o.input_start_s = 1.0;
    auto m = measure_roll_mode_time_constant(tr, o);
    INFO(m.reason);
    REQUIRE(m.ok());
    CHECK(m.value == Approx(tau).epsilon(0.01));
    o.steady_value_canonical_unit = 0.3 - 4;
    CHECK(measure_roll_mode_time_constant(tr, o).value == Approx(tau).epsilon(0.01));
  }
}

TEST_CASE("roll mode failure paths", "[roll_mode]") {
  auto decay =
      test::make_trace(0, 1, 20, {{"p", "deg/s", [](double t) { return std::exp(-t / 2); }}});
  RollModeOptions o;
  CHECK(reason_code(measure_roll_mode_time_constant(decay, o).reason) == reason::missing_parameter);
  o.input_removal_s = 0.0;
  CHECK(reason_code(measure_roll_mode_time_constant(decay, o).reason) == reason::not_reached);
  auto zero = test::make_trace(0, 5, 20, {{"p", "deg/s", [](double) { return 0.0; }}});
  CHECK(reason_code(measure_roll_mode_time_constant(zero, o).reason) == reason::no_response);
  RollModeOptions r;
  r.form = RollModeForm::rise_after_step;
  auto osc =
      test::make_trace(0, 5, 20, {{"p", "deg/s", [](double t) { return 1 + std::sin(3 * t); }}});
  CHECK(reason_code(measure_roll_mode_time_constant(osc, r).reason) == reason::not_settled);
  auto bank = test::make_trace(0, 5, 20, {{"p", "deg", [](double t) { return t; }}});
  CHECK(reason_code(measure_roll_mode_time_constant(bank, o).reason) ==
        reason::wrong_unit_dimension);
}

TEST_CASE("decay: the peak of the roll the input drove - not the opposite Dutch-roll swing",
          "[roll_mode]") {
  // After the removal p decays from +2 deg/s (tau 1.2 s) while a Dutch-roll swing drives it
  // to -3 deg/s within the peak search: K must be the +2 deg/s, T0 at the removal.
  const double tau = 1.2, tr_s = 2.0;
  auto f = [&](double t) {
    if (t < tr_s) return 0.0;
    const double x = t - tr_s;
    return 2.0 * std::exp(-x / tau) - 5.0 * std::sin(1.2 * x) * std::exp(-0.1 * x) * (x > 0.3);
  };
  auto tr = test::make_trace(0, 12, 100, {{"p", "deg/s", f}});
  RollModeOptions o;
  o.input_removal_s = tr_s;
  o.origin = DecayOrigin::peak_after_removal;
  o.peak_search_s = 3.0;
  auto m = measure_roll_mode_time_constant(tr, o);
  REQUIRE(m.ok());
  double k = NAN;
  for (const auto& [name, v] : m.provenance.parameters)
    if (name == "K_deg_s") k = v;
  CHECK(k > 0.0);
  CHECK(k == Approx(2.0).epsilon(0.01));
}
