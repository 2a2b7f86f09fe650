#pragma once
// SISO rational transfer functions G(s) = N(s)/D(s) and their state-space realisation, the
// building blocks of augmentation systems (gyro, washout/rate filter, accelerometer, servo).
//
// Polynomials are coefficient vectors, highest power first: {1, 164.6, 14152.1} is
// s^2 + 164.6 s + 14152.1. Root-locus ("gain/zeros/poles") form:
//   G(s) = gain * prod(s - z_i) / prod(s - p_j)
// where gain is the high-frequency (leading-coefficient) gain, not the DC gain.
#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace fqcheck {

struct TransferFunction {
  std::vector<double> numerator;    // highest power first
  std::vector<double> denominator;  // highest power first, leading coefficient non-zero

  // Every root is listed here: a non-real root must come with its conjugate. (Case files
  // write a pair once as [re, im]; the loader adds the conjugate.)
  static TransferFunction from_gain_zeros_poles(double gain,
                                                const std::vector<std::complex<double>>& zeros,
                                                const std::vector<std::complex<double>>& poles);
  // k (constant)
  static TransferFunction constant(double k);
  // Washout k tau s / (tau s + 1): passes changes, blocks steady values.
  static TransferFunction washout(double time_constant_s, double gain = 1.0);
  // Second-order low-pass  k omega^2 / (s^2 + 2 zeta omega s + omega^2)  (unit DC gain for k = 1).
  static TransferFunction second_order(double natural_frequency_rad_s, double damping_ratio,
                                       double gain = 1.0);
  // Value at s (complex), e.g. DC gain at s = 0.
  std::complex<double> evaluate(std::complex<double> s) const;
  std::size_t order() const { return denominator.empty() ? 0 : denominator.size() - 1; }
};

// Polynomial with the given roots (leading coefficient 1); conjugates are paired, so the
// result is real when the roots come in conjugate pairs (throws std::invalid_argument if not).
std::vector<double> polynomial_from_roots(const std::vector<std::complex<double>>& roots);

// Controllable-canonical realisation x' = A x + B u, y = C x + D u. Throws
// std::invalid_argument when the transfer function is improper (numerator degree above the
// denominator's), has a zero leading denominator coefficient, or non-finite coefficients.
struct SisoRealization {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0.0;
};
SisoRealization realize(const TransferFunction& tf);

}  // namespace fqcheck
