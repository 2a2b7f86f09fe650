#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "fqcheck/measure/dutch_roll.hpp"
#include "fqcheck/measure/preconditions.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;
using test::kPi;

TEST_CASE("TPR relation reproduces the reference table", "[dutch_roll]") {
  // measurement-methods.md 1.1 table and inverse thresholds
  const std::vector<std::pair<double, double>> table = {
      {0.9, 0.0335}, {0.75, 0.0912}, {0.5, 0.2155}, {0.25, 0.4037},
      {0.1, 0.5912}, {0.05, 0.6901}, {0.01, 0.8261}};
  for (auto [tpr, zeta] : table) {
    CHECK(damping_ratio_from_transient_peak_ratio(tpr) == Approx(zeta).margin(1e-4));
  }
  const std::vector<std::pair<double, double>> inverse = {
      {0.02, 0.9391}, {0.08, 0.7771}, {0.19, 0.5445}, {0.2, 0.5266}, {0.4, 0.2538}};
  for (auto [zeta, tpr] : inverse) {
    CHECK(transient_peak_ratio_from_damping_ratio(zeta) == Approx(tpr).margin(1e-4));
  }
  CHECK(std::isnan(damping_ratio_from_transient_peak_ratio(0.0)));
  CHECK(std::isnan(damping_ratio_from_transient_peak_ratio(-1.0)));
}

TEST_CASE("damped sinusoids: zeta within 1 % - omega_n within 0.5 %", "[dutch_roll]") {
  for (double zeta : {0.02, 0.05, 0.1, 0.2, 0.4, 0.7}) {
    for (double wn : {0.3, 1.0, 3.0}) {
      for (double rate : {20.0, 50.0, 200.0}) {
        const double wd = wn * std::sqrt(1 - zeta * zeta);
        const double period = 2 * kPi / wd;
        const double decay_to_5pct = std::log(20.0) / (zeta * wn);
        const double duration = std::min(8 * period, decay_to_5pct + period);
        auto tr = test::make_trace(0, std::max(duration, 1.6 * period), rate,
                                   {{"beta", "deg", test::damped_cosine(zeta, wn, 2.0, 0.7)}});
        DutchRollOptions o;
        o.min_peak_fraction = 0.01;
        auto r = measure_dutch_roll(tr, o);
        INFO("zeta " << zeta << " wn " << wn << " rate " << rate << " " << r.damping_ratio.reason);
        REQUIRE(r.damping_ratio.ok());
        CHECK(r.damping_ratio.value == Approx(zeta).epsilon(0.01));
        CHECK(r.natural_frequency.value == Approx(wn).epsilon(0.005));
        CHECK(r.damping_frequency_product.value == Approx(zeta * wn).epsilon(0.012));
        CHECK(r.period.value == Approx(period).epsilon(0.005));
        CHECK(r.damping_ratio.unit == "1");
        CHECK(r.natural_frequency.unit == "rad/s");
      }
    }
  }
}

TEST_CASE("growing oscillation gives negative damping", "[dutch_roll]") {
  for (double zeta : {-0.0044, -0.02, -0.1}) {
    auto tr =
        test::make_trace(0, 40, 50, {{"beta", "deg", test::damped_cosine(zeta, 1.02, 0.1, 1.0)}});
    auto r = measure_dutch_roll(tr, {});
    INFO(r.damping_ratio.reason);
    REQUIRE(r.damping_ratio.ok());
    CHECK(r.damping_ratio.value == Approx(zeta).epsilon(0.01));
    CHECK(r.natural_frequency.value == Approx(1.02).epsilon(0.005));
    CHECK(r.damping_frequency_product.value < 0);
  }
}

TEST_CASE("extrema before the input end are discounted", "[dutch_roll]") {
  // A large forced swing before 2 s, then the free mode: only the free mode counts.
  auto free = test::damped_cosine(0.1, 1.0, 1.0, 0.0, 2.0);
  auto f = [&](double t) { return t < 2.0 ? 5.0 * std::sin(kPi * t) : free(t); };
  auto tr = test::make_trace(0, 30, 100, {{"beta", "deg", f}});
  DutchRollOptions o;
  o.input_end_s = 2.0;
  auto r = measure_dutch_roll(tr, o);
  REQUIRE(r.damping_ratio.ok());
  CHECK(r.damping_ratio.value == Approx(0.1).epsilon(0.01));
  for (const auto& p : r.damping_ratio.provenance.points) CHECK(p.time_s > 2.0);
}

