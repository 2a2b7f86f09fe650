#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/measure/phase.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;
using test::kPi;

namespace {
double angdiff(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180) d -= 360;
  if (d < -180) d += 360;
  return d;
}
}  // namespace

TEST_CASE("wrap helpers", "[phase]") {
  CHECK(wrap_phase_nonpositive_deg(0.0) == 0.0);
  CHECK(wrap_phase_nonpositive_deg(-360.0) == 0.0);
  CHECK(wrap_phase_nonpositive_deg(-400.0) == Approx(-40.0));
  CHECK(wrap_phase_nonpositive_deg(10.0) == Approx(-350.0));
  CHECK(wrap_phase_0_360_deg(-10.0) == Approx(350.0));
  CHECK(wrap_phase_0_360_deg(360.0) == 0.0);
}

TEST_CASE("delay-free sinusoids on ramps: psi_beta and angle p/beta within 1 deg", "[phase]") {
  // beta = 0.4 cos(w t + psi_b) + ramp, p = cos(w t + psi_p) + ramp; the phases are the ones
  // the signals are made with (cosine convention, time from the input at t = 0).
  const std::vector<double> psis = {-20, -95, -138, -219.3, -266.4, -303, -350};
  for (double td : {3.5, 7.0588}) {
    const double w = 2 * kPi / td;
    for (double psib : psis) {
      for (double lead : {4.0, 92.0, 122.0, 180.0, 307.0}) {
        const double psip = psib + lead;
        auto beta = [&](double t) {
          return 0.4 * std::cos(w * t + psib * kPi / 180) + 0.03 * t + 0.1;
        };
        auto p = [&](double t) { return std::cos(w * t + psip * kPi / 180) + 0.8 - 0.02 * t; };
        auto tr = test::make_trace(0, 6 * td, 20, {{"beta", "deg", beta}, {"p", "deg/s", p}});
        for (bool given_period : {true, false}) {
          PhaseOptions o;
          o.roll_mode_time_constant_s = 1.0;
          if (given_period) o.dutch_roll_period_s = td;
          auto m = measure_sideslip_phase(tr, o);
          auto a = measure_roll_rate_sideslip_phase(tr, o);
          INFO("T " << td << " psi_b " << psib << " lead " << lead << " given " << given_period
                    << " " << m.reason << " " << a.reason);
          REQUIRE(m.ok());
          REQUIRE(a.ok());
          CHECK(m.value <= 0.0);
          CHECK(m.value > -360.0);
          CHECK(std::abs(angdiff(m.value, psib)) < 1.0);
          CHECK(a.value >= 0.0);
          CHECK(a.value < 360.0);
          CHECK(std::abs(angdiff(a.value, lead)) < 1.0);
        }
      }
    }
  }
}

TEST_CASE("MIL-F-8785C worked example: t = 2.95 s - T_d = 3.5 s gives -303 deg", "[phase]") {
  auto beta = [](double t) { return std::cos(2 * kPi * (t - 2.95) / 3.5); };
  auto tr = test::make_trace(0, 15, 50, {{"beta", "deg", beta}});
  PhaseOptions o;
  o.dutch_roll_period_s = 3.5;
  o.roll_mode_time_constant_s = 0.5;
  auto m = measure_sideslip_phase(tr, o);
  REQUIRE(m.ok());
  CHECK(m.value == Approx(-303.43).margin(0.5));
}

TEST_CASE("left command uses minima", "[phase]") {
  const double w = 1.0;
  auto beta = [&](double t) { return -0.4 * std::cos(w * t - 1.0); };
  auto tr = test::make_trace(0, 40, 20, {{"beta", "deg", beta}});
  PhaseOptions o;
  o.dutch_roll_period_s = 2 * kPi;
  o.roll_mode_time_constant_s = 1.0;
  o.direction = RollDirection::left;
  auto m = measure_sideslip_phase(tr, o);
  REQUIRE(m.ok());
  CHECK(std::abs(angdiff(m.value, -57.2958)) < 1.0);
}

