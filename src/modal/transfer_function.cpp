#include "fqcheck/modal/transfer_function.hpp"

#include <cmath>
#include <stdexcept>

namespace fqcheck::modal {
namespace {

void require_valid_system(const StateSpace& s) {
  if (s.A.rows() == 0 || s.A.cols() == 0)
    throw std::invalid_argument("transfer_function: empty state matrix A");
  if (s.A.rows() != s.A.cols())
    throw std::invalid_argument("transfer_function: state matrix A is not square");
  const Eigen::Index n = s.A.rows();
  if (s.B.rows() != n || s.C.cols() != n || s.D.rows() != s.C.rows() || s.D.cols() != s.B.cols()) {
    throw std::invalid_argument("transfer_function: inconsistent A, B, C, D dimensions");
  }
  if (!s.A.allFinite() || !s.B.allFinite() || !s.C.allFinite() || !s.D.allFinite()) {
    throw std::invalid_argument("transfer_function: non-finite matrix entry");
  }
}

std::size_t count_origin_roots(const std::vector<Complex>& roots, double tolerance) {
  std::size_t count = 0;
  for (const Complex& z : roots) count += std::abs(z) <= tolerance ? 1 : 0;
  return count;
}

// Removes `count` roots of smallest magnitude that lie at the origin, and `count` trailing
// (near-zero) coefficients, i.e. divides by s^count.
void remove_origin_factors(Polynomial& p, std::vector<Complex>& roots, std::size_t count,
                           double tolerance) {
  for (std::size_t k = 0; k < count; ++k) {
    p.pop_back();
    for (auto it = roots.begin(); it != roots.end(); ++it) {
      if (std::abs(*it) <= tolerance) {
        roots.erase(it);
        break;
      }
    }
  }
}

}  // namespace

TransferFunction transfer_function(const StateSpace& system, Eigen::Index input_index,
                                   Eigen::Index output_index,
                                   const TransferFunctionOptions& options) {
  require_valid_system(system);
  if (input_index < 0 || input_index >= system.B.cols()) {
    throw std::invalid_argument("transfer_function: input index out of range");
  }
  if (output_index < 0 || output_index >= system.C.rows()) {
    throw std::invalid_argument("transfer_function: output index out of range");
  }
  const Eigen::MatrixXd& A = system.A;
  const Eigen::Index n = A.rows();
  const Eigen::VectorXd b = system.B.col(input_index);
  const Eigen::RowVectorXd c = system.C.row(output_index);
  const double d = system.D(output_index, input_index);

  TransferFunction tf;
  const auto in = static_cast<std::size_t>(input_index);
  const auto out = static_cast<std::size_t>(output_index);
  tf.input = in < system.inputs.size() ? system.inputs[in].name : "u" + std::to_string(input_index);
  tf.input_unit = in < system.inputs.size() ? system.inputs[in].unit : "";
  tf.output =
      out < system.outputs.size() ? system.outputs[out].name : "y" + std::to_string(output_index);
  tf.output_unit = out < system.outputs.size() ? system.outputs[out].unit : "";
  tf.denominator = characteristic_polynomial(A);
  tf.poles = polynomial_roots(tf.denominator);

  // Relative degree of the strictly proper part c adj(sI - A) b from the Markov
  // parameters c A^(k-1) b.
  const double a_norm = A.norm();
  int strictly_proper_degree = -1;  // relative degree of c adj b / D; -1: c adj b = 0
  double leading_markov = 0.0;
  if (b.norm() > 0.0 && c.norm() > 0.0) {
    Eigen::VectorXd v = b;
    double scale = c.norm() * b.norm();
    for (Eigen::Index k = 1; k <= n; ++k) {
      const double markov = c.dot(v);
      if (std::abs(markov) > options.markov_tolerance * scale) {
        strictly_proper_degree = static_cast<int>(k);
        leading_markov = markov;
        break;
      }
      v = A * v;
      scale *= std::max(a_norm, 1e-300);
    }
  }
  if (strictly_proper_degree < 0 && d == 0.0) {
    tf.identically_zero = true;
    tf.relative_degree = static_cast<int>(n) + 1;
    return tf;
  }

  Polynomial numerator(static_cast<std::size_t>(n + 1), 0.0);
  if (strictly_proper_degree > 0) {
    const double alpha = std::max(a_norm, 1.0) / (b.norm() * c.norm());
    const Polynomial updated = characteristic_polynomial(A - alpha * b * c);
    const auto first = static_cast<std::size_t>(strictly_proper_degree);
    // coefficients above s^(n - r) are structurally zero; the s^(n - r) one is the Markov
    // parameter (computed without cancellation)
    for (std::size_t k = first; k < numerator.size(); ++k) {
      numerator[k] = (updated[k] - tf.denominator[k]) / alpha;
    }
    numerator[first] = leading_markov;
  }
  for (std::size_t k = 0; k < numerator.size(); ++k) numerator[k] += d * tf.denominator[k];
  const int relative_degree = d != 0.0 ? 0 : strictly_proper_degree;
  numerator.erase(numerator.begin(), numerator.begin() + relative_degree);

  tf.numerator = numerator;
  tf.relative_degree = relative_degree;
  tf.high_frequency_gain = numerator.front();
  tf.zeros = polynomial_roots(numerator);

  if (options.cancel_common_origin_roots) {
    const double tolerance =
        options.origin_tolerance * std::max(1.0, A.cwiseAbs().colwise().sum().maxCoeff());
    const std::size_t common =
        std::min(count_origin_roots(tf.zeros, tolerance), count_origin_roots(tf.poles, tolerance));
    remove_origin_factors(tf.numerator, tf.zeros, common, tolerance);
    remove_origin_factors(tf.denominator, tf.poles, common, tolerance);
    tf.cancelled_origin_factors = static_cast<int>(common);
  }
  return tf;
}

TransferFunction transfer_function(const StateSpace& system, std::string_view input_name,
                                   std::string_view output_name,
                                   const TransferFunctionOptions& options) {
  const auto input = system.input_index(input_name);
  if (!input)
    throw std::invalid_argument("transfer_function: unknown input '" + std::string(input_name) +
                                "'");
  const auto output = system.output_index(output_name);
  if (!output)
    throw std::invalid_argument("transfer_function: unknown output '" + std::string(output_name) +
                                "'");
  return transfer_function(system, *input, *output, options);
}

Complex evaluate_transfer_function(const TransferFunction& tf, Complex s) {
  if (tf.identically_zero) return 0.0;
  return evaluate_polynomial(tf.numerator, s) / evaluate_polynomial(tf.denominator, s);
}

}  // namespace fqcheck::modal
