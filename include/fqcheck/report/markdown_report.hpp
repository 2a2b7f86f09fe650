#pragma once
// Compliance reports in GitHub-flavoured Markdown, for any airplane: per flight condition the
// modes, the Dutch-roll table, the large and small aileron-input tables, roll mode and spiral,
// the model cross-checks and a compliance matrix (requirement x configuration: verdict, value,
// limit, margin, Level), then the verdict details. Headings come from the case (aircraft
// name), the criteria (spec, title) and the test plan's maneuver definitions.
//
//  * Published values ([[published]] of the case file) stand in "published ..." columns beside
//    the computed ones, shown for comparison, never graded; each table names the sources
//    (PublishedValues::source) of the values it shows. Columns without any value are left out.
//  * Dimensionless values ("" or "1") print no unit.
//  * Free text in table cells (verdict notes and reasons, cross-check fields, waivers) goes
//    through table_cell_escape; display names and ids through markdown_escape.
//  * Verdict details: one row per requirement and configuration (aggregate verdicts); their
//    notes grouped by requirement, each distinct text once with the configurations it belongs
//    to. Per-maneuver verdicts are in the JSON results.
//  * Footnotes of indeterminate measurements: one per distinct reason, naming the
//    configurations and metrics it belongs to (the maneuver is the row of the cell).
//  * Waived verdicts keep their status, are marked "(waived)" with their waiver in the notes,
//    and are counted apart ("waived" column) in the summary (report/verdict_counts.hpp).
//  * The header names the run: fqcheck version, case, criteria, Level, and the --set
//    parameter overrides and --condition / --config scopes when there are any.
// Output is deterministic (no dates), so committed reports can be checked against the code.
#include <map>
#include <string>
#include <string_view>

#include "fqcheck/evaluation/check_case.hpp"

namespace fqcheck::report {

struct MarkdownReport {
  // file name (relative to the case's report directory) -> content
  std::map<std::string, std::string> files;
};

// Files: README.md (header, summary matrix over conditions, index) and <condition id>.md.
// Condition ids must be safe ids (io/atomic_file.hpp; the case loader enforces it): another id
// is an internal error (std::logic_error). Display names and other free text from the inputs
// are escaped with markdown_escape.
MarkdownReport markdown_report(const evaluation::CheckResult& result,
                               const evaluation::CaseResult& case_result);

// Free text made safe for a Markdown table cell, heading or link text: control characters
// (newlines, tabs) become spaces; | \ < > [ ] ` become HTML character references. Text
// without these characters is returned unchanged.
std::string markdown_escape(std::string_view text);

// Free text made safe for a GFM table cell (and readable elsewhere in the page): '|' -> "\|",
// '\' -> "\\", '<' -> "&lt;" where it could open HTML or an autolink (followed by a letter,
// '/', '!' or '?'; "<= 60" is kept), tab / LF / CR -> a space, other control characters
// removed. Text without these characters is returned unchanged.
std::string table_cell_escape(std::string_view text);

}  // namespace fqcheck::report
