#pragma once
// Limit curves: polylines with linear interpolation, optionally periodic in x (the psi_beta
// axis of MIL-F-8785C Figures 4, 5 and 6 runs from 0 to -360 deg and is continuous across
// 0 = -360 deg, criteria.md B.8).
//
// A Curve stores its breakpoints with strictly increasing x (a file may list them in either
// order; the loader sorts them and rejects non-monotonic x). For a periodic curve,
// x.back() - x.front() equals the period and y.front() == y.back(); an abscissa outside the
// domain is wrapped into it (x - n * period). A non-periodic curve has no value outside its
// domain (NaN).
//
// The uncertainty of a digitised curve (criteria.md B.8, B.9, B.12: about +-3 deg in x and
// +-0.01 / +-0.2 in y) is data of the curve; see within_uncertainty_band.
#include <optional>
#include <string>
#include <vector>

namespace fqcheck::criteria {

struct Curve {
  std::string name;            // e.g. "fig4_middle"
  std::string title;           // e.g. "MIL-F-8785C Figure 4, middle boundary"
  std::string x_unit = "deg";  // psi_beta axis
  std::string y_unit = "1";
  std::vector<double> x;  // strictly increasing
  std::vector<double> y;
  std::optional<double> period;  // 360 for the psi_beta axis
  double uncertainty_x = 0.0;    // half-width of the reading band, in x_unit
  double uncertainty_y = 0.0;    // in y_unit
  std::string source;            // where the breakpoints come from
  std::string note;              // measured ranges, alternatives, choices
};

// Wraps x into [x.front(), x.front() + period) for a periodic curve; returns x unchanged for
// a non-periodic one.
double wrap_into_domain(const Curve& c, double x);

// Linear interpolation; NaN when x (after wrapping) is outside the domain or not finite.
double curve_value(const Curve& c, double x);

double curve_minimum(const Curve& c);
double curve_maximum(const Curve& c);

// Smallest and largest curve value over the closed x interval [lo, hi] (lo <= hi), taking
// the wrap-around into account for periodic curves. {NaN, NaN} if undefined.
struct CurveRange {
  double minimum;
  double maximum;
};
CurveRange curve_range(const Curve& c, double lo, double hi);

// True when y lies within the curve's reading uncertainty around x: between
// min(curve over [x - ux, x + ux]) - uy and max(curve over [x - ux, x + ux]) + uy.
bool within_uncertainty_band(const Curve& c, double x, double y);

// Problems with a curve's data, empty when it is valid: fewer than two points, x not strictly
// increasing, sizes differ, non-finite values, a periodic curve whose domain is not one
// period long or whose end values differ.
std::string curve_defect(const Curve& c);

// --- The psi_beta axes of MIL-F-8785C Figures 4 and 5 (criteria.md B.10) ---------------
//
// Angles are wrapped into (-360, 0] (psi_beta) and [0, 360) (angle p/beta).
double wrap_phase_lag_deg(double psi_beta_deg);
double wrap_phase_lead_deg(double angle_deg);

// The figures' upper scale applies "when p leads beta by 45 deg to 225 deg"; the lower
// scale, "when p leads beta by 225 deg through 360 deg to 45 deg", is the upper one shifted
// by 180 deg. Returns the abscissa on the upper scale (the one the curves are stored in):
//   45 <= angle(p/beta) <= 225:  x = psi_beta
//   otherwise:                   x = wrap(psi_beta + 180) into (-360, 0]
// The figure does not define the behaviour at exactly 45 and 225 deg; both are taken to
// belong to the upper scale (the closed interval of the criteria.md formula).
double figure4_abscissa_deg(double psi_beta_deg, double angle_p_beta_deg);
inline constexpr double kUpperScaleLeadMinDeg = 45.0;
inline constexpr double kUpperScaleLeadMaxDeg = 225.0;

}  // namespace fqcheck::criteria
