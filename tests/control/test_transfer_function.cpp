#include <catch2/catch.hpp>
#include <complex>

#include "fqcheck/control/transfer_function.hpp"

using namespace fqcheck;

namespace {
std::complex<double> realization_response(const SisoRealization& r, std::complex<double> s) {
  const auto n = r.A.rows();
  if (n == 0) return r.D;
  Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - r.A.cast<std::complex<double>>();
  Eigen::VectorXcd x = M.fullPivLu().solve(r.B.cast<std::complex<double>>());
  return (r.C.cast<std::complex<double>>() * x)(0) + r.D;
}
}  // namespace

TEST_CASE("realisation reproduces the transfer function's frequency response", "[control]") {
  const TransferFunction cases[] = {
      {{14152.1}, {1.0, 164.6, 14152.1}},                                            // gyro
      TransferFunction::from_gain_zeros_poles(7.23, {0.0}, {-0.435, -1.54}),         // rate filter
      TransferFunction::from_gain_zeros_poles(2.463e5, {}, {-30.3, -50.0, -150.0}),  // servo
      {{2.0, 3.0, 1.0}, {1.0, 4.0, 5.0}},                                            // biproper
      TransferFunction::constant(3.5),
      TransferFunction::washout(2.0, 1.5),
  };
  for (const auto& tf : cases) {
    const auto r = realize(tf);
    for (auto s : {std::complex<double>(0.0, 0.1), {0.0, 1.0}, {0.5, 3.0}, {-0.2, 30.0}}) {
      const auto expected = tf.evaluate(s);
      const auto got = realization_response(r, s);
      CHECK(std::abs(got - expected) <= 1e-9 * std::max(1.0, std::abs(expected)));
    }
  }
}

TEST_CASE("named blocks have their documented gains", "[control]") {
  CHECK(std::abs(TransferFunction::washout(3.0).evaluate(0.0)) == 0.0);
  CHECK(std::abs(TransferFunction::washout(3.0).evaluate({0.0, 1e6}) - 1.0) < 1e-5);
  CHECK(std::abs(TransferFunction::second_order(85.9, 0.7).evaluate(0.0) - 1.0) < 1e-12);
  // Servo DC gain 2.463e5 / (30.3 * 50 * 150) = 1.084 (mc135-control.md section 2).
  const auto servo = TransferFunction::from_gain_zeros_poles(2.463e5, {}, {-30.3, -50, -150});
  CHECK(servo.evaluate(0.0).real() == Approx(1.084).epsilon(1e-3));
}

TEST_CASE("complex roots must be paired - improper transfer functions are rejected", "[control]") {
  CHECK_THROWS_AS(polynomial_from_roots({{-1.0, 2.0}}), std::invalid_argument);
  CHECK(polynomial_from_roots({{-1.0, 2.0}, {-1.0, -2.0}}) == std::vector<double>{1.0, 2.0, 5.0});
  CHECK_THROWS_AS(realize({{1.0, 0.0, 0.0}, {1.0, 1.0}}), std::invalid_argument);
  CHECK_THROWS_AS(realize({{1.0}, {0.0, 1.0}}), std::invalid_argument);
  CHECK_THROWS_AS(realize({{std::nan("")}, {1.0, 1.0}}), std::invalid_argument);
}
