#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "fqcheck/modal/modal_analysis.hpp"
#include "fqcheck/modal/root_locus.hpp"
#include "fqcheck/modal/transfer_function.hpp"
#include "mc135_test_airframe.hpp"
#include "yaw_damper_test_loop.hpp"

using namespace fqcheck::modal;

namespace {

double distance_to_nearest(const std::vector<Complex>& roots, Complex z) {
  double best = std::numeric_limits<double>::infinity();
  for (const Complex& r : roots) best = std::min(best, std::abs(r - z));
  return best;
}

// Thesis eq 2-18 yaw-damper open loop, built from its factors (reference/mc135-control.md
// section 2): servo Ks/((s+30.3)(s+50)(s+150)), gyro 14152.1/(s^2+164.6s+14152.1), rate
// filter Kh s/((s+.435)(s+1.54)), airframe r/delta_r = AR N_r(s)/D(s) with the common heading
// root cancelled. N and D monic (the normalisation of Appendix E's sensitivities); the
// closed loop is D + K N = 0 with K = Ks Kh 14152.1 |AR| K_F (the thesis's
// "K = -132 x 10^8 K_F", the minus sign being the airframe gain AR < 0 with the damper
// signal summed positively).
struct YawDamperLoop {
  OpenLoop loop;
  double gain_per_unit_flap_switch;  // K / K_F
  TransferFunction airframe_yaw_rate;
};

YawDamperLoop yaw_damper_loop(const mc135_test::PrimedDerivatives& d) {
  TransferFunctionOptions options;
  options.cancel_common_origin_roots = true;
  const TransferFunction r =
      transfer_function(mc135_test::build_airframe(d), "delta_r", "r", options);
  const Polynomial monic_numerator = scale_polynomial(r.numerator, 1.0 / r.high_frequency_gain);
  Polynomial denominator = r.denominator;
  denominator = multiply_polynomials(denominator, polynomial_from_roots({-30.3, -50.0, -150.0}));
  denominator = multiply_polynomials(denominator, {1.0, 164.6, 14152.1});
  denominator = multiply_polynomials(denominator, polynomial_from_roots({-0.435, -1.54}));
  const double servo_gain = 2.463e5, filter_gain = 7.23, gyro_gain = 14152.1;
  return {OpenLoop{multiply_polynomials({1.0, 0.0}, monic_numerator), denominator,
                   LocusKind::negative_feedback},
          servo_gain * filter_gain * gyro_gain * -r.high_frequency_gain, r};
}

// The "troublesome" pair: the branch that ends at the right-half-plane yaw-rate zeros
// (reference 4.4), followed backwards from a very high gain down to K_F = 0.
struct BranchPoint {
  double flap_switch_gain;
  Complex root;
};
std::vector<BranchPoint> troublesome_branch(const YawDamperLoop& yd, double max_flap_switch_gain) {
  std::vector<double> gains;
  for (double kf = 1e4; kf > max_flap_switch_gain; kf /= 1.05)
    gains.push_back(kf * yd.gain_per_unit_flap_switch);
  for (int i = 20000; i >= 0; --i)
    gains.push_back(max_flap_switch_gain * i / 20000.0 * yd.gain_per_unit_flap_switch);
  Complex right_half_plane_zero;
  for (const Complex& z : yd.airframe_yaw_rate.zeros) {
    if (z.imag() > 0) right_half_plane_zero = z;
  }
  const std::vector<LocusPoint> sweep = sweep_gains(yd.loop, gains);
  const std::vector<Complex> branch = follow_branch(sweep, right_half_plane_zero);
  std::vector<BranchPoint> result;
  for (std::size_t i = 0; i < branch.size(); ++i) {
    result.push_back({sweep[i].gain / yd.gain_per_unit_flap_switch, branch[i]});
  }
  return result;
}

BranchPoint at_flap_switch_gain(const std::vector<BranchPoint>& branch, double kf) {
  return *std::min_element(
      branch.begin(), branch.end(), [kf](const BranchPoint& a, const BranchPoint& b) {
        return std::abs(a.flap_switch_gain - kf) < std::abs(b.flap_switch_gain - kf);
      });
}

}  // namespace

