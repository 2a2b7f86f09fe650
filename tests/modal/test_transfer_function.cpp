#include <Eigen/SVD>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "fqcheck/modal/transfer_function.hpp"
#include "mc135_test_airframe.hpp"

using namespace fqcheck::modal;

namespace {

double distance_to_nearest(const std::vector<Complex>& roots, Complex z) {
  double best = std::numeric_limits<double>::infinity();
  for (const Complex& r : roots) best = std::min(best, std::abs(r - z));
  return best;
}

// Companion (controllable canonical) realisation of num/den, hidden by a random similarity
// transform so that the algorithm sees a full matrix.
fqcheck::StateSpace disguised_realisation(const Polynomial& num, const Polynomial& den,
                                          double feedthrough, unsigned seed) {
  const int n = static_cast<int>(den.size()) - 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) A(i, i + 1) = 1.0;
  for (int j = 0; j < n; ++j) A(n - 1, j) = -den[static_cast<std::size_t>(n - j)];
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  b(n - 1) = 1.0;
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(n);
  for (std::size_t k = 0; k < num.size(); ++k) c(static_cast<int>(num.size() - 1 - k)) = num[k];
  std::srand(seed);
  const Eigen::MatrixXd T = Eigen::MatrixXd::Random(n, n) + 2.0 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd T_inverse = T.inverse();
  fqcheck::StateSpace s;
  s.A = T * A * T_inverse;
  s.B = T * b;
  s.C = c * T_inverse;
  s.D = Eigen::MatrixXd::Constant(1, 1, feedthrough);
  s.inputs = {{"u", "1"}};
  s.outputs = {{"y", "1"}};
  return s;
}

// Smallest / largest singular value of the Rosenbrock system matrix [zI - A, -b; c, d].
double rosenbrock_singularity(const fqcheck::StateSpace& s, Eigen::Index input, Eigen::Index output,
                              Complex z) {
  const Eigen::Index n = s.A.rows();
  Eigen::MatrixXcd R(n + 1, n + 1);
  R.topLeftCorner(n, n) = z * Eigen::MatrixXcd::Identity(n, n) - s.A.cast<Complex>();
  R.topRightCorner(n, 1) = -s.B.col(input).cast<Complex>();
  R.bottomLeftCorner(1, n) = s.C.row(output).cast<Complex>();
  R(n, n) = s.D(output, input);
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXcd>(R).singularValues();
  return sv(sv.size() - 1) / sv(0);
}

}  // namespace

TEST_CASE("numerator of known rational functions from disguised realisations", "[modal][tf]") {
  struct Case {
    const char* name;
    std::vector<Complex> zeros, poles;
    double gain, feedthrough;
  };
  const std::vector<Case> cases{
      {"relative degree 1", {{-2, 0}, {3, 0}}, {{-1, 0}, {-4, 0}, {-5, 0}}, 1.5, 0.0},
      {"relative degree 2, complex zeros",
       {{0.09, 0.35}, {0.09, -0.35}},
       {{-0.6, 0}, {-0.01, 0.9}, {-0.01, -0.9}, {-3, 0}},
       -0.52,
       0.0},
      {"relative degree 3", {{-7, 0}}, {{-1, 1}, {-1, -1}, {-2, 0}, {-10, 0}}, 4.0, 0.0},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      const Polynomial num = polynomial_from_roots(c.zeros, c.gain);
      const Polynomial den = polynomial_from_roots(c.poles);
      const fqcheck::StateSpace s = disguised_realisation(num, den, c.feedthrough, 7u);
      const TransferFunction tf = transfer_function(s, 0, 0);
      CHECK(tf.relative_degree == static_cast<int>(c.poles.size() - c.zeros.size()));
      CHECK(tf.high_frequency_gain == Approx(c.gain).epsilon(1e-10));
      REQUIRE(tf.zeros.size() == c.zeros.size());
      for (const Complex& z : c.zeros)
        CHECK(distance_to_nearest(tf.zeros, z) < 1e-6 * std::max(1.0, std::abs(z)));
      for (const Complex& p : c.poles)
        CHECK(distance_to_nearest(tf.poles, p) < 1e-6 * std::max(1.0, std::abs(p)));
      for (std::size_t k = 0; k < num.size(); ++k)
        CHECK(tf.numerator[k] == Approx(num[k]).epsilon(1e-9).margin(1e-12));
    }
  }
  SECTION("feedthrough: N = d D + c adj b, degree n") {
    const Polynomial num = polynomial_from_roots({{-2, 0}}, 3.0);
    const Polynomial den = polynomial_from_roots({{-1, 0}, {-4, 0}});
    const TransferFunction tf = transfer_function(disguised_realisation(num, den, 0.5, 11u), 0, 0);
    const Polynomial expected =
        add_polynomials(num, scale_polynomial(den, 0.5));  // 0.5 s^2 + 5.5 s + 8
    CHECK(tf.relative_degree == 0);
    CHECK(tf.high_frequency_gain == Approx(0.5).epsilon(1e-12));
    REQUIRE(tf.numerator.size() == 3);
    for (std::size_t k = 0; k < 3; ++k)
      CHECK(tf.numerator[k] == Approx(expected[k]).epsilon(1e-10));
  }
}

