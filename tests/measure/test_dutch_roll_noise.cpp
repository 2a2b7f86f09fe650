// Noise-aware Dutch-roll reading (DutchRollOptions::noise_aware) against analytic truth:
// x(t) = A e^{-zeta omega_n t} sin(omega_d t) after the input end (t = 0), on a trim offset
// and a slow linear drift, plus seeded white noise, at 20-100 Hz. The truth is the zeta and
// omega_n the signal was built with (omega_d = omega_n sqrt(1 - zeta^2)), never the
// program's own output.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "fqcheck/measure/dutch_roll.hpp"
#include "fqcheck/measure/noise.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;
using fqcheck::measure::test::kPi;

namespace {

constexpr double kAmplitude = 2.0;            // deg
constexpr double kOffset = 0.2 * kAmplitude;  // trim offset, deg

struct Case {
  double zeta, omega_n, noise_fraction, rate_hz;
  unsigned seed;
  bool with_trim = true;
  double drift_fraction = 0.1;  // drift over the record, fraction of A
};

// The record: trim segment [-trim, 0), response [0, duration].
Trace make_record(const Case& c, double& duration) {
  const double amplitude = kAmplitude;
  const double sigma = c.zeta * c.omega_n;
  const double omega_d = c.omega_n * std::sqrt(1.0 - c.zeta * c.zeta);
  const double period = 2.0 * kPi / omega_d;
  duration = std::min(std::max(3.0 * period, std::log(1.0 / 0.05) / sigma), 6.0 * period);
  const double trim = c.with_trim ? 5.0 : 0.0;
  const double offset = kOffset;
  const double drift = c.drift_fraction * amplitude / duration;  // deg/s
  std::mt19937 rng(c.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<double> t;
  std::vector<double> v;
  const auto n = static_cast<std::size_t>(std::llround((duration + trim) * c.rate_hz));
  for (std::size_t i = 0; i <= n; ++i) {
    const double ti = -trim + static_cast<double>(i) / c.rate_hz;
    const double free = ti >= 0 ? amplitude * std::exp(-sigma * ti) * std::sin(omega_d * ti) : 0.0;
    t.push_back(ti);
    v.push_back(offset + drift * ti + free + c.noise_fraction * amplitude * unit(rng));
  }
  return Trace(std::move(t), {Channel{"beta", "deg", std::move(v)}});
}

DutchRollOptions noise_aware_options(const Case& c) {
  DutchRollOptions o;
  o.noise_aware = true;
  o.input_end_s = 0.0;
  o.trim_end_s = c.with_trim ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  // without a trim segment the caller states the steady state (as the conditioning's trim
  // removal does for recorded data)
  if (!c.with_trim) o.reference_level_canonical_unit = kOffset;
  return o;
}

}  // namespace

TEST_CASE("noise-aware dutch roll: analytic damped sinusoids with noise and drift",
          "[dutch_roll][noise]") {
  // At least 98 % of the records read (the others indeterminate: too_few_extrema).
  // Accuracy: zeta within 10 %, omega_n within 3 % of the truth, or the reading says it is
  // not that good (its uncertainty is larger than the tolerance): never wrong without a
  // warning (at most 1 % of the readings, the tail of a 95 % interval); at least 95 % of
  // the readings within tolerance. (zeta = 0.5 is not in the
  // grid: with 2-3 usable extrema it is not yet read reliably, docs/measurements.md.)
  // Coverage: value +- uncertainty holds the truth in >= 90 % of the readings (zeta,
  // omega_n, T_d), counted.
  const double zetas[] = {0.03, 0.1, 0.2};
  const double omegas[] = {0.5, 1.5, 3.0};
  const double noises[] = {0.005, 0.02, 0.05};
  const double rates[] = {20.0, 50.0, 100.0};
  std::size_t runs = 0, read = 0, within = 0, wrong_unflagged = 0, zeta_covered = 0,
              omega_covered = 0, period_covered = 0;
  double worst_zeta = 0.0, worst_omega = 0.0;
  for (double zeta : zetas) {
    for (double omega : omegas) {
      for (double noise : noises) {
        for (double rate : rates) {
          for (unsigned seed = 1; seed <= 4; ++seed) {
            const bool trim = seed % 2 == 1;
            const Case c{zeta, omega, noise, rate, seed, trim, 0.1};
            double duration = 0.0;
            const auto trace = make_record(c, duration);
            const auto r = measure_dutch_roll(trace, noise_aware_options(c));
            INFO("zeta " << zeta << " omega_n " << omega << " noise " << noise << " rate " << rate
                         << " seed " << seed << " trim " << c.with_trim);
            INFO("reason " << r.damping_ratio.reason);
            ++runs;
            // not enough extrema above the noise is an honest answer, never a wrong number
            if (!r.damping_ratio.ok()) {
              CHECK(reason_code(r.damping_ratio.reason) == reason::too_few_extrema);
              continue;
            }
            ++read;
            REQUIRE(r.damping_ratio.has_uncertainty());
            REQUIRE(r.natural_frequency.has_uncertainty());
            REQUIRE(r.period.has_uncertainty());
            const double z = r.damping_ratio.value, w = r.natural_frequency.value;
            const double uz = r.damping_ratio.uncertainty, uw = r.natural_frequency.uncertainty;
            INFO("zeta read " << z << " +- " << uz << ", omega_n read " << w << " +- " << uw);
            CHECK(z > 0.0);  // a decaying oscillation never reads as negative damping
            const double ez = std::abs(z - zeta) / zeta, ew = std::abs(w - omega) / omega;
            worst_zeta = std::max(worst_zeta, ez);
            worst_omega = std::max(worst_omega, ew);
            const bool unflagged =
                (ez > 0.10 && uz <= 0.10 * zeta) || (ew > 0.03 && uw <= 0.03 * omega);
            if (unflagged) WARN("outside tolerance without a warning");
            wrong_unflagged += unflagged;
            within += ez <= 0.10 && ew <= 0.03;
            const double omega_d = omega * std::sqrt(1.0 - zeta * zeta);
            zeta_covered += std::abs(z - zeta) <= uz;
            omega_covered += std::abs(w - omega) <= uw;
            period_covered +=
                std::abs(r.period.value - 2.0 * kPi / omega_d) <= r.period.uncertainty;
          }
        }
      }
    }
  }
  const double n = static_cast<double>(read);
  const std::string summary =
      "runs " + std::to_string(runs) + ", read " + std::to_string(read) + ", within tolerance " +
      std::to_string(within) + ", outside without warning " + std::to_string(wrong_unflagged) +
      ", zeta covered " + std::to_string(zeta_covered) + ", omega_n covered " +
      std::to_string(omega_covered) + ", T_d covered " + std::to_string(period_covered) +
      ", worst zeta error " + std::to_string(worst_zeta) + ", worst omega_n error " +
      std::to_string(worst_omega);
  INFO(summary);
  CHECK(static_cast<double>(read) >= 0.98 * static_cast<double>(runs));
  CHECK(static_cast<double>(within) >= 0.95 * n);
  CHECK(static_cast<double>(wrong_unflagged) <= 0.01 * n);
  CHECK(static_cast<double>(zeta_covered) >= 0.9 * n);
  CHECK(static_cast<double>(omega_covered) >= 0.9 * n);
  CHECK(static_cast<double>(period_covered) >= 0.9 * n);
  WARN(summary);
}

TEST_CASE("noise estimate: trim scatter and white sensor noise", "[noise]") {
  // White noise of 0.05 deg on a trim segment with a slope: sigma_t and sigma_w both read
  // 0.05 within 15 %, rho near 0; a pure sinusoid without noise has (almost) no white noise.
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 0.05);
  std::vector<double> t, v;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(-10.0 + 0.01 * i);
    v.push_back(0.3 + 0.01 * t.back() + unit(rng));
  }
  const Signal s{"beta", "deg", Dimension::angle, t, v};
  const auto n = estimate_noise(s, -10.0, 0.0, 0.0, 0.0);
  REQUIRE(n.has_trim());
  CHECK(n.trim_sigma == Approx(0.05).epsilon(0.15));
  CHECK(n.white_sigma == Approx(0.05).epsilon(0.15));
  CHECK(n.trim_lag1_correlation < 0.1);
  CHECK(n.trim_slope == Approx(0.01).margin(0.002));
  std::vector<double> clean;
  for (double x : t) clean.push_back(std::sin(1.5 * x));
  const Signal c{"beta", "deg", Dimension::angle, t, clean};
  CHECK(estimate_noise(c, 1.0, 0.0, -10.0, 0.0).white_sigma < 1e-4);
}

