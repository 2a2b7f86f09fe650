#pragma once
// Airplane Classes and Flight Phase Categories (MIL-F-8785C 1.3, 1.4), shared by the
// aircraft model (case files) and the criteria (limit tables).
//   Class I small/light; II medium, land-based (II-L) or carrier-based (II-C); III large and
//   heavy; IV high manoeuvrability.
//   Category A non-terminal, rapid manoeuvring or precision tracking; B non-terminal, gradual
//   (cruise); C terminal (take-off, power approach, landing).
#include <optional>
#include <string_view>

namespace fqcheck {

enum class AircraftClass { I, II_L, II_C, III, IV };
enum class FlightPhaseCategory { A, B, C };

std::string_view aircraft_class_name(AircraftClass c);  // "I", "II-L", "II-C", "III", "IV"
std::string_view category_name(FlightPhaseCategory c);  // "A", "B", "C"
// Exact names as above; a case file's "II" is read as II-L.
std::optional<AircraftClass> parse_aircraft_class(std::string_view s);
std::optional<FlightPhaseCategory> parse_category(std::string_view s);

}  // namespace fqcheck