TEST_CASE("N/D equals C (sI - A)^-1 B + D and the zeros make the Rosenbrock matrix singular",
          "[modal][tf]") {
  const fqcheck::StateSpace s = mc135_test::build_airframe(mc135_test::power_approach(), 20.0);
  for (Eigen::Index input = 0; input < 2; ++input) {
    for (Eigen::Index output = 0; output < 6; ++output) {
      const TransferFunction tf = transfer_function(s, input, output);
      for (const Complex point : {Complex(0.3, 0.7), Complex(-2.0, 1.5), Complex(0.05, -4.0)}) {
        const Eigen::MatrixXcd resolvent =
            (point * Eigen::MatrixXcd::Identity(5, 5) - s.A.cast<Complex>()).inverse();
        const Complex direct =
            (s.C.row(output).cast<Complex>() * resolvent * s.B.col(input).cast<Complex>())(0, 0) +
            s.D(output, input);
        CHECK(std::abs(evaluate_transfer_function(tf, point) - direct) <=
              1e-10 * std::max(1.0, std::abs(direct)));
      }
      for (const Complex& z : tf.zeros) {
        INFO("output " << output << " input " << input << " zero " << z);
        CHECK(rosenbrock_singularity(s, input, output, z) < 1e-9);
      }
    }
  }
}

// Appendix D rudder numerators, reference/mc135-airframe.md 6.3 ("reading to test against").
struct PublishedNumerator {
  const char* name;
  mc135_test::PrimedDerivatives derivatives;
  const char* output;
  double gain;
  std::vector<Complex> roots;
  int cancelled;  // common roots at s = 0
};

