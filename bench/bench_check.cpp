// Benchmark: the whole MC-135 check as the main job runs it (simulation, measurement,
// grading, Markdown + JSON + JUnit rendering; files not written), against both criteria
// files. The simulation-only share is printed as the baseline of the ratio.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/evaluation/check_case.hpp"
#include "fqcheck/report/json_results.hpp"
#include "fqcheck/report/junit.hpp"
#include "fqcheck/report/markdown_report.hpp"

using namespace fqcheck;

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  const std::string src = FQCHECK_SOURCE_DIR;
  const auto c = load_case(src + "/cases/mc135.toml");
  for (const char* file : {"/criteria/mil-f-8785a.toml", "/criteria/mil-f-8785c.toml"}) {
    const auto cr = criteria::load_criteria(src + file);
    double best_sim = 1e300, best_check = 1e300, best_all = 1e300;
    std::size_t bytes = 0;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      for (const auto& cond : c.conditions) {
        for (const auto& cfg : c.configurations) {
          const auto sys = build_system(c, cond.condition.id, cfg.id);
          for (const auto& m : cr.test_plan) (void)simulate(sys, m);
        }
      }
      auto t1 = std::chrono::steady_clock::now();
      evaluation::CheckResult result;
      result.criteria_file = file;
      result.criteria_spec = cr.spec;
      result.fqcheck_version = "bench";
      result.cases.push_back(evaluation::check_case(c, cr, {}));
      auto t2 = std::chrono::steady_clock::now();
      bytes = 0;
      for (const auto& [name, text] : report::markdown_report(result, result.cases.front()).files) {
        bytes += text.size();
      }
      bytes += report::check_result_to_json_text(result, 1).size();
      bytes += report::check_result_to_junit(result).size();
      auto t3 = std::chrono::steady_clock::now();
      best_sim = std::min(best_sim, std::chrono::duration<double>(t1 - t0).count());
      best_check = std::min(best_check, std::chrono::duration<double>(t2 - t1).count());
      best_all = std::min(best_all, std::chrono::duration<double>(t3 - t1).count());
    }
    fmt::print(
        "{}: simulation only {:.1f} ms; check (simulate + measure + grade) {:.1f} ms "
        "(ratio {:.2f}); with all outputs rendered ({} kB) {:.1f} ms (ratio {:.2f}); best of {}\n",
        file, best_sim * 1e3, best_check * 1e3, best_check / best_sim, bytes / 1024, best_all * 1e3,
        best_all / best_sim, repeats);
  }
  return 0;
}
