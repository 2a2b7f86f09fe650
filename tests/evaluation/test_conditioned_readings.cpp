// Conditioning then measuring, against analytic truth (issue 11, "conditioning that does not
// bias the readings"): a first-order roll response with a known tau_R, a damped sinusoid with
// a known frequency, white noise of a given sigma, conditioned by flighttest::condition_trace
// and measured by the measure area as `fqcheck analyze` does.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "fqcheck/flighttest/conditioning.hpp"
#include "fqcheck/measure/oscillation_ratio.hpp"
#include "fqcheck/measure/roll_mode.hpp"

using namespace fqcheck;

namespace {
constexpr double kPi = 3.14159265358979323846;

struct Record {
  std::vector<double> t, p, beta, da;
};

// An aileron pulse of 5 deg from t_on to t_off into a first-order roll mode (tau) with
// steady roll rate k_ss, and a Dutch roll in sideslip (omega_d, zeta 0.1) started by it;
// white noise of sigma_p on p and sigma_beta on beta (seeded).
Record pulse_record(double rate_hz, double tau, double omega_d, double k_ss, double t_on,
                    double t_off, double length_s, double sigma_p, double sigma_beta,
                    unsigned seed) {
  Record r;
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double dt = 1.0 / rate_hz, zeta = 0.1;
  const double sig = zeta * omega_d / std::sqrt(1.0 - zeta * zeta);
  const auto n = static_cast<std::size_t>(length_s / dt) + 1;
  const double k_off = k_ss * (1.0 - std::exp(-(t_off - t_on) / tau));
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    double p = 0.0;
    if (t > t_on && t <= t_off) p = k_ss * (1.0 - std::exp(-(t - t_on) / tau));
    if (t > t_off) p = k_off * std::exp(-(t - t_off) / tau);
    const double a = t > t_on ? t - t_on : 0.0;
    const double beta = 1.5 * std::exp(-sig * a) * std::sin(omega_d * a);
    r.t.push_back(t);
    r.p.push_back(p + sigma_p * unit(rng));
    r.beta.push_back(beta + sigma_beta * unit(rng));
    r.da.push_back(t > t_on && t <= t_off ? 5.0 : 0.0);
  }
  return r;
}

Trace trace_of(const Record& r) {
  return Trace(r.t, {{"p", "deg/s", r.p}, {"beta", "deg", r.beta}, {"delta_a", "deg", r.da}});
}

double tau_reading(const Trace& trace, double t_off) {
  measure::RollModeOptions o;
  o.input_removal_s = t_off;
  const auto m = measure::measure_roll_mode_time_constant(trace, o);
  INFO(m.reason);
  REQUIRE(m.ok());
  return m.value;
}
}  // namespace

TEST_CASE("conditioned readings: tau_R within 5 % of truth after conditioning",
          "[evaluation][conditioning]") {
  // Table: tau_R 0.2-2 s, omega_d 0.5-3 rad/s, 20-100 Hz; noise 0.05 deg/s on a 10 deg/s
  // roll (0.5 %) and 0.05 deg on sideslip. The pulse lasts 4 tau_R (p reaches 98 % of
  // k_ss), the record 15 tau_R after it or 25 s.
  for (double rate : {20.0, 50.0, 100.0}) {
    for (double tau : {0.2, 0.5, 1.0, 2.0}) {
      for (double wd : {0.5, 1.5, 3.0}) {
        const double t_on = 6.0, t_off = t_on + 4.0 * tau;
        const double length = std::max(25.0, t_off + 15.0 * tau);
        const auto rec = pulse_record(rate, tau, wd, 10.0, t_on, t_off, length, 0.05, 0.05,
                                      static_cast<unsigned>(rate * 100 + tau * 10 + wd));
        const auto out = flighttest::condition_trace(trace_of(rec));
        const auto& rep = out.report;
        INFO("rate " << rate << " Hz, tau_R " << tau << " s, omega_d " << wd << " rad/s; fc "
                     << rep.filter_cutoff_hz << " Hz (" << rep.cutoff_reason << "), filtered "
                     << rep.filtered);
        // the roll mode is estimated from the data within 10 %
        CHECK(rep.roll_mode_source.rfind("estimated", 0) == 0);
        CHECK(rep.roll_mode_time_constant_s == Approx(tau).epsilon(0.10));
        const double reading = tau_reading(out.trace, t_off);
        CHECK(reading == Approx(tau).epsilon(0.05));
      }
    }
  }
}

