#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "fqcheck/modal/modal_analysis.hpp"
#include "fqcheck/modal/polynomial.hpp"
#include "mc135_test_airframe.hpp"
#include "yaw_damper_test_loop.hpp"

using namespace fqcheck::modal;

namespace {

double relative_error(double actual, double expected) {
  return std::abs(actual - expected) / std::abs(expected);
}

const Mode& require_mode(const ModalAnalysis& analysis, const std::optional<std::size_t>& index) {
  REQUIRE(index.has_value());
  return analysis.modes[*index];
}

// |N(lambda)| for a numerator given as gain and roots (plus `origin_factors` factors s).
double numerator_magnitude(double gain, const std::vector<Complex>& roots, int origin_factors,
                           Complex lambda) {
  Complex value = gain;
  for (const Complex& z : roots) value *= lambda - z;
  for (int k = 0; k < origin_factors; ++k) value *= lambda;
  return std::abs(value);
}

}  // namespace

TEST_CASE("synthetic decoupled system: analytic mode numbers and labels", "[modal][modes]") {
  // Dutch roll on (beta, r): omega_n = 1.5, zeta = 0.2; roll p' = -3 p; spiral phi' = p - 0.02 phi;
  // heading psi' = r. All eigenvalues known in closed form.
  const double wn = 1.5, zeta = 0.2;
  fqcheck::StateSpace s;
  s.A = Eigen::MatrixXd::Zero(5, 5);
  s.A(0, 2) = 1.0;       // beta' = r
  s.A(2, 0) = -wn * wn;  // r' = -wn^2 beta - 2 zeta wn r
  s.A(2, 2) = -2.0 * zeta * wn;
  s.A(1, 1) = -3.0;
  s.A(3, 1) = 1.0;
  s.A(3, 3) = -0.02;
  s.A(4, 2) = 1.0;
  s.states = {{"beta", "rad"}, {"p", "rad/s"}, {"r", "rad/s"}, {"phi", "rad"}, {"psi", "rad"}};
  const ModalAnalysis a = analyze_modes(s);

  REQUIRE(a.modes.size() == 4);  // one entry per conjugate pair
  const Mode& dr = require_mode(a, a.dutch_roll);
  CHECK(dr.kind == ModeKind::dutch_roll);
  CHECK(dr.oscillatory);
  CHECK(dr.natural_frequency_rad_s == Approx(wn).epsilon(1e-12));
  CHECK(*dr.damping_ratio == Approx(zeta).epsilon(1e-12));
  CHECK(dr.damped_frequency_rad_s == Approx(wn * std::sqrt(1 - zeta * zeta)).epsilon(1e-12));
  CHECK(*dr.period_s ==
        Approx(2 * std::numbers::pi / (wn * std::sqrt(1 - zeta * zeta))).epsilon(1e-12));
  CHECK(*dr.time_to_half_s == Approx(std::numbers::ln2 / (zeta * wn)).epsilon(1e-12));
  CHECK_FALSE(dr.time_to_double_s.has_value());
  CHECK(*dr.phi_to_beta_ratio == Approx(0.0).margin(1e-12));  // decoupled: no bank angle

  const Mode& roll = require_mode(a, a.roll);
  CHECK(roll.real_part_per_s == Approx(-3.0).epsilon(1e-12));
  CHECK(*roll.time_constant_s == Approx(1.0 / 3.0).epsilon(1e-12));
  CHECK(*roll.damping_ratio == 1.0);
  const Mode& spiral = require_mode(a, a.spiral);
  CHECK(spiral.real_part_per_s == Approx(-0.02).epsilon(1e-12));
  CHECK(*spiral.time_constant_s == Approx(50.0).epsilon(1e-12));
  const Mode& heading = require_mode(a, a.heading);
  CHECK(heading.natural_frequency_rad_s < 1e-12);
  CHECK_FALSE(heading.damping_ratio.has_value());
  CHECK_FALSE(heading.time_constant_s.has_value());
  for (const Mode& m : a.modes) {
    double sum = 0.0;
    for (double p : m.participation) sum += p;
    CHECK(sum == Approx(1.0).epsilon(1e-12));
    CHECK(m.airframe_participation == Approx(1.0).epsilon(1e-12));
  }
  CHECK(mode_kind_name(ModeKind::dutch_roll) == "dutch_roll");
  CHECK(find_mode(a, ModeKind::augmentation_real) == nullptr);
}

