#pragma once
// Case files (TOML, docs/case-format.md): an aircraft, its flight conditions with their
// stability derivatives and named parameters, and its configurations (augmentation block
// diagrams). Parsed once into typed structs by the shared strict reader
// (io/internal/toml_reader.hpp); every error is an InputError naming file:line:column and the
// TOML key path, elements of arrays of tables by id ("condition.cruise.derivatives.C_n_beta",
// "configuration.yd.block.washout.poles[0]"; "condition[0].id" while the id is in question,
// "waiver[0]" / "published[0]" for entries without an id), in the wording every fqcheck TOML
// reader uses ("unknown key 'x' (known keys: ...)", "missing required key 'x'", "expected a
// number, got a string", "expected a finite number, got nan").
//
// Derivatives may be given
//   form = "non_dimensional"  unit = "per_deg" | "per_rad", stability axes, with [mass]
//                             (density, wing area, span, weight, body-axis inertias rotated to
//                             stability axes by the trim angle of attack, as Appendix D does)
//   form = "dimensional"      unit = "per_rad" | "per_deg", primed = true | false (unprimed
//                             needs [mass] inertias to prime them), axes = "stability" | "body"
// Block gains, saturation limits and the accelerometer station are numbers or expressions of
// named parameters ("K_F", "K_S * K_A / 0.219"), resolved per flight condition, so that
// studies can sweep them (`parameter_overrides`).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fqcheck/control/closed_loop.hpp"
#include "fqcheck/core/error.hpp"
#include "fqcheck/core/maneuver.hpp"
#include "fqcheck/core/waiver.hpp"
#include "fqcheck/model/aircraft.hpp"
#include "fqcheck/model/airframe.hpp"

namespace fqcheck {

using ParameterSet = std::map<std::string, double>;

// A number or a product/quotient of numbers and parameter names, e.g. "K_S * K_A / 0.219".
struct ParameterExpression {
  std::string text;  // as written (for messages and provenance)
  SourceLocation where;
  double evaluate(const ParameterSet& p) const;  // throws InputError for an unknown name
};

struct BlockSpec {
  std::string id;
  BlockType type = BlockType::gain;
  std::vector<SignalRef> inputs;
  TransferFunction transfer_function;
  ParameterExpression gain;       // gain blocks
  ParameterExpression limit_deg;  // saturation blocks (symmetric, deg)
  std::string output_unit = "1";
  SourceLocation where;
};

struct ConfigurationSpec {
  std::string id, name, description;
  std::vector<BlockSpec> blocks;
  std::string rudder_output, aileron_output;
  ParameterExpression accelerometer_station_ft;  // default "0"
  bool accelerometer_side_force_only = false;
  ParameterSet default_parameters;  // used where a condition does not set them
  SourceLocation where;
};

struct ConditionSpec {
  FlightCondition condition;
  ParameterSet parameters;
  std::string derivative_form;  // as given: "non_dimensional per_deg", "dimensional primed ..."
  std::optional<MassProperties> mass;
  std::optional<Inertias> stability_inertias;
  SourceLocation where;
};

// Values the source publishes for a condition/configuration (and optionally a maneuver),
// shown beside the computed ones in reports; never used as pass/fail tests.
struct PublishedValues {
  std::string condition, configuration, maneuver;  // maneuver may be empty
  std::string source;                              // e.g. "thesis Table V (analog)"
  std::map<std::string, double> values;            // metric id -> value
};

struct CaseFile {
  std::string path;
  std::string aircraft_name;
  AircraftClass aircraft_class = AircraftClass::III;
  std::string description;
  // Control travel from neutral to a stop, deg (plan entries may be sized by it).
  std::optional<double> aileron_travel_deg, rudder_travel_deg;
  std::vector<ConditionSpec> conditions;
  std::vector<ConfigurationSpec> configurations;
  std::optional<std::vector<ManeuverSpec>> test_plan;  // overrides the criteria's plan
  std::vector<PublishedValues> published;
  std::vector<Waiver> waivers;  // [[waiver]] (core/waiver.hpp)

  const ConditionSpec& condition(std::string_view id) const;          // throws InputError
  const ConfigurationSpec& configuration(std::string_view id) const;  // throws InputError
};

// Largest |value| of a named parameter (case file or --set): gains, limits and stations.
inline constexpr double kMaxParameterMagnitude = 1e6;
// The message for a parameter outside that range.
std::string parameter_range_message(double value);

CaseFile load_case(const std::filesystem::path& path);
CaseFile parse_case(std::string_view text, const std::string& source_name);

// The configuration's block diagram with parameters resolved for a condition
// (condition parameters, then overrides, then the configuration's defaults).
BlockDiagram resolve_diagram(const ConfigurationSpec& config, const ParameterSet& parameters);
ParameterSet effective_parameters(const ConditionSpec& condition, const ConfigurationSpec& config,
                                  const ParameterSet& overrides = {});

// Airframe + augmentation for one condition and configuration. Assembly errors (algebraic
// loop, unknown signal) are reported as InputError at the configuration's location.
ClosedLoopSystem build_system(const CaseFile& c, std::string_view condition_id,
                              std::string_view configuration_id,
                              const ParameterSet& overrides = {});

}  // namespace fqcheck
