#pragma once
// Aircraft classification and flight conditions (MIL-F-8785C 1.3-1.4; the thesis's Table I
// and Appendix D program inputs).
#include <optional>
#include <string>
#include <string_view>

#include "fqcheck/core/classification.hpp"
#include "fqcheck/model/derivatives.hpp"

namespace fqcheck {

// Axes of the dimensional derivatives and of the rate states p, r.
//   stability: x along the trimmed relative wind (the thesis's Appendix D program). Equations
//              of mc135-airframe.md section 2 (phi' = p, psi' = r, gravity g/U (cos theta0 phi
//              + sin theta0 psi) in beta', theta0 = gamma0).
//   body:      x along the fuselage reference line, theta0 = gamma0 + alpha0; beta' carries the
//              kinematic terms sin(alpha0) p - cos(alpha0) r, phi' = p + tan(theta0) r,
//              psi' = r / cos(theta0) (Etkin's body-axis small-perturbation equations).
enum class DerivativeAxes { stability, body };

// One trimmed flight condition: the data the linear lateral-directional model needs.
// Derivatives are held as dimensional, primed values per radian (the form the equations of
// motion use); case files may give them in other forms (model/derivatives.hpp converts).
struct FlightCondition {
  std::string id;    // e.g. "cruise1"
  std::string name;  // e.g. "Cruise 1"
  FlightPhaseCategory category = FlightPhaseCategory::B;
  // The envelope the rules need (8785C 1.4, 3.1.8): the flight phase code ("CR", "PA", ...;
  // empty = not given) and the speed range of the roll-performance tables (Class III / IV).
  std::string flight_phase;
  std::optional<SpeedRange> speed_range;
  double true_airspeed_ft_s = 0.0;     // U0
  double altitude_ft = 0.0;            // informative: only the density enters the equations
  double flight_path_angle_deg = 0.0;  // gamma0; theta0 = gamma0 in stability axes
  double trim_alpha_deg = 0.0;         // alpha0: body to stability axes
  double gravity_ft_s2 = 32.17;        // Appendix D program input G
  DerivativeAxes axes = DerivativeAxes::stability;
  PrimedDerivatives derivatives;  // in `axes`, per rad
};

}  // namespace fqcheck
