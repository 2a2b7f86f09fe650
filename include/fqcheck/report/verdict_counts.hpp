#pragma once
// Counting requirement (aggregate) verdicts the same way in every report (JSON summary,
// JUnit counts, Markdown summary tables).
//
//  * Only aggregate verdicts count: one per requirement and configuration.
//  * A waived verdict (Verdict::waiver set, core/waiver.hpp) is counted in `waived` and in no
//    status bucket, whatever its own status: it is shown apart and left out of the
//    configuration's result. It is never counted as a pass.
//  * A configuration's result: "fail" when a non-waived verdict failed; else "indeterminate"
//    when a non-waived verdict is indeterminate; else "pass" (pass and not_applicable only,
//    or nothing graded).
#include <string_view>

#include "fqcheck/criteria/engine.hpp"
#include "fqcheck/evaluation/check_case.hpp"

namespace fqcheck::report {

struct VerdictCounts {
  int pass = 0, fail = 0, indeterminate = 0, not_applicable = 0, waived = 0;

  // Counts `v` if it is an aggregate verdict (per-maneuver verdicts are ignored).
  void add(const criteria::Verdict& v);
  void add(const VerdictCounts& other);
  int total() const { return pass + fail + indeterminate + not_applicable + waived; }
};

// The aggregate verdicts of one configuration.
VerdictCounts count_verdicts(const evaluation::ConfigurationResult& cfg);

enum class ConfigurationStatus { pass, fail, indeterminate };
ConfigurationStatus configuration_status(const VerdictCounts& counts);
std::string_view configuration_status_name(ConfigurationStatus s);  // "pass", "fail", ...

}  // namespace fqcheck::report