namespace {
// Independent extremum count: sign changes of the sample difference, no hysteresis.
std::vector<std::pair<double, double>> brute_extrema(const std::function<double(double)>& f,
                                                     double t0, double t1, double dt) {
  std::vector<std::pair<double, double>> out;
  for (double t = t0 + dt; t < t1 - dt; t += dt) {
    const double a = f(t - dt), b = f(t), c = f(t + dt);
    if ((b > a && b >= c) || (b < a && b <= c)) out.emplace_back(t, b);
  }
  return out;
}
}  // namespace

TEST_CASE("two modes: every pair listed - reported values are the minimum over pairs",
          "[dutch_roll]") {
  auto m1 = test::damped_cosine(0.12, 1.0, 1.0, 0.3);
  auto m2 = test::damped_cosine(0.05, 1.35, 0.35, 1.1);
  auto f = [&](double t) { return m1(t) + m2(t); };
  auto tr = test::make_trace(0, 30, 100, {{"beta", "deg", f}});
  DutchRollOptions o;
  o.min_peak_fraction = 0.05;
  auto r = measure_dutch_roll(tr, o);
  REQUIRE(r.damping_ratio.ok());
  const auto& tables = r.damping_ratio.provenance.tables;
  REQUIRE(tables.size() == 1);
  const auto& rows = tables[0].rows;
  // independent count of the alternating run above 5 % of the largest extremum
  auto ex = brute_extrema(f, 0, 30, 0.001);
  double emax = 0;
  for (auto& e : ex) emax = std::max(emax, std::abs(e.second));
  std::size_t run = 0;
  for (std::size_t i = 0; i < ex.size(); ++i) {
    if (std::abs(ex[i].second) < 0.05 * emax) break;
    if (i > 0 && ex[i].second * ex[i - 1].second >= 0) break;
    ++run;
  }
  CHECK(rows.size() == run - 1);
  double zmin = 1e9, wmin = 1e9, pmin = 1e9, zmax = -1e9;
  for (const auto& row : rows) {
    zmin = std::min(zmin, row[7]);
    zmax = std::max(zmax, row[7]);
    wmin = std::min(wmin, row[10]);
    pmin = std::min(pmin, row[11]);
  }
  CHECK(zmax - zmin > 0.02);  // the pairs really differ (beating)
  CHECK(r.damping_ratio.value == zmin);
  CHECK(r.natural_frequency.value == wmin);
  CHECK(r.damping_frequency_product.value == pmin);
}

TEST_CASE("noisy damped sinusoid: zeta within 5 % - omega_n within 2 %", "[dutch_roll]") {
  // White Gaussian noise, sigma = 1 % of the first peak, 50 Hz, T = 6.3 s. Smoothing used
  // (documented in docs/measurements.md): detection on a +-0.5 s (T/12) moving average,
  // least-squares parabola over +-1.0 s (T/6), ripple threshold 10 %, peaks down to 50 % of
  // the largest (the least-favourable rule takes the minimum over pairs, so every pair must
  // be good to 5 %: the small late peaks are excluded).
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}) {
    for (double zeta : {0.05, 0.1, 0.2}) {
      std::mt19937 gen(seed);
      std::normal_distribution<double> noise(0.0, 0.01);
      auto clean = test::damped_cosine(zeta, 1.0, 1.0, 0.5);
      std::vector<double> t, v;
      for (int i = 0; i <= 50 * 40; ++i) {
        t.push_back(i / 50.0);
        v.push_back(clean(t.back()) + noise(gen));
      }
      Trace tr(t, {Channel{"beta", "deg", v}});
      DutchRollOptions o;
      o.extrema.smoothing_half_width_s = 0.5;
      o.extrema.parabola_half_width_s = 1.0;
      o.extrema.ripple_fraction = 0.1;
      o.min_peak_fraction = 0.5;
      auto r = measure_dutch_roll(tr, o);
      INFO("seed " << seed << " zeta " << zeta << " " << r.damping_ratio.reason);
      REQUIRE(r.damping_ratio.ok());
      CHECK(r.damping_ratio.value == Approx(zeta).epsilon(0.05));
      CHECK(r.natural_frequency.value == Approx(1.0).epsilon(0.02));
    }
  }
}