TEST_CASE("analytic root loci", "[modal][locus]") {
  SECTION("K/(s(s+2)): roots -1 +- sqrt(1-K), breakaway -1 at K = 1, no crossing") {
    const OpenLoop loop{{1.0}, {1.0, 2.0, 0.0}, LocusKind::negative_feedback};
    for (double k : {0.0, 0.36, 1.0, 5.0}) {
      const std::vector<Complex> roots = closed_loop_roots(loop, k);
      const Complex root_offset = std::sqrt(Complex(1.0 - k, 0.0));
      CHECK(distance_to_nearest(roots, -1.0 + root_offset) < 1e-7);
      CHECK(distance_to_nearest(roots, -1.0 - root_offset) < 1e-7);
    }
    const std::vector<BreakawayPoint> breakaway = breakaway_points(loop);
    REQUIRE(breakaway.size() == 1);
    CHECK(breakaway[0].s_per_s == Approx(-1.0).epsilon(1e-12));
    CHECK(breakaway[0].gain == Approx(1.0).epsilon(1e-12));
    CHECK(imaginary_axis_crossings(loop).empty());
    CHECK(gain_at_point(loop, -0.5) == Approx(0.75).epsilon(1e-14));
    CHECK(gain_at_point(loop, 1.0) < 0.0);  // not on the 180-degree locus
  }
  SECTION("K/(s+1)^3: crossing at omega = sqrt(3), K = 8") {
    const OpenLoop loop{{1.0}, {1.0, 3.0, 3.0, 1.0}, LocusKind::negative_feedback};
    const std::vector<ImaginaryAxisCrossing> crossings = imaginary_axis_crossings(loop);
    REQUIRE(crossings.size() == 1);
    CHECK(crossings[0].omega_rad_s == Approx(std::sqrt(3.0)).epsilon(1e-12));
    CHECK(crossings[0].gain == Approx(8.0).epsilon(1e-12));
    CHECK(distance_to_nearest(closed_loop_roots(loop, 8.0), Complex(0, std::sqrt(3.0))) < 1e-9);
  }
  SECTION("zero-angle locus K/(s+1)^3: real root crosses the origin at K = 1") {
    const OpenLoop loop{{1.0}, {1.0, 3.0, 3.0, 1.0}, LocusKind::positive_feedback};
    const std::vector<ImaginaryAxisCrossing> crossings = imaginary_axis_crossings(loop);
    REQUIRE(crossings.size() == 1);
    CHECK(crossings[0].omega_rad_s == 0.0);
    CHECK(crossings[0].gain == Approx(1.0).epsilon(1e-12));
    CHECK(closed_loop_polynomial(loop, 1.0) == Polynomial{1.0, 3.0, 3.0, 0.0});
    CHECK(gain_at_point(loop, 0.5) == Approx(3.375).epsilon(1e-14));  // D(s)/N(s)
  }
  SECTION("sweep and branch following") {
    const OpenLoop loop{
        {1.0, 3.0}, {1.0, 3.0, 2.0, 0.0}, LocusKind::negative_feedback};  // (s+3)/(s(s+1)(s+2))
    std::vector<double> gains;
    for (int i = 0; i <= 400; ++i) gains.push_back(0.05 * i);
    const std::vector<LocusPoint> sweep = sweep_gains(loop, gains);
    REQUIRE(sweep.size() == gains.size());
    const std::vector<Complex> branch = follow_branch(sweep, Complex(-3.0, 0.0));
    REQUIRE(branch.size() == gains.size());
    for (std::size_t i = 0; i < branch.size(); ++i) {
      // every point of the followed branch is a closed-loop root at its gain
      CHECK(std::abs(evaluate_polynomial(closed_loop_polynomial(loop, gains[i]), branch[i])) <
            1e-8);
    }
    CHECK(std::abs(branch.front() - Complex(-2.0, 0.0)) < 1e-12);  // the open-loop pole nearest -3
  }
}

