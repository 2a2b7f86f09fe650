#include "fqcheck/control/transfer_function.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace fqcheck {

std::vector<double> polynomial_from_roots(const std::vector<std::complex<double>>& roots) {
  std::vector<std::complex<double>> c{1.0};
  for (const auto& r : roots) {
    std::vector<std::complex<double>> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] -= r * c[i];
    }
    c = std::move(next);
  }
  std::vector<double> out;
  double scale = 0.0;
  for (const auto& x : c) scale = std::max(scale, std::abs(x));
  for (const auto& x : c) {
    if (std::abs(x.imag()) > 1e-9 * std::max(1.0, scale)) {
      throw std::invalid_argument("complex roots must come in conjugate pairs");
    }
    out.push_back(x.real());
  }
  return out;
}

TransferFunction TransferFunction::from_gain_zeros_poles(
    double gain, const std::vector<std::complex<double>>& zeros,
    const std::vector<std::complex<double>>& poles) {
  TransferFunction tf;
  tf.numerator = polynomial_from_roots(zeros);
  for (auto& c : tf.numerator) c *= gain;
  tf.denominator = polynomial_from_roots(poles);
  return tf;
}

TransferFunction TransferFunction::constant(double k) {
  return {{k}, {1.0}};
}

TransferFunction TransferFunction::washout(double tau, double gain) {
  return {{gain * tau, 0.0}, {tau, 1.0}};
}

TransferFunction TransferFunction::second_order(double w, double zeta, double gain) {
  return {{gain * w * w}, {1.0, 2.0 * zeta * w, w * w}};
}

std::complex<double> TransferFunction::evaluate(std::complex<double> s) const {
  auto horner = [&](const std::vector<double>& p) {
    std::complex<double> acc = 0.0;
    for (double c : p) acc = acc * s + c;
    return acc;
  };
  return horner(numerator) / horner(denominator);
}

SisoRealization realize(const TransferFunction& tf) {
  for (double c : tf.numerator) {
    if (!std::isfinite(c)) throw std::invalid_argument("non-finite numerator coefficient");
  }
  for (double c : tf.denominator) {
    if (!std::isfinite(c)) throw std::invalid_argument("non-finite denominator coefficient");
  }
  if (tf.denominator.empty() || tf.denominator.front() == 0.0) {
    throw std::invalid_argument("denominator leading coefficient must be non-zero");
  }
  // Strip leading zeros of the numerator.
  std::vector<double> num = tf.numerator;
  while (num.size() > 1 && num.front() == 0.0) num.erase(num.begin());
  if (num.empty()) num = {0.0};
  const std::size_t n = tf.denominator.size() - 1;
  if (num.size() - 1 > n) {
    throw std::invalid_argument(
        fmt::format("improper transfer function: numerator degree {} exceeds denominator degree {}",
                    num.size() - 1, n));
  }
  const double a0 = tf.denominator.front();
  std::vector<double> a(n + 1), b(n + 1, 0.0);
  for (std::size_t i = 0; i <= n; ++i) a[i] = tf.denominator[i] / a0;
  for (std::size_t i = 0; i < num.size(); ++i) b[n + 1 - num.size() + i] = num[i] / a0;
  for (std::size_t i = 0; i <= n; ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i]) || !std::isfinite(b[i] - a[i] * b[0])) {
      throw std::invalid_argument(fmt::format(
          "the coefficients overflow when divided by the leading denominator coefficient {:g}",
          a0));
    }
  }
  SisoRealization r;
  r.D = b[0];
  r.A = Eigen::MatrixXd::Zero(n, n);
  r.B = Eigen::VectorXd::Zero(n);
  r.C = Eigen::RowVectorXd::Zero(n);
  if (n == 0) return r;
  // States x1..xn with x_{k}' = x_{k+1}, x_n' = -a_n x1 - ... - a_1 xn + u;
  // y = sum (b_{n-k+1} - a_{n-k+1} b0) x_k + b0 u.
  for (std::size_t k = 0; k + 1 < n; ++k) r.A(k, k + 1) = 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    r.A(n - 1, k) = -a[n - k];
    r.C(k) = b[n - k] - a[n - k] * b[0];
  }
  r.B(n - 1) = 1.0;
  return r;
}

}  // namespace fqcheck