TEST_CASE("conditioned readings: noise-free data gets no filter and reads tau_R exactly",
          "[evaluation][conditioning]") {
  for (double rate : {20.0, 100.0}) {
    for (double tau : {0.2, 2.0}) {
      const double t_on = 6.0, t_off = t_on + 4.0 * tau;
      const auto rec = pulse_record(rate, tau, 1.5, 10.0, t_on, t_off, 40.0, 0.0, 0.0, 1);
      const auto out = flighttest::condition_trace(trace_of(rec));
      INFO("rate " << rate << " tau " << tau);
      CHECK_FALSE(out.report.filtered);
      CHECK(out.trace.metadata().count("lowpass_cutoff_hz") == 0);
      REQUIRE(out.report.channel_noise.size() == 2);
      for (const auto& c : out.report.channel_noise) {
        CHECK_FALSE(c.filtered);
        CHECK(c.reason.find("not filtered") != std::string::npos);
      }
      // unfiltered: the sampled first-order decay read exactly (36.8 % crossing, linear
      // interpolation between samples: error below (dt/tau)^2 / 8)
      CHECK(tau_reading(out.trace, t_off) == Approx(tau).epsilon(0.01));
    }
  }
}

TEST_CASE("conditioned readings: p_osc/p_av against the analytic response",
          "[evaluation][conditioning]") {
  // A held 2-deg aileron step at t_on = 6 s: p = K (1 - e^{-a/tau}) + B e^{-sigma a}
  // sin(omega a), a = t - t_on, plus 0.03 deg/s of white noise; sideslip a Dutch roll with
  // 0.03 deg of noise. Truth: x1, x2, x3 = the first peak, minimum and peak of the
  // noise-free p (dense grid), three-peak formula (zeta 0.1 given). After conditioning the
  // reading is within 0.01 of it; the pre-input value comes from the data before the input
  // (the trim, 0 within the noise), not from the low-passed sample at t_on.
  for (double rate : {20.0, 50.0, 100.0}) {
    for (double tau : {0.2, 0.5, 1.0}) {
      for (double wd : {0.8, 1.5}) {
        const double t_on = 6.0, k = 4.0, b = 1.0, sig = 0.1 * wd, dt = 1.0 / rate;
        auto response = [&](double t) {
          const double a = t - t_on;
          return a <= 0 ? 0.0
                        : k * (1 - std::exp(-a / tau)) + b * std::exp(-sig * a) * std::sin(wd * a);
        };
        std::vector<double> x;
        {
          double prev2 = 0.0, prev = 0.0;
          for (double t = t_on; t < t_on + 30.0 && x.size() < 3; t += 1e-4) {
            const double v = response(t);
            const bool want_peak = x.size() != 1;
            if (t > t_on + 2e-4 &&
                (want_peak ? (prev > prev2 && prev > v) : (prev < prev2 && prev < v)))
              x.push_back(prev);
            prev2 = prev;
            prev = v;
          }
        }
        REQUIRE(x.size() == 3);
        const double truth = (x[0] + x[2] - 2 * x[1]) / (x[0] + x[2] + 2 * x[1]);
        std::mt19937 rng(static_cast<unsigned>(rate + 10 * tau + 100 * wd));
        std::normal_distribution<double> unit(0.0, 1.0);
        std::vector<double> t, p, beta, da;
        for (std::size_t i = 0; i * dt <= 40.0; ++i) {
          const double ti = static_cast<double>(i) * dt;
          const double a = ti > t_on ? ti - t_on : 0.0;
          t.push_back(ti);
          p.push_back(response(ti) + 0.03 * unit(rng));
          beta.push_back(0.8 * std::exp(-sig * a) * std::sin(wd * a) + 0.03 * unit(rng));
          da.push_back(ti > t_on ? 2.0 : 0.0);
        }
        const auto out = flighttest::condition_trace(
            Trace(t, {{"p", "deg/s", p}, {"beta", "deg", beta}, {"delta_a", "deg", da}}));
        measure::OscillationRatioOptions o;
        o.input_start_s = t_on;
        o.damping_ratio = 0.1;
        o.dutch_roll_period_s = 2 * kPi / wd;
        // noisy data (docs/measurements.md, "Noisy data"): detection smoothing T/12, a
        // least-squares parabola over +- T/6
        o.extrema.parabola_half_width_s = (2 * kPi / wd) / 6.0;
        o.extrema.smoothing_half_width_s = (2 * kPi / wd) / 12.0;
        const auto m = measure::measure_roll_rate_oscillation_ratio(out.trace, o);
        INFO("rate " << rate << " tau " << tau << " omega_d " << wd << " filtered "
                     << out.report.filtered << " fc " << out.report.filter_cutoff_hz << " "
                     << m.reason);
        REQUIRE(m.ok());
        CHECK(m.value == Approx(truth).margin(0.01));
        double pre = std::nan(""), pre_end = std::nan("");
        for (const auto& nv : m.provenance.parameters) {
          if (nv.first.rfind("pre_input_value_", 0) == 0) pre = nv.second;
          if (nv.first == "pre_input_window_end_s") pre_end = nv.second;
        }
        CHECK(std::abs(pre) < 0.01);  // the trim (0), 3 sigma / sqrt(n) of the window
        // from the data before the input, ending 1/fc before it when p was low-passed
        const bool p_filtered =
            out.trace.metadata().count("lowpass_channels") &&
            out.trace.metadata().at("lowpass_channels").find('p') != std::string::npos;
        const double guard = p_filtered ? std::max(0.5, 1.0 / out.report.filter_cutoff_hz) : 0.5;
        CHECK(pre_end <= t_on - guard + 1e-9);
      }
    }
  }
}

