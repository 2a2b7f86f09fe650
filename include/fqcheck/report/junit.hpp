#pragma once
// JUnit XML of a CheckResult, for CI dashboards (docs/results-format.md, "JUnit XML").
//
//   <testsuites name="fqcheck <spec>" tests failures errors skipped>
//     <testsuite name="<case>/<condition>/<configuration>" tests failures errors skipped>
//       <properties> criteria, spec, level, class, category, gated </properties>
//       <testcase classname="<spec> <paragraph>" name="<requirement title>"> ... one per
//       requirement aggregate verdict (file order)
//
// Testcase name: the requirement title, "<title> (<requirement id>)" when two requirements of
// the configuration share spec, paragraph and title.
// <case> is the case file's stem (cases/mc135.toml -> "mc135"), else the aircraft name.
// Status mapping:
//   pass            empty testcase
//   fail            <failure type="fail" message="...">: value, comparator, limit, margin,
//                   unit, paragraph, Level evaluated, maneuver of the worst verdict; the
//                   body repeats it with the checks and notes
//   indeterminate   <error type="indeterminate" message="<reason>">
//   not_applicable  <skipped message="not applicable: <reason>"/>
//   not gated       every testcase of a non-gated configuration is <skipped message="not
//                   gated"/>, its body giving the status it would have had; the suite has
//                   property gated = false. (So a non-gated failure never fails CI.)
// Escaping: & < > " ' as entities; tab, LF, CR as character references in attributes;
// other characters XML 1.0 forbids (C0 controls, U+FFFE/U+FFFF, invalid UTF-8) are
// written as the visible text "\uXXXX" (invalid bytes as U+FFFD).
#include <string>
#include <string_view>

#include "fqcheck/evaluation/check_case.hpp"

namespace fqcheck::report {

std::string check_result_to_junit(const evaluation::CheckResult& result);

// XML 1.0 text / attribute escaping as described above (exposed for tests and other reports).
std::string xml_escape(std::string_view text, bool attribute);

}  // namespace fqcheck::report
