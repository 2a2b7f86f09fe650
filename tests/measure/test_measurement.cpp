// The Measurement contract across every measurement of the area: total functions (no
// exception, named reasons), finite or documented-infinite values.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "fqcheck/measure/dutch_roll.hpp"
#include "fqcheck/measure/large_input.hpp"
#include "fqcheck/measure/measurement.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/measure/oscillation_ratio.hpp"
#include "fqcheck/measure/phase.hpp"
#include "fqcheck/measure/roll_mode.hpp"
#include "fqcheck/measure/settling.hpp"
#include "fqcheck/measure/sideslip_excursion.hpp"
#include "fqcheck/measure/spiral.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;

namespace {

struct Times {
  double start = 0, end = 2, removal = 2, td = 6, tau = 1;
  bool give_td = true, give_tau = true;
};

std::vector<Measurement> run_all(const Trace& tr, const Times& tm) {
  std::vector<Measurement> out;
  auto add = [&](Measurement m) { out.push_back(std::move(m)); };
  DutchRollOptions d;
  d.input_end_s = tm.end;
  auto dr = measure_dutch_roll(tr, d);
  add(dr.damping_ratio), add(dr.natural_frequency), add(dr.damping_frequency_product),
      add(dr.period);
  RollModeOptions rm;
  rm.input_removal_s = tm.removal;
  add(measure_roll_mode_time_constant(tr, rm));
  rm.form = RollModeForm::rise_after_step;
  rm.input_start_s = tm.start;
  add(measure_roll_mode_time_constant(tr, rm));
  SpiralOptions sp;
  sp.release_s = tm.start;
  auto s = measure_spiral(tr, sp);
  add(s.time_to_double), add(s.time_to_half);
  FirstMinimumOptions fm;
  fm.input_start_s = tm.start;
  add(measure_roll_rate_first_minimum_ratio(tr, fm));
  fm.input_removal_s = tm.removal;
  add(measure_roll_rate_first_minimum_ratio(tr, fm));
  SideslipAtBankChangeOptions sb;
  sb.input_start_s = tm.start;
  add(measure_sideslip_at_bank_change(tr, sb));
  BankAngleAtTimeOptions ba;
  ba.input_start_s = tm.start;
  ba.time_after_input_s = 2;
  ba.required_bank_change_deg = 30;
  auto b = measure_bank_angle_at_time(tr, ba);
  add(b.bank_angle_at_time), add(b.roll_performance_ratio);
  OscillationRatioOptions orr;
  orr.input_start_s = tm.start;
  add(measure_roll_rate_oscillation_ratio(tr, orr));
  add(measure_bank_oscillation_ratio(tr, orr));
  orr.damping_ratio = 0.3;
  add(measure_roll_rate_oscillation_ratio(tr, orr));
  PhaseOptions ph;
  ph.input_start_s = tm.start;
  if (tm.give_td) ph.dutch_roll_period_s = tm.td;
  if (tm.give_tau) ph.roll_mode_time_constant_s = tm.tau;
  add(measure_sideslip_phase(tr, ph));
  add(measure_roll_rate_sideslip_phase(tr, ph));
  SideslipMaxChangeOptions sm;
  sm.input_start_s = tm.start;
  if (tm.give_td) sm.dutch_roll_period_s = tm.td;
  add(measure_sideslip_max_change(tr, sm));
  sm.window = SideslipWindow::program_fixed;
  sm.amount = SideslipAmount::max_minus_min;
  add(measure_sideslip_max_change(tr, sm));
  SmallInputBankChangeOptions sib;
  sib.input_start_s = tm.start;
  if (tm.give_td) sib.dutch_roll_period_s = tm.td;
  auto si = measure_small_input_bank_change(tr, sib);
  add(si);
  TimeToSteadyStateOptions ts;
  ts.time_origin_s = tm.start;
  add(measure_time_to_steady_state(tr, ts));
  auto cd = measure_max_control_deflection(tr, {});
  add(cd.rudder), add(cd.augmentation);
  return out;
}

void check_contract(const std::vector<Measurement>& ms) {
  for (const auto& m : ms) {
    INFO(m.metric << " " << m.reason);
    REQUIRE(find_metric(m.metric).has_value());
    CHECK(find_metric(m.metric)->unit == m.unit);
    if (m.ok()) {
      CHECK(m.reason.empty());
      CHECK_FALSE(std::isnan(m.value));
      if (std::isinf(m.value)) {
        CHECK_FALSE(m.provenance.notes.empty());  // documented infinity
        CHECK(
            (m.metric == metric::spiral_time_to_double || m.metric == metric::spiral_time_to_half));
      }
      CHECK_FALSE(m.provenance.definition.empty());
      CHECK_FALSE(m.provenance.source.empty());
    } else {
      CHECK(std::isnan(m.value));
      REQUIRE_FALSE(m.reason.empty());
      CHECK(reason_code(m.reason) != reason::internal_error);
      CHECK(m.reason.find(": ") != std::string::npos);
    }
  }
}

Trace all_channels(std::vector<double> t, const std::function<double(double)>& f) {
  std::vector<Channel> cs;
  for (auto [n, u] : std::vector<std::pair<const char*, const char*>>{{"beta", "deg"},
                                                                      {"p", "deg/s"},
                                                                      {"phi", "deg"},
                                                                      {"delta_r", "deg"},
                                                                      {"delta_r_sas", "deg"}}) {
    Channel c{n, u, {}};
    for (double x : t) c.values.push_back(f(x));
    cs.push_back(c);
  }
  return Trace(std::move(t), std::move(cs));
}

}  // namespace

