#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <string>

#include "fqcheck/core/error.hpp"
#include "fqcheck/flighttest/conditioning.hpp"

using namespace fqcheck;
using namespace fqcheck::flighttest;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Least-squares amplitude and phase (deg) of a sinusoid of known frequency over [i0, i1).
std::pair<double, double> fit_sinusoid(const std::vector<double>& t, const std::vector<double>& y,
                                       double w, std::size_t i0, std::size_t i1) {
  double ss = 0, cc = 0, sc = 0, ys = 0, yc = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    const double s = std::sin(w * t[i]), c = std::cos(w * t[i]);
    ss += s * s;
    cc += c * c;
    sc += s * c;
    ys += y[i] * s;
    yc += y[i] * c;
  }
  const double det = ss * cc - sc * sc;
  const double a = (ys * cc - yc * sc) / det;  // y ~ a sin + b cos
  const double b = (yc * ss - ys * sc) / det;
  return {std::hypot(a, b), std::atan2(b, a) * 180.0 / kPi};
}

std::vector<double> uniform_time(double dt, std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * dt;
  return t;
}
}  // namespace

TEST_CASE("conditioning: jittered sampling resampled to the median dt", "[flighttest][cond]") {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  const double dt = 0.01, w = 1.4;
  std::vector<double> t, beta;
  double now = 0.0;
  for (int i = 0; i < 3000; ++i) {
    t.push_back(now);
    beta.push_back(std::sin(w * now));
    now += dt * (1.0 + jitter(rng));
  }
  const Trace trace(t, {{"beta", "deg", beta}});
  ConditioningOptions o;
  o.lowpass = false;
  o.despike = false;
  const auto out = condition_trace(trace, o);
  const auto& rep = out.report;
  CHECK(rep.resampled);
  CHECK(rep.sampling.relative_jitter > 0.15);
  CHECK(rep.resampled_to_dt_s == Approx(dt).epsilon(0.02));
  CHECK(rep.sampling.gaps.empty());
  // Linear-interpolation error bound (w dt_max)^2 / 8 with dt_max = 1.2 dt.
  const double bound = std::pow(w * 1.2 * dt, 2) / 8.0;
  double worst = 0.0;
  const auto& tr = out.trace.time();
  const auto& br = out.trace.values("beta");
  for (std::size_t k = 0; k < tr.size(); ++k) {
    CHECK(tr[k] == Approx(tr[0] + k * rep.resampled_to_dt_s).margin(1e-9));
    worst = std::max(worst, std::abs(br[k] - std::sin(w * tr[k])));
  }
  CHECK(worst < bound);
  CHECK(worst > 0.0);
  // Uniform data is not resampled.
  const Trace uniform(uniform_time(dt, 100), {{"beta", "deg", std::vector<double>(100, 1.0)}});
  CHECK_FALSE(condition_trace(uniform, o).report.resampled);
}

TEST_CASE("conditioning: gaps are found - reported and never interpolated", "[flighttest][cond]") {
  std::vector<double> t;
  for (int i = 0; i <= 1000; ++i) {
    if (i > 400 && i < 450) continue;  // 0.5-s hole after t = 4.00 s
    t.push_back(i * 0.01);
  }
  std::vector<double> x(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) x[i] = t[i];
  const auto s = sampling_summary(t);
  REQUIRE(s.gaps.size() == 1);
  CHECK(s.gaps[0].start_s == Approx(4.00));
  CHECK(s.gaps[0].end_s == Approx(4.50));
  CHECK(s.median_dt_s == Approx(0.01));
  CHECK(window_has_gap(s.gaps, 3.0, 10.0));
  CHECK(window_has_gap(s.gaps, 4.2, 4.3));
  CHECK_FALSE(window_has_gap(s.gaps, 0.0, 3.99));
  CHECK_FALSE(window_has_gap(s.gaps, 4.5, 10.0));
  ConditioningOptions o;
  o.lowpass = false;
  const auto out = condition_trace(Trace(t, {{"beta", "deg", x}}), o);
  REQUIRE(out.report.sampling.gaps.size() == 1);
  CHECK(out.report.resampled);
  const auto& tr = out.trace.time();
  const auto& xr = out.trace.values("beta");
  std::size_t nan_count = 0;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const bool inside = tr[k] > 4.0 + 1e-9 && tr[k] < 4.5 - 1e-9;
    if (inside) {
      CHECK(std::isnan(xr[k]));
      ++nan_count;
    } else {
      CHECK(xr[k] == Approx(tr[k]).margin(1e-9));
    }
  }
  CHECK(nan_count == 49);
  // A larger factor accepts the hole as sampling.
  CHECK(sampling_summary(t, 100.0).gaps.empty());
}

