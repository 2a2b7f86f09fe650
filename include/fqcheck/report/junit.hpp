#pragma once
// JUnit XML of a CheckResult, for CI dashboards (docs/results-format.md, "JUnit XML").
//
//   <testsuites name="fqcheck <spec>" tests failures errors skipped>
//     <testsuite name="<case>/<condition>/<configuration>" tests failures errors skipped>
//       <properties> criteria, spec, level, case, class, category, condition(_id),
//         configuration(_id), gated, parameter_override.<NAME> per --set, condition_scope /
//         configuration_scope when the run was restricted </properties>
//       <testcase classname="fqcheck.<case>.<condition id>.<configuration id>"
//                 name="<spec> <paragraph> <requirement title>"> ... one per requirement
//       aggregate verdict (file order)
//
// Identity. CI servers key a test by classname + name (GitLab keeps the first of duplicates)
// and split the classname at its dots (Jenkins: package.class). So every suite has its own
// classname of exactly four dot-separated parts: "fqcheck", the case (file stem, else the
// aircraft name), the condition id and the configuration id, each with every character
// outside [A-Za-z0-9_-] replaced by '_'; a classname that is already taken in the document
// gets "-2", "-3", ... (input order). The name keeps the paragraph's dots (names are not
// split); " (<requirement id>)" is appended when two requirements of the configuration share
// spec, paragraph and title, " #2", ... if still not unique.
// Status mapping (every message names condition and configuration):
//   pass            empty testcase
//   fail            <failure type="fail" message="...">: requirement, condition,
//                   configuration, value, comparator, limit, margin (unit), Level evaluated /
//                   achieved, Class, Category, maneuver of the worst verdict; the body repeats
//                   it with the checks and notes
//   indeterminate   <error type="indeterminate" message="indeterminate at ...: <reason>">
//   not_applicable  <skipped message="not applicable at ...: <reason>"/>
//   waived          <skipped message="waived: <reason> (<reference>)">, the body giving the
//                   verdict's own status and the waiver (never written as a pass)
//   not gated       every other testcase of a non-gated configuration is <skipped
//                   message="not gated: status <status> at ...">, its body giving the status it
//                   would have had; the suite has property gated = false. (So a non-gated
//                   failure never fails CI.)
// Escaping: & < > " ' as entities; tab, LF, CR as character references in attributes;
// other characters XML 1.0 forbids (C0 controls, U+FFFE/U+FFFF, invalid UTF-8) are
// written as the visible text "\uXXXX" (invalid bytes as U+FFFD).
#include <string>
#include <string_view>

#include "fqcheck/evaluation/check_case.hpp"

namespace fqcheck::report {

std::string check_result_to_junit(const evaluation::CheckResult& result);

// "fqcheck.<case>.<condition>.<configuration>" with each part restricted to [A-Za-z0-9_-] as
// described above (before the "-2" of a repeated classname).
std::string junit_classname(std::string_view case_label, std::string_view condition_id,
                            std::string_view configuration_id);

// XML 1.0 text / attribute escaping as described above (exposed for tests and other reports).
std::string xml_escape(std::string_view text, bool attribute);

}  // namespace fqcheck::report