TEST_CASE("dutch roll failure paths", "[dutch_roll]") {
  SECTION("flat signal") {
    auto tr = test::make_trace(0, 10, 10, {{"beta", "deg", [](double) { return 0.3; }}});
    auto r = measure_dutch_roll(tr, {});
    CHECK_FALSE(r.damping_ratio.ok());
    CHECK(reason_code(r.damping_ratio.reason) == reason::no_oscillation);
    CHECK(std::isnan(r.natural_frequency.value));
  }
  SECTION("single extremum") {
    auto tr =
        test::make_trace(0, 10, 10, {{"beta", "deg", [](double t) { return std::sin(0.3 * t); }}});
    auto r = measure_dutch_roll(tr, {});
    CHECK(reason_code(r.damping_ratio.reason) == reason::too_few_extrema);
  }
  SECTION("missing channel and wrong unit") {
    auto tr = test::make_trace(0, 10, 10, {{"ay", "ft/s^2", [](double t) { return std::sin(t); }}});
    CHECK(reason_code(measure_dutch_roll(tr, {}).period.reason) == reason::missing_channel);
    DutchRollOptions o;
    o.channel = "ay";
    CHECK(reason_code(measure_dutch_roll(tr, o).period.reason) == reason::wrong_unit_dimension);
  }
  SECTION("clipped") {
    auto f = [](double t) { return std::clamp(std::exp(-0.05 * t) * std::sin(t), -0.6, 0.6); };
    auto tr = test::make_trace(0, 30, 20, {{"beta", "deg", f}});
    CHECK(reason_code(measure_dutch_roll(tr, {}).damping_ratio.reason) == reason::clipped);
  }
  SECTION("input end after the record") {
    auto tr = test::make_trace(0, 10, 10, {{"beta", "deg", [](double t) { return std::sin(t); }}});
    DutchRollOptions o;
    o.input_end_s = 20;
    CHECK(reason_code(measure_dutch_roll(tr, o).damping_ratio.reason) ==
          reason::window_outside_record);
  }
  SECTION("rate channel in rad/s is converted") {
    auto tr =
        test::make_trace(0, 40, 50, {{"p", "rad/s", test::damped_cosine(0.1, 1.0, 0.01, 0.4)}});
    DutchRollOptions o;
    o.channel = "p";
    auto r = measure_dutch_roll(tr, o);
    REQUIRE(r.damping_ratio.ok());
    CHECK(r.damping_ratio.value == Approx(0.1).epsilon(0.01));
    CHECK(r.damping_ratio.provenance.tables[0].columns[3] == "dx1_deg/s");
  }
}

TEST_CASE("peak-to-peak swings cancel a slowly varying offset that biases eq 3-1", "[dutch_roll]") {
  // x = e^{-sigma t} cos(omega_d t) + offset e^{-t/100}: the spiral-like residue of a
  // fourth-order response. Half-cycle deviations about zero alternate in error; the swings
  // do not (to first order in the offset's slope).
  const double zeta = 0.02, wn = 0.9;
  auto osc = test::damped_cosine(zeta, wn, 1.0, 1.0);
  auto f = [&](double t) { return osc(t) + 0.05 * std::exp(-t / 107.0); };
  auto tr = test::make_trace(0, 40, 100, {{"beta", "deg", f}});
  DutchRollOptions o;
  o.input_end_s = 0.5;
  const auto about_zero = measure_dutch_roll(tr, o);
  o.amplitude = TprAmplitude::peak_to_peak_swing;
  const auto swings = measure_dutch_roll(tr, o);
  REQUIRE(about_zero.damping_ratio.ok());
  REQUIRE(swings.damping_ratio.ok());
  const double error_about_zero = std::abs(about_zero.damping_ratio.value - zeta);
  const double error_swings = std::abs(swings.damping_ratio.value - zeta);
  CHECK(error_about_zero > 0.3 * zeta);  // strongly biased (least favourable pair)
  CHECK(error_swings < 0.05 * zeta);
  CHECK(error_swings < error_about_zero / 5.0);
  CHECK(swings.natural_frequency.value == Approx(wn).epsilon(0.005));
  // One pair fewer than extrema - 1: each pair needs three extrema.
  CHECK(swings.damping_ratio.provenance.tables.front().rows.size() + 1 ==
        about_zero.damping_ratio.provenance.tables.front().rows.size());
}
