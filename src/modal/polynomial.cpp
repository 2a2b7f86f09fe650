#include "fqcheck/modal/polynomial.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "balance.hpp"
#include "fqcheck/core/error.hpp"

namespace fqcheck::modal {
namespace {

void require_finite(const Polynomial& p, const char* what) {
  for (double c : p) {
    if (!std::isfinite(c))
      throw std::invalid_argument(std::string(what) + ": non-finite coefficient");
  }
}

// Horner's scheme for p and p' together.
void evaluate_with_derivative(const Polynomial& p, Complex s, Complex& value, Complex& slope) {
  value = 0.0;
  slope = 0.0;
  for (double c : p) {
    slope = slope * s + value;
    value = value * s + c;
  }
}

Complex polish_complex_root(const Polynomial& p, Complex z) {
  Complex value, slope;
  evaluate_with_derivative(p, z, value, slope);
  for (int iteration = 0; iteration < 4; ++iteration) {
    if (value == 0.0 || slope == 0.0) break;
    const Complex candidate = z - value / slope;
    Complex candidate_value, candidate_slope;
    evaluate_with_derivative(p, candidate, candidate_value, candidate_slope);
    if (!(std::abs(candidate_value) < std::abs(value))) break;
    z = candidate;
    value = candidate_value;
    slope = candidate_slope;
  }
  return z;
}

}  // namespace

namespace detail {
// Parlett-Reinsch balancing (powers of two, so exact) of a square matrix in place.
Eigen::VectorXd balance(Eigen::MatrixXd& M) {
  const Eigen::Index n = M.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  const double radix = 2.0;
  bool converged = false;
  for (int sweep = 0; sweep < 100 && !converged; ++sweep) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double column_norm = 0.0, row_norm = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        column_norm += std::abs(M(j, i));
        row_norm += std::abs(M(i, j));
      }
      if (column_norm == 0.0 || row_norm == 0.0) continue;
      double g = row_norm / radix, f = 1.0;
      const double s = column_norm + row_norm;
      while (column_norm < g) {
        f *= radix;
        column_norm *= radix * radix;
      }
      g = row_norm * radix;
      while (column_norm > g) {
        f /= radix;
        column_norm /= radix * radix;
      }
      if ((column_norm + row_norm) / f < 0.95 * s) {
        converged = false;
        d(i) *= f;
        M.row(i) /= f;
        M.col(i) *= f;
      }
    }
  }
  return d;
}
}  // namespace detail

int polynomial_degree(const Polynomial& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] != 0.0) return static_cast<int>(p.size() - 1 - i);
  }
  return -1;
}

Polynomial trim_leading_zeros(const Polynomial& p) {
  auto first = std::find_if(p.begin(), p.end(), [](double c) { return c != 0.0; });
  return Polynomial(first, p.end());
}

Polynomial add_polynomials(const Polynomial& a, const Polynomial& b) {
  Polynomial result(std::max(a.size(), b.size()), 0.0);
  const std::size_t n = result.size();
  for (std::size_t i = 0; i < a.size(); ++i) result[n - a.size() + i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) result[n - b.size() + i] += b[i];
  return trim_leading_zeros(result);
}

Polynomial subtract_polynomials(const Polynomial& a, const Polynomial& b) {
  return add_polynomials(a, scale_polynomial(b, -1.0));
}

Polynomial multiply_polynomials(const Polynomial& a, const Polynomial& b) {
  if (a.empty() || b.empty()) return {};
  Polynomial result(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) result[i + j] += a[i] * b[j];
  }
  return trim_leading_zeros(result);
}

Polynomial scale_polynomial(const Polynomial& p, double factor) {
  Polynomial result = p;
  for (double& c : result) c *= factor;
  return trim_leading_zeros(result);
}

Polynomial derivative_of_polynomial(const Polynomial& p) {
  const Polynomial q = trim_leading_zeros(p);
  if (q.size() <= 1) return {};
  Polynomial result(q.size() - 1);
  const std::size_t n = q.size() - 1;  // degree
  for (std::size_t i = 0; i < n; ++i) result[i] = q[i] * static_cast<double>(n - i);
  return result;
}

Complex evaluate_polynomial(const Polynomial& p, Complex s) {
  Complex value = 0.0;
  for (double c : p) value = value * s + c;
  return value;
}

double evaluate_polynomial(const Polynomial& p, double s) {
  double value = 0.0;
  for (double c : p) value = value * s + c;
  return value;
}