TEST_CASE("conditioning: trim bias from the quiet data before the input", "[flighttest][cond]") {
  const double dt = 0.02;
  const auto t = uniform_time(dt, 1000);  // 20 s
  std::vector<double> beta(t.size()), phi(t.size()), da(t.size()), p(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double after = t[i] >= 6.0 ? t[i] - 6.0 : 0.0;
    da[i] = 0.3 + (t[i] >= 6.0 ? 5.0 : 0.0);       // trim 0.3 deg, step 5 deg at 6 s
    beta[i] = 0.7 + 0.2 * std::sin(1.3 * after);   // bias 0.7 deg
    p[i] = -0.4 + 3.0 * (1.0 - std::exp(-after));  // bias -0.4 deg/s
    phi[i] = 20.0;                                 // a state, never trimmed
  }
  const Trace trace(
      t, {{"beta", "deg", beta}, {"p", "deg/s", p}, {"phi", "deg", phi}, {"delta_a", "deg", da}});
  const auto w = initial_quiet_window(trace);
  REQUIRE(w);
  CHECK(w->end_s == Approx(6.0 - 0.5));
  CHECK(w->start_s == 0.0);
  ConditioningOptions o;
  o.lowpass = false;
  const auto out = condition_trace(trace, o);
  std::map<std::string, double> bias;
  for (const auto& b : out.report.biases) bias[b.channel] = b.bias;
  CHECK(bias.at("beta") == Approx(0.7).epsilon(1e-12));
  CHECK(bias.at("p") == Approx(-0.4).epsilon(1e-12));
  CHECK(bias.at("delta_a") == Approx(0.3).epsilon(1e-12));
  CHECK_FALSE(bias.contains("phi"));
  CHECK(out.trace.values("phi")[500] == 20.0);
  CHECK(out.trace.values("beta")[100] == Approx(0.0).margin(1e-12));
  CHECK(out.trace.values("delta_a")[900] == Approx(5.0).epsilon(1e-12));
  // No input: no quiet window, nothing removed, a note.
  const Trace still(t, {{"beta", "deg", beta}, {"delta_a", "deg", std::vector<double>(t.size())}});
  const auto none = condition_trace(still, o);
  CHECK(none.report.biases.empty());
  CHECK_FALSE(none.report.notes.empty());
}

TEST_CASE("conditioning: forward-backward Butterworth is zero phase", "[flighttest][cond]") {
  const double dt = 0.01, fc = 1.0;
  const auto t = uniform_time(dt, 6001);   // 60 s
  const std::size_t i0 = 1000, i1 = 5000;  // away from the ends
  // Forward-backward: |H|^2 of the analogue Butterworth 1/(1 + (W/Wc)^4) at the bilinear-warped
  // frequency W = tan(pi f dt) (pre-warped so that W/Wc = 1 at fc exactly).
  auto expected = [&](double f) {
    const double ratio = std::tan(kPi * f * dt) / std::tan(kPi * fc * dt);
    return 1.0 / (1.0 + std::pow(ratio, 4));
  };
  struct Row {
    double f_hz;
  };
  for (const Row row : {Row{0.2}, Row{0.25}, Row{1.0}, Row{3.0}}) {
    INFO("f = " << row.f_hz << " Hz");
    const double w = 2.0 * kPi * row.f_hz;
    std::vector<double> y(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) y[i] = std::sin(w * t[i] + 0.3);
    REQUIRE(lowpass_zero_phase(y, dt, fc));
    const auto [amp, phase] = fit_sinusoid(t, y, w, i0, i1);
    CHECK(amp == Approx(expected(row.f_hz)).epsilon(1e-3));
    CHECK(phase == Approx(0.3 * 180.0 / kPi).margin(1.0));
    if (row.f_hz <= 0.25) {
      CHECK(std::abs(amp - 1.0) < 0.01);  // the stated acceptance: amplitude within 1 %
    }
  }
  // Refuses when the cut-off is too close to Nyquist.
  std::vector<double> z(100, 1.0);
  CHECK_FALSE(lowpass_zero_phase(z, 0.1, 2.0));
  // A constant stays constant (steady-state initial conditions: no edge transient).
  std::vector<double> c(500, 3.25);
  REQUIRE(lowpass_zero_phase(c, dt, fc));
  for (double v : c) CHECK(v == Approx(3.25).epsilon(1e-12));
}