TEST_CASE("unstable real mode: time to double - no time to half", "[modal][modes]") {
  fqcheck::StateSpace s;
  s.A = Eigen::MatrixXd::Zero(2, 2);
  s.A(0, 0) = -2.0;  // p
  s.A(1, 1) = 0.05;  // phi (divergent spiral)
  s.A(1, 0) = 1.0;
  s.states = {{"p", "rad/s"}, {"phi", "rad"}};
  const ModalAnalysis a = analyze_modes(s);
  const Mode& spiral = require_mode(a, a.spiral);
  CHECK(*spiral.time_to_double_s == Approx(std::numbers::ln2 / 0.05).epsilon(1e-12));
  CHECK_FALSE(spiral.time_to_half_s.has_value());
  CHECK(*spiral.damping_ratio == -1.0);
  CHECK_FALSE(a.dutch_roll.has_value());  // named absence, not a number
  CHECK(!a.notes.empty());
}

// Published Appendix D characteristic roots and mode data, reference/mc135-airframe.md 6.1.
struct PublishedModes {
  const char* name;
  mc135_test::PrimedDerivatives derivatives;
  double dutch_roll_sigma, dutch_roll_omega_d, roll_root, spiral_root;
  double zdr, wdr, wddr;
  double roll_time_constant_s, spiral_time_constant_s, period_s, half_or_double_s;
  double zdr_tolerance;  // relative
};

TEST_CASE("MC-135 airframe modes against the published Appendix D roots",
          "[modal][modes][golden]") {
  const std::vector<PublishedModes> cases{
      // C1: TR and TS prints damaged; 1/root of the published roots used instead.
      {"Cruise 1", mc135_test::cruise1(), -0.00945, 0.8901, -0.6201, -0.00935, 0.010615, 0.890176,
       0.890125, 1.0 / 0.6201, 1.0 / 0.00935, 7.0588, 73.352, 1e-3},
      // C2: sigma = +0.0045 is tiny; the published ZDR and time to double are reproduced to
      // 1.4e-3 relative (6e-6 absolute in zeta; the reference's own reconstruction shows the
      // same 1.1e-3), so these two get 2e-3.
      {"Cruise 2", mc135_test::cruise2(), 0.004499, 1.02562, -0.88586, -0.011356, -0.0043867,
       1.02563, 1.02562, 1.12885, 88.0568, 6.1262, 154.06, 2e-3},
      {"Power Approach", mc135_test::power_approach(), -0.02595, 0.7407, -1.13695, -0.02402,
       0.0350074, 0.741179, 0.740728, 0.879544, 41.6320, 8.4825, 26.714, 1e-3},
  };
  for (const PublishedModes& c : cases) {
    SECTION(c.name) {
      const ModalAnalysis a = analyze_modes(mc135_test::build_airframe(c.derivatives));
      REQUIRE(a.modes.size() == 4);
      const Mode& dr = require_mode(a, a.dutch_roll);
      const Mode& roll = require_mode(a, a.roll);
      const Mode& spiral = require_mode(a, a.spiral);
      const Mode& heading = require_mode(a, a.heading);
      const Complex published_dr(c.dutch_roll_sigma, c.dutch_roll_omega_d);
      CHECK(std::abs(dr.eigenvalue() - published_dr) / std::abs(published_dr) < 1e-3);
      CHECK(relative_error(roll.real_part_per_s, c.roll_root) < 1e-3);
      CHECK(relative_error(spiral.real_part_per_s, c.spiral_root) < 1e-3);
      CHECK(heading.natural_frequency_rad_s < 1e-12);
      CHECK(!roll.oscillatory);
      CHECK(!spiral.oscillatory);

      CHECK(relative_error(*dr.damping_ratio, c.zdr) < c.zdr_tolerance);
      CHECK(relative_error(dr.natural_frequency_rad_s, c.wdr) < 1e-4);
      CHECK(relative_error(dr.damped_frequency_rad_s, c.wddr) < 1e-4);
      CHECK(relative_error(*dr.period_s, c.period_s) < 1e-4);
      CHECK(relative_error(*roll.time_constant_s, c.roll_time_constant_s) < 1e-3);
      CHECK(relative_error(*spiral.time_constant_s, c.spiral_time_constant_s) < 1e-3);
      if (c.dutch_roll_sigma < 0) {
        CHECK(relative_error(*dr.time_to_half_s, c.half_or_double_s) < 1e-3);
      } else {
        CHECK(relative_error(*dr.time_to_double_s, c.half_or_double_s) < c.zdr_tolerance);
      }
    }
  }
}

