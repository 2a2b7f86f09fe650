// Timing of every measurement on a 10-minute, 100-Hz synthetic trace (60001 samples):
// a lightly damped Dutch roll on a ramp in beta, p and phi, rudder channels. Plain
// std::chrono timer; prints the time per call and the total.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "fqcheck/measure/dutch_roll.hpp"
#include "fqcheck/measure/large_input.hpp"
#include "fqcheck/measure/oscillation_ratio.hpp"
#include "fqcheck/measure/phase.hpp"
#include "fqcheck/measure/roll_mode.hpp"
#include "fqcheck/measure/settling.hpp"
#include "fqcheck/measure/sideslip_excursion.hpp"
#include "fqcheck/measure/spiral.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;

int main() {
  const double rate = 100.0, duration = 600.0;
  const auto n = static_cast<std::size_t>(duration * rate) + 1;
  std::vector<double> t(n);
  std::vector<Channel> cs = {{"beta", "deg", {}},
                             {"p", "deg/s", {}},
                             {"phi", "deg", {}},
                             {"delta_r", "deg", {}},
                             {"delta_r_sas", "deg", {}}};
  const double zeta = 0.01, wn = 0.9, wd = wn * std::sqrt(1 - zeta * zeta);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) / rate;
    t[i] = x;
    const double dr = std::exp(-zeta * wn * x);
    cs[0].values.push_back(0.2 * dr * std::cos(wd * x - 2.0) + 0.001 * x);
    cs[1].values.push_back(1 - std::exp(-x / 1.5) + 0.3 * dr * std::cos(wd * x - 0.5));
    cs[2].values.push_back(20 * std::exp(0.002 * x) + 0.5 * dr * std::sin(wd * x));
    cs[3].values.push_back(3 * dr * std::sin(wd * x + 1));
    cs[4].values.push_back(1 * dr * std::sin(wd * x + 2));
  }
  const Trace tr(t, cs);
  struct Case {
    const char* name;
    std::function<bool()> run;  // returns ok() of one result, to keep the call alive
  };
  const std::vector<Case> cases = {
      {"dutch_roll", [&] { return measure_dutch_roll(tr, {}).damping_ratio.ok(); }},
      {"roll_mode (decay)",
       [&] {
         RollModeOptions o;
         o.input_removal_s = 2.0;
         return measure_roll_mode_time_constant(tr, o).ok();
       }},
      {"spiral",
       [&] {
         SpiralOptions o;
         o.channel = "phi";
         return measure_spiral(tr, o).time_to_double.ok();
       }},
      {"roll_rate_first_minimum_ratio",
       [&] { return measure_roll_rate_first_minimum_ratio(tr, {}).ok(); }},
      {"sideslip_at_bank_change", [&] { return measure_sideslip_at_bank_change(tr, {}).ok(); }},
      {"bank_angle_at_time",
       [&] {
         BankAngleAtTimeOptions o;
         o.time_after_input_s = 2;
         o.required_bank_change_deg = 30;
         return measure_bank_angle_at_time(tr, o).bank_angle_at_time.ok();
       }},
      {"roll_rate_oscillation_ratio",
       [&] { return measure_roll_rate_oscillation_ratio(tr, {}).ok(); }},
      {"bank_oscillation_ratio", [&] { return measure_bank_oscillation_ratio(tr, {}).ok(); }},
      {"sideslip_phase",
       [&] {
         PhaseOptions o;
         o.roll_mode_time_constant_s = 1.5;
         return measure_sideslip_phase(tr, o).ok();
       }},
      {"roll_rate_sideslip_phase",
       [&] {
         PhaseOptions o;
         o.roll_mode_time_constant_s = 1.5;
         return measure_roll_rate_sideslip_phase(tr, o).ok();
       }},
      {"sideslip_max_change",
       [&] {
         SideslipMaxChangeOptions o;
         o.dutch_roll_period_s = 7.0;
         return measure_sideslip_max_change(tr, o).ok();
       }},
      {"small_input_bank_change",
       [&] {
         SmallInputBankChangeOptions o;
         o.dutch_roll_period_s = 7.0;
         return measure_small_input_bank_change(tr, o).ok();
       }},
      {"time_to_steady_state", [&] { return measure_time_to_steady_state(tr, {}).ok(); }},
      {"max_control_deflection",
       [&] { return measure_max_control_deflection(tr, {}).rudder.ok(); }},
  };
  std::printf("trace: %zu samples (%.0f s at %.0f Hz), %zu channels\n", n, duration, rate,
              cs.size());
  std::printf("%-32s %8s %12s %6s\n", "measurement", "calls", "ms/call", "ok");
  double total_ms = 0.0;
  for (const auto& c : cases) {
    const int calls = 20;
    bool ok = false;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) ok = c.run();
    const auto t1 = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count() / calls;
    total_ms += ms;
    std::printf("%-32s %8d %12.3f %6s\n", c.name, calls, ms, ok ? "yes" : "no");
  }
  std::printf("%-32s %8s %12.3f\n", "total (one call of each)", "", total_ms);
  return 0;
}