TEST_CASE("conditioning: Hampel filter removes spikes - keeps steps", "[flighttest][cond]") {
  const double dt = 0.01;
  const auto t = uniform_time(dt, 2000);
  std::vector<double> clean(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) clean[i] = 2.0 * std::sin(1.3 * t[i]);
  auto x = clean;
  const std::vector<std::size_t> spikes{100, 555, 556, 1200, 1999};
  for (auto i : spikes) x[i] += (i % 2 ? -4.0 : 6.0);
  const auto r = hampel_filter(x, t);
  CHECK(r.replaced == spikes.size());
  // Replaced by the window median: within 3 samples of slope (2.6 deg/s x 0.01 s) of clean.
  for (auto i : spikes) CHECK(x[i] == Approx(clean[i]).margin(3 * 2.6 * dt));
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (std::find(spikes.begin(), spikes.end(), i) == spikes.end()) CHECK(x[i] == clean[i]);
  }
  // A step and a 1-s pulse are not spikes.
  std::vector<double> u(t.size(), 0.0);
  for (std::size_t i = 500; i < t.size(); ++i) u[i] = 5.0;
  for (std::size_t i = 1000; i < 1100; ++i) u[i] = -5.0;
  const auto before = u;
  CHECK(hampel_filter(u, t).replaced == 0);
  CHECK(u == before);
  // NaN samples are skipped.
  std::vector<double> n{1.0, std::nan(""), 1.0, 50.0, 1.0, 1.0, std::nan("")};
  const auto rn = hampel_filter(n, uniform_time(dt, n.size()));
  CHECK(rn.replaced == 1);
  CHECK(n[3] == 1.0);
  CHECK(std::isnan(n[1]));
}

TEST_CASE("conditioning: Dutch-roll frequency estimate and the cut-off", "[flighttest][cond]") {
  const double dt = 0.01, wd = 1.3;
  const auto t = uniform_time(dt, 9001);  // 90 s
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<double> beta(t.size()), da(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double a = t[i] > 10.0 ? t[i] - 10.0 : 0.0;
    da[i] = t[i] > 10.0 ? 2.0 : 0.0;
    beta[i] = 0.05 * a + 1.5 * std::exp(-0.03 * a) * std::sin(wd * a);  // ramp + Dutch roll
  }
  const auto est = estimate_oscillation_frequency_rad_s(beta, dt);
  REQUIRE(est);
  CHECK(*est == Approx(wd).epsilon(0.02));
  auto noisy = beta;
  for (auto& v : noisy) v += noise(rng);
  // No roll-rate channel: no roll-mode estimate, the fallback tau_R 0.2 s (0.796 Hz) is
  // faster than the Dutch roll (0.207 Hz) and sets fc = 10 x 0.796 Hz.
  const auto out = condition_trace(Trace(t, {{"beta", "deg", noisy}, {"delta_a", "deg", da}}));
  CHECK(out.report.filtered);
  CHECK(out.report.dutch_roll_frequency_source == "estimated from beta (periodogram peak)");
  CHECK(out.report.dutch_roll_frequency_rad_s == Approx(wd).epsilon(0.02));
  CHECK(out.report.roll_mode_source.rfind("assumed", 0) == 0);
  CHECK(out.report.filter_cutoff_hz == Approx(10.0 / (2 * kPi * 0.2)));
  CHECK(out.report.cutoff_reason.find("roll-mode corner") != std::string::npos);
  CHECK(out.report.filtered_channels == std::vector<std::string>{"beta"});
  CHECK(out.trace.metadata().at("lowpass_channels") == "beta");
  CHECK(std::stod(out.trace.metadata().at("lowpass_cutoff_hz")) ==
        Approx(out.report.filter_cutoff_hz));
  // Flat or short data: no estimate.
  CHECK_FALSE(estimate_oscillation_frequency_rad_s(std::vector<double>(9001, 1.0), dt));
  CHECK_FALSE(estimate_oscillation_frequency_rad_s(std::vector<double>(100, 1.0), dt));
  // Given modes are used as they are; the faster one sets fc.
  ConditioningOptions o;
  o.dutch_roll_frequency_rad_s = 2.0;
  o.roll_mode_time_constant_s = 1.0;  // 1 rad/s: slower than the Dutch roll
  const auto given = condition_trace(Trace(t, {{"beta", "deg", noisy}}), o);
  CHECK(given.report.dutch_roll_frequency_source == "given");
  CHECK(given.report.roll_mode_source == "given");
  CHECK(given.report.filter_cutoff_hz == Approx(10.0 * 2.0 / (2 * kPi)));
  CHECK(given.report.cutoff_reason.find("Dutch-roll frequency") != std::string::npos);
  o.roll_mode_time_constant_s = 0.25;  // 4 rad/s: faster
  CHECK(condition_trace(Trace(t, {{"beta", "deg", noisy}}), o).report.filter_cutoff_hz ==
        Approx(10.0 * 4.0 / (2 * kPi)));
  o.cutoff_to_mode_ratio = 5.0;
  CHECK(condition_trace(Trace(t, {{"beta", "deg", noisy}}), o).report.filter_cutoff_hz ==
        Approx(5.0 * 4.0 / (2 * kPi)));
}

