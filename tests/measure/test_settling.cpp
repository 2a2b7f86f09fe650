#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/measure/settling.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;

TEST_CASE("time to steady state: analytic decays", "[settling]") {
  // x = e^{-t/2}: largest excursion 1, 5 % band -> last exit at 2 ln 20 = 5.991 s
  auto tr =
      test::make_trace(0, 20, 20, {{"beta", "deg", [](double t) { return std::exp(-t / 2); }}});
  auto m = measure_time_to_steady_state(tr, {});
  REQUIRE(m.ok());
  CHECK(m.value == Approx(2 * std::log(20.0)).epsilon(1e-3));
  TimeToSteadyStateOptions o;
  o.band_absolute_canonical_unit = 0.1;
  CHECK(measure_time_to_steady_state(tr, o).value == Approx(2 * std::log(10.0)).epsilon(1e-3));
  // damped oscillation: last exit is the last band crossing; first entry the first one
  auto osc = test::make_trace(
      0, 60, 50, {{"beta", "deg", [](double t) { return std::exp(-0.2 * t) * std::cos(t); }}});
  // independent: scan |x| > 0.05 densely
  double last = 0, first = -1;
  for (double t = 0; t < 60; t += 1e-4) {
    const double v = std::abs(std::exp(-0.2 * t) * std::cos(t));
    if (v > 0.05) last = t;
    if (first < 0 && v <= 0.05) first = t;
  }
  CHECK(measure_time_to_steady_state(osc, {}).value == Approx(last).margin(0.01));
  TimeToSteadyStateOptions fe;
  fe.rule = SettlingRule::first_entry;
  CHECK(measure_time_to_steady_state(osc, fe).value == Approx(first).margin(0.01));
}

TEST_CASE("time to steady state failure paths", "[settling]") {
  auto grow = test::make_trace(
      0, 20, 20, {{"beta", "deg", [](double t) { return std::exp(0.1 * t) * std::sin(t); }}});
  CHECK(reason_code(measure_time_to_steady_state(grow, {}).reason) == reason::not_settled);
  auto zero = test::make_trace(0, 20, 20, {{"beta", "deg", [](double) { return 0.0; }}});
  CHECK(reason_code(measure_time_to_steady_state(zero, {}).reason) == reason::no_response);
  TimeToSteadyStateOptions o;
  o.band_fraction = 0;
  CHECK(reason_code(measure_time_to_steady_state(zero, o).reason) == reason::invalid_option);
}

TEST_CASE("maximum control deflections", "[settling]") {
  auto tr = test::make_trace(0, 10, 100,
                             {{"delta_r", "rad", [](double t) { return -0.05 * std::sin(t); }},
                              {"delta_r_sas", "deg", [](double t) { return 1.5 * std::cos(t); }}});
  auto r = measure_max_control_deflection(tr, {});
  REQUIRE(r.rudder.ok());
  CHECK(r.rudder.value == Approx(0.05 * 57.29577951308232).epsilon(1e-4));
  CHECK(r.augmentation.value == Approx(1.5));
  auto only = test::make_trace(0, 10, 100, {{"delta_r", "deg", [](double t) { return t; }}});
  auto r2 = measure_max_control_deflection(only, {});
  CHECK(r2.rudder.value == Approx(10.0));
  CHECK(reason_code(r2.augmentation.reason) == reason::missing_channel);
}
