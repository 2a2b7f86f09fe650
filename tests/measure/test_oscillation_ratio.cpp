#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/measure/oscillation_ratio.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;

TEST_CASE("published traces: POSC/PAV matches the program", "[oscillation_ratio]") {
  // mc135-airframe.md 6.5: C1 0.1522, PA 0.8747 (three-peak form; Dutch-roll zeta 0.0106 and
  // 0.035 from the printed mode data); 2 %.
  struct Row {
    const char* file;
    double zeta;
    double expected;
  };
  for (auto [file, zeta, expected] :
       {Row{"mc135_cruise1_aileron_step_1deg.csv", 0.010615, 0.1522},
        Row{"mc135_power_approach_aileron_step_1deg.csv", 0.0350074, 0.8747}}) {
    auto tr = test::published_column(file, "p_deg_s", "p", "deg/s");
    OscillationRatioOptions o;
    o.damping_ratio = zeta;
    o.pre_input_value_canonical_unit = 0.0;  // trim; the t = 0 row of p may be flagged
    auto m = measure_roll_rate_oscillation_ratio(tr, o);
    INFO(file << " " << m.reason);
    REQUIRE(m.ok());
    CHECK(m.value == Approx(expected).epsilon(0.02));
    // without zeta: measured from the trace's own swings, same (three-peak) formula here
    o.damping_ratio.reset();
    auto m2 = measure_roll_rate_oscillation_ratio(tr, o);
    REQUIRE(m2.ok());
    CHECK(m2.value == Approx(expected).epsilon(0.02));
  }
}

TEST_CASE("published Cruise 2: p3 beyond the legible record -> indeterminate",
          "[oscillation_ratio]") {
  // mc135-airframe.md 6.5: "p3 beyond the legible part" (p flagged from 7.8 s).
  auto tr = test::published_column("mc135_cruise2_aileron_step_1deg.csv", "p_deg_s", "p", "deg/s");
  OscillationRatioOptions o;
  o.damping_ratio = -0.0043867;
  o.pre_input_value_canonical_unit = 0.0;
  auto m = measure_roll_rate_oscillation_ratio(tr, o);
  CHECK_FALSE(m.ok());
  CHECK(reason_code(m.reason) == reason::not_reached);
  // the two-peak form needs only p1, p2 (and the spurious dip at 2.8 s must not be p2)
  o.damping_ratio = 0.3;
  auto m2 = measure_roll_rate_oscillation_ratio(tr, o);
  REQUIRE(m2.ok());
  const double q = 0.61 / 0.8578;
  CHECK(m2.value == Approx((1 - q) / (1 + q)).epsilon(0.05));
}

namespace {
struct Peaks {
  double x1 = 0, x2 = 0, x3 = 0;
};
Peaks dense_peaks(const std::function<double(double)>& f, double t0, double t1) {
  Peaks p;
  int k = 0;
  const double h = 1e-4;
  for (double t = t0 + h; t < t1 && k < 3; t += h) {
    const double a = f(t - h), b = f(t), c = f(t + h);
    const bool mx = b > a && b >= c, mn = b < a && b <= c;
    if (k == 0 && mx)
      p.x1 = b, ++k;
    else if (k == 1 && mn)
      p.x2 = b, ++k;
    else if (k == 2 && mx)
      p.x3 = b, ++k;
  }
  return p;
}
}  // namespace

