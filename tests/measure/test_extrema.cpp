#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "fqcheck/measure/extrema.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;
using fqcheck::measure::test::kPi;

namespace {
Signal sig(const Trace& t, const char* ch = "x") {
  return *prepare_signal(t, ch, {Dimension::angle, Dimension::angular_rate}).signal;
}
}  // namespace

TEST_CASE("parabolic refinement is exact for a parabola - uneven spacing too", "[extrema]") {
  auto f = [](double t) { return 3 - 2 * (t - 1.234) * (t - 1.234); };
  for (std::vector<double> ts : {std::vector<double>{0, 0.5, 1.0, 1.5, 2.0, 2.5},
                                 std::vector<double>{0, 0.4, 1.1, 1.9, 2.2, 3}}) {
    std::vector<double> v;
    for (double t : ts) v.push_back(f(t));
    auto s = sig(Trace(ts, {Channel{"x", "deg", v}}));
    auto r = find_extrema(s, 0.0, -1, 10);
    REQUIRE(r.extrema.size() == 1);
    CHECK(r.extrema[0].kind == ExtremumKind::peak);
    CHECK(r.extrema[0].refined);
    CHECK(r.extrema[0].time_s == Approx(1.234));
    CHECK(r.extrema[0].value == Approx(3.0));
    CHECK(r.extrema[0].deviation == Approx(3.0));
  }
}

TEST_CASE("alternation - ripple rule - window discounting", "[extrema]") {
  // sine with a small ripple: only the big extrema survive
  auto f = [](double t) { return std::sin(t) + 0.01 * std::sin(23 * t); };
  auto s = sig(test::make_trace(0, 20, 100, {{"x", "deg", f}}));
  auto r = find_extrema(s, 0.0, 0.0, 20.0);
  REQUIRE(r.extrema.size() == 6);  // peaks near pi/2 + 2k pi, valleys near 3 pi/2 + 2k pi
  for (std::size_t i = 0; i < r.extrema.size(); ++i) {
    CHECK(r.extrema[i].kind == (i % 2 == 0 ? ExtremumKind::peak : ExtremumKind::valley));
    // the ripple's slope (0.23) moves the true extrema of the sum by up to 0.23 rad
    CHECK(r.extrema[i].time_s == Approx(3.14159265 / 2 * (2 * i + 1)).margin(0.25));
    CHECK(std::abs(r.extrema[i].value) == Approx(1.0).margin(0.04));
  }
  // without the ripple rule the wiggles appear
  ExtremumOptions none;
  none.ripple_fraction = 0.0;
  CHECK(find_extrema(s, 0.0, 0.0, 20.0, none).extrema.size() > 10);
  // extrema at or before from_s are discounted
  auto late = find_extrema(s, 0.0, 3.14159265 / 2, 20.0);
  REQUIRE_FALSE(late.extrema.empty());
  CHECK(late.extrema[0].kind == ExtremumKind::valley);
}

TEST_CASE("the published Cruise 2 roll-rate dip at 2.8 s is ignored", "[extrema]") {
  auto tr = test::published_column("mc135_cruise2_aileron_step_1deg.csv", "p_deg_s", "p", "deg/s");
  auto s = sig(tr, "p");
  auto r = find_extrema(s, 0.0, 0.0, s.end_s());
  REQUIRE(r.extrema.size() >= 2);
  CHECK(r.extrema[0].kind == ExtremumKind::peak);
  CHECK(r.extrema[0].time_s == Approx(2.6).margin(0.15));
  CHECK(r.extrema[1].kind == ExtremumKind::valley);
  CHECK(r.extrema[1].time_s > 5.0);  // the first minimum, not the 2.8-s dip
  CHECK(r.extrema[1].value == Approx(0.61).epsilon(0.01));
}

TEST_CASE("clipped - flat and short signals", "[extrema]") {
  auto clip = sig(test::make_trace(
      0, 10, 20, {{"x", "deg", [](double t) { return std::min(std::sin(t), 0.8); }}}));
  auto r = find_extrema(clip, 0.0, 0.0, 10.0);
  REQUIRE_FALSE(r.extrema.empty());
  CHECK(r.extrema[0].clipped);
  auto flat = sig(test::make_trace(0, 10, 20, {{"x", "deg", [](double) { return 2.0; }}}));
  CHECK(find_extrema(flat, 2.0, 0.0, 10.0).extrema.empty());
  CHECK(find_extrema(flat, 0.0, 0.0, 10.0).extrema.empty());
  CHECK(find_extrema(clip, 0.0, 5.0, 5.05).extrema.empty());
  CHECK(find_extrema(clip, std::nan(""), 0.0, 10.0).extrema.empty());
}

TEST_CASE("local least-squares extremum fit: vertex and its noise", "[extrema][noise]") {
  // cos(w (t - t0)) sampled at 50 Hz, fitted over +- T/8 (a = w T/8 = pi/4): the continuous
  // least-squares parabola of cos x on [-a, a] has its vertex at x = 0 with the value
  // 1 - a^4/280 (projection of the x^4/24 term onto {1, x^2}).
  const double w = 1.3, t0 = 4.321, period = 2.0 * kPi / w;
  const double a = kPi / 4.0;
  std::vector<double> t, v;
  for (int i = 0; i <= 500; ++i) {
    t.push_back(0.02 * i);
    v.push_back(std::cos(w * (t.back() - t0)));
  }
  const Signal clean{"beta", "deg", Dimension::angle, t, v};
  const auto f = fit_extremum_locally(clean, t0 + 0.3, period / 8.0, ExtremumKind::peak);
  REQUIRE(f.ok);
  CHECK(f.time_s == Approx(t0).margin(1e-6));
  CHECK(f.value == Approx(1.0 - std::pow(a, 4) / 280.0).margin(2e-4));
  CHECK(f.curvature == Approx(-w * w).epsilon(0.05));
  CHECK_FALSE(fit_extremum_locally(clean, t0, period / 8.0, ExtremumKind::valley).ok);
  // White noise of 0.02: the scatter of the fitted value and time over seeds matches
  // sigma sqrt(value_variance_factor) and sigma sqrt(time_variance_factor) within 15 %.
  const double sigma = 0.02;
  double s_value = 0.0, s_time = 0.0, m_value = 0.0, m_time = 0.0;
  const int seeds = 400;
  std::vector<double> values, times;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::normal_distribution<double> noise(0.0, sigma);
    auto noisy = clean;
    for (auto& x : noisy.values) x += noise(rng);
    const auto g = fit_extremum_locally(noisy, t0 + 0.1, period / 8.0, ExtremumKind::peak);
    REQUIRE(g.ok);
    values.push_back(g.value);
    times.push_back(g.time_s);
  }
  for (int k = 0; k < seeds; ++k) m_value += values[k] / seeds, m_time += times[k] / seeds;
  for (int k = 0; k < seeds; ++k) {
    s_value += (values[k] - m_value) * (values[k] - m_value) / (seeds - 1);
    s_time += (times[k] - m_time) * (times[k] - m_time) / (seeds - 1);
  }
  CHECK(std::sqrt(s_value) == Approx(sigma * std::sqrt(f.value_variance_factor)).epsilon(0.15));
  CHECK(std::sqrt(s_time) == Approx(sigma * std::sqrt(f.time_variance_factor)).epsilon(0.15));
  CHECK(m_time == Approx(t0).margin(3.0 * std::sqrt(s_time / seeds) + 1e-4));
}