TEST_CASE("conditioning: Dutch-roll frequency from a 20-s record", "[flighttest][cond]") {
  // A doublet-like start, then a damped Dutch roll (zeta 0.1) with a spiral ramp, 20 s in
  // all, 20-100 Hz, omega_d 0.5-3 rad/s. The old rule (a record of 2 / 0.05 Hz = 40 s) gave
  // no estimate; the cut-off needs the frequency within its margin, 10 % is asked here.
  for (double rate : {20.0, 50.0, 100.0}) {
    for (double wd : {0.5, 0.8, 1.5, 3.0}) {
      const double dt = 1.0 / rate, sig = 0.1 * wd;
      const auto t = uniform_time(dt, static_cast<std::size_t>(20.0 * rate) + 1);
      std::vector<double> beta(t.size());
      for (std::size_t i = 0; i < t.size(); ++i) {
        const double a = t[i] > 1.0 ? t[i] - 1.0 : 0.0;
        beta[i] = 0.02 * a + 2.0 * std::exp(-sig * a) * std::sin(wd * a);
      }
      const auto est = estimate_oscillation_frequency_rad_s(beta, dt);
      INFO("rate " << rate << " omega_d " << wd);
      REQUIRE(est);
      CHECK(*est == Approx(wd).epsilon(0.10));
    }
  }
  // 1.5 cycles are needed: 0.3 rad/s (T = 21 s) in a 20-s record is not estimated.
  const auto t = uniform_time(0.05, 401);
  std::vector<double> slow(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) slow[i] = std::sin(0.3 * t[i]);
  CHECK_FALSE(estimate_oscillation_frequency_rad_s(slow, 0.05));
}

TEST_CASE("conditioning: the cut-off margin bounds the error on a mode", "[flighttest][cond]") {
  // A mode e^{s t} through the forward-backward filter comes out as H(s) e^{s t},
  // H(s) = 1/(1 + (s/omega_c)^4): |H - 1| <= r^4/(1 - r^4), r = |s|/omega_c (the header's
  // bound; 1e-4 at the default M = 10). Damped sinusoids and a decaying exponential at
  // r = 1/10 and 1/5, far from the record ends: the filtered signal against the analytic
  // H(s) e^{s t} (complex arithmetic) and against the bound.
  struct Row {
    double sigma, omega, margin;
  };
  for (const Row row : {Row{-0.1, 1.4, 10.0}, Row{-0.5, 3.0, 10.0}, Row{-2.0, 0.0, 10.0},
                        Row{-0.1, 1.4, 5.0}, Row{-5.0, 0.0, 5.0}}) {
    const double dt = 0.005;
    const std::complex<double> s(row.sigma, row.omega);
    const double wc = row.margin * std::abs(s);
    const auto t = uniform_time(dt, 4001);  // 20 s, time from the middle
    std::vector<double> y(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) y[i] = std::exp(s * (t[i] - 10.0)).real();
    const auto x = y;
    REQUIRE(lowpass_zero_phase(y, dt, wc / (2 * kPi)));
    const std::complex<double> h = 1.0 / (1.0 + std::pow(s / wc, 4));
    const double r4 = std::pow(1.0 / row.margin, 4);
    double worst = 0.0, worst_model = 0.0;
    for (std::size_t i = 1000; i <= 3000; ++i) {  // 5 s from either end
      const double e = std::exp(s * (t[i] - 10.0)).real();
      const double env = std::abs(std::exp(s * (t[i] - 10.0)));
      worst = std::max(worst, std::abs(y[i] - x[i]) / env);
      worst_model =
          std::max(worst_model, std::abs(y[i] - (h * std::exp(s * (t[i] - 10.0))).real()) / env);
      (void)e;
    }
    INFO("s = " << row.sigma << " + j " << row.omega << ", M = " << row.margin);
    CHECK(worst <= r4 / (1.0 - r4) * 1.01);
    CHECK(worst_model < 0.05 * r4);  // the filter is H(s) on the mode (bilinear warping aside)
  }
}

