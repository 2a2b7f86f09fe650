#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/measure/spiral.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;

namespace {
bool has_note(const Measurement& m, const std::string& word) {
  for (auto& n : m.provenance.notes)
    if (n.find(word) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("exponential growth: time to double within 1 %", "[spiral]") {
  struct Row {
    double t2, record, wobble, phi0;
  };
  for (auto row : {Row{15, 30, 0, 20}, Row{15, 30, 0, -20}, Row{60, 30, 0, 20}, Row{200, 60, 0, 20},
                   Row{15, 30, 0.5, 20}, Row{60, 40, 0.5, 20}}) {
    // plain copies: lambdas cannot capture structured bindings in C++20 with clang 14
    const double t2 = row.t2, record = row.record, wobble = row.wobble, phi0 = row.phi0;
    const double lam = std::log(2.0) / t2;
    auto f = [&](double t) {
      return phi0 * std::exp(lam * t) + wobble * std::exp(-0.03 * t) * std::sin(0.9 * t);
    };
    auto tr = test::make_trace(0, record, 20, {{"phi", "deg", f}});
    auto r = measure_spiral(tr, {});
    INFO("T2 " << t2 << " record " << record << " wobble " << wobble << " "
               << r.time_to_double.reason);
    REQUIRE(r.time_to_double.ok());
    CHECK(r.time_to_double.value == Approx(t2).epsilon(0.01));
    CHECK(has_note(r.time_to_double, "fitted trend"));
    REQUIRE(r.time_to_half.ok());
    CHECK(std::isinf(r.time_to_half.value));
  }
}

TEST_CASE("convergent spiral: time to double +inf - time to half", "[spiral]") {
  struct Row {
    double thalf, record;
  };
  for (auto row : {Row{20, 60}, Row{100, 30}, Row{41.6 * std::log(2.0), 30}}) {
    const double thalf = row.thalf, record = row.record;
    auto f = [&](double t) { return 20 * std::exp(-std::log(2.0) / thalf * t); };
    auto tr = test::make_trace(0, record, 10, {{"phi", "deg", f}});
    auto r = measure_spiral(tr, {});
    REQUIRE(r.time_to_double.ok());
    CHECK(std::isinf(r.time_to_double.value));
    CHECK(r.time_to_double.value > 0);
    CHECK_FALSE(r.time_to_double.provenance.notes.empty());
    REQUIRE(r.time_to_half.ok());
    CHECK(r.time_to_half.value == Approx(thalf).epsilon(0.01));
  }
}

TEST_CASE("release later in the record - failure paths", "[spiral]") {
  auto f = [](double t) { return t < 3 ? 20.0 : 20 * std::exp(std::log(2.0) / 10 * (t - 3)); };
  auto tr = test::make_trace(0, 30, 10, {{"phi", "deg", f}});
  SpiralOptions o;
  o.release_s = 3;
  CHECK(measure_spiral(tr, o).time_to_double.value == Approx(10).epsilon(0.01));
  auto zero = test::make_trace(0, 30, 10, {{"phi", "deg", [](double) { return 0.0; }}});
  CHECK(reason_code(measure_spiral(zero, {}).time_to_double.reason) == reason::no_response);
  auto shortrec =
      test::make_trace(0, 3, 10, {{"phi", "deg", [](double t) { return 20 + t * 0.1; }}});
  CHECK(reason_code(measure_spiral(shortrec, {}).time_to_double.reason) ==
        reason::record_too_short);
  o.release_s = 100;
  CHECK(reason_code(measure_spiral(tr, o).time_to_half.reason) == reason::window_outside_record);
}

TEST_CASE("spiral: trend with a Dutch-roll wobble and the roll subsidence - both signs",
          "[spiral]") {
  // phi = 20 e^{lambda t} + wobble at the Dutch-roll frequency (given, as a check gives it)
  // + roll subsidence: the fitted trend's ln 2 / |lambda| within 1 %, the sign decided.
  struct Row {
    double lambda, wobble, record;
  };
  const double w = 0.9, sigma = 0.02, tau = 1.4;
  for (auto row : {Row{-0.0093, 2.0, 200}, Row{-0.024, 3.0, 90}, Row{+0.0125, 1.0, 160},
                   Row{-0.0042, 1.0, 480}}) {
    const double lambda = row.lambda, wobble = row.wobble, record = row.record;
    auto f = [&](double t) {
      return 20 * std::exp(lambda * t) + wobble * std::exp(-sigma * t) * std::sin(w * t + 0.3) -
             4.0 * std::exp(-t / tau);
    };
    auto tr = test::make_trace(0, record, 20, {{"phi", "deg", f}});
    SpiralOptions o;
    o.dutch_roll_period_s = 2 * M_PI / w;
    o.dutch_roll_decay_rate_1_s = sigma;
    o.roll_mode_time_constant_s = tau;
    auto r = measure_spiral(tr, o);
    INFO("lambda " << lambda << " " << r.time_to_half.reason);
    REQUIRE(r.time_to_double.ok());
    REQUIRE(r.time_to_half.ok());
    if (lambda > 0) {
      CHECK(r.time_to_double.value == Approx(std::log(2.0) / lambda).epsilon(0.01));
      CHECK(std::isinf(r.time_to_half.value));
    } else {
      CHECK(r.time_to_half.value == Approx(std::log(2.0) / -lambda).epsilon(0.01));
      CHECK(std::isinf(r.time_to_double.value));
    }
  }
}

TEST_CASE("spiral: a bank angle that runs away through zero diverges - never halves", "[spiral]") {
  // MC-135 Cruise 1 with C_n_beta = -0.004 (roots +0.875, +0.057): phi 20 -> -62 deg at 5 s
  // and on to -1e22. A signed reading called that "halved"; |phi| and the trend do not.
  auto f = [](double t) { return 20 * (2.0 * std::exp(0.057 * t) - std::exp(0.875 * t) * 1.0); };
  auto tr = test::make_trace(0, 30, 20, {{"phi", "deg", f}});
  auto r = measure_spiral(tr, {});
  REQUIRE(r.time_to_double.ok());
  CHECK(r.time_to_double.value < 1.0);  // ln 2 / 0.875 = 0.79 s
  CHECK(std::isinf(r.time_to_half.value));
}

TEST_CASE(
    "spiral: a record too short to tell the sign gives a lower bound - never a pass by default",
    "[spiral]") {
  // lambda = -0.002 1/s with a large wobble and 2-deg disturbances, 5.5 s of fit: the sign
  // is not decided, and both times are conservative lower bounds.
  auto f = [](double t) {
    return 20 * std::exp(-0.002 * t) + 3.0 * std::sin(0.9 * t) + 2.0 * std::sin(7.3 * t + 1.0);
  };
  auto tr = test::make_trace(0, 10.5, 20, {{"phi", "deg", f}});
  SpiralOptions o;
  o.dutch_roll_period_s = 2 * M_PI / 0.9;
  o.dutch_roll_decay_rate_1_s = 0.0;
  auto r = measure_spiral(tr, o);
  REQUIRE(r.time_to_double.ok());
  bool lower = false;
  for (const auto& [k, v] : r.time_to_double.provenance.parameters)
    if (k == "lower_bound") lower = v != 0.0;
  CHECK(lower);
  CHECK(std::isfinite(r.time_to_double.value));
  CHECK(r.time_to_double.value < std::log(2.0) / 0.002);
}