TEST_CASE("bad traces give indeterminate results with named reasons", "[measurement]") {
  std::vector<double> t10;
  for (int i = 0; i < 200; ++i) t10.push_back(0.1 * i);
  struct Row {
    const char* name;
    Trace trace;
    std::vector<std::string_view> accepted;  // reason codes allowed for every measurement
    bool all_indeterminate;
  };
  auto nan_at = [](double t) { return std::abs(t - 5.0) < 1e-9 ? std::nan("") : std::sin(t); };
  std::vector<double> dec = t10;
  std::swap(dec[50], dec[51]);
  std::vector<Row> rows;
  rows.push_back({"empty", Trace(), {reason::empty_trace}, true});
  rows.push_back(
      {"single",
       all_channels({0.0}, [](double) { return 1.0; }),
       {reason::too_few_samples, reason::window_outside_record, reason::missing_parameter},
       true});
  rows.push_back({"nan", all_channels(t10, nan_at), {reason::non_finite_value}, true});
  rows.push_back({"decreasing",
                  all_channels(dec, [](double t) { return std::sin(t); }),
                  {reason::non_increasing_time},
                  true});
  rows.push_back({"too short",
                  all_channels({0.0, 0.1}, [](double t) { return t; }),
                  {reason::too_few_samples, reason::window_outside_record, reason::not_reached,
                   reason::no_response, reason::missing_parameter},
                  true});
  for (const auto& r : rows) {
    auto ms = run_all(r.trace, {});
    check_contract(ms);
    for (const auto& m : ms) {
      INFO(r.name << ": " << m.metric << " " << m.reason);
      // a maximum over two samples is a legitimate number
      const bool deflection = m.metric == metric::max_rudder_deflection ||
                              m.metric == metric::max_augmentation_rudder_deflection;
      if (r.all_indeterminate && !(deflection && r.trace.size() == 2)) CHECK_FALSE(m.ok());
      if (!m.ok()) {
        bool ok = false;
        for (auto c : r.accepted) ok = ok || reason_code(m.reason) == c;
        CHECK(ok);
      }
    }
  }
}

TEST_CASE("constant and clipped traces: oscillation measurements are indeterminate",
          "[measurement]") {
  std::vector<double> t;
  for (int i = 0; i <= 600; ++i) t.push_back(0.05 * i);
  auto constant = all_channels(t, [](double) { return 0.0; });
  auto clipped = all_channels(
      t, [](double x) { return std::clamp(2 * std::exp(-0.02 * x) * std::sin(x), -1.0, 1.0); });
  for (const auto* tr : {&constant, &clipped}) {
    auto ms = run_all(*tr, {});
    check_contract(ms);
    for (const auto& m : ms) {
      const bool oscillatory = m.metric == metric::dutch_roll_damping_ratio ||
                               m.metric == metric::roll_rate_first_minimum_ratio ||
                               m.metric == metric::roll_rate_oscillation_ratio ||
                               m.metric == metric::sideslip_phase ||
                               m.metric == metric::roll_mode_time_constant;
      INFO(m.metric << " " << m.reason);
      if (oscillatory) CHECK_FALSE(m.ok());
    }
  }
  auto dr = measure_dutch_roll(clipped, {});
  CHECK(reason_code(dr.damping_ratio.reason) == reason::clipped);
  CHECK(reason_code(measure_roll_rate_oscillation_ratio(clipped, {}).reason) == reason::clipped);
}