TEST_CASE("phase failure paths", "[phase]") {
  auto tr = test::make_trace(0, 20, 20, {{"beta", "deg", [](double t) { return 0.1 * t; }}});
  PhaseOptions o;
  o.roll_mode_time_constant_s = 1.0;
  o.dutch_roll_period_s = 5.0;
  // a ramp has no Dutch-roll oscillation to take a phase from: not observable (the '#')
  CHECK(reason_code(measure_sideslip_phase(tr, o).reason) == reason::not_observable);
  o.dutch_roll_period_s.reset();
  CHECK(reason_code(measure_sideslip_phase(tr, o).reason) == reason::too_few_extrema);
  o.roll_mode_time_constant_s.reset();
  CHECK(reason_code(measure_sideslip_phase(tr, o).reason) == reason::missing_parameter);
  CHECK(reason_code(measure_roll_rate_sideslip_phase(tr, o).reason) == reason::missing_channel);
  o.roll_mode_time_constant_s = 30.0;
  CHECK(reason_code(measure_sideslip_phase(tr, o).reason) == reason::window_outside_record);
}

TEST_CASE("roll subsidence in p: the optional exponential trend recovers angle p/beta", "[phase]") {
  // After a step the roll rate's non-oscillatory part is p_ss (1 - e^{-t/tau_R}) plus a slow
  // ramp; a straight line leaves the subsidence in the "Dutch-roll component" and moves its
  // peak. Same phases as a lightly damped Dutch roll (T_d = 7 s, zeta = 0.02).
  const double td = 7.0, tau = 1.6, zeta = 0.02, w = 2 * kPi / td;
  const double psi_b = -220.0, lead = 122.0;
  auto osc = [&](double t, double phase_deg, double amp) {
    return amp * std::exp(-zeta * w * t) * std::cos(w * t + phase_deg * kPi / 180.0);
  };
  auto beta = [&](double t) { return osc(t, psi_b, 0.1) + 0.01 * t; };
  auto p = [&](double t) {
    return osc(t, psi_b + lead, 0.15) + 1.0 - std::exp(-t / tau) + 0.005 * t;
  };
  auto tr = test::make_trace(0, 20, 100, {{"beta", "deg", beta}, {"p", "deg/s", p}});
  PhaseOptions o;
  o.dutch_roll_period_s = td;
  o.roll_mode_time_constant_s = tau;
  o.dutch_roll_decay_rate_1_s = zeta * w;
  const auto plain = measure_roll_rate_sideslip_phase(tr, o);
  o.remove_roll_subsidence_from_p = true;
  const auto fitted = measure_roll_rate_sideslip_phase(tr, o);
  REQUIRE(fitted.ok());
  CHECK(std::abs(angdiff(fitted.value, lead)) < 2.0);
  // without the subsidence term the line leaves it in the "component": either biased, or
  // (as now) refused because the sinusoid does not explain what the line leaves
  if (plain.ok()) {
    CHECK(std::abs(angdiff(plain.value, lead)) > 5.0);
  } else {
    CHECK(reason_code(plain.reason) == reason::not_observable);
  }
}

TEST_CASE("psi_beta: a bow without a Dutch-roll oscillation is not observable", "[phase]") {
  // The MC-135 SAS shape: sideslip rises monotonically to a slow ramp (first-order build-up
  // plus the spiral ramp), no reversal: no Dutch-roll phase exists to read.
  auto bow = [](double t) { return t <= 0 ? 0.0 : 0.7 * (1 - std::exp(-t / 1.2)) + 0.012 * t; };
  auto p = [](double t) { return t <= 0 ? 0.0 : 3.5 * (1 - std::exp(-t / 1.0)) - 0.02 * t; };
  auto tr = test::make_trace(0, 20, 100, {{"beta", "deg", bow}, {"p", "deg/s", p}});
  PhaseOptions o;
  o.dutch_roll_period_s = 5.3;
  o.roll_mode_time_constant_s = 1.3;
  o.dutch_roll_decay_rate_1_s = 0.45;
  auto m = measure_sideslip_phase(tr, o);
  CHECK_FALSE(m.ok());
  CHECK(reason_code(m.reason) == reason::not_observable);
  CHECK(reason_code(measure_roll_rate_sideslip_phase(tr, o).reason) == reason::not_observable);
  // the same trend with a visible Dutch-roll oscillation on it is observable, at its phase
  const double w = 2 * kPi / 5.3;
  auto osc = [&](double t) { return bow(t) + 0.2 * std::exp(-0.05 * t) * std::cos(w * t - 2.0); };
  auto tr2 = test::make_trace(0, 20, 100, {{"beta", "deg", osc}, {"p", "deg/s", p}});
  o.dutch_roll_decay_rate_1_s = 0.05;
  auto m2 = measure_sideslip_phase(tr2, o);
  INFO(m2.reason);
  CHECK(m2.ok());
}

