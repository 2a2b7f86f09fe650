#include "fqcheck/model/derivatives.hpp"

#include <cmath>

namespace fqcheck {

std::string_view derivative_variable_name(DerivativeVariable v) {
  switch (v) {
    case DerivativeVariable::beta:
      return "beta";
    case DerivativeVariable::betadot:
      return "betadot";
    case DerivativeVariable::p:
      return "p";
    case DerivativeVariable::r:
      return "r";
    case DerivativeVariable::da:
      return "da";
    case DerivativeVariable::dr:
      return "dr";
  }
  return "?";
}

bool is_rate_variable(DerivativeVariable v) {
  return v == DerivativeVariable::betadot || v == DerivativeVariable::p ||
         v == DerivativeVariable::r;
}

Inertias stability_axis_inertias(const Inertias& body, double a) {
  const double c = std::cos(a), s = std::sin(a);
  Inertias out;
  out.ix_slug_ft2 =
      body.ix_slug_ft2 * c * c + body.iz_slug_ft2 * s * s - body.ixz_slug_ft2 * std::sin(2 * a);
  out.iz_slug_ft2 =
      body.ix_slug_ft2 * s * s + body.iz_slug_ft2 * c * c + body.ixz_slug_ft2 * std::sin(2 * a);
  out.ixz_slug_ft2 = 0.5 * (body.ix_slug_ft2 - body.iz_slug_ft2) * std::sin(2 * a) +
                     body.ixz_slug_ft2 * std::cos(2 * a);
  return out;
}

DimensionalDerivatives dimensionalise(const NonDimensionalDerivatives& c, const MassProperties& m,
                                      const Inertias& stability, double U, double g) {
  const double q = 0.5 * m.density_slug_ft3 * U * U;
  const double mass = m.weight_lb / g;
  const double S = m.wing_area_ft2, b = m.span_ft;
  DimensionalDerivatives d;
  for (auto v : all_derivative_variables) {
    const double length = is_rate_variable(v) ? b / (2.0 * U) : 1.0;
    d.y(v) = q * S * length * c.y(v) / mass;
    d.l(v) = q * S * b * length * c.l(v) / stability.ix_slug_ft2;
    d.n(v) = q * S * b * length * c.n(v) / stability.iz_slug_ft2;
  }
  return d;
}

PrimedDerivatives prime(const DimensionalDerivatives& d, const Inertias& in) {
  const double ix = in.ix_slug_ft2, iz = in.iz_slug_ft2, ixz = in.ixz_slug_ft2;
  const double den = 1.0 - ixz * ixz / (ix * iz);
  PrimedDerivatives p;
  for (auto v : all_derivative_variables) {
    p.y(v) = d.y(v);
    p.l(v) = (d.l(v) + (ixz / ix) * d.n(v)) / den;
    p.n(v) = (d.n(v) + (ixz / iz) * d.l(v)) / den;
  }
  return p;
}

}  // namespace fqcheck