TEST_CASE("randomized traces: every measurement is total", "[measurement][random]") {
  std::mt19937 gen(20240611u);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const char* units_angle[] = {"deg", "rad", "deg/s", "ft/s^2"};
  const char* units_rate[] = {"deg/s", "rad/s", "deg", "g"};
  std::size_t measured = 0, indeterminate = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    const std::size_t n = static_cast<std::size_t>(U(gen) < 0.1 ? U(gen) * 4 : U(gen) * 400);
    const double dt = 0.01 + U(gen) * 0.2;
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) {
      t[i] = -1 + dt * static_cast<double>(i) + (U(gen) < 0.3 ? 0.3 * dt * (U(gen) - 0.5) : 0.0);
    }
    if (n > 3 && U(gen) < 0.03) t[n / 2] = t[n / 2 - 1];
    if (n > 3 && U(gen) < 0.02) t[n / 3] = std::nan("");
    const int kind = static_cast<int>(U(gen) * 7);
    const double a = (U(gen) - 0.5) * 40, z = (U(gen) - 0.4) * 0.8, w = 0.2 + U(gen) * 3,
                 ph = U(gen) * 6, noise = U(gen) < 0.3 ? U(gen) * 0.2 : 0.0;
    std::normal_distribution<double> N(0.0, 1.0);
    auto f = [&](double x) -> double {
      double v = 0;
      switch (kind) {
        case 0:
          v = a * std::exp(-z * w * x) * std::cos(w * x + ph);
          break;
        case 1:
          v = a;
          break;
        case 2:
          v = a * (1 - std::exp(-x / (0.2 + U(gen)))) + std::sin(w * x);
          break;
        case 3:
          v = a * std::exp(z * x);
          break;
        case 4:
          v = std::clamp(a * std::sin(w * x), -std::abs(a) / 2, std::abs(a) / 2);
          break;
        case 5:
          v = a * N(gen);
          break;
        default:
          v = a * x + std::sin(w * x) * std::exp(-0.1 * x);
          break;
      }
      v += noise * std::abs(a) * N(gen);
      if (!std::isfinite(v)) v = 0;
      if (U(gen) < 0.0005) v = std::nan("");
      return v;
    };
    std::vector<Channel> cs;
    for (auto [name, angle] : std::vector<std::pair<const char*, bool>>{{"beta", true},
                                                                        {"p", false},
                                                                        {"phi", true},
                                                                        {"delta_r", true},
                                                                        {"delta_r_sas", true}}) {
      if (U(gen) < 0.1) continue;  // missing channel
      const char* unit =
          U(gen) < 0.9
              ? (angle ? units_angle[U(gen) < 0.7 ? 0 : 1] : units_rate[U(gen) < 0.7 ? 0 : 1])
              : (angle ? units_angle[2 + (U(gen) < 0.5)] : units_rate[2 + (U(gen) < 0.5)]);
      Channel c{name, unit, {}};
      for (double x : t) c.values.push_back(f(x));
      cs.push_back(std::move(c));
    }
    Trace tr(t, cs);
    Times tm;
    tm.start = U(gen) * 3 - 0.5;
    tm.end = tm.start + U(gen) * 3;
    tm.removal = tm.start + U(gen) * 5;
    tm.td = U(gen) < 0.1 ? -1 : 0.5 + U(gen) * 10;
    tm.tau = U(gen) * 3;
    tm.give_td = U(gen) < 0.7;
    tm.give_tau = U(gen) < 0.7;
    std::vector<Measurement> ms;
    REQUIRE_NOTHROW(ms = run_all(tr, tm));
    for (const auto& m : ms) {
      (m.ok() ? measured : indeterminate)++;
      // cheap checks on every result; full check_contract on a sample (speed)
      if (m.ok()) {
        if (std::isinf(m.value)) REQUIRE_FALSE(m.provenance.notes.empty());
        REQUIRE_FALSE(std::isnan(m.value));
      } else {
        REQUIRE_FALSE(m.reason.empty());
        INFO(m.metric << " " << m.reason);
        REQUIRE(reason_code(m.reason) != reason::internal_error);
      }
    }
    if (iter % 50 == 0) check_contract(ms);
  }
  // the generator exercises both outcomes substantially
  CHECK(measured > 5000);
  CHECK(indeterminate > 5000);
}