TEST_CASE("a step taken off: the phase fit ends at the removal", "[phase]") {
  // Linear superposition: the removal at T_r adds minus the step response delayed by T_r,
  // x(t) - x(t - T_r) with x = a damped sinusoid of known phase on a ramp. The phases of
  // the step are psi_b and lead; the fit must end at T_r (window_end_s), a fit to the end
  // of the record reads the sum of both responses.
  const double td = 5.0, w = 2 * kPi / td, sigma = 0.05;
  for (double psib : {-40.0, -150.0, -260.0}) {
    for (double lead : {60.0, 140.0}) {
      for (double removal : {12.0, 16.0}) {
        auto step = [&](double t, double amp, double phase_deg, double slope) {
          if (t <= 0.0) return 0.0;
          return amp * std::exp(-sigma * t) * std::cos(w * t + phase_deg * kPi / 180) + slope * t;
        };
        auto beta = [&](double t) {
          return step(t, 0.4, psib, 0.03) - step(t - removal, 0.4, psib, 0.03);
        };
        auto p = [&](double t) {
          return step(t, 1.0, psib + lead, -0.02) - step(t - removal, 1.0, psib + lead, -0.02);
        };
        auto tr = test::make_trace(0, 30, 50, {{"beta", "deg", beta}, {"p", "deg/s", p}});
        PhaseOptions o;
        o.roll_mode_time_constant_s = 0.5;
        o.dutch_roll_period_s = td;
        o.dutch_roll_decay_rate_1_s = sigma;
        o.window_end_s = removal;
        const auto m = measure_sideslip_phase(tr, o);
        const auto a = measure_roll_rate_sideslip_phase(tr, o);
        INFO("psi_b " << psib << " lead " << lead << " removal " << removal << " " << m.reason
                      << " " << a.reason);
        REQUIRE(m.ok());
        REQUIRE(a.ok());
        // the first peak of e^{-sigma t} cos(w t + psi) lies where tan(w t + psi) = -sigma/w:
        // psi_beta (from the peak time) = psi + atan(sigma/w); both channels decay alike, so
        // angle p/beta is the lead itself
        const double psi_peak = psib + std::atan(sigma / w) * 180 / kPi;
        CHECK(std::abs(angdiff(m.value, psi_peak)) < 1.0);
        CHECK(std::abs(angdiff(a.value, lead)) < 1.0);
        CHECK(m.provenance.window_end_s == Approx(removal));
        // the fit past the removal sees the removal's own response too
        o.window_end_s.reset();
        const auto m_all = measure_sideslip_phase(tr, o);
        const auto a_all = measure_roll_rate_sideslip_phase(tr, o);
        const bool psi_off = !m_all.ok() || std::abs(angdiff(m_all.value, psi_peak)) > 1.0;
        const bool angle_off = !a_all.ok() || std::abs(angdiff(a_all.value, lead)) > 1.0;
        CHECK((psi_off || angle_off));
      }
    }
  }
  // A window that ends before the search starts: indeterminate, saying so.
  auto tr =
      test::make_trace(0, 30, 50, {{"beta", "deg", [&](double t) { return std::sin(w * t); }}});
  PhaseOptions o;
  o.roll_mode_time_constant_s = 2.0;
  o.dutch_roll_period_s = td;
  o.window_end_s = 1.5;
  const auto m = measure_sideslip_phase(tr, o);
  CHECK(reason_code(m.reason) == reason::window_outside_record);
  CHECK(m.reason.find("input removal") != std::string::npos);
  o.window_end_s = std::nan("");
  CHECK(reason_code(measure_sideslip_phase(tr, o).reason) == reason::invalid_option);
}
