// Limit curves: interpolation, wrap-around at 0 / -360 deg, ranges, reading band, and the
// Figure 4/5 angle(p/beta) axis rule. Golden values are hand interpolations of the
// criteria.md B.8 polylines.
#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/criteria/curve.hpp"

using namespace fqcheck::criteria;

namespace {
// 8785C Figure 4 middle boundary (criteria.md B.8), ascending x.
Curve fig4_middle() {
  Curve c;
  c.name = "fig4_middle";
  c.x = {-360, -350, -270, -200, -120, 0};
  c.y = {0.10, 0.10, 0.60, 0.60, 0.10, 0.10};
  c.period = 360.0;
  c.uncertainty_x = 3.0;
  c.uncertainty_y = 0.01;
  return c;
}
}  // namespace

TEST_CASE("curve: linear interpolation between breakpoints", "[curve]") {
  const auto c = fig4_middle();
  REQUIRE(curve_defect(c).empty());
  struct Row {
    double x, y;
  };
  // hand values: rise -200 -> -120 from .6 to .1, fall -350 -> -270 from .1 to .6
  const Row rows[] = {{-160, 0.35}, {-310, 0.35}, {-140, 0.225}, {-200, 0.60}, {-235, 0.60},
                      {-120, 0.10}, {-60, 0.10},  {-330, 0.225}, {-355, 0.10}};
  for (const auto& r : rows) {
    CAPTURE(r.x);
    CHECK(curve_value(c, r.x) == Approx(r.y).margin(1e-12));
  }
}

TEST_CASE("curve: periodic wrap-around at 0 / -360 deg", "[curve]") {
  const auto c = fig4_middle();
  struct Row {
    double x, y;
  };
  // x + n * 360 must give the same value: 40 -> -320, -400 -> -40, 200 -> -160
  const Row rows[] = {{0.0, 0.10},    {-360.0, 0.10},   {360.0, 0.10},
                      {40.0, 0.2875}, {-320.0, 0.2875}, {-400.0, 0.10},
                      {200.0, 0.35},  {-520.0, 0.35},   {720.0 - 160.0, 0.35}};
  for (const auto& r : rows) {
    CAPTURE(r.x);
    CHECK(curve_value(c, r.x) == Approx(r.y).margin(1e-12));
  }
  CHECK(wrap_into_domain(c, 0.0) == Approx(-360.0));
  CHECK(wrap_into_domain(c, 10.0) == Approx(-350.0));
}

TEST_CASE("curve: non-periodic curves have no value outside their domain", "[curve]") {
  Curve c;
  c.x = {0, 10};
  c.y = {1, 3};
  CHECK(curve_value(c, 5) == Approx(2.0));
  CHECK(std::isnan(curve_value(c, 10.5)));
  CHECK(std::isnan(curve_value(c, -0.1)));
  CHECK(std::isnan(curve_value(c, std::nan(""))));
}

TEST_CASE("curve: minimum - maximum and range over an interval", "[curve]") {
  const auto c = fig4_middle();
  CHECK(curve_minimum(c) == 0.10);
  CHECK(curve_maximum(c) == 0.60);
  auto r = curve_range(c, -210, -190);  // plateau then the start of the fall
  CHECK(r.minimum == Approx(0.5375));
  CHECK(r.maximum == Approx(0.60));
  r = curve_range(c, -5, 5);  // across the seam: flat on both sides
  CHECK(r.minimum == Approx(0.10));
  CHECK(r.maximum == Approx(0.10));
  r = curve_range(c, -365, -345);  // across the seam, includes the start of the rise at -350
  CHECK(r.minimum == Approx(0.10));
  CHECK(r.maximum == Approx(0.10 + 5.0 / 80.0 * 0.5));
  r = curve_range(c, -1000, 1000);
  CHECK(r.minimum == 0.10);
  CHECK(r.maximum == 0.60);
}

TEST_CASE("curve: reading-uncertainty band (+-3 deg - +-0.01)", "[curve]") {
  const auto c = fig4_middle();
  // at the corner -120: over [-123, -117] the curve spans .1 .. .1 + 3/80*.5 = .11875
  CHECK(within_uncertainty_band(c, -120, 0.125));
  CHECK(within_uncertainty_band(c, -120, 0.091));
  CHECK_FALSE(within_uncertainty_band(c, -120, 0.13));
  CHECK_FALSE(within_uncertainty_band(c, -120, 0.089));
  CHECK_FALSE(within_uncertainty_band(c, -235, 0.5));  // plateau .6, far below
}

TEST_CASE("curve: defects are named", "[curve]") {
  auto c = fig4_middle();
  c.x[2] = -360;  // not increasing
  CHECK_THAT(curve_defect(c), Catch::Contains("monotonic"));
  c = fig4_middle();
  c.y.back() = 0.2;  // discontinuous across the period
  CHECK_THAT(curve_defect(c), Catch::Contains("continuous"));
  c = fig4_middle();
  c.x.front() = -350.5;  // spans less than one period
  c.x[1] = -350.2;
  CHECK_THAT(curve_defect(c), Catch::Contains("period"));
  c = fig4_middle();
  c.y.pop_back();
  CHECK_THAT(curve_defect(c), Catch::Contains("lengths"));
}

TEST_CASE("curve: phase wrapping", "[curve]") {
  struct Row {
    double in, lag, lead;
  };
  const Row rows[] = {{0, 0, 0},        {-360, 0, 0}, {10, -350, 10}, {-370, -10, 350},
                      {-303, -303, 57}, {720, 0, 0},  {359, -1, 359}, {-1, -1, 359}};
  for (const auto& r : rows) {
    CAPTURE(r.in);
    CHECK(wrap_phase_lag_deg(r.in) == Approx(r.lag).margin(1e-12));
    CHECK(wrap_phase_lead_deg(r.in) == Approx(r.lead).margin(1e-12));
  }
}

TEST_CASE("curve: Figure 4/5 axis rule shifts psi_beta by 180 deg outside 45..225", "[curve]") {
  struct Row {
    double psi, angle, x;
  };
  const Row rows[] = {
      {-100, 100, -100},                       // upper scale
      {-100, 45, -100},                        // boundary included
      {-100, 225, -100},                       // boundary included
      {-100, 44.9, -280},                      // lower scale
      {-100, 225.1, -280},                     // lower scale
      {-100, 300, -280},   {-100, -60, -280},  // -60 == 300
      {-300, 10, -120},                        // -300 + 180 = -120
      {-226, 92, -226},                        // thesis Table VII C1 MC135: upper
      {-158, 326, -338},  // thesis Table XIV PA MC135: lower, -158 + 180 = 22 -> -338
      {-196, 4, -16},     // thesis Table XIV PA YD: lower
  };
  for (const auto& r : rows) {
    CAPTURE(r.psi, r.angle);
    CHECK(figure4_abscissa_deg(r.psi, r.angle) == Approx(r.x).margin(1e-12));
  }
  CHECK(std::isnan(figure4_abscissa_deg(std::nan(""), 100)));
}
