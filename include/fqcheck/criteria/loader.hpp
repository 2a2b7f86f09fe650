#pragma once
// Loading a criteria file (format: docs/criteria-format.md) into criteria::Criteria.
//
// Everything is checked at load time, so that grading never meets a malformed criterion:
// TOML syntax, unknown keys (at every level), wrong value types, missing required keys,
// metric ids not in the registry (measure/metrics.hpp) or whose registry unit differs from
// the unit the file states, unknown maneuver purposes, Classes, Categories, flight phases,
// speed ranges, comparators, Levels not declared in `levels`, curves with non-monotonic x
// or (periodic) not continuous across the period, references to unknown curves, overlapping
// curve or roll-performance rows, a divided metric without a roll-performance table, etc.
// Every error is an fqcheck::InputError naming file:line:column and the dotted key
// with array elements named by their ids (e.g. "criteria/mil-f-8785c.toml:212:5:
// requirement."8785C-3.3.2.2".limits[1].value: expected a number, got a string").
#include <filesystem>
#include <string>
#include <string_view>

#include "fqcheck/criteria/criteria.hpp"

namespace fqcheck::criteria {

inline constexpr std::string_view kCriteriaSchema = "fqcheck-criteria/1";

Criteria load_criteria(const std::filesystem::path& file);
Criteria parse_criteria(std::string_view text, std::string source_name);

}  // namespace fqcheck::criteria
