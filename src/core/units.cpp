#include "fqcheck/core/units.hpp"

#include <array>

namespace fqcheck {
namespace {
struct Entry {
  std::string_view spelling;
  Dimension dimension;
  double to_canonical;
};
constexpr double ft_per_m = 1.0 / 0.3048;
constexpr std::array kUnits{
    Entry{"s", Dimension::time, 1.0},
    Entry{"ms", Dimension::time, 1e-3},
    Entry{"min", Dimension::time, 60.0},
    Entry{"deg", Dimension::angle, 1.0},
    Entry{"rad", Dimension::angle, deg_per_rad},
    Entry{"deg/s", Dimension::angular_rate, 1.0},
    Entry{"rad/s", Dimension::angular_rate, deg_per_rad},
    Entry{"ft/s^2", Dimension::acceleration, 1.0},
    Entry{"ft/s2", Dimension::acceleration, 1.0},
    Entry{"m/s^2", Dimension::acceleration, ft_per_m},
    Entry{"m/s2", Dimension::acceleration, ft_per_m},
    Entry{"g", Dimension::acceleration, standard_gravity_ft_s2},
    Entry{"ft", Dimension::length, 1.0},
    Entry{"m", Dimension::length, ft_per_m},
    Entry{"ft/s", Dimension::speed, 1.0},
    Entry{"m/s", Dimension::speed, ft_per_m},
    Entry{"kt", Dimension::speed, 1852.0 / 3600.0 * ft_per_m},
    Entry{"1", Dimension::dimensionless, 1.0},
    Entry{"%", Dimension::dimensionless, 0.01},
    Entry{"-", Dimension::dimensionless, 1.0},
    Entry{"", Dimension::dimensionless, 1.0},
};
}  // namespace

std::string_view canonical_unit(Dimension d) {
  switch (d) {
    case Dimension::time:
      return "s";
    case Dimension::angle:
      return "deg";
    case Dimension::angular_rate:
      return "deg/s";
    case Dimension::acceleration:
      return "ft/s^2";
    case Dimension::length:
      return "ft";
    case Dimension::speed:
      return "ft/s";
    case Dimension::dimensionless:
      return "1";
  }
  return "1";
}

std::string_view dimension_name(Dimension d) {
  switch (d) {
    case Dimension::time:
      return "time";
    case Dimension::angle:
      return "angle";
    case Dimension::angular_rate:
      return "angular rate";
    case Dimension::acceleration:
      return "acceleration";
    case Dimension::length:
      return "length";
    case Dimension::speed:
      return "speed";
    case Dimension::dimensionless:
      return "dimensionless";
  }
  return "dimensionless";
}

std::optional<UnitInfo> lookup_unit(std::string_view unit) {
  for (const auto& e : kUnits) {
    if (e.spelling == unit) {
      return UnitInfo{std::string(canonical_unit(e.dimension)), e.dimension, e.to_canonical};
    }
  }
  return std::nullopt;
}

std::optional<double> conversion_factor(std::string_view from, std::string_view to) {
  auto a = lookup_unit(from);
  auto b = lookup_unit(to);
  if (!a || !b || a->dimension != b->dimension) return std::nullopt;
  return a->to_canonical / b->to_canonical;
}

}  // namespace fqcheck