TEST_CASE("conditioning: noise decides whether a channel is filtered", "[flighttest][cond]") {
  // White noise of sigma on a 2-deg sinusoid: the fourth-difference estimate recovers sigma
  // (within 10 %, 6000 samples) and the channel is filtered only above 1e-3 x amplitude.
  const double dt = 0.01;
  const auto t = uniform_time(dt, 6001);
  struct Row {
    double sigma;
    bool filtered;
  };
  for (const Row row : {Row{0.0, false}, Row{0.0005, false}, Row{0.01, true}, Row{0.1, true}}) {
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::vector<double> beta(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      beta[i] = 2.0 * std::sin(1.3 * t[i]) + row.sigma * noise(rng);
    }
    const double est = estimate_noise_sigma(beta);
    INFO("sigma " << row.sigma << " estimate " << est);
    if (row.sigma > 0.0) {
      CHECK(est == Approx(row.sigma).epsilon(0.10));
    } else {
      CHECK(est < 1e-6);  // (1.3 x 0.01)^4 x 2 / sqrt 70: the sinusoid's own share
    }
    ConditioningOptions o;
    o.dutch_roll_frequency_rad_s = 1.3;
    o.roll_mode_time_constant_s = 1.0;
    const auto out = condition_trace(Trace(t, {{"beta", "deg", beta}}), o);
    REQUIRE(out.report.channel_noise.size() == 1);
    const auto& cn = out.report.channel_noise.front();
    CHECK(cn.channel == "beta");
    CHECK(cn.amplitude == Approx(2.0).margin(0.02 + 3.0 * row.sigma));  // the noisy range
    CHECK(cn.filtered == row.filtered);
    CHECK(out.report.filtered == row.filtered);
    CHECK(cn.reason.find(row.filtered ? "low-passed" : "not filtered") != std::string::npos);
  }
}

TEST_CASE("conditioning: roll-mode time constant from the roll equation", "[flighttest][cond]") {
  // p-dot = -p / tau + L_beta beta + L_da delta_a with a Dutch-roll sideslip driving p
  // (coupling), an aileron doublet and a pulse; integrated exactly per sample (beta and the
  // aileron piecewise constant over a 1-ms substep): the fit returns tau within 3 % at
  // 100 Hz and 12 % at 20 Hz (the inputs' edges fall between samples; the cut-off's margin
  // absorbs 30 %).
  for (double tau : {0.2, 0.5, 1.0, 2.0}) {
    for (double rate : {20.0, 100.0}) {
      const double dt = 1.0 / rate, h = 0.001;
      const auto t = uniform_time(dt, static_cast<std::size_t>(30.0 * rate) + 1);
      std::vector<double> p(t.size()), beta(t.size()), da(t.size());
      auto beta_of = [](double x) {
        return x > 3.0 ? 1.0 * std::exp(-0.1 * (x - 3.0)) * std::sin(1.5 * (x - 3.0)) : 0.0;
      };
      auto da_of = [](double x) {
        return (x > 3.0 && x <= 4.0)     ? 3.0
               : (x > 4.0 && x <= 5.0)   ? -3.0
               : (x > 12.0 && x <= 14.0) ? 4.0
                                         : 0.0;
      };
      double state = 0.0, now = 0.0;
      for (std::size_t i = 0; i < t.size(); ++i) {
        while (now < t[i] - 1e-12) {
          const double u = 2.0 * beta_of(now + 0.5 * h) + 1.5 * da_of(now + 0.5 * h);
          const double a = std::exp(-h / tau);
          state = a * state + (1.0 - a) * tau * u;
          now += h;
        }
        p[i] = state;
        beta[i] = beta_of(t[i]);
        da[i] = da_of(t[i]);
      }
      const auto est = estimate_roll_mode_time_constant_s(
          Trace(t, {{"p", "deg/s", p}, {"beta", "deg", beta}, {"delta_a", "deg", da}}));
      INFO("tau " << tau << " rate " << rate);
      REQUIRE(est);
      CHECK(*est == Approx(tau).epsilon(rate >= 100.0 ? 0.03 : 0.12));
    }
  }
  // No roll excitation (p is noise only), or no p: no estimate.
  const auto t = uniform_time(0.01, 3001);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<double> p(t.size());
  for (auto& v : p) v = noise(rng);
  CHECK_FALSE(estimate_roll_mode_time_constant_s(Trace(t, {{"p", "deg/s", p}})));
  CHECK_FALSE(estimate_roll_mode_time_constant_s(Trace(t, {{"beta", "deg", p}})));
}

