#pragma once
// Physical units of trace channels and case-file quantities.
//
// A unit is spelled as in channel metadata ("deg", "rad/s", "ft/s^2", ...). Each belongs to
// a dimension; conversion is a pure scale factor (no offsets occur here). fqcheck's
// canonical units, used by every Trace it produces and every measurement it makes:
//   time s, angle deg, angular rate deg/s, acceleration ft/s^2, length ft, speed ft/s.
#include <optional>
#include <string>
#include <string_view>

namespace fqcheck {

enum class Dimension { time, angle, angular_rate, acceleration, length, speed, dimensionless };

struct UnitInfo {
  std::string canonical;  // canonical unit of the dimension, e.g. "deg/s"
  Dimension dimension;
  double to_canonical;  // value_in_canonical = value * to_canonical
};

// Recognised spellings (case-sensitive except where noted in the implementation):
//   s, ms, min; deg, rad; deg/s, rad/s; ft/s^2, ft/s2, m/s^2, m/s2, g; ft, m; ft/s, m/s, kt;
//   1, %, -, "" (dimensionless; % = 0.01). Returns nullopt for an unknown unit.
std::optional<UnitInfo> lookup_unit(std::string_view unit);

// Canonical unit of a dimension ("s", "deg", "deg/s", "ft/s^2", "ft", "ft/s", "1").
std::string_view canonical_unit(Dimension d);

std::string_view dimension_name(Dimension d);

// Scale factor from `from` to `to`; nullopt when either is unknown or dimensions differ.
std::optional<double> conversion_factor(std::string_view from, std::string_view to);

// Standard gravity used for "g" units, ft/s^2 (Appendix D program input G).
inline constexpr double standard_gravity_ft_s2 = 32.17;
inline constexpr double pi = 3.14159265358979323846;
inline constexpr double deg_per_rad = 180.0 / pi;

}  // namespace fqcheck
