#pragma once
// The test plan of a criteria file (and of a case file, which may override it): an array of
// tables, one maneuver each, parsed into core ManeuverSpec (core/maneuver.hpp):
//
//   [[test_plan]]
//   id = "aileron_step_20"        # unique in the plan
//   kind = "aileron-step"         # maneuver_kind_name(), '-' or '_'
//   purpose = "large_roll"        # maneuver_purpose_name()
//   magnitude_deg = 20.0          # control deflection; not allowed for bank-release
//   start_s = 0.0                 # default 0
//   hold_s = inf                  # default inf (held); required (finite) for pulses/doublets
//   second_hold_s = 0.0           # doublets only, required there
//   initial_bank_deg = -45.0      # default 0; required for bank-release
//   stop_bank_change_deg = 90.0   # omitted = no stop rule
//   duration_s = 20.0             # required
//   note = "..."                  # which choices the thesis leaves open, and the one made
//
// Errors are fqcheck::InputError naming file:line:column and the key
// ("test_plan.aileron_step_20.hold_s"; "test_plan[3].id" while the id itself is in question). Ids
// follow io::is_safe_id.
#include <toml++/toml.h>

#include <string>
#include <vector>

#include "fqcheck/core/maneuver.hpp"

namespace fqcheck::io {

// `file` names the source in errors; `key` is the array's key ("test_plan").
std::vector<ManeuverSpec> parse_test_plan(const toml::array& plan, const std::string& file,
                                          const std::string& key = "test_plan");

}  // namespace fqcheck::io