TEST_CASE("MC-135 rudder numerators against Appendix D (gains and roots within 0.5 %)",
          "[modal][tf][golden]") {
  const std::vector<PublishedNumerator> cases{
      {"C1 beta", mc135_test::cruise1(), "beta", 0.02295, {0.0156959, -0.523755, -22.7905}, 1},
      {"C1 phi", mc135_test::cruise1(), "phi", 0.3287, {2.03758, -1.63073}, 1},
      {"C1 r",
       mc135_test::cruise1(),
       "r",
       -0.52373,
       {-0.688445, {0.092336, 0.353735}, {0.092336, -0.353735}},
       1},
      {"C2 beta", mc135_test::cruise2(), "beta", 0.02837, {0.01821, -0.7094, -29.4713}, 1},
      {"C2 phi", mc135_test::cruise2(), "phi", 0.3680, {2.9299, -2.17826}, 1},
      {"C2 r",
       mc135_test::cruise2(),
       "r",
       -0.8382,
       {-0.874901, {0.071612, 0.38727}, {0.071612, -0.38727}},
       1},
      {"PA beta", mc135_test::power_approach(), "beta", 0.03836, {0.0524, -1.09288, -8.607}, 1},
      // the g sin(theta0) psi term: root -0.005919 instead of 0, nothing cancelled
      {"PA phi", mc135_test::power_approach(), "phi", 0.1528, {-0.00591861, 2.721, -1.27353}, 0},
      {"PA r",
       mc135_test::power_approach(),
       "r",
       -0.33494,
       {-1.12703, {0.0442, 0.3955}, {0.0442, -0.3955}},
       1},
  };
  TransferFunctionOptions options;
  options.cancel_common_origin_roots = true;
  for (const PublishedNumerator& c : cases) {
    SECTION(c.name) {
      const TransferFunction tf = transfer_function(mc135_test::build_airframe(c.derivatives),
                                                    "delta_r", c.output, options);
      CHECK(tf.cancelled_origin_factors == c.cancelled);
      CHECK(tf.input == "delta_r");
      CHECK(tf.output == c.output);
      CHECK(std::abs(tf.high_frequency_gain - c.gain) <= 5e-3 * std::abs(c.gain));
      REQUIRE(tf.zeros.size() == c.roots.size());
      CHECK(tf.poles.size() ==
            static_cast<std::size_t>(5 - c.cancelled));  // heading root goes with the common s
      for (const Complex& z : c.roots) {
        INFO("published root " << z);
        CHECK(distance_to_nearest(tf.zeros, z) <= 5e-3 * std::abs(z));
      }
    }
  }
}

TEST_CASE("common zero at s = 0 is kept unless cancellation is asked for", "[modal][tf]") {
  const fqcheck::StateSpace s = mc135_test::build_airframe(mc135_test::cruise1());
  const TransferFunction kept = transfer_function(s, "delta_r", "r");
  CHECK(kept.cancelled_origin_factors == 0);
  CHECK(kept.zeros.size() == 4);
  CHECK(kept.poles.size() == 5);
  CHECK(distance_to_nearest(kept.zeros, 0.0) < 1e-9);
  CHECK(distance_to_nearest(kept.poles, 0.0) < 1e-9);
  TransferFunctionOptions cancel;
  cancel.cancel_common_origin_roots = true;
  const TransferFunction cancelled = transfer_function(s, "delta_r", "r", cancel);
  CHECK(cancelled.cancelled_origin_factors == 1);
  CHECK(cancelled.numerator.size() == 4);
  CHECK(cancelled.denominator.size() == 5);
  CHECK(distance_to_nearest(cancelled.zeros, 0.0) > 0.3);
  // psi/delta_r = r/(s delta_r): the denominator zero root stays (one s cancels, the
  // numerator has no zero root left)
  const TransferFunction heading = transfer_function(s, "delta_r", "psi", cancel);
  CHECK(heading.cancelled_origin_factors == 0);
  CHECK(heading.relative_degree == 2);
}

