// Benchmark: the whole default test plan for every MC-135 condition and configuration
// (3 x 3 x 9 maneuvers), with each integrator. Prints wall time per run of the plan and per
// simulated second; the exact piecewise-linear integrator is the baseline of the ratio.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "fqcheck/io/case_file.hpp"
#include "fqcheck/sim/simulate.hpp"

using namespace fqcheck;

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
  const auto c = load_case(std::string(FQCHECK_SOURCE_DIR) + "/cases/mc135.toml");
  const auto plan = default_test_plan();
  std::vector<ClosedLoopSystem> systems;
  for (const auto& cond : c.conditions) {
    for (const auto& cfg : c.configurations)
      systems.push_back(build_system(c, cond.condition.id, cfg.id));
  }
  double simulated_s = 0.0;
  for (const auto& m : plan) simulated_s += m.duration_s;
  simulated_s *= static_cast<double>(systems.size());
  double best[2] = {1e300, 1e300};
  std::size_t steps[2] = {0, 0};
  const Integrator kinds[2] = {Integrator::exact_piecewise_linear, Integrator::odeint_dopri5};
  for (int r = 0; r < repeats; ++r) {
    for (int k = 0; k < 2; ++k) {
      SimulationOptions o;
      o.integrator = kinds[k];
      std::size_t n = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (const auto& s : systems) {
        for (const auto& m : plan) n += simulate(s, m, o).integrator_steps;
      }
      const double dt =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best[k] = std::min(best[k], dt);
      steps[k] = n;
    }
  }
  fmt::print(
      "whole default plan: {} systems x {} maneuvers = {:.0f} simulated s at 100 Hz, best of {}\n",
      systems.size(), plan.size(), simulated_s, repeats);
  for (int k = 0; k < 2; ++k) {
    fmt::print("  {:<46} {:8.2f} ms  {:7.2f} us per simulated s  {:7} steps  ratio {:.2f}\n",
               integrator_name(kinds[k]), best[k] * 1e3, best[k] / simulated_s * 1e6, steps[k],
               best[k] / best[0]);
  }
  return 0;
}
