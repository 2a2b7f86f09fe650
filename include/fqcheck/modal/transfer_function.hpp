#pragma once
// Single-input single-output transfer functions y_i/u_j = N(s)/D(s) of a StateSpace, the
// thesis Appendix D "numerators" (gains AB, AP, AR and roots of beta, phi, r / delta_r) and
// Table XV (a_y / delta_r at accelerometer station l_x).
//
//   D(s) = det(sI - A)                                  (monic, degree n)
//   N(s) = c adj(sI - A) b + d D(s),   c = C.row(i), b = B.col(j), d = D(i, j)
//
// N is computed with the rank-one determinant identity
//   det(sI - A + alpha b c) = D(s) (1 + alpha c (sI - A)^-1 b) = D(s) + alpha c adj(sI - A) b,
// exact and linear in alpha, so c adj(sI - A) b = [det(sI - A + alpha b c) - D(s)] / alpha with
// alpha = ||A||_F / (||b|| ||c||) (the update as large as A, limiting cancellation in the
// difference). Both determinants use characteristic_polynomial (Hessenberg + La Budde).
// The degree of N is fixed by the first Markov parameter c A^(k-1) b that is not negligible
// (|.| > markov_tolerance ||c|| ||A||^(k-1) ||b||), so structural zeros of the high-order
// coefficients are exact zeros and no spurious large root appears; with d != 0 the degree
// is n and the leading coefficient d. Accuracy: about 1e-12 relative in the coefficients and
// better than 1e-8 in well-conditioned zeros (tested to 1e-6 against analytic cases and
// against the Rosenbrock system matrix [sI - A, -b; c, d], singular at each zero).
//
// high_frequency_gain is the leading coefficient of N: lim s^r N(s)/D(s) for s -> infinity,
// r the relative degree (the thesis's "gain" of a factored numerator).
//
// Common roots at s = 0: with cancel_common_origin_roots, min(#zeros at 0, #poles at 0)
// factors s are removed from N and D (roots with |z| <= origin_tolerance max(1, ||A||_1)),
// e.g. the heading root of the 5-state airframe shared by the beta, phi and r numerators
// (Appendix D omits it). A root near but not at 0 (Power Approach phi/delta_r: -0.005919)
// is never cancelled.
#include <complex>
#include <string>
#include <string_view>
#include <vector>

#include "fqcheck/modal/polynomial.hpp"
#include "fqcheck/model/state_space.hpp"

namespace fqcheck::modal {

struct TransferFunctionOptions {
  bool cancel_common_origin_roots = false;
  double markov_tolerance = 1e-10;
  double origin_tolerance = 1e-9;
};

struct TransferFunction {
  std::string input, output;  // names from the StateSpace
  std::string input_unit, output_unit;
  Polynomial numerator;            // highest power first; empty if N = 0
  Polynomial denominator;          // monic
  std::vector<Complex> zeros;      // roots of numerator
  std::vector<Complex> poles;      // roots of denominator
  double high_frequency_gain = 0;  // leading coefficient of numerator (0 if N = 0)
  int relative_degree = 0;         // deg D - deg N (deg D + 1 if N = 0)
  int cancelled_origin_factors = 0;
  bool identically_zero = false;  // no path from the input to the output
};

// Throws std::invalid_argument for inconsistent or empty matrices, non-finite entries,
// an index out of range or an unknown name.
TransferFunction transfer_function(const StateSpace& system, Eigen::Index input_index,
                                   Eigen::Index output_index,
                                   const TransferFunctionOptions& options = {});
TransferFunction transfer_function(const StateSpace& system, std::string_view input_name,
                                   std::string_view output_name,
                                   const TransferFunctionOptions& options = {});

// N(s)/D(s) at a complex point (complex infinity is not represented: a pole gives inf/nan).
Complex evaluate_transfer_function(const TransferFunction& tf, Complex s);

}  // namespace fqcheck::modal