TEST_CASE("analytic roll responses: both formulas - threshold at 0.2", "[oscillation_ratio]") {
  auto f = [](double t) {
    return t <= 0 ? 0.0 : 1 - std::exp(-1.5 * t) + 0.4 * std::exp(-0.08 * t) * std::sin(1.1 * t);
  };
  auto pk = dense_peaks(f, 0, 30);
  auto tr = test::make_trace(-1, 30, 25, {{"p", "deg/s", f}});
  const std::vector<std::pair<double, double>> table = {
      {0.1, (pk.x1 + pk.x3 - 2 * pk.x2) / (pk.x1 + pk.x3 + 2 * pk.x2)},
      {0.2, (pk.x1 + pk.x3 - 2 * pk.x2) / (pk.x1 + pk.x3 + 2 * pk.x2)},  // exactly 0.2: 3-peak
      {0.2000001, (pk.x1 - pk.x2) / (pk.x1 + pk.x2)},
      {0.5, (pk.x1 - pk.x2) / (pk.x1 + pk.x2)}};
  for (auto [zeta, expected] : table) {
    OscillationRatioOptions o;
    o.damping_ratio = zeta;
    o.pre_input_value_canonical_unit = 0.0;  // trim; the t = 0 row of p may be flagged
    auto m = measure_roll_rate_oscillation_ratio(tr, o);
    INFO("zeta " << zeta);
    REQUIRE(m.ok());
    CHECK(m.value == Approx(expected).epsilon(1e-3));
  }
}

TEST_CASE("monotonic roll rate gives 0 with a note - failure paths", "[oscillation_ratio]") {
  auto mono = test::make_trace(
      -1, 10, 20, {{"p", "deg/s", [](double t) { return t < 0 ? 0 : 1 - std::exp(-2 * t); }}});
  OscillationRatioOptions with_td;
  with_td.dutch_roll_period_s = 7.0;  // the 10-s record covers one Dutch-roll period
  auto m = measure_roll_rate_oscillation_ratio(mono, with_td);
  REQUIRE(m.ok());
  CHECK(m.value == 0.0);
  REQUIRE_FALSE(m.provenance.notes.empty());
  // without T_d a monotonic record cannot rule an oscillation out (the 0.3-s record of a
  // step once passed 3.3.2.2.1 this way)
  CHECK(reason_code(measure_roll_rate_oscillation_ratio(mono, {}).reason) ==
        reason::record_too_short);
  auto tiny = test::make_trace(
      -0.1, 0.3, 100, {{"p", "deg/s", [](double t) { return t < 0 ? 0 : 1 - std::exp(-2 * t); }}});
  CHECK(reason_code(measure_roll_rate_oscillation_ratio(tiny, with_td).reason) ==
        reason::record_too_short);
  // peak but the record ends before the minimum, shorter than T_d after the peak
  auto shortrec = test::make_trace(
      -1, 4, 20, {{"p", "deg/s", [](double t) { return t < 0 ? 0 : std::sin(0.8 * t); }}});
  CHECK(reason_code(measure_roll_rate_oscillation_ratio(shortrec, with_td).reason) ==
        reason::record_too_short);
  auto flat = test::make_trace(0, 10, 20, {{"p", "deg/s", [](double) { return 0.5; }}});
  CHECK(reason_code(measure_roll_rate_oscillation_ratio(flat, {}).reason) == reason::no_response);
}

TEST_CASE("bank oscillation ratio after an impulse", "[oscillation_ratio]") {
  // phi = 10 (1 - e^{-2t}) + 1.5 e^{-0.1 t} sin(0.9 t): overshoot, drop-back, second rise
  auto f = [](double t) {
    return t <= 0 ? 0.0
                  : 10 * (1 - std::exp(-2 * t)) + 1.5 * std::exp(-0.1 * t) * std::sin(0.9 * t);
  };
  auto pk = dense_peaks(f, 0, 30);
  auto tr = test::make_trace(-1, 30, 20, {{"phi", "deg", f}});
  OscillationRatioOptions o;
  o.damping_ratio = 0.1;
  auto m = measure_bank_oscillation_ratio(tr, o);
  REQUIRE(m.ok());
  CHECK(m.metric == "bank_oscillation_ratio");
  CHECK(m.value == Approx((pk.x1 + pk.x3 - 2 * pk.x2) / (pk.x1 + pk.x3 + 2 * pk.x2)).epsilon(1e-3));
  // staircase: phi-dot wobbles without changing sign -> 0 with a note
  auto g = [](double t) {
    return t <= 0 ? 0.0
                  : 10 * (1 - std::exp(-0.3 * t)) + 0.3 * std::sin(1.0 * t) * std::exp(-0.3 * t);
  };
  auto ts = test::make_trace(-1, 8, 20, {{"phi", "deg", g}});
  o.dutch_roll_period_s = 2 * M_PI;  // the record (8 s) covers one Dutch-roll period
  auto ms = measure_bank_oscillation_ratio(ts, o);
  REQUIRE(ms.ok());
  CHECK(ms.value == 0.0);
  // the same monotonic response on a record shorter than T_d cannot rule an oscillation out
  auto tshort = test::make_trace(-1, 3, 20, {{"phi", "deg", g}});
  auto mshort = measure_bank_oscillation_ratio(tshort, o);
  CHECK_FALSE(mshort.ok());
  CHECK(reason_code(mshort.reason) == reason::record_too_short);
  o.dutch_roll_period_s.reset();  // and without T_d the record length cannot be judged
  CHECK(reason_code(measure_bank_oscillation_ratio(ts, o).reason) == reason::record_too_short);
}

