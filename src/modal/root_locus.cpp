#include "fqcheck/modal/root_locus.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace fqcheck::modal {
namespace {

void require_valid_loop(const OpenLoop& loop) {
  for (const Polynomial* p : {&loop.numerator, &loop.denominator}) {
    for (double c : *p) {
      if (!std::isfinite(c))
        throw std::invalid_argument("root locus: non-finite polynomial coefficient");
    }
  }
  const int n_degree = polynomial_degree(loop.numerator);
  const int d_degree = polynomial_degree(loop.denominator);
  if (n_degree < 0) throw std::invalid_argument("root locus: numerator N is the zero polynomial");
  if (d_degree < 0) throw std::invalid_argument("root locus: denominator D is the zero polynomial");
  if (n_degree > d_degree)
    throw std::invalid_argument("root locus: improper open loop (deg N > deg D)");
}

double sign_of(LocusKind kind) {
  return kind == LocusKind::negative_feedback ? 1.0 : -1.0;
}

bool is_practically_real(const Complex& z) {
  return std::abs(z.imag()) <= 1e-7 * std::max(1.0, std::abs(z.real()));
}

// Real and imaginary parts of p(j omega) as real polynomials in omega (highest first).
void split_on_imaginary_axis(const Polynomial& p_in, Polynomial& real_part,
                             Polynomial& imaginary_part) {
  const Polynomial p = trim_leading_zeros(p_in);
  const std::size_t n = p.size();
  real_part.assign(n, 0.0);
  imaginary_part.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t power = n - 1 - i;  // j^power: 1, j, -1, -j
    switch (power % 4) {
      case 0:
        real_part[i] = p[i];
        break;
      case 1:
        imaginary_part[i] = p[i];
        break;
      case 2:
        real_part[i] = -p[i];
        break;
      default:
        imaginary_part[i] = -p[i];
        break;
    }
  }
  real_part = trim_leading_zeros(real_part);
  imaginary_part = trim_leading_zeros(imaginary_part);
}

}  // namespace

Polynomial closed_loop_polynomial(const OpenLoop& loop, double gain) {
  require_valid_loop(loop);
  if (!std::isfinite(gain) || gain < 0.0)
    throw std::invalid_argument("root locus: gain must be finite and >= 0");
  return add_polynomials(loop.denominator,
                         scale_polynomial(loop.numerator, sign_of(loop.kind) * gain));
}

std::vector<Complex> closed_loop_roots(const OpenLoop& loop, double gain) {
  return polynomial_roots(closed_loop_polynomial(loop, gain));
}

Complex gain_at_point(const OpenLoop& loop, Complex s) {
  require_valid_loop(loop);
  const Complex n = evaluate_polynomial(loop.numerator, s);
  if (n == 0.0)
    throw std::domain_error("root locus: N(s) = 0 at this point (open-loop zero, K infinite)");
  return -sign_of(loop.kind) * evaluate_polynomial(loop.denominator, s) / n;
}

double gain_at_point(const OpenLoop& loop, double s) {
  return gain_at_point(loop, Complex(s, 0.0)).real();
}

std::vector<BreakawayPoint> breakaway_points(const OpenLoop& loop) {
  require_valid_loop(loop);
  const Polynomial condition = subtract_polynomials(
      multiply_polynomials(loop.numerator, derivative_of_polynomial(loop.denominator)),
      multiply_polynomials(derivative_of_polynomial(loop.numerator), loop.denominator));
  std::vector<BreakawayPoint> result;
  if (polynomial_degree(condition) < 1) return result;
  for (const Complex& z : polynomial_roots(condition)) {
    if (!is_practically_real(z)) continue;
    const double s = z.real();
    if (evaluate_polynomial(loop.numerator, s) == 0.0) continue;
    const double k = gain_at_point(loop, s);
    if (std::isfinite(k) && k >= 0.0) result.push_back({s, k});
  }
  return result;
}

std::vector<ImaginaryAxisCrossing> imaginary_axis_crossings(const OpenLoop& loop) {
  require_valid_loop(loop);
  Polynomial d_real, d_imag, n_real, n_imag;
  split_on_imaginary_axis(loop.denominator, d_real, d_imag);
  split_on_imaginary_axis(loop.numerator, n_real, n_imag);
  // Im[D conj(N)] = D_i N_r - D_r N_i
  const Polynomial condition = subtract_polynomials(multiply_polynomials(d_imag, n_real),
                                                    multiply_polynomials(d_real, n_imag));
  std::vector<ImaginaryAxisCrossing> result;
  std::vector<double> candidates;
  if (polynomial_degree(condition) >= 1) {
    for (const Complex& z : polynomial_roots(condition)) {
      if (is_practically_real(z) && z.real() > 0.0) candidates.push_back(z.real());
    }
  }
  if (evaluate_polynomial(loop.numerator, 0.0) != 0.0) candidates.insert(candidates.begin(), 0.0);
  for (double omega : candidates) {
    const Complex s(0.0, omega);
    if (evaluate_polynomial(loop.numerator, s) == 0.0) continue;
    // an open-loop pole on the axis is where a branch starts (K = 0), not a crossing
    double magnitude_scale = 0.0;
    for (double c : loop.denominator) magnitude_scale = magnitude_scale * omega + std::abs(c);
    if (std::abs(evaluate_polynomial(loop.denominator, s)) <= 1e-12 * magnitude_scale) continue;
    const Complex k = gain_at_point(loop, s);
    if (!std::isfinite(k.real()) || k.real() <= 0.0 ||
        std::abs(k.imag()) > 1e-6 * std::max(1.0, std::abs(k))) {
      continue;
    }
    result.push_back({omega, k.real()});
  }
  return result;
}

std::vector<LocusPoint> sweep_gains(const OpenLoop& loop, const std::vector<double>& gains) {
  std::vector<LocusPoint> sweep;
  sweep.reserve(gains.size());
  for (double k : gains) sweep.push_back({k, closed_loop_roots(loop, k)});
  return sweep;
}

std::vector<Complex> follow_branch(const std::vector<LocusPoint>& sweep, Complex start) {
  if (sweep.empty()) throw std::invalid_argument("follow_branch: empty sweep");
  std::vector<Complex> branch;
  Complex current = start;
  for (const LocusPoint& point : sweep) {
    if (point.roots.empty())
      throw std::invalid_argument("follow_branch: sweep point without roots");
    double best = std::numeric_limits<double>::infinity();
    Complex next = point.roots.front();
    for (const Complex& z : point.roots) {
      if (std::abs(z - current) < best) {
        best = std::abs(z - current);
        next = z;
      }
    }
    branch.push_back(next);
    current = next;
  }
  return branch;
}

}  // namespace fqcheck::modal
