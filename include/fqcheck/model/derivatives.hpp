#pragma once
// Lateral-directional stability derivatives and their conversions, as the thesis's Appendix D
// program (Griffin, SEG-TR-66-52) does them (reference: mc135-airframe.md sections 1 and 5).
//
//   q = rho U^2 / 2,  m = W / g,  C per rad = C per deg * 180/pi
//   Y_x = q S C_Yx / m                 (beta, da, dr: ft/s^2 per rad)
//   Y_x = q S (b/2U) C_Yx / m          (p, r, betadot: ft/s per rad/s)
//   L_x = q S b C_lx / Ix,  L_x = q S b (b/2U) C_lx / Ix   (rate terms);  N_x likewise with Iz
// Stability-axis inertias from body axes (alpha = trim angle of attack):
//   Ix  = IXB cos^2 a + IZB sin^2 a - IXZB sin 2a
//   Iz  = IXB sin^2 a + IZB cos^2 a + IXZB sin 2a
//   Ixz = (IXB - IZB)/2 sin 2a + IXZB cos 2a
// Primed (inertia-coupled) moments, X = beta, betadot, p, r, da, dr:
//   L_X' = (L_X + (Ixz/Ix) N_X) / (1 - Ixz^2/(Ix Iz)),  N_X' = (N_X + (Ixz/Iz) L_X) / (same)
// Sign conventions (thesis, Ch. I): positive aileron = right aileron up (C_l_da > 0 rolls
// right); positive rudder = trailing edge left (C_n_dr < 0, C_Y_dr > 0).
#include <array>
#include <string_view>

namespace fqcheck {

// Index of a derivative's motion or control variable.
enum class DerivativeVariable { beta, betadot, p, r, da, dr };
inline constexpr std::array<DerivativeVariable, 6> all_derivative_variables{
    DerivativeVariable::beta, DerivativeVariable::betadot, DerivativeVariable::p,
    DerivativeVariable::r,    DerivativeVariable::da,      DerivativeVariable::dr};
std::string_view derivative_variable_name(DerivativeVariable v);  // "beta", "betadot", ...
// True for the rate derivatives non-dimensionalised on b/(2U): betadot, p, r.
bool is_rate_variable(DerivativeVariable v);

// A set of side-force, rolling- and yawing-moment derivatives indexed by DerivativeVariable.
struct DerivativeTriple {
  std::array<double, 6> Y{}, L{}, N{};
  double& y(DerivativeVariable v) { return Y[static_cast<std::size_t>(v)]; }
  double& l(DerivativeVariable v) { return L[static_cast<std::size_t>(v)]; }
  double& n(DerivativeVariable v) { return N[static_cast<std::size_t>(v)]; }
  double y(DerivativeVariable v) const { return Y[static_cast<std::size_t>(v)]; }
  double l(DerivativeVariable v) const { return L[static_cast<std::size_t>(v)]; }
  double n(DerivativeVariable v) const { return N[static_cast<std::size_t>(v)]; }
};

// Non-dimensional coefficients C_Y, C_l, C_n per radian (stability axes).
struct NonDimensionalDerivatives : DerivativeTriple {};
// Dimensional, unprimed, per radian (Y in ft/s^2 or ft/s per rad, L and N in 1/s^2 or 1/s).
struct DimensionalDerivatives : DerivativeTriple {};
// Dimensional, primed L' and N' (Y unchanged), per radian, stability axes.
struct PrimedDerivatives : DerivativeTriple {};

struct Inertias {
  double ix_slug_ft2 = 0.0, iz_slug_ft2 = 0.0, ixz_slug_ft2 = 0.0;
};

struct MassProperties {
  double density_slug_ft3 = 0.0;
  double wing_area_ft2 = 0.0;
  double span_ft = 0.0;
  double weight_lb = 0.0;
  Inertias body_axes;  // IXB, IZB, IXZB
};

// Body-axis inertias rotated into stability axes by the trim angle of attack.
Inertias stability_axis_inertias(const Inertias& body, double trim_alpha_rad);

// Non-dimensional (per rad, stability axes) to dimensional unprimed; `stability` are the
// stability-axis inertias.
DimensionalDerivatives dimensionalise(const NonDimensionalDerivatives& c, const MassProperties& m,
                                      const Inertias& stability, double true_airspeed_ft_s,
                                      double gravity_ft_s2);

// L, N -> L', N' with the product of inertia (Y unchanged).
PrimedDerivatives prime(const DimensionalDerivatives& d, const Inertias& inertias);

}  // namespace fqcheck
