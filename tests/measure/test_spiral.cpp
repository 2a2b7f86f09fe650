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
  for (auto [t2, record, wobble, phi0] :
       {Row{15, 30, 0, 20}, Row{15, 30, 0, -20}, Row{60, 30, 0, 20}, Row{200, 60, 0, 20},
        Row{15, 30, 0.5, 20}, Row{60, 40, 0.5, 20}}) {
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
    CHECK(has_note(r.time_to_double, t2 > record ? "extrapolated" : "directly"));
    REQUIRE(r.time_to_half.ok());
    CHECK(std::isinf(r.time_to_half.value));
  }
}

TEST_CASE("convergent spiral: time to double +inf, time to half", "[spiral]") {
  struct Row {
    double thalf, record;
  };
  for (auto [thalf, record] : {Row{20, 60}, Row{100, 30}, Row{41.6 * std::log(2.0), 30}}) {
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

TEST_CASE("release later in the record; failure paths", "[spiral]") {
  auto f = [](double t) { return t < 3 ? 20.0 : 20 * std::exp(std::log(2.0) / 10 * (t - 3)); };
  auto tr = test::make_trace(0, 30, 10, {{"phi", "deg", f}});
  SpiralOptions o;
  o.release_s = 3;
  CHECK(measure_spiral(tr, o).time_to_double.value == Approx(10).epsilon(0.01));
  auto zero = test::make_trace(0, 30, 10, {{"phi", "deg", [](double) { return 0.0; }}});
  CHECK(reason_code(measure_spiral(zero, {}).time_to_double.reason) == reason::no_response);
  auto shortrec =
      test::make_trace(0, 3, 10, {{"phi", "deg", [](double t) { return 20 + t * 0.1; }}});
  CHECK(reason_code(measure_spiral(shortrec, {}).time_to_double.reason) == reason::not_reached);
  o.release_s = 100;
  CHECK(reason_code(measure_spiral(tr, o).time_to_half.reason) == reason::window_outside_record);
}
