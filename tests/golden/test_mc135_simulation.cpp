// The simulator on the MC-135 case: integrators against each other, the limiter, the stop rule.
#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/io/case_file.hpp"
#include "fqcheck/sim/simulate.hpp"
#include "support.hpp"

using namespace fqcheck;
using fqcheck::testing::source_path;

namespace {
double peak(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}
}  // namespace

TEST_CASE("odeint agrees with the exact zero-order-hold solution to 1e-6 of each peak", "[sim]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  std::size_t compared = 0;
  for (const auto& cond : c.conditions) {
    for (const auto& cfg : c.configurations) {
      const auto sys = build_system(c, cond.condition.id, cfg.id);
      for (const auto& m : default_test_plan()) {
        SimulationOptions ode, exact;
        exact.integrator = Integrator::exact_piecewise_linear;
        const auto a = simulate(sys, m, ode);
        const auto b = simulate(sys, m, exact);
        REQUIRE(a.trace.size() == b.trace.size());
        if (!a.clipped.empty()) continue;  // linear configurations only
        for (const auto& ch : a.trace.channels()) {
          const auto& x = ch.values;
          const auto& y = b.trace.values(ch.name);
          const double scale = std::max(peak(y), 1e-12);
          double worst = 0.0;
          for (std::size_t k = 0; k < x.size(); ++k) worst = std::max(worst, std::abs(x[k] - y[k]));
          INFO(cond.condition.id << " " << cfg.id << " " << m.id << " " << ch.name);
          CHECK(worst <= 1e-6 * scale);
        }
        ++compared;
      }
    }
  }
  CHECK(compared >= 60);
}

TEST_CASE("the limiter clips exactly - reports its intervals and does not chatter", "[sim]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  // Power Approach yaw damper with a 1-deg limit: the 5-deg doublet drives it into the limit.
  const auto sys = build_system(c, "power_approach", "yd", {{"rudder_limit_deg", 1.0}});
  const auto m = default_test_plan().front();
  REQUIRE(m.kind == ManeuverKind::rudder_doublet);
  SimulationResult results[2];
  int i = 0;
  for (auto integ : {Integrator::odeint_dopri5, Integrator::exact_piecewise_linear}) {
    SimulationOptions o;
    o.integrator = integ;
    const auto r = simulate(sys, m, o);
    const auto& t = r.trace.time();
    const auto& sas = r.trace.values("delta_r_sas");
    const auto& servo = r.trace.values("sas.servo");
    REQUIRE_FALSE(r.clipped.empty());
    CHECK(r.clipped.size() < 20);
    for (const auto& iv : r.clipped) {
      CHECK(iv.saturation == "limiter");
      CHECK(iv.end_s - iv.start_s > 0.05);  // no chattering
      CHECK(std::abs(iv.side) == 1);
    }
    for (std::size_t k = 0; k < t.size(); ++k) {
      CHECK(std::abs(sas[k]) <= 1.0 + 1e-12);
      bool clipped = false;
      for (const auto& iv : r.clipped) clipped = clipped || (t[k] > iv.start_s && t[k] < iv.end_s);
      if (clipped) {
        CHECK(std::abs(sas[k]) == Approx(1.0).margin(1e-12));
        CHECK(std::abs(servo[k]) >= 1.0 - 1e-9);
      } else {
        CHECK(sas[k] == Approx(servo[k]).margin(1e-9));
      }
    }
    results[i++] = r;
  }
  // Both integrators locate the same corners.
  REQUIRE(results[0].clipped.size() == results[1].clipped.size());
  for (std::size_t k = 0; k < results[0].clipped.size(); ++k) {
    CHECK(results[0].clipped[k].start_s == Approx(results[1].clipped[k].start_s).margin(1e-6));
    CHECK(results[0].clipped[k].end_s == Approx(results[1].clipped[k].end_s).margin(1e-6));
  }
  const auto& a = results[0].trace.values("beta");
  const auto& b = results[1].trace.values("beta");
  for (std::size_t k = 0; k < a.size(); ++k) CHECK(a[k] == Approx(b[k]).margin(1e-6 * peak(b)));
}

TEST_CASE("the stop rule removes the input at the 90-deg bank change", "[sim]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  const auto sys = build_system(c, "cruise1", "sas");
  ManeuverSpec m;
  for (const auto& x : default_test_plan()) {
    if (x.id == "aileron_step_20") m = x;
  }
  REQUIRE(m.initial_bank_deg == -45.0);
  const auto r = simulate(sys, m);
  REQUIRE(std::isfinite(r.input_removed_s));
  const auto& t = r.trace.time();
  const auto& phi = r.trace.values("phi");
  const auto& da = r.trace.values("delta_a");
  CHECK(phi.front() == Approx(-45.0));
  // Interpolate phi at the removal time.
  std::size_t k = 0;
  while (t[k + 1] < r.input_removed_s) ++k;
  const double f = (r.input_removed_s - t[k]) / (t[k + 1] - t[k]);
  const double phi_removed = phi[k] + f * (phi[k + 1] - phi[k]);
  CHECK(phi_removed - (-45.0) == Approx(90.0).margin(2e-3));
  CHECK(da[k] == 20.0);
  CHECK(da[k + 1] == 0.0);
  CHECK(r.trace.metadata().at("input_removed_s").size() > 0);
}

TEST_CASE("bank-and-release starts from the disturbed bank with controls free", "[sim]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  ManeuverSpec m = parse_maneuver_spec("bank-release:20");
  const auto r = simulate(build_system(c, "cruise1", "basic"), m);
  CHECK(r.trace.values("phi").front() == 20.0);
  CHECK(peak(r.trace.values("delta_a")) == 0.0);
  CHECK(peak(r.trace.values("delta_r")) == 0.0);
  // Convergent spiral (root -0.00935): bank below 20 deg after 60 s.
  CHECK(std::abs(r.trace.values("phi").back()) < 20.0);
}

TEST_CASE("bank-and-release with a lead-in holds the bank until the release", "[sim]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  ManeuverSpec m = parse_maneuver_spec("bank-release:20");
  m.start_s = 5.0;
  m.duration_s = 20.0;
  const auto r = simulate(build_system(c, "cruise1", "basic"), m);
  const auto& t = r.trace.time();
  const auto& phi = r.trace.values("phi");
  const auto& beta = r.trace.values("beta");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] <= 5.0) {
      CHECK(phi[k] == 20.0);
      CHECK(beta[k] == 0.0);
    }
  }
  // After the release the airframe responds exactly as a release at t = 0 does.
  ManeuverSpec at0 = parse_maneuver_spec("bank-release:20");
  at0.duration_s = 15.0;
  const auto r0 = simulate(build_system(c, "cruise1", "basic"), at0);
  CHECK(phi[1500] == Approx(r0.trace.values("phi")[1000]).margin(1e-9));
}
