#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "fqcheck/cli/commands.hpp"
#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/evaluation/check_case.hpp"
#include "fqcheck/io/atomic_file.hpp"
#include "fqcheck/report/json_results.hpp"
#include "fqcheck/report/junit.hpp"
#include "fqcheck/report/markdown_report.hpp"

#ifndef FQCHECK_VERSION
#define FQCHECK_VERSION "unknown"
#endif

namespace fqcheck::cli {

namespace {

void print_summary(const evaluation::CheckResult& r) {
  for (const auto& c : r.cases) {
    for (const auto& cond : c.conditions) {
      for (const auto& cfg : cond.configurations) {
        int n[4] = {0, 0, 0, 0};
        std::string failed;
        for (const auto& v : cfg.verdicts) {
          if (!v.aggregate) continue;
          ++n[static_cast<int>(v.status)];
          if (v.status == criteria::VerdictStatus::fail ||
              v.status == criteria::VerdictStatus::indeterminate) {
            failed += fmt::format(" {}{}", v.paragraph,
                                  v.status == criteria::VerdictStatus::fail ? "" : "(?)");
          }
        }
        std::cout << fmt::format(
            "{:<14} {:<16} {:<5} pass {:>2}  fail {:>2}  indeterminate {:>2}  "
            "n/a {:>2}{}\n",
            cond.condition.id, cfg.id, cfg.gated ? "gated" : "-", n[0], n[1], n[2], n[3],
            failed.empty() ? "" : "  :" + failed);
      }
    }
  }
}

}  // namespace

int run_check(const CheckArgs& a) {
  namespace fs = std::filesystem;
  std::string criteria_file = a.criteria_file;
  if (criteria_file.empty()) criteria_file = "criteria/mil-f-8785a.toml";
  const auto criteria = criteria::load_criteria(criteria_file);

  // Load every input before writing anything: a bad input leaves existing outputs intact.
  std::vector<CaseFile> cases;
  for (const auto& f : a.case_files) cases.push_back(load_case(f));
  std::vector<const CaseFile*> case_ptrs;
  for (const auto& c : cases) case_ptrs.push_back(&c);
  const ParameterSet overrides = parameter_overrides(a.parameters, case_ptrs);
  for (const auto& g : a.gate) {
    for (const auto& c : cases) (void)c.configuration(g);  // unknown gate -> InputError
  }

  evaluation::CheckOptions opt;
  opt.level = a.level.value_or(1);
  if (std::find(criteria.levels.begin(), criteria.levels.end(), opt.level) ==
      criteria.levels.end()) {
    throw InputError({criteria_file, 0, 0, "--level"},
                     fmt::format("Level {} is not defined by these criteria", opt.level));
  }
  opt.gate = a.gate;
  opt.parameter_overrides = overrides;

  evaluation::CheckResult result;
  result.criteria_file = criteria_file;
  result.criteria_spec = criteria.spec;
  result.criteria_title = criteria.title;
  result.fqcheck_version = FQCHECK_VERSION;
  result.level = opt.level;
  for (const auto& c : cases) result.cases.push_back(evaluation::check_case(c, criteria, opt));

  // Render everything, then write (atomically, file by file).
  std::vector<std::pair<fs::path, std::string>> outputs;
  if (a.out_dir) {
    for (const auto& c : result.cases) {
      const auto dir = fs::path(*a.out_dir) / fs::path(c.case_file.path).stem();
      for (const auto& [name, text] : report::markdown_report(result, c).files) {
        outputs.emplace_back(dir / name, text);
      }
    }
  }
  if (a.json_file) outputs.emplace_back(*a.json_file, report::check_result_to_json_text(result, 1));
  if (a.junit_file) outputs.emplace_back(*a.junit_file, report::check_result_to_junit(result));
  for (const auto& [path, text] : outputs) write_file_atomically(path, text);

  if (!a.quiet) {
    print_summary(result);
    for (const auto& [path, text] : outputs) std::cout << "wrote " << path.string() << "\n";
  }
  const bool pass = result.gated_pass();
  if (!a.quiet) {
    std::cout << (pass ? "result: every gated requirement passes\n"
                       : "result: a gated requirement fails or is indeterminate (exit 1)\n");
  }
  return pass ? 0 : 1;
}

}  // namespace fqcheck::cli
