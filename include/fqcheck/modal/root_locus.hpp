#pragma once
// Root-locus tools for an open loop G(s)H(s) = K N(s)/D(s) given as polynomials (thesis
// Chapter II eqs 2-18, 2-22, 2-23; Appendix E, Fisher's root-locus program).
//
//   negative_feedback (180-degree locus):  D(s) + K N(s) = 0,  K >= 0
//   positive_feedback (zero-angle locus):  D(s) - K N(s) = 0,  K >= 0
//                                           (the thesis's a_y loop, "sign of the feedback
//                                           must be reversed ... zero angle root locus")
// Sensitivity (Appendix E "sensitivity") at a point s on the locus:
//   K(s) = -D(s)/N(s) (180 deg) or +D(s)/N(s) (0 deg); s is on the locus iff K(s) is real
//   and >= 0. The thesis's printed sensitivities are for monic-normalised factors; pass N
//   and D accordingly.
// Breakaway / break-in points: real roots of N D' - N' D = 0 at which K(s) is finite and
//   >= 0 (a double closed-loop root). Complex roots of that polynomial are not reported.
// Imaginary-axis crossings: omega >= 0 with D(j omega) conj(N(j omega)) real and K > 0
//   (i.e. Im[D(jw) conj N(jw)] = 0, a real polynomial in omega, odd); omega = 0 is reported
//   only when N(0) != 0 (a real root passing through the origin). Open-loop poles on the
//   axis (K = 0, |D(jw)| <= 1e-12 sum |d_k| w^k) are branch starts, not crossings.
// Closed-loop roots: polynomial_roots of D +- K N (companion matrix + Newton polishing).
#include <vector>

#include "fqcheck/modal/polynomial.hpp"

namespace fqcheck::modal {

enum class LocusKind { negative_feedback, positive_feedback };

struct OpenLoop {
  Polynomial numerator;    // N(s)
  Polynomial denominator;  // D(s)
  LocusKind kind = LocusKind::negative_feedback;
};

struct BreakawayPoint {
  double s_per_s;  // real abscissa
  double gain;     // K at that point
};

struct ImaginaryAxisCrossing {
  double omega_rad_s;
  double gain;
};

struct LocusPoint {
  double gain;
  std::vector<Complex> roots;  // polynomial_roots order (ascending real part)
};

// D +- K N. Throws std::invalid_argument for a zero or non-finite N or D, a negative or
// non-finite K, or deg N > deg D (improper loop: closed-loop roots leave to infinity).
Polynomial closed_loop_polynomial(const OpenLoop& loop, double gain);
std::vector<Complex> closed_loop_roots(const OpenLoop& loop, double gain);

// K(s) for a complex point (real and >= 0 on the locus); throws std::domain_error if
// N(s) = 0 (a zero of the open loop: K infinite).
Complex gain_at_point(const OpenLoop& loop, Complex s);
// Real point: the real K(s); may be negative (then s lies on the complementary locus).
double gain_at_point(const OpenLoop& loop, double s);

std::vector<BreakawayPoint> breakaway_points(const OpenLoop& loop);
std::vector<ImaginaryAxisCrossing> imaginary_axis_crossings(const OpenLoop& loop);

// Closed-loop roots for each gain of the list (in the given order).
std::vector<LocusPoint> sweep_gains(const OpenLoop& loop, const std::vector<double>& gains);

// Follows one branch through a sweep by nearest-root continuity, starting from the root of
// sweep.front() closest to start. Reliable when the gain steps are small against the root
// spacing. Returns one root per sweep point. Throws std::invalid_argument on an empty sweep.
std::vector<Complex> follow_branch(const std::vector<LocusPoint>& sweep, Complex start);

}  // namespace fqcheck::modal