TEST_CASE("MC-135 characteristic quartic coefficients (Appendix D B - C - D - E)",
          "[modal][modes][golden]") {
  struct Quartic {
    const char* name;
    mc135_test::PrimedDerivatives derivatives;
    double b, c, d, e;
  };
  // C1 B and E OCR-corrected (reference 6.2); C2 C "1.0339" corrected to 1.0539.
  const std::vector<Quartic> cases{
      {"Cruise 1", mc135_test::cruise1(), 0.64836, 0.81011, 0.49899, 0.0045935},
      {"Cruise 2", mc135_test::cruise2(), 0.88822, 1.0539, 0.94371, 0.010582},
      {"Power Approach", mc135_test::power_approach(), 1.2129, 0.63693, 0.63919, 0.015002},
  };
  for (const Quartic& q : cases) {
    SECTION(q.name) {
      const Polynomial p = characteristic_polynomial(mc135_test::build_airframe(q.derivatives).A);
      REQUIRE(p.size() == 6);  // s (s^4 + B s^3 + C s^2 + D s + E)
      CHECK(p[0] == 1.0);
      CHECK(relative_error(p[1], q.b) < 1e-3);
      CHECK(relative_error(p[2], q.c) < 1e-3);
      CHECK(relative_error(p[3], q.d) < 1e-3);
      CHECK(relative_error(p[4], q.e) < 1e-3);
      CHECK(std::abs(p[5]) < 1e-14);  // heading root
    }
  }
}

TEST_CASE(
    "Dutch-roll |phi/beta| equals the ratio of the published numerators at the published root",
    "[modal][modes][golden]") {
  // Independent route: the residues of phi/delta_r and beta/delta_r at the Dutch-roll pole
  // are in the ratio of the eigenvector components, so |phi/beta| = |N_phi(l)| / |N_beta(l)|
  // with the published gains and roots (reference 6.3) and the published root l (6.1).
  struct Case {
    const char* name;
    mc135_test::PrimedDerivatives derivatives;
    Complex lambda;
    double phi_gain;
    std::vector<Complex> phi_roots;
    int phi_origin_factors;  // the printed numerator omits s where it cancels
    double beta_gain;
    std::vector<Complex> beta_roots;
  };
  const std::vector<Case> cases{
      {"Cruise 1",
       mc135_test::cruise1(),
       {-0.00945, 0.890125},
       0.3287,
       {2.03758, -1.63073},
       1,
       0.02295,
       {0.0156959, -0.523755, -22.7905}},
      {"Cruise 2",
       mc135_test::cruise2(),
       {0.004499, 1.02562},
       0.3680,
       {2.9299, -2.17826},
       1,
       0.02837,
       {0.01821, -0.7094, -29.4713}},
      // PA: phi/delta_r has the root -0.005919 instead of 0, so no s factor was cancelled.
      {"Power Approach",
       mc135_test::power_approach(),
       {-0.02595, 0.740728},
       0.1528,
       {-0.00591861, 2.721, -1.27353},
       0,
       0.03836,
       {0.0524, -1.09288, -8.607}},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      const ModalAnalysis a = analyze_modes(mc135_test::build_airframe(c.derivatives));
      const Mode& dr = require_mode(a, a.dutch_roll);
      const double expected =
          numerator_magnitude(c.phi_gain, c.phi_roots, c.phi_origin_factors, c.lambda) /
          numerator_magnitude(c.beta_gain, c.beta_roots, 1, c.lambda);
      INFO("eigenvector " << *dr.phi_to_beta_ratio << ", published numerators " << expected);
      CHECK(relative_error(*dr.phi_to_beta_ratio, expected) < 5e-3);
      CHECK(
          *dr.omega_n_squared_phi_to_beta_rad2_s2 ==
          Approx(dr.natural_frequency_rad_s * dr.natural_frequency_rad_s * *dr.phi_to_beta_ratio));
      // far below the 20 (rad/s)^2 of MIL-F-8785C Table VI (reference 6.5 note)
      CHECK(*dr.omega_n_squared_phi_to_beta_rad2_s2 < 20.0);
    }
  }
}