TEST_CASE("conditioned readings: the corner an ideal input edge leaves sets the margin",
          "[evaluation][conditioning]") {
  // Noise-free ideal pulse, filtered whatever the noise (threshold 0) with tau_R given: the
  // 36.8 % decay reading moves by about +0.35/M for M >= 5 (conditioning.hpp: the corner
  // rounded by 0.35 Delta / omega_c), within 1.5 points; the steady-state error of the mode
  // itself, r^4, is far smaller. At M = 3 it is worse than that leading-order term.
  for (double margin : {3.0, 5.0, 10.0, 20.0}) {
    for (double tau : {0.5, 2.0}) {
      const double t_on = 6.0, t_off = t_on + 5.0 * tau;
      const auto rec = pulse_record(100.0, tau, 1.0, 10.0, t_on, t_off, 60.0, 0.0, 0.0, 1);
      flighttest::ConditioningOptions o;
      o.noise_to_signal_threshold = 0.0;
      o.roll_mode_time_constant_s = tau;
      o.dutch_roll_frequency_rad_s = 0.1;  // slower than the roll mode: the roll sets fc
      o.cutoff_to_mode_ratio = margin;
      const auto out = flighttest::condition_trace(trace_of(rec), o);
      REQUIRE(out.report.filtered);
      const double bias = tau_reading(out.trace, t_off) / tau - 1.0;
      INFO("M " << margin << " tau " << tau << " bias " << bias);
      if (margin >= 5.0) {
        CHECK(bias == Approx(0.35 / margin).margin(0.015));
      } else {
        CHECK(bias > 0.35 / margin);
      }
    }
  }
}
