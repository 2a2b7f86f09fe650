// Simulated 1-deg aileron steps of the basic airframe against the published Appendix D time
// histories (unflagged entries only; tolerance 1 % of each column's peak).
#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/io/case_file.hpp"
#include "fqcheck/sim/simulate.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::testing;

TEST_CASE("1-deg aileron step matches the published time histories", "[golden][sim]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  const std::pair<const char*, const char*> runs[] = {
      {"cruise1", "mc135_cruise1_aileron_step_1deg.csv"},
      {"cruise2", "mc135_cruise2_aileron_step_1deg.csv"},
      {"power_approach", "mc135_power_approach_aileron_step_1deg.csv"}};
  for (auto integrator : {Integrator::odeint_dopri5, Integrator::exact_piecewise_linear}) {
    for (const auto& [cond, file] : runs) {
      const auto sys = build_system(c, cond, "basic");
      auto m = parse_maneuver_spec("aileron-step:1");
      m.duration_s = 11.0;
      SimulationOptions opt;
      opt.integrator = integrator;
      const auto r = simulate(sys, m, opt);
      for (const auto& [column, channel] :
           {std::pair{"p_deg_s", "p"}, {"phi_deg", "phi"}, {"beta_deg", "beta"}}) {
        const auto published = read_published_column(file, column);
        double peak = 0.0;
        for (const auto& s : published) {
          if (s.usable) peak = std::max(peak, std::abs(s.value));
        }
        const auto& t = r.trace.time();
        const auto& y = r.trace.values(channel);
        std::size_t compared = 0;
        for (const auto& s : published) {
          if (!s.usable) continue;
          const auto k = static_cast<std::size_t>(std::lround(s.time_s * 100.0));
          REQUIRE(t[k] == Approx(s.time_s).margin(1e-9));
          INFO(cond << " " << column << " t = " << s.time_s);
          CHECK(std::abs(y[k] - s.value) <= 0.01 * peak);
          ++compared;
        }
        CHECK(compared >= 55);  // most entries are usable (C2 p: 72 of 86)
      }
    }
  }
}
