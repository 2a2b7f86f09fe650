#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "fqcheck/cli/commands.hpp"
#include "fqcheck/cli/outputs.hpp"
#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/criteria/locate.hpp"
#include "fqcheck/evaluation/check_case.hpp"
#include "fqcheck/report/json_results.hpp"
#include "fqcheck/report/junit.hpp"
#include "fqcheck/report/markdown_report.hpp"

#ifndef FQCHECK_VERSION
#define FQCHECK_VERSION "unknown"
#endif

namespace fqcheck::cli {

namespace {

void print_summary(const evaluation::CheckResult& r) {
  std::string overrides;
  for (const auto& [k, v] : r.parameter_overrides) {
    overrides += fmt::format("{}{}={:g}", overrides.empty() ? "" : ", ", k, v);
  }
  for (const auto& c : r.cases) {
    std::cout << fmt::format("{} ({}): {} Level {}{}\n", c.case_file.aircraft_name,
                             c.case_file.path, r.criteria_spec, r.level,
                             overrides.empty() ? "" : "; overrides " + overrides);
    for (const auto& cond : c.conditions) {
      for (const auto& cfg : cond.configurations) {
        int n[4] = {0, 0, 0, 0};
        int waived = 0;
        std::string failed;
        for (const auto& v : cfg.verdicts) {
          if (!v.aggregate) continue;
          if (v.waiver) {
            ++waived;
            continue;
          }
          ++n[static_cast<int>(v.status)];
          if (v.status == criteria::VerdictStatus::fail ||
              v.status == criteria::VerdictStatus::indeterminate) {
            failed += fmt::format(" {}{}", v.paragraph,
                                  v.status == criteria::VerdictStatus::fail ? "" : "(?)");
          }
        }
        std::cout << fmt::format(
            "  {:<14} {:<16} {:<5} pass {:>2}  fail {:>2}  indeterminate {:>2}  "
            "n/a {:>2}{}{}\n",
            cond.condition.id, cfg.id, cfg.gated ? "gated" : "-", n[0], n[1], n[2], n[3],
            waived > 0 ? fmt::format("  waived {:>2}", waived) : std::string(),
            failed.empty() ? "" : "  :" + failed);
      }
    }
  }
}

}  // namespace

int run_check(const CheckArgs& a) {
  // A path, or a shipped criteria file by name ("mil-f-8785c"): criteria/locate.hpp.
  const std::string criteria_file =
      criteria::locate_criteria(a.criteria_file.empty() ? "mil-f-8785a" : a.criteria_file).string();
  const auto criteria = criteria::load_criteria(criteria_file);

  // Load every input before writing anything: a bad input leaves existing outputs intact.
  std::vector<CaseFile> cases;
  for (const auto& f : a.case_files) cases.push_back(load_case(criteria::locate_case(f)));
  std::vector<const CaseFile*> case_ptrs;
  for (const auto& c : cases) case_ptrs.push_back(&c);
  const ParameterSet overrides = parameter_overrides(a.parameters, case_ptrs);
  for (const auto& g : a.gate) {
    for (const auto& c : cases) (void)c.configuration(g);  // unknown gate -> InputError
  }
  // Scope: every id must name a condition / configuration of at least one case.
  auto check_scope = [&](const std::vector<std::string>& ids, std::string_view option,
                         bool condition) {
    for (const auto& id : ids) {
      const bool found = std::any_of(cases.begin(), cases.end(), [&](const CaseFile& c) {
        return condition ? std::any_of(c.conditions.begin(), c.conditions.end(),
                                       [&](const auto& x) { return x.condition.id == id; })
                         : std::any_of(c.configurations.begin(), c.configurations.end(),
                                       [&](const auto& x) { return x.id == id; });
      });
      if (!found) {
        std::string known;
        for (const auto& c : cases) {
          if (condition) {
            for (const auto& x : c.conditions)
              known += (known.empty() ? "" : ", ") + x.condition.id;
          } else {
            for (const auto& x : c.configurations) known += (known.empty() ? "" : ", ") + x.id;
          }
        }
        throw InputError({"", 0, 0, std::string(option)},
                         fmt::format("no {} '{}' in the case file(s) (known: {})",
                                     condition ? "flight condition" : "configuration", id, known));
      }
    }
  };
  check_scope(a.conditions, "--condition", true);
  check_scope(a.configurations, "--config", false);

  evaluation::CheckOptions opt;
  opt.level = a.level.value_or(1);
  if (std::find(criteria.levels.begin(), criteria.levels.end(), opt.level) ==
      criteria.levels.end()) {
    throw InputError({criteria_file, 0, 0, "--level"},
                     fmt::format("Level {} is not defined by these criteria", opt.level));
  }
  opt.gate = a.gate;
  opt.conditions = a.conditions;
  opt.configurations = a.configurations;
  opt.parameter_overrides = overrides;

  // Where everything goes, checked before the (long) check runs: colliding report folders,
  // links and special files at the targets are refused now.
  std::vector<ReportFolderTarget> folders;
  if (a.out_dir) {
    for (const auto& c : cases) folders.push_back(report_folder_target(*a.out_dir, c.path));
  }
  std::vector<FileTarget> file_targets;
  if (a.json_file) file_targets.push_back({"--json", *a.json_file});
  if (a.junit_file) file_targets.push_back({"--junit", *a.junit_file});
  check_output_targets(folders, file_targets);

  evaluation::CheckResult result;
  result.criteria_file = criteria_file;
  result.criteria_spec = criteria.spec;
  result.criteria_title = criteria.title;
  result.fqcheck_version = FQCHECK_VERSION;
  result.level = opt.level;
  result.parameter_overrides = overrides;
  result.condition_scope = a.conditions;
  result.configuration_scope = a.configurations;
  for (const auto& c : cases) result.cases.push_back(evaluation::check_case(c, criteria, opt));

  // Render everything, then write: each case's report folder as one set, then the files
  // (each atomically).
  std::vector<ReportFolder> reports;
  for (std::size_t i = 0; i < folders.size(); ++i) {
    reports.push_back({folders[i], report::markdown_report(result, result.cases[i]).files});
  }
  std::vector<FileOutput> files;
  if (a.json_file) files.push_back({file_targets[0], report::check_result_to_json_text(result, 1)});
  if (a.junit_file) {
    files.push_back({file_targets[a.json_file ? 1 : 0], report::check_result_to_junit(result)});
  }
  const auto written = write_outputs(reports, files);

  if (!a.quiet) {
    print_summary(result);
    for (const auto& path : written) std::cout << "wrote " << path.string() << "\n";
  }
  const bool pass = result.gated_pass();
  const std::size_t disagreements = result.gated_model_disagreements();
  const bool gate_ok = pass && !(a.gate_on_disagreement && disagreements > 0);
  if (!a.quiet) {
    if (disagreements > 0) {
      std::cout << fmt::format(
          "model cross-checks: {} gated verdict(s) rest on a reading that disagrees with the "
          "linear model (see the reports){}\n",
          disagreements, a.gate_on_disagreement ? "; --gate-on-disagreement: exit 1" : "");
    }
    std::cout << (gate_ok ? "result: every gated requirement passes\n"
                  : pass  ? "result: a gated verdict disagrees with its model cross-check "
                            "(exit 1)\n"
                          : "result: a gated requirement fails or is indeterminate (exit 1)\n");
  }
  return gate_ok ? 0 : 1;
}

}  // namespace fqcheck::cli
