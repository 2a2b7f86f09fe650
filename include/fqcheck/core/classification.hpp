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

// Speed ranges of the roll-performance tables (8785C 3.3.4.1, 3.3.4.2): Class IV VL/L/M/H,
// Class III L/M/H. VL: V_min <= V < V_min + 20 kt; L: V_min <= V < 1.8 V_min; M: 1.8 V_min
// <= V < 0.7 V_max; H: 0.7 V_max <= V <= V_max (8785C Table VIIIa footnotes).
enum class SpeedRange { VL, L, M, H };
inline constexpr SpeedRange kAllSpeedRanges[] = {SpeedRange::VL, SpeedRange::L, SpeedRange::M,
                                                 SpeedRange::H};
std::string_view speed_range_name(SpeedRange s);  // "VL", "L", "M", "H"
std::optional<SpeedRange> parse_speed_range(std::string_view s);

// 8785C 1.4 flight-phase codes (CO, GA, ..., PA, L) and the Category each belongs to.
bool is_flight_phase_code(std::string_view code);
std::optional<FlightPhaseCategory> flight_phase_category(std::string_view code);

}  // namespace fqcheck
