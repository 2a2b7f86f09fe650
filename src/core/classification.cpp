#include "fqcheck/core/classification.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace fqcheck {

std::string_view aircraft_class_name(AircraftClass c) {
  switch (c) {
    case AircraftClass::I:
      return "I";
    case AircraftClass::II_L:
      return "II-L";
    case AircraftClass::II_C:
      return "II-C";
    case AircraftClass::III:
      return "III";
    case AircraftClass::IV:
      return "IV";
  }
  return "?";
}

std::optional<AircraftClass> parse_aircraft_class(std::string_view s) {
  if (s == "I") return AircraftClass::I;
  if (s == "II" || s == "II-L") return AircraftClass::II_L;
  if (s == "II-C") return AircraftClass::II_C;
  if (s == "III") return AircraftClass::III;
  if (s == "IV") return AircraftClass::IV;
  return std::nullopt;
}

std::string_view category_name(FlightPhaseCategory c) {
  switch (c) {
    case FlightPhaseCategory::A:
      return "A";
    case FlightPhaseCategory::B:
      return "B";
    case FlightPhaseCategory::C:
      return "C";
  }
  return "?";
}

std::optional<FlightPhaseCategory> parse_category(std::string_view s) {
  if (s == "A") return FlightPhaseCategory::A;
  if (s == "B") return FlightPhaseCategory::B;
  if (s == "C") return FlightPhaseCategory::C;
  return std::nullopt;
}

namespace {
constexpr std::array<std::pair<SpeedRange, std::string_view>, 4> kSpeedNames{{
    {SpeedRange::VL, "VL"},
    {SpeedRange::L, "L"},
    {SpeedRange::M, "M"},
    {SpeedRange::H, "H"},
}};
// MIL-F-8785C 1.4 (criteria.md B.1).
constexpr std::array<std::pair<std::string_view, FlightPhaseCategory>, 22> kFlightPhases{{
    {"CO", FlightPhaseCategory::A}, {"GA", FlightPhaseCategory::A}, {"WD", FlightPhaseCategory::A},
    {"AR", FlightPhaseCategory::A}, {"RC", FlightPhaseCategory::A}, {"RR", FlightPhaseCategory::A},
    {"TF", FlightPhaseCategory::A}, {"AS", FlightPhaseCategory::A}, {"FF", FlightPhaseCategory::A},
    {"CL", FlightPhaseCategory::B}, {"CR", FlightPhaseCategory::B}, {"LO", FlightPhaseCategory::B},
    {"RT", FlightPhaseCategory::B}, {"D", FlightPhaseCategory::B},  {"ED", FlightPhaseCategory::B},
    {"DE", FlightPhaseCategory::B}, {"AD", FlightPhaseCategory::B}, {"TO", FlightPhaseCategory::C},
    {"CT", FlightPhaseCategory::C}, {"PA", FlightPhaseCategory::C}, {"WO", FlightPhaseCategory::C},
    {"L", FlightPhaseCategory::C},
}};
}  // namespace

std::string_view speed_range_name(SpeedRange s) {
  for (const auto& [k, n] : kSpeedNames) {
    if (k == s) return n;
  }
  return "?";
}

std::optional<SpeedRange> parse_speed_range(std::string_view s) {
  for (const auto& [k, n] : kSpeedNames) {
    if (n == s) return k;
  }
  return std::nullopt;
}

bool is_flight_phase_code(std::string_view code) {
  return flight_phase_category(code).has_value();
}

std::optional<FlightPhaseCategory> flight_phase_category(std::string_view code) {
  for (const auto& [c, cat] : kFlightPhases) {
    if (c == code) return cat;
  }
  return std::nullopt;
}

}  // namespace fqcheck