TEST_CASE("noise-aware dutch roll: light correlated noise widens the interval", "[noise]") {
  // AR(1) disturbance (rho 0.98 at 50 Hz, a turbulence-like response of 3 % of A) on top of
  // white noise: the reading stays within its (wider) stated interval in most seeds.
  std::size_t covered = 0, read = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const double zeta = 0.08, omega = 1.2, rate = 50.0, amplitude = 2.0;
    const double omega_d = omega * std::sqrt(1.0 - zeta * zeta);
    std::mt19937 rng(seed);
    std::normal_distribution<double> unit(0.0, 1.0);
    std::vector<double> t, v;
    double ar = 0.0;
    for (int i = 0; i <= static_cast<int>(35.0 * rate); ++i) {
      const double ti = -5.0 + i / rate;
      ar = 0.98 * ar + std::sqrt(1.0 - 0.98 * 0.98) * 0.03 * amplitude * unit(rng);
      const double free =
          ti >= 0 ? amplitude * std::exp(-zeta * omega * ti) * std::sin(omega_d * ti) : 0.0;
      t.push_back(ti);
      v.push_back(free + ar + 0.005 * amplitude * unit(rng));
    }
    DutchRollOptions o;
    o.noise_aware = true;
    o.trim_end_s = 0.0;
    const auto r = measure_dutch_roll(Trace(t, {Channel{"beta", "deg", v}}), o);
    if (!r.damping_ratio.ok()) continue;
    ++read;
    covered += std::abs(r.damping_ratio.value - zeta) <= r.damping_ratio.uncertainty;
  }
  INFO("read " << read << " covered " << covered);
  CHECK(read >= 8);
  CHECK(static_cast<double>(covered) >= 0.8 * static_cast<double>(read));
}
