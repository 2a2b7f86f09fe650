#pragma once
// Machine-readable results of `fqcheck check` / `fqcheck analyze`: one JSON document, schema
// id "fqcheck-results/2" (described by docs/results-schema.json, every field explained in
// docs/results-format.md). /2 added the run's parameter overrides and scopes, waivers and the
// three-valued configuration result.
//
// Layout: tool, criteria, level, parameter_overrides, condition_scope, configuration_scope,
// cases[] > conditions[] > configurations[] > maneuvers[] (with every measurement and its
// provenance) and verdicts[], then a summary.
//
// Choices (documented in docs/results-format.md):
//  * Arrays keep the order of the CheckResult (file / plan order); objects carry their "id".
//  * Non-finite numbers: JSON has no inf / NaN. A non-finite number field "x" is written as
//    "x": null together with "x_text": "inf" | "-inf" | "nan". A null without "x_text" means
//    "not available" (e.g. a mode that was not identified). Table cells that are non-finite
//    are null and listed in the table's "non_finite_cells" [{row, column, text}].
//  * Measurement ids: every measurement of a maneuver gets an id "<maneuver id>/<metric>"
//    ("#2", "#3", ... appended when a metric is taken twice on the same maneuver, e.g.
//    roll_performance_ratio for two Levels), unique within the configuration. Verdicts list
//    the ids of the measurements they used ("measurement_ids") instead of embedding copies.
//    A measurement used by a verdict that no maneuver holds (|phi/beta|_d from the modal
//    analysis) is written once in the configuration's "configuration_measurements" with
//    id "configuration/<metric>".
//  * Summary counts are of requirement (aggregate) verdicts only: one per requirement and
//    configuration (report/verdict_counts.hpp). Per-maneuver verdicts are in "verdicts" with
//    "aggregate": false. A waived verdict (its "waiver" object set) is counted in "waived"
//    only, never in its status's count, and left out of its configuration's "result":
//    "fail" when a verdict failed, else "indeterminate" when one is, else "pass".
//  * gated_pass: CheckResult::gated_pass (every aggregate verdict of every gated
//    configuration is pass or not_applicable); "result" is "pass" / "fail" accordingly.
//  * parameter_overrides: the run's --set values as [{name, value}] in name order.
#include <nlohmann/json.hpp>
#include <string>

#include "fqcheck/evaluation/check_case.hpp"

namespace fqcheck::report {

inline constexpr const char* kResultsSchemaId = "fqcheck-results/2";

nlohmann::json check_result_to_json(const evaluation::CheckResult& result);

// The maneuver of the per-maneuver verdict an aggregate took its result from (same
// requirement, status, value and margin, first in plan order); empty when the aggregate has
// no per-maneuver verdicts or `v` is not an aggregate. Written as "governing_maneuver_id".
std::string governing_maneuver_id(const evaluation::ConfigurationResult& configuration,
                                  const criteria::Verdict& v);

// The document as text (indent < 0: compact). Invalid UTF-8 in any string is replaced by
// U+FFFD instead of throwing.
std::string check_result_to_json_text(const evaluation::CheckResult& result, int indent = 2);

}  // namespace fqcheck::report
