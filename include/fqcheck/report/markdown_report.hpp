#pragma once
// Compliance reports in GitHub-flavoured Markdown, laid out like the thesis's Tables V-XIV:
// per flight condition the Dutch-roll table (5-deg rudder doublet), the large and small
// aileron-input tables, roll mode and spiral, and a compliance matrix (requirement x
// configuration: verdict, value, limit, margin, Level). Where the case records the thesis's
// published values they stand in a column beside the computed ones ("thesis" columns: analog
// results, shown for comparison, never graded). Output is deterministic (no dates), so the
// committed reports can be checked against the code.
#include <map>
#include <string>

#include "fqcheck/evaluation/check_case.hpp"

namespace fqcheck::report {

struct MarkdownReport {
  // file name (relative to the case's report directory) -> content
  std::map<std::string, std::string> files;
};

// Files: README.md (header, summary matrix over conditions, index) and <condition id>.md.
MarkdownReport markdown_report(const evaluation::CheckResult& result,
                               const evaluation::CaseResult& case_result);

}  // namespace fqcheck::report
