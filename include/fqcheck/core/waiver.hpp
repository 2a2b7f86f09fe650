#pragma once
// A waiver (or deviation): a programme's formal decision that a requirement need not be met
// for a configuration / flight condition, recorded as data in the case file:
//
//   [[waiver]]
//   requirement = "3.3.2.4"          # the paragraph, as the criteria file names it
//   configuration = "basic"          # optional: default every configuration
//   condition = "cruise1"            # optional: default every flight condition
//   reason = "yaw damper not fitted on the basic airframe"
//   reference = "Deviation request DR-0042 (2026-11-30)"
//
// A waived verdict keeps its status (a waived fail is still a fail): it is shown with its
// waiver in every output, counted apart, and left out of the pass/fail gate. It is never
// read as a pass.
#include <string>

#include "fqcheck/core/error.hpp"

namespace fqcheck {

struct Waiver {
  std::string requirement;    // paragraph ("3.3.2.4") or requirement id
  std::string configuration;  // empty = every configuration
  std::string condition;      // empty = every flight condition
  std::string reason;         // required
  std::string reference;      // required: the document that grants it
  SourceLocation where;       // where the case file declares it

  bool applies_to(std::string_view requirement_id, std::string_view paragraph,
                  std::string_view condition_id, std::string_view configuration_id) const {
    const bool req = requirement == requirement_id || requirement == paragraph;
    return req && (configuration.empty() || configuration == configuration_id) &&
           (condition.empty() || condition == condition_id);
  }
};

}  // namespace fqcheck
