#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "fqcheck/modal/polynomial.hpp"

using namespace fqcheck::modal;

namespace {

// Distance from z to the nearest element of roots.
double distance_to_nearest(const std::vector<Complex>& roots, Complex z) {
  double best = std::numeric_limits<double>::infinity();
  for (const Complex& r : roots) best = std::min(best, std::abs(r - z));
  return best;
}

void require_same_polynomial(const Polynomial& actual, const Polynomial& expected,
                             double relative_tolerance) {
  REQUIRE(actual.size() == expected.size());
  double scale = 0.0;
  for (double c : expected) scale = std::max(scale, std::abs(c));
  for (std::size_t i = 0; i < expected.size(); ++i) {
    INFO("coefficient " << i << ": " << actual[i] << " vs " << expected[i]);
    CHECK(std::abs(actual[i] - expected[i]) <= relative_tolerance * scale);
  }
}

}  // namespace

TEST_CASE("polynomial arithmetic against hand-expanded products", "[modal][polynomial]") {
  CHECK(multiply_polynomials({1, 1}, {1, 2}) == Polynomial{1, 3, 2});
  CHECK(multiply_polynomials({1, 0, 1}, {1, -1}) == Polynomial{1, -1, 1, -1});
  CHECK(add_polynomials({1, 2, 3}, {4, 5}) == Polynomial{1, 6, 8});
  CHECK(add_polynomials({1, 2}, {-1, 5}) == Polynomial{7});  // leading zero trimmed
  CHECK(subtract_polynomials({1, 2, 3}, {1, 2, 3}).empty());
  CHECK(scale_polynomial({1, -2}, 3.0) == Polynomial{3, -6});
  CHECK(derivative_of_polynomial({2, 3, 4, 5}) == Polynomial{6, 6, 4});
  CHECK(derivative_of_polynomial({7}).empty());
  CHECK(polynomial_degree({0, 0, 3, 1}) == 1);
  CHECK(polynomial_degree({}) == -1);
  CHECK(polynomial_degree({0.0}) == -1);
  CHECK(evaluate_polynomial({1, 0, 1}, Complex(0, 1)) == Complex(0, 0));
  CHECK(evaluate_polynomial({2, -3, 1}, 2.0) == 3.0);
  CHECK(evaluate_polynomial({1, 2, 3}, Complex(1, 1)) == Complex(5, 4));  // 2j + (2 + 2j) + 3
}

TEST_CASE("roots of polynomials with known roots", "[modal][polynomial]") {
  struct Case {
    const char* name;
    std::vector<Complex> roots;
    double tolerance;  // relative to max(1, |root|)
  };
  const std::vector<Case> cases{
      {"three real", {{1, 0}, {2, 0}, {3, 0}}, 1e-12},
      {"complex pair and real", {{-1, 2}, {-1, -2}, {5, 0}}, 1e-12},
      {"widely spread (1e-3 .. 1e3)", {{-1e-3, 0}, {-1, 0}, {-1e3, 0}}, 1e-12},
      {"servo/gyro-like spread",
       {{-0.00935, 0}, {-0.62, 0}, {-150, 0}, {-82.3, 85.9}, {-82.3, -85.9}},
       1e-11},
      {"degree 10, roots 1..10",
       {{1, 0}, {2, 0}, {3, 0}, {4, 0}, {5, 0}, {6, 0}, {7, 0}, {8, 0}, {9, 0}, {10, 0}},
       1e-8},
      {"triple root (ill-conditioned, eps^(1/3))", {{-1, 0}, {-1, 0}, {-1, 0}}, 1e-4},
      {"lightly damped pair", {{-0.00945, 0.8901}, {-0.00945, -0.8901}}, 1e-12},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      const Polynomial p = polynomial_from_roots(c.roots, 2.5);
      const std::vector<Complex> computed = polynomial_roots(p);
      REQUIRE(computed.size() == c.roots.size());
      for (const Complex& expected : c.roots) {
        INFO("expected root " << expected);
        CHECK(distance_to_nearest(computed, expected) <=
              c.tolerance * std::max(1.0, std::abs(expected)));
      }
      // real polynomial: exact conjugate symmetry of the result
      for (const Complex& z : computed) CHECK(distance_to_nearest(computed, std::conj(z)) == 0.0);
    }
  }
}