TEST_CASE("no oscillation is a determinate 0 - a shallow minimum is kept", "[oscillation_ratio]") {
  // A first peak followed by a monotonic decay (MC-135 Cruise 1 SAS shape): 0, with the
  // hysteresis bound; T_d = 6 s, record 20 s.
  auto decay = [](double t) { return t <= 0 ? 0.0 : 8.0 * t * std::exp(-t / 1.5) + 0.1 * t; };
  auto tr = test::make_trace(-1, 20, 50, {{"p", "deg/s", decay}});
  OscillationRatioOptions o;
  o.dutch_roll_period_s = 6.0;
  o.damping_ratio = 0.35;
  auto m = measure_roll_rate_oscillation_ratio(tr, o);
  INFO(m.reason);
  // the 0.1 t ramp makes p rise again: a genuine minimum, not "no oscillation"
  REQUIRE(m.ok());
  CHECK(m.value > 0.0);
  auto mono = [](double t) { return t <= 0 ? 0.0 : 8.0 * t * std::exp(-t / 1.5) + 1.0 - 0.01 * t; };
  auto tm = test::make_trace(-1, 20, 50, {{"p", "deg/s", mono}});
  auto m0 = measure_roll_rate_oscillation_ratio(tm, o);
  REQUIRE(m0.ok());
  CHECK(m0.value == 0.0);
  // a peak with no minimum on a record shorter than T_d after the peak: indeterminate
  auto tms = test::make_trace(-1, 5, 50, {{"p", "deg/s", mono}});
  CHECK(reason_code(measure_roll_rate_oscillation_ratio(tms, o).reason) ==
        reason::record_too_short);
  // A shallow minimum 0.5 % of the mean level deep (the MC-135 Cruise 2 SAS shape: P1 5.13,
  // P2 4.03, then a rise of 0.025 deg/s): the two-peak ratio from it, exact.
  auto shallow = [](double t) {
    return t <= 0 ? 0.0
                  : 4.04 * (1 - std::exp(-2 * t)) + 2.2 * std::exp(-0.45 * t) * std::sin(0.9 * t);
  };
  auto pk = dense_peaks(shallow, 0, 20);
  auto tsh = test::make_trace(-1, 20, 100, {{"p", "deg/s", shallow}});
  auto msh = measure_roll_rate_oscillation_ratio(tsh, o);
  REQUIRE(msh.ok());
  CHECK(msh.value == Approx((pk.x1 - pk.x2) / (pk.x1 + pk.x2)).epsilon(1e-3));
}

