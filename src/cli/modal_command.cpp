#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <iostream>
#include <set>

#include "fqcheck/cli/commands.hpp"
#include "fqcheck/criteria/locate.hpp"
#include "fqcheck/io/case_file.hpp"
#include "fqcheck/report/modal_report.hpp"

namespace fqcheck::cli {

std::pair<std::string, double> parse_parameter_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError({"", 0, 0, "--set"}, fmt::format("'{}': expected NAME=VALUE", text));
  }
  const std::string name = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  double v = 0.0;
  auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || p != value.data() + value.size() || !std::isfinite(v)) {
    throw InputError({"", 0, 0, "--set"},
                     fmt::format("'{}': '{}' is not a finite number", text, value));
  }
  return {name, v};
}

ParameterSet parameter_overrides(const std::vector<std::string>& items,
                                 const std::vector<const CaseFile*>& cases) {
  std::set<std::string> known;
  for (const auto* c : cases) {
    for (const auto& cond : c->conditions) {
      for (const auto& [k, v] : cond.parameters) known.insert(k);
    }
    for (const auto& cfg : c->configurations) {
      for (const auto& [k, v] : cfg.default_parameters) known.insert(k);
    }
  }
  ParameterSet p;
  for (const auto& s : items) {
    const auto [name, value] = parse_parameter_override(s);
    if (!known.count(name)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError({"", 0, 0, "--set"},
                       fmt::format("'{}' is not a parameter of the case (parameters: {})", name,
                                   list.empty() ? "none" : list));
    }
    if (!(std::abs(value) <= kMaxParameterMagnitude)) {
      throw InputError({"", 0, 0, "--set"},
                       fmt::format("{}: {}", name, parameter_range_message(value)));
    }
    p[name] = value;
  }
  return p;
}

int run_modal(const ModalArgs& a) {
  const auto c = load_case(criteria::locate_case(a.case_file));
  const auto overrides = parameter_overrides(a.parameters, {&c});
  std::vector<std::string> conds = a.conditions, cfgs = a.configurations;
  if (conds.empty()) {
    for (const auto& x : c.conditions) conds.push_back(x.condition.id);
  }
  if (cfgs.empty()) {
    for (const auto& x : c.configurations) cfgs.push_back(x.id);
  }
  std::vector<report::ConfigurationModal> results;
  for (const auto& cond : conds) {
    for (const auto& cfg : cfgs)
      results.push_back(report::analyze_configuration(c, cond, cfg, overrides));
  }
  if (a.json) {
    std::cout << report::modal_to_json(c, results).dump(2) << "\n";
  } else {
    std::cout << fmt::format("{} (Class {}), {}\n\n", c.aircraft_name,
                             aircraft_class_name(c.aircraft_class), c.path)
              << report::format_modal_table(results);
  }
  return 0;
}

}  // namespace fqcheck::cli
