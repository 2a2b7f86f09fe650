#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/measure/preconditions.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;

TEST_CASE("prepare_signal refuses bad data with a named reason", "[preconditions]") {
  struct Row {
    Trace trace;
    std::string_view code;
  };
  const double nan = std::nan("");
  std::vector<Row> rows;
  rows.push_back({Trace(), reason::empty_trace});
  rows.push_back({Trace({0.0}, {Channel{"beta", "deg", {1.0}}}), reason::too_few_samples});
  rows.push_back(
      {Trace({0.0, nan, 2.0}, {Channel{"beta", "deg", {1, 2, 3}}}), reason::non_finite_time});
  rows.push_back(
      {Trace({0.0, 2.0, 1.0}, {Channel{"beta", "deg", {1, 2, 3}}}), reason::non_increasing_time});
  rows.push_back(
      {Trace({0.0, 1.0, 1.0}, {Channel{"beta", "deg", {1, 2, 3}}}), reason::non_increasing_time});
  rows.push_back(
      {Trace({0.0, 1.0, 2.0}, {Channel{"p", "deg/s", {1, 2, 3}}}), reason::missing_channel});
  rows.push_back({Trace({0.0, 1.0, 2.0}, {Channel{"beta", "deg/s", {1, 2, 3}}}),
                  reason::wrong_unit_dimension});
  rows.push_back({Trace({0.0, 1.0, 2.0}, {Channel{"beta", "deg", {1, INFINITY, 3}}}),
                  reason::non_finite_value});
  rows.push_back(
      {Trace({0.0, 1.0, 2.0}, {Channel{"beta", "deg", {1, nan, 3}}}), reason::non_finite_value});
  for (const auto& r : rows) {
    auto p = prepare_signal(r.trace, "beta", {Dimension::angle}, 3);
    INFO(p.reason);
    CHECK_FALSE(p);
    CHECK(reason_code(p.reason) == r.code);
    CHECK(p.reason.size() > r.code.size() + 2);  // a detail follows the code
  }
}

TEST_CASE("prepare_signal converts to canonical units", "[preconditions]") {
  Trace t({0.0, 1.0, 2.0}, {Channel{"beta", "rad", {0.0, 0.1, -0.2}}});
  auto p = prepare_signal(t, "beta", {Dimension::angle});
  REQUIRE(p);
  CHECK(p.signal->unit == "deg");
  CHECK(p.signal->values[1] == Approx(0.1 * 180 / 3.14159265358979323846));
}

TEST_CASE("interpolation and crossings", "[preconditions]") {
  Trace t({0.0, 1.0, 3.0}, {Channel{"x", "deg", {0.0, 2.0, -2.0}}});
  auto s = *prepare_signal(t, "x", {Dimension::angle}).signal;
  CHECK(*value_at(s, 0.5) == Approx(1.0));
  CHECK(*value_at(s, 2.0) == Approx(0.0));
  CHECK_FALSE(value_at(s, -0.1));
  CHECK_FALSE(value_at(s, 3.1));
  CHECK(*first_crossing(s, 1.0, 0.0, 3.0) == Approx(0.5));
  CHECK(*first_crossing(s, 1.0, 1.0, 3.0) == Approx(1.5));
  CHECK_FALSE(first_crossing(s, 5.0, 0.0, 3.0));
  auto r = samples_in(s, 0.5, 3.0);
  REQUIRE(r);
  CHECK(r->first == 1);
  CHECK(r->last == 2);
  CHECK_FALSE(samples_in(s, 1.1, 2.9));
}