TEST_CASE("root-locus failure paths", "[modal][locus]") {
  const OpenLoop good{{1.0}, {1.0, 1.0}, LocusKind::negative_feedback};
  CHECK_THROWS_AS(closed_loop_roots(OpenLoop{{1.0, 0.0, 0.0}, {1.0, 1.0}}, 1.0),
                  std::invalid_argument);
  CHECK_THROWS_AS(closed_loop_roots(OpenLoop{{}, {1.0, 1.0}}, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(closed_loop_roots(OpenLoop{{1.0}, {0.0}}, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(closed_loop_roots(OpenLoop{{std::nan("")}, {1.0, 1.0}}, 1.0),
                  std::invalid_argument);
  CHECK_THROWS_AS(closed_loop_roots(good, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(closed_loop_roots(good, std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(gain_at_point(OpenLoop{{1.0, 2.0}, {1.0, 0.0, 1.0}}, -2.0), std::domain_error);
  CHECK_THROWS_AS(follow_branch({}, Complex(0, 0)), std::invalid_argument);
}

TEST_CASE("MC-135 yaw damper - Cruise 1: thesis eq 2-18 - 2-22 and Appendix E",
          "[modal][locus][golden]") {
  const YawDamperLoop yd = yaw_damper_loop(mc135_test::cruise1());
  // eq 2-18: K = -132 x 10^8 K_F
  CHECK(std::abs(yd.gain_per_unit_flap_switch - 1.32e10) < 0.005 * 1.32e10);

  SECTION("eq 2-22 closed-loop roots at K_F = .219 (thesis column, within 2 % of |root|)") {
    const std::vector<Complex> roots =
        closed_loop_roots(yd.loop, 0.219 * yd.gain_per_unit_flap_switch);
    REQUIRE(roots.size() == 11);
    for (const Complex thesis :
         {Complex(-0.605, 0.768), Complex(-0.605, -0.768), Complex(-0.74, 0), Complex(-30.5, 0),
          Complex(-49.9, 0), Complex(-150, 0), Complex(-0.3, 0.7), Complex(-0.3, -0.7)}) {
      INFO("thesis root " << thesis);
      CHECK(distance_to_nearest(roots, thesis) <= 0.02 * std::abs(thesis));
    }
    // the thesis's "-.009" repeats the open-loop spiral; the printed eq 2-18 gives -0.007
    // (reference 4.2): absolute check only
    CHECK(distance_to_nearest(roots, Complex(-0.009, 0)) < 0.0025);
    // gyro poles unchanged
    CHECK(distance_to_nearest(roots, Complex(-82.3, 85.9)) < 0.1);
  }

  SECTION("Appendix E branch 2 sensitivities (within 1 %) and breakaway") {
    struct Point {
      double s, sensitivity;
    };
    for (const Point& p :
         {Point{-0.455, 1.0906e8}, Point{-0.475, 1.9900e8}, Point{-0.495, 2.6976e8},
          Point{-0.515, 3.2039e8}, Point{-0.535, 3.4869e8}}) {
      INFO("s = " << p.s);
      CHECK(std::abs(gain_at_point(yd.loop, p.s) - p.sensitivity) <= 0.01 * p.sensitivity);
    }
    const std::vector<BreakawayPoint> breakaway = breakaway_points(yd.loop);
    const auto near = std::find_if(breakaway.begin(), breakaway.end(), [](const BreakawayPoint& b) {
      return b.s_per_s > -0.6 && b.s_per_s < -0.5;
    });
    REQUIRE(near != breakaway.end());
    CHECK(std::abs(near->gain - 3.5307e8) <= 0.01 * 3.5307e8);  // printed breakaway sensitivity
    CHECK(std::abs(near->s_per_s - (-0.54522)) <=
          0.01 * 0.54522);  // next printed point of the branch
  }

  SECTION("Appendix E branch 9: imaginary-axis crossing omega = 0.41640") {
    const std::vector<ImaginaryAxisCrossing> crossings = imaginary_axis_crossings(yd.loop);
    const auto low = std::find_if(
        crossings.begin(), crossings.end(),
        [](const ImaginaryAxisCrossing& c) { return c.omega_rad_s > 0.1 && c.omega_rad_s < 1.0; });
    REQUIRE(low != crossings.end());
    CHECK(std::abs(low->omega_rad_s - 0.41640) <= 0.01 * 0.41640);
    // printed sensitivity 2.0922e10; the printed eq 2-18 itself gives 2.053e10 (reference 4.3)
    CHECK(std::abs(low->gain - 2.0922e10) <= 0.025 * 2.0922e10);
    // a closed-loop root really sits on the axis there
    CHECK(distance_to_nearest(closed_loop_roots(yd.loop, low->gain), Complex(0, low->omega_rad_s)) <
          1e-6);
  }
}

TEST_CASE(
    "MC-135 yaw damper: maximum zeta omega_n of the troublesome pair (thesis l. 607-611 - 722)",
    "[modal][locus][golden]") {
  SECTION("Cruise 1: maximum .29, reached at K_F = .219") {
    const std::vector<BranchPoint> branch =
        troublesome_branch(yaw_damper_loop(mc135_test::cruise1()), 1.0);
    const auto best = std::max_element(
        branch.begin(), branch.end(),
        [](const BranchPoint& a, const BranchPoint& b) { return a.root.real() > b.root.real(); });
    CHECK(std::abs(-best->root.real() - 0.29) <= 0.01);
    CHECK(std::abs(best->flap_switch_gain - 0.219) <= 0.01);
    CHECK(std::abs(branch.back().root - Complex(-0.00945, 0.8901)) <
          1e-3);  // starts at the Dutch-roll pole
  }
  SECTION("Power Approach: maximum .14 at K_F about .322; .12 with the cruise K_F = .219") {
    const std::vector<BranchPoint> branch =
        troublesome_branch(yaw_damper_loop(mc135_test::power_approach()), 1.0);
    const auto best = std::max_element(
        branch.begin(), branch.end(),
        [](const BranchPoint& a, const BranchPoint& b) { return a.root.real() > b.root.real(); });
    CHECK(std::abs(-best->root.real() - 0.14) <= 0.01);
    CHECK(std::abs(best->flap_switch_gain - 0.322) <= 0.01);
    CHECK(std::abs(-at_flap_switch_gain(branch, 0.219).root.real() - 0.12) <= 0.01);
    CHECK(std::abs(branch.back().root - Complex(-0.02595, 0.7407)) < 1e-3);
  }
  SECTION("Cruise 2: .33 at the design K_F = .219") {
    // In this loop the branch to the right-half-plane zeros starts at the ROLL pole and
    // reaches larger zeta omega_n at lower K_F (on the real axis and just after leaving it),
    // so the thesis's ".33 maximum" is matched by the value at K_F = .219 (reference 4.4).
    const std::vector<BranchPoint> branch =
        troublesome_branch(yaw_damper_loop(mc135_test::cruise2()), 1.0);
    const BranchPoint design = at_flap_switch_gain(branch, 0.219);
    CHECK(design.root.imag() > 0.1);
    CHECK(std::abs(-design.root.real() - 0.33) <= 0.01);
    CHECK(std::abs(branch.back().root - Complex(-0.88586, 0.0)) < 1e-3);
  }
}

TEST_CASE("closed-loop roots of D + K N equal the eigenvalues of the closed-loop state space",
          "[modal][locus]") {
  // Two independent routes: polynomial factors + companion roots here, block state space +
  // Hessenberg/QR eigenvalues in analyze_modes. The state space keeps the heading root s = 0
  // that the locus polynomial cancels.
  for (const auto& d :
       {mc135_test::cruise1(), mc135_test::cruise2(), mc135_test::power_approach()}) {
    const YawDamperLoop yd = yaw_damper_loop(d);
    for (double kf : {0.1, 0.219, 0.322, 1.0}) {
      const std::vector<Complex> roots =
          closed_loop_roots(yd.loop, kf * yd.gain_per_unit_flap_switch);
      const ModalAnalysis modes = analyze_modes(mc135_test::yaw_damper_closed_loop(d, kf));
      std::size_t compared = 0;
      for (const Mode& m : modes.modes) {
        if (m.natural_frequency_rad_s < 1e-9) continue;  // heading
        INFO("K_F " << kf << " eigenvalue " << m.eigenvalue());
        CHECK(distance_to_nearest(roots, m.eigenvalue()) <= 1e-5 * m.natural_frequency_rad_s);
        compared += m.oscillatory ? 2 : 1;
      }
      CHECK(compared == roots.size());
    }
  }
}