TEST_CASE("pre-input value from the data before the input, not the lifted sample at t0",
          "[oscillation_ratio]") {
  // p = 0.2 deg/s of trim before the input at t0 = 6 s, a step response with a Dutch-roll
  // wobble after it (zeta 0.1, three-peak form not needed: zeta given 0.3, two-peak form),
  // and a bump of 0.3 deg/s over [t0 - 0.8, t0] standing for what a zero-phase filter puts
  // before an input edge. Truth: x1, x2 from the analytic response about the trim 0.2.
  const double t0 = 6.0, k = 4.0, tau = 0.5, b = 1.2, w = 1.6, sig = 0.16;
  auto response = [&](double t) {
    const double a = t - t0;
    return a <= 0 ? 0.0 : k * (1 - std::exp(-a / tau)) + b * std::exp(-sig * a) * std::sin(w * a);
  };
  auto lifted = [&](double t) {
    const double bump = (t > t0 - 0.8 && t <= t0) ? 0.3 * (1.0 - (t0 - t) / 0.8) : 0.0;
    return 0.2 + response(t) + bump;
  };
  // analytic extrema of the response (dense grid, independent of find_extrema)
  double x1 = NAN, x2 = NAN;
  {
    double prev = response(t0), prev2 = prev;
    for (double t = t0 + 1e-4; t < t0 + 20.0; t += 1e-4) {
      const double v = response(t);
      if (std::isnan(x1) && prev > prev2 && prev > v)
        x1 = prev;
      else if (!std::isnan(x1) && std::isnan(x2) && prev < prev2 && prev < v)
        x2 = prev;
      prev2 = prev;
      prev = v;
    }
  }
  REQUIRE(std::isfinite(x2));
  const double truth = (x1 - x2) / (x1 + x2);
  auto tr = test::make_trace(0, 26, 50, {{"p", "deg/s", lifted}});
  OscillationRatioOptions o;
  o.input_start_s = t0;
  o.damping_ratio = 0.3;
  o.dutch_roll_period_s = 2 * test::kPi / w;
  // the trace says it was low-passed at 1 Hz: the window ends 1 s before t0, the bump is out
  const auto filtered =
      tr.with_metadata("lowpass_cutoff_hz", "1").with_metadata("lowpass_channels", "beta,p");
  const auto m = measure_roll_rate_oscillation_ratio(filtered, o);
  INFO(m.reason);
  REQUIRE(m.ok());
  CHECK(m.value == Approx(truth).epsilon(0.002));
  auto parameter = [](const Measurement& r, const std::string& prefix) {
    for (const auto& nv : r.provenance.parameters) {
      if (nv.first.rfind(prefix, 0) == 0) return nv.second;
    }
    return std::nan("");
  };
  CHECK(parameter(m, "pre_input_value_") == Approx(0.2).epsilon(1e-12));
  CHECK(parameter(m, "pre_input_window_end_s") <= t0 - 1.0 + 1e-9);
  CHECK(parameter(m, "pre_input_window_end_s") >= t0 - 1.0 - 0.02);
  // not low-passed (no metadata): guard 0.5 s, the window [0.5, 5.5] s takes in the bump's
  // first 0.3 s (a measurable shift), and with o.pre_input_guard_s = 0.8 it is exact again
  const auto plain = measure_roll_rate_oscillation_ratio(tr, o);
  REQUIRE(plain.ok());
  CHECK(std::abs(plain.value - truth) > 1e-4);
  o.pre_input_guard_s = 0.8;
  CHECK(measure_roll_rate_oscillation_ratio(tr, o).value == Approx(truth).epsilon(0.002));
  // the value at t0 (the old rule) reads the bump: 0.2 + 0.3 -> biased
  o.pre_input_value_canonical_unit = 0.5;
  CHECK(std::abs(measure_roll_rate_oscillation_ratio(tr, o).value - truth) > 0.01);
  // no data before the input: the value at t0, as for a simulated trace
  o.pre_input_value_canonical_unit.reset();
  auto late = test::make_trace(t0, 26, 50, {{"p", "deg/s", lifted}});
  const auto at_t0 = measure_roll_rate_oscillation_ratio(late, o);
  REQUIRE(at_t0.ok());
  CHECK(parameter(at_t0, "pre_input_value_") == Approx(0.5).epsilon(1e-9));
  CHECK(std::isnan(parameter(at_t0, "pre_input_window_end_s")));
  // a channel not in lowpass_channels keeps the plain guard
  const auto other =
      tr.with_metadata("lowpass_cutoff_hz", "1").with_metadata("lowpass_channels", "beta,phi");
  o.pre_input_guard_s = 0.5;
  CHECK(measure_roll_rate_oscillation_ratio(other, o).value == Approx(plain.value));
}
