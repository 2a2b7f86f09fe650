#pragma once
// Real polynomials as coefficient vectors, HIGHEST power first:
//   {a0, a1, ..., an}  <->  a0 s^n + a1 s^(n-1) + ... + an.
// The empty vector is the zero polynomial. Used for characteristic polynomials det(sI - A),
// transfer-function numerators (thesis Appendix D "AB, BB, CB, ..." coefficient lists) and
// root-locus polynomials (thesis eq 2-18).
//
// Choices:
// * roots(): eigenvalues of the companion matrix (Eigen's real Schur / Francis QR), after
//   Parlett-Reinsch diagonal balancing of the companion matrix (powers of two, exact), then
//   one to a few Newton polishing steps on the original coefficients, each accepted only if
//   it reduces |p(z)| (so multiple roots, where Newton is slow, are never made worse).
//   Exact zero roots (trailing zero coefficients) are split off first and returned as 0.
//   Roots of a real polynomial come in exact complex-conjugate pairs; real roots have an
//   imaginary part of exactly 0. Order: ascending real part, then ascending imaginary part.
//   Accuracy: backward stable (the roots of a nearby polynomial); for simple,
//   well-separated roots the relative error is a few 1e-15 times the root condition number.
// * characteristic_polynomial(): orthogonal reduction to upper Hessenberg form (Householder,
//   Eigen::HessenbergDecomposition), then La Budde's recurrence (expansion of det(sI - H)
//   along the last column of each leading block). Real arithmetic, O(n^3), no eigenvalue
//   pairing; each coefficient is the exact coefficient of a matrix within O(eps ||A||) of A.
//   This is preferred over forming prod(s - lambda_i) from computed eigenvalues (which is
//   equivalent in the backward sense but needs conjugate-pair bookkeeping) and over
//   Faddeev-LeVerrier (which loses accuracy quickly with n through the trace recursion).
#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace fqcheck::modal {

using Polynomial = std::vector<double>;  // highest power first
using Complex = std::complex<double>;

// Degree after leading zeros are ignored; -1 for the zero polynomial.
int polynomial_degree(const Polynomial& p);
// Removes leading (highest-power) coefficients that are exactly zero.
Polynomial trim_leading_zeros(const Polynomial& p);

Polynomial add_polynomials(const Polynomial& a, const Polynomial& b);
Polynomial subtract_polynomials(const Polynomial& a, const Polynomial& b);
Polynomial multiply_polynomials(const Polynomial& a, const Polynomial& b);
Polynomial scale_polynomial(const Polynomial& p, double factor);
Polynomial derivative_of_polynomial(const Polynomial& p);

// Horner evaluation at a complex (or real) point.
Complex evaluate_polynomial(const Polynomial& p, Complex s);
double evaluate_polynomial(const Polynomial& p, double s);

// Roots, see above. Throws std::invalid_argument for the zero polynomial, a non-finite
// coefficient. A non-zero constant has no roots (empty result).
std::vector<Complex> polynomial_roots(const Polynomial& p);

// leading_coefficient * prod (s - root_i). Complex roots must come in conjugate pairs
// (checked to 1e-9 relative; throws std::invalid_argument otherwise); the tiny imaginary
// residue of the product is dropped.
Polynomial polynomial_from_roots(const std::vector<Complex>& roots,
                                 double leading_coefficient = 1.0);

// Monic det(sI - A), degree n. Throws std::invalid_argument for an empty or non-square
// matrix or non-finite entries.
Polynomial characteristic_polynomial(const Eigen::MatrixXd& A);

}  // namespace fqcheck::modal