std::vector<Complex> polynomial_roots(const Polynomial& p_in) {
  require_finite(p_in, "polynomial_roots");
  Polynomial p = trim_leading_zeros(p_in);
  if (p.empty())
    throw std::invalid_argument("polynomial_roots: zero polynomial has no finite root set");
  std::vector<Complex> roots;
  while (p.size() > 1 && p.back() == 0.0) {  // exact roots at s = 0
    p.pop_back();
    roots.emplace_back(0.0, 0.0);
  }
  const Eigen::Index n = static_cast<Eigen::Index>(p.size()) - 1;
  if (n >= 1) {
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index j = 0; j < n; ++j)
      companion(0, j) = -p[static_cast<std::size_t>(j + 1)] / p[0];
    for (Eigen::Index i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
    (void)detail::balance(companion);
    Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, /*computeEigenvectors=*/false);
    if (solver.info() != Eigen::Success) {
      throw NumericalError("polynomial_roots: companion eigenvalue iteration did not converge");
    }
    const Eigen::VectorXcd eigenvalues = solver.eigenvalues();
    for (Eigen::Index i = 0; i < n; ++i) {
      const Complex z = eigenvalues(i);
      if (z.imag() == 0.0) {
        const Complex polished = polish_complex_root(p, z);  // stays real: real arithmetic path
        roots.emplace_back(polished.real(), 0.0);
      } else if (z.imag() > 0.0) {
        Complex polished = polish_complex_root(p, z);
        if (polished.imag() <= 0.0) polished = z;  // never let polishing merge a pair
        roots.push_back(polished);
        roots.push_back(std::conj(polished));
      }
    }
    if (roots.size() != static_cast<std::size_t>(polynomial_degree(p_in))) {
      throw NumericalError("polynomial_roots: unpaired complex eigenvalue of the companion matrix");
    }
  }
  std::sort(roots.begin(), roots.end(), [](const Complex& a, const Complex& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return roots;
}

Polynomial polynomial_from_roots(const std::vector<Complex>& roots, double leading_coefficient) {
  std::vector<Complex> product{Complex(leading_coefficient, 0.0)};
  for (const Complex& z : roots) {
    if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) {
      throw std::invalid_argument("polynomial_from_roots: non-finite root");
    }
    product.emplace_back(0.0, 0.0);
    for (std::size_t i = product.size() - 1; i > 0; --i) product[i] -= z * product[i - 1];
  }
  double scale = 0.0;
  for (const Complex& c : product) scale = std::max(scale, std::abs(c));
  Polynomial result(product.size());
  for (std::size_t i = 0; i < product.size(); ++i) {
    if (std::abs(product[i].imag()) > 1e-9 * std::max(scale, 1e-300)) {
      throw std::invalid_argument(
          "polynomial_from_roots: complex roots are not in conjugate pairs (complex coefficients)");
    }
    result[i] = product[i].real();
  }
  return result;
}

Polynomial characteristic_polynomial(const Eigen::MatrixXd& A) {
  if (A.rows() == 0 || A.cols() == 0)
    throw std::invalid_argument("characteristic_polynomial: empty matrix");
  if (A.rows() != A.cols())
    throw std::invalid_argument("characteristic_polynomial: matrix is not square");
  if (!A.allFinite())
    throw std::invalid_argument("characteristic_polynomial: non-finite matrix entry");
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd H = A;
  if (n > 2) H = Eigen::HessenbergDecomposition<Eigen::MatrixXd>(A).matrixH();
  // 1-based accessors for the recurrence.
  auto h = [&H](Eigen::Index row, Eigen::Index col) { return H(row - 1, col - 1); };
  std::vector<Polynomial> leading{Polynomial{1.0}};  // det(sI - H_i), H_i leading i x i block
  for (Eigen::Index i = 1; i <= n; ++i) {
    Polynomial next =
        multiply_polynomials({1.0, -h(i, i)}, leading[static_cast<std::size_t>(i - 1)]);
    double subdiagonal_product = 1.0;
    for (Eigen::Index m = 1; m <= i - 1; ++m) {
      subdiagonal_product *= h(i - m + 1, i - m);
      const double factor = h(i - m, i) * subdiagonal_product;
      if (factor != 0.0) {
        next = subtract_polynomials(
            next, scale_polynomial(leading[static_cast<std::size_t>(i - m - 1)], factor));
      }
    }
    leading.push_back(next);
  }
  return leading.back();
}

}  // namespace fqcheck::modal