TEST_CASE(
    "MC-135 yaw damper closed loop: two pairs near the Dutch roll - augmentation modes labelled",
    "[modal][modes][augmentation]") {
  SECTION("Cruise 1, K_F = .219: thesis eq 2-22 roots") {
    const ModalAnalysis a =
        analyze_modes(mc135_test::yaw_damper_closed_loop(mc135_test::cruise1(), 0.219));
    REQUIRE(a.modes.size() == 9);
    // eq 2-22 (thesis rounding): -.3 +- j.7 the Dutch roll, -.605 +- j.768 the roll/filter pair.
    const Mode& dr = require_mode(a, a.dutch_roll);
    CHECK(std::abs(dr.eigenvalue() - Complex(-0.3, 0.7)) / std::abs(Complex(-0.3, 0.7)) < 0.02);
    const Mode* coupled = find_mode(a, ModeKind::coupled_oscillatory);
    REQUIRE(coupled != nullptr);
    CHECK(std::abs(coupled->eigenvalue() - Complex(-0.605, 0.768)) /
              std::abs(Complex(-0.605, 0.768)) <
          0.02);
    const Mode& roll = require_mode(a, a.roll);
    CHECK(relative_error(roll.real_part_per_s, -0.74) < 0.02);
    // thesis prints -.009 (the open-loop value); the printed eq 2-18 itself gives -0.007
    // (reference 4.2), so only an absolute check
    const Mode& spiral = require_mode(a, a.spiral);
    CHECK(std::abs(spiral.real_part_per_s - (-0.009)) < 0.0025);
    CHECK(require_mode(a, a.heading).natural_frequency_rad_s < 1e-9);
    std::vector<double> augmentation_real;
    int augmentation_oscillatory = 0;
    for (const Mode& m : a.modes) {
      if (m.kind == ModeKind::augmentation_real) augmentation_real.push_back(m.real_part_per_s);
      if (m.kind == ModeKind::augmentation_oscillatory) {
        ++augmentation_oscillatory;
        CHECK(std::abs(m.eigenvalue() - Complex(-82.3, 85.9)) < 0.2);  // the gyro
      }
    }
    REQUIRE(augmentation_real.size() == 3);  // servo: -30.5, -49.9, -150 (eq 2-22)
    CHECK(relative_error(augmentation_real[0], -30.5) < 0.02);
    CHECK(relative_error(augmentation_real[1], -49.9) < 0.02);
    CHECK(relative_error(augmentation_real[2], -150.0) < 0.02);
    CHECK(augmentation_oscillatory == 1);
  }
  SECTION("Cruise 2 and Power Approach: both low-frequency pairs kept (reference 4.7)") {
    struct Case {
      mc135_test::PrimedDerivatives derivatives;
      double flap_switch_gain;
      double wn_low, zeta_low, wn_high, zeta_high;  // reference 4.7 YD column
    };
    for (const Case& c : {Case{mc135_test::cruise2(), 0.219, 0.715, 0.468, 1.360, 0.443},
                          Case{mc135_test::power_approach(), 0.322, 0.624, 0.227, 1.151, 0.738}}) {
      const ModalAnalysis a =
          analyze_modes(mc135_test::yaw_damper_closed_loop(c.derivatives, c.flap_switch_gain));
      std::vector<const Mode*> pairs;
      for (const Mode& m : a.modes) {
        if (m.kind == ModeKind::dutch_roll || m.kind == ModeKind::coupled_oscillatory)
          pairs.push_back(&m);
      }
      REQUIRE(pairs.size() == 2);
      REQUIRE(a.dutch_roll.has_value());
      // modes are ordered by omega_n
      CHECK(relative_error(pairs[0]->natural_frequency_rad_s, c.wn_low) < 0.01);
      CHECK(std::abs(*pairs[0]->damping_ratio - c.zeta_low) < 0.005);
      CHECK(relative_error(pairs[1]->natural_frequency_rad_s, c.wn_high) < 0.01);
      CHECK(std::abs(*pairs[1]->damping_ratio - c.zeta_high) < 0.005);
    }
  }
}

TEST_CASE("modal analysis failure paths throw std::invalid_argument", "[modal][modes]") {
  fqcheck::StateSpace empty;
  CHECK_THROWS_AS(analyze_modes(empty), std::invalid_argument);
  fqcheck::StateSpace non_square;
  non_square.A = Eigen::MatrixXd::Zero(2, 3);
  non_square.states = {{"beta", "rad"}, {"p", "rad/s"}};
  CHECK_THROWS_AS(analyze_modes(non_square), std::invalid_argument);
  fqcheck::StateSpace with_nan = mc135_test::build_airframe(mc135_test::cruise1());
  with_nan.A(2, 0) = std::nan("");
  CHECK_THROWS_AS(analyze_modes(with_nan), std::invalid_argument);
  fqcheck::StateSpace wrong_names = mc135_test::build_airframe(mc135_test::cruise1());
  wrong_names.states.pop_back();
  CHECK_THROWS_AS(analyze_modes(wrong_names), std::invalid_argument);
}

TEST_CASE("defective state matrix: participation from eigenvector magnitudes - with a note",
          "[modal][modes]") {
  fqcheck::StateSpace s;
  s.A = Eigen::MatrixXd::Zero(2, 2);
  s.A(1, 0) = 1.0;  // phi' = p, p' = 0: Jordan block at 0
  s.states = {{"p", "rad/s"}, {"phi", "rad"}};
  const ModalAnalysis a = analyze_modes(s);
  CHECK_FALSE(a.modes.empty());
  bool noted = false;
  for (const auto& note : a.notes) noted = noted || note.find("singular") != std::string::npos;
  CHECK(noted);
}