TEST_CASE("exact zero roots are split off - leading zeros ignored", "[modal][polynomial]") {
  const std::vector<Complex> r = polynomial_roots({0.0, 1.0, -1.0, 0.0, 0.0});  // s^2 (s - 1)
  REQUIRE(r.size() == 3);
  CHECK(r[0] == Complex(0, 0));
  CHECK(r[1] == Complex(0, 0));
  CHECK(std::abs(r[2] - Complex(1, 0)) < 1e-15);
  CHECK(polynomial_roots({4.0}).empty());
}

TEST_CASE("polynomial_from_roots expands and rejects unpaired complex roots",
          "[modal][polynomial]") {
  CHECK(polynomial_from_roots({{-1, 0}, {-2, 0}}) == Polynomial{1, 3, 2});
  require_same_polynomial(polynomial_from_roots({{-1, 1}, {-1, -1}}, 2.0), {2, 4, 4}, 1e-15);
  CHECK_THROWS_AS(polynomial_from_roots({{-1, 1}}), std::invalid_argument);
}

TEST_CASE("characteristic polynomial matches independent constructions", "[modal][polynomial]") {
  SECTION("companion matrix returns its own polynomial") {
    const Polynomial p{1.0, 0.648354, 0.810105, 0.498904, 0.004593};
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(4, 4);
    for (int j = 0; j < 4; ++j) companion(0, j) = -p[static_cast<std::size_t>(j + 1)];
    for (int i = 1; i < 4; ++i) companion(i, i - 1) = 1.0;
    require_same_polynomial(characteristic_polynomial(companion), p, 1e-14);
  }
  SECTION("triangular matrix: product of (s - diagonal)") {
    Eigen::MatrixXd T(3, 3);
    T << 2, 5, -7, 0, -1, 4, 0, 0, 0.5;
    require_same_polynomial(characteristic_polynomial(T),
                            polynomial_from_roots({{2, 0}, {-1, 0}, {0.5, 0}}), 1e-14);
  }
  SECTION("random matrices: trace, determinant and eigenvalues") {
    std::srand(12345);
    for (int n : {1, 2, 5, 8, 12}) {
      const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
      const Polynomial p = characteristic_polynomial(A);
      REQUIRE(p.size() == static_cast<std::size_t>(n + 1));
      CHECK(p[0] == 1.0);
      CHECK(std::abs(p[1] + A.trace()) < 1e-12);
      const double det = A.determinant();
      CHECK(std::abs(p[static_cast<std::size_t>(n)] - std::pow(-1.0, n) * det) <
            1e-12 * std::max(1.0, std::abs(det)));
      // prod (s - lambda_i) from Eigen's eigenvalues of A itself (a different route)
      const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
      std::vector<Complex> roots(lambda.data(), lambda.data() + lambda.size());
      require_same_polynomial(p, polynomial_from_roots(roots), 1e-11);
    }
  }
}

TEST_CASE("polynomial failure paths throw std::invalid_argument", "[modal][polynomial]") {
  CHECK_THROWS_AS(polynomial_roots({}), std::invalid_argument);
  CHECK_THROWS_AS(polynomial_roots({0.0, 0.0}), std::invalid_argument);
  CHECK_THROWS_AS(polynomial_roots({1.0, std::nan(""), 2.0}), std::invalid_argument);
  CHECK_THROWS_AS(polynomial_roots({1.0, std::numeric_limits<double>::infinity()}),
                  std::invalid_argument);
  CHECK_THROWS_AS(characteristic_polynomial(Eigen::MatrixXd()), std::invalid_argument);
  CHECK_THROWS_AS(characteristic_polynomial(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  Eigen::MatrixXd with_nan = Eigen::MatrixXd::Identity(3, 3);
  with_nan(1, 2) = std::nan("");
  CHECK_THROWS_AS(characteristic_polynomial(with_nan), std::invalid_argument);
  CHECK_THROWS_AS(polynomial_from_roots({{std::nan(""), 0.0}}), std::invalid_argument);
}
