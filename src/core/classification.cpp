#include "fqcheck/core/classification.hpp"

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

}  // namespace fqcheck