TEST_CASE("Table XV lateral-acceleration gains a_y/delta_r at four accelerometer stations",
          "[modal][tf][golden]") {
  struct Row {
    double station_ft, c1, c2, pa;
  };
  const std::vector<Row> table{{-47, 41.3, 58.12, 26.29},
                               {0, 16.68, 18.73, 10.55},
                               {20, 6.2, 1.96, 3.85},
                               {30, 0.964, -6.42, 0.50}};
  TransferFunctionOptions options;
  options.cancel_common_origin_roots = true;
  for (const Row& row : table) {
    const double gains[3] = {row.c1, row.c2, row.pa};
    const mc135_test::PrimedDerivatives conditions[3] = {
        mc135_test::cruise1(), mc135_test::cruise2(), mc135_test::power_approach()};
    for (int k = 0; k < 3; ++k) {
      const TransferFunction tf = transfer_function(
          mc135_test::build_airframe(conditions[k], row.station_ft), "delta_r", "ay", options);
      INFO("l_x " << row.station_ft << " condition " << k << " gain " << tf.high_frequency_gain);
      CHECK(tf.relative_degree == 0);
      CHECK(tf.output_unit == "ft/s^2");
      CHECK(std::abs(tf.high_frequency_gain - gains[k]) <= 0.01 * std::abs(gains[k]));
    }
  }
  SECTION("Cruise 1 zeros (Table XV, eq 2-20), printed to 2-3 digits") {
    struct Zeros {
      double station_ft;
      std::vector<Complex> zeros;
    };
    for (const Zeros& z :
         {Zeros{-47, {-0.074, -0.80, {0.19, 0.128}, {0.19, -0.128}}},
          Zeros{0, {-0.193, -0.967, 0.068, 0.61}}, Zeros{20, {-0.282, -1.35, 0.048, 1.14}},
          Zeros{30, {-0.336, -3.03, 0.041, 3.19}}}) {
      const TransferFunction tf =
          transfer_function(mc135_test::build_airframe(mc135_test::cruise1(), z.station_ft),
                            "delta_r", "ay", options);
      REQUIRE(tf.zeros.size() == 4);
      for (const Complex& expected : z.zeros) {
        INFO("l_x " << z.station_ft << " zero " << expected);
        CHECK(distance_to_nearest(tf.zeros, expected) <= 0.005 + 0.003 * std::abs(expected));
      }
    }
  }
}

TEST_CASE("transfer function with no path from input to output is identically zero",
          "[modal][tf]") {
  fqcheck::StateSpace s;
  s.A = Eigen::MatrixXd::Zero(2, 2);
  s.A(0, 0) = -1.0;
  s.A(1, 1) = -2.0;
  s.B = Eigen::MatrixXd::Zero(2, 1);
  s.B(0, 0) = 1.0;
  s.C = Eigen::MatrixXd::Zero(1, 2);
  s.C(0, 1) = 1.0;
  s.D = Eigen::MatrixXd::Zero(1, 1);
  const TransferFunction tf = transfer_function(s, 0, 0);
  CHECK(tf.identically_zero);
  CHECK(tf.numerator.empty());
  CHECK(tf.high_frequency_gain == 0.0);
  CHECK(evaluate_transfer_function(tf, Complex(1, 1)) == Complex(0, 0));
}

TEST_CASE("transfer function failure paths throw std::invalid_argument", "[modal][tf]") {
  const fqcheck::StateSpace good = mc135_test::build_airframe(mc135_test::cruise1());
  CHECK_THROWS_AS(transfer_function(fqcheck::StateSpace{}, 0, 0), std::invalid_argument);
  CHECK_THROWS_AS(transfer_function(good, "delta_x", "beta"), std::invalid_argument);
  CHECK_THROWS_AS(transfer_function(good, "delta_r", "nz"), std::invalid_argument);
  CHECK_THROWS_AS(transfer_function(good, 2, 0), std::invalid_argument);
  CHECK_THROWS_AS(transfer_function(good, 0, 6), std::invalid_argument);
  CHECK_THROWS_AS(transfer_function(good, -1, 0), std::invalid_argument);
  fqcheck::StateSpace nan_b = good;
  nan_b.B(1, 1) = std::nan("");
  CHECK_THROWS_AS(transfer_function(nan_b, 1, 0), std::invalid_argument);
  fqcheck::StateSpace bad_dims = good;
  bad_dims.D = Eigen::MatrixXd::Zero(6, 3);
  CHECK_THROWS_AS(transfer_function(bad_dims, 0, 0), std::invalid_argument);
  fqcheck::StateSpace non_square = good;
  non_square.A = Eigen::MatrixXd::Zero(5, 4);
  CHECK_THROWS_AS(transfer_function(non_square, 0, 0), std::invalid_argument);
}