TEST_CASE("conditioning: bad data never throws", "[flighttest][cond]") {
  CHECK_NOTHROW(condition_trace(Trace()));
  CHECK_FALSE(condition_trace(Trace()).report.notes.empty());
  const Trace one({0.0}, {{"beta", "deg", {1.0}}});
  CHECK(condition_trace(one).trace.values("beta") == std::vector<double>{1.0});
  const Trace backwards({0.0, 1.0, 0.5}, {{"beta", "deg", {1.0, 2.0, 3.0}}});
  const auto b = condition_trace(backwards);
  CHECK_FALSE(b.report.notes.empty());
  CHECK(b.trace.values("beta") == std::vector<double>{1.0, 2.0, 3.0});
  std::vector<double> nan_time{0.0, std::nan(""), 2.0};
  CHECK_NOTHROW(condition_trace(Trace(nan_time, {{"beta", "deg", {1.0, 2.0, 3.0}}})));
  const auto s = sampling_summary({});
  CHECK(std::isnan(s.median_dt_s));
}

TEST_CASE("conditioning: absurd time stamps are refused before anything is allocated",
          "[flighttest][cond][budget]") {
  // Five 0.01-s steps and a last stamp far away: the resampling grid would be span / 0.01 s.
  // Before the budget, 1e4 s took 21 s and 1.15 GB, 1e12 s ended in std::bad_alloc; a
  // non-finite span or a subnormal dt was a float-to-integer overflow.
  constexpr double kSub = std::numeric_limits<double>::denorm_min();
  struct Row {
    const char* what;
    std::vector<double> time;
    const char* message;  // part of the error text
  };
  const std::vector<Row> rows{
      {"last stamp 1e4 s",
       {0.0, 0.01, 0.02, 0.03, 0.04, 1e4},
       "resampling 6 samples spanning 10000 s at the median spacing 0.01 s would need 1e+06 "
       "samples; the limit is 1e+05 (ConditioningOptions::max_samples)"},
      {"last stamp 1e6 s", {0.0, 0.01, 0.02, 0.03, 0.04, 1e6}, "would need 1e+08 samples"},
      {"last stamp 1e12 s",
       {0.0, 0.01, 0.02, 0.03, 0.04, 1e12},
       "resampling 6 samples spanning 1e+12 s at the median spacing 0.01 s would need 1e+14 "
       "samples"},
      {"infinite span", {-1e308, 0.0, 0.01, 0.02, 0.03, 1e308}, "the span inf s is not a finite"},
      {"subnormal dt, uniform",
       {0.0, kSub, 2 * kSub, 3 * kSub, 4 * kSub, 5 * kSub},
       "the median spacing 4.94066e-324 s is subnormal"},
      {"subnormal dt with a gap",
       {0.0, kSub, 2 * kSub, 3 * kSub, 4 * kSub, 1.0},
       "the median spacing 4.94066e-324 s is subnormal"},
  };
  ConditioningOptions o;
  o.max_samples = 1e5;  // the default (5e7) would refuse 1e4 s too, but only just
  for (const auto& row : rows) {
    INFO(row.what);
    const Trace trace(row.time, {{"beta", "deg", {0, 1, 0, -1, 0, 1}}},
                      {{"source", "flight_17.csv"}});
    try {
      (void)condition_trace(trace, o);
      FAIL("not refused");
    } catch (const InputError& e) {
      CHECK(e.where().file == "flight_17.csv");
      CHECK(e.where().key == "time");
      CHECK_THAT(e.what(), Catch::StartsWith("flight_17.csv: time: "));
      CHECK_THAT(e.message(), Catch::Contains(row.message));
    }
    // Refused before allocating (the old code took 21 s for 1e4 s or never returned); no
    // wall-clock bound here, the CTest timeout catches a relapse.
  }
  // The default budget: 5e7 samples; the 1e4-s file (1e6 samples) is then accepted...
  const Trace wide({0.0, 0.01, 0.02, 0.03, 0.04, 1e4}, {{"beta", "deg", {0, 1, 0, -1, 0, 1}}});
  const auto ok = condition_trace(wide);
  CHECK(ok.report.resampled);
  CHECK(ok.trace.size() == 1000001);
  // ... and 1e6 s (1e8 samples) is not; without "source" metadata the error has no file.
  const Trace wider({0.0, 0.01, 0.02, 0.03, 0.04, 1e6}, {{"beta", "deg", {0, 1, 0, -1, 0, 1}}});
  try {
    (void)condition_trace(wider);
    FAIL("not refused");
  } catch (const InputError& e) {
    CHECK(e.where().file.empty());
    CHECK_THAT(e.message(),
               Catch::EndsWith("the limit is 5e+07 (ConditioningOptions::max_samples)"));
  }
  // resample_uniform applies the same budget.
  CHECK_THROWS_AS(resample_uniform(wider, 0.01, {}), InputError);
  CHECK_THROWS_AS(resample_uniform(wide, 0.01, {}, 1e5), InputError);
  CHECK(resample_uniform(wide, 1.0, {}, 1e5).size() == 10001);
  // The count itself, at the edge of the budget.
  CHECK(resampled_sample_count(0.0, 1.0, 0.01, 2, 101, "") == 101);
  CHECK_THROWS_AS(resampled_sample_count(0.0, 1.0, 0.01, 2, 100, ""), InputError);
  CHECK_THROWS_WITH(resampled_sample_count(0.0, 1.0, std::nan(""), 2, 100, "f.csv"),
                    Catch::Contains("the median spacing nan s is not finite"));
  // A requested spacing is named as such.
  ConditioningOptions fine;
  fine.resample_dt_s = 1e-6;
  CHECK_THROWS_WITH(condition_trace(wide, fine),
                    Catch::Contains("at the requested spacing 1e-06 s would need 1e+10 samples"));
}

TEST_CASE("conditioning: the resampling budget and dt options are validated",
          "[flighttest][cond][budget]") {
  const Trace trace({0.0, 0.01, 0.02, 0.03}, {{"beta", "deg", {0, 1, 0, -1}}});
  for (const double bad :
       {0.0, 1.0, -5.0, std::nan(""), std::numeric_limits<double>::infinity(), 1e300}) {
    INFO(bad);
    ConditioningOptions o;
    o.max_samples = bad;
    CHECK_THROWS_AS(condition_trace(trace, o), std::invalid_argument);
  }
  for (const double bad : {0.0, -0.01, std::nan(""), std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::denorm_min()}) {
    INFO(bad);
    ConditioningOptions o;
    o.resample_dt_s = bad;
    CHECK_THROWS_AS(condition_trace(trace, o), std::invalid_argument);
  }
  ConditioningOptions o;
  o.max_samples = 2.0;  // the smallest budget: still conditions a trace needing no resampling
  CHECK_NOTHROW(condition_trace(trace, o));
}

TEST_CASE("conditioning: tiny dt or cut-off never overflows a sample count",
          "[flighttest][cond][budget]") {
  // Block length 0.2 / dt and filter padding 3 / (fc dt) are checked in floating point.
  std::vector<double> x(1000, 0.0);
  x[500] = 1.0;
  CHECK_FALSE(estimate_oscillation_frequency_rad_s(x, std::numeric_limits<double>::denorm_min()));
  CHECK_FALSE(estimate_oscillation_frequency_rad_s(x, 1e-300));
  const auto before = x;
  CHECK(lowpass_zero_phase(x, 0.01, 1e-300));  // padding 3e302 samples: run left as it is
  CHECK(x == before);
}
