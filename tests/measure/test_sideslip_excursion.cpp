#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/measure/sideslip_excursion.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::measure;

TEST_CASE("published traces: DBMAX (0-2 s - max - min) matches the program", "[sideslip]") {
  // mc135-airframe.md 6.5: C1 0.07231, C2 about 0.021 (beta(2 s) 0.0147-0.0149 judged
  // damaged, minus the minimum -0.006172: here beta(2 s) is interpolated between the
  // unflagged 1.8 and 2.1 s rows), PA 0.2247 (print 0.2340 damaged); 2 %.
  struct Row {
    const char* file;
    double expected;
  };
  for (auto [file, expected] : {Row{"mc135_cruise1_aileron_step_1deg.csv", 0.07231},
                                Row{"mc135_cruise2_aileron_step_1deg.csv", 0.021},
                                Row{"mc135_power_approach_aileron_step_1deg.csv", 0.2247}}) {
    auto tr = test::published_column(file, "beta_deg", "beta", "deg");
    SideslipMaxChangeOptions o;
    o.window = SideslipWindow::program_fixed;
    o.amount = SideslipAmount::max_minus_min;
    auto m = measure_sideslip_max_change(tr, o);
    INFO(file << " " << m.reason);
    REQUIRE(m.ok());
    CHECK(m.value == Approx(expected).epsilon(0.02));
    CHECK(m.provenance.window_end_s == Approx(2.0));
  }
}

TEST_CASE("Delta beta_max window and amount rules", "[sideslip]") {
  // beta = 0.3 - 0.5 sin(2 pi t / 8): T_d = 8 s -> specification window 4 s.
  const double td = 8.0;
  auto f = [&](double t) { return 0.3 - 0.5 * std::sin(2 * test::kPi * t / td) * (t > 0); };
  auto tr = test::make_trace(0, 10, 10, {{"beta", "deg", f}});
  struct Row {
    SideslipWindow w;
    SideslipAmount a;
    double expected, window_end;
  };
  const double at2 = 0.5 * std::sin(2 * test::kPi * 2 / td);  // 0.5 (peak at 2 s)
  for (auto [w, a, expected, wend] :
       {Row{SideslipWindow::specification, SideslipAmount::change_from_initial, 0.5, 4.0},
        Row{SideslipWindow::program_fixed, SideslipAmount::change_from_initial, at2, 2.0},
        Row{SideslipWindow::specification, SideslipAmount::max_minus_min, 0.5, 4.0}}) {
    SideslipMaxChangeOptions o;
    o.window = w;
    o.amount = a;
    o.dutch_roll_period_s = td;
    auto m = measure_sideslip_max_change(tr, o);
    REQUIRE(m.ok());
    CHECK(m.value == Approx(expected).epsilon(1e-4));
    CHECK(m.provenance.window_end_s == Approx(wend));
    for (auto& [k, v] : m.provenance.parameters)
      if (k == "adverse") CHECK(v == 0.0);  // proverse
  }
  // short period: the window is 2 s
  SideslipMaxChangeOptions o;
  o.dutch_roll_period_s = 3.0;
  auto m = measure_sideslip_max_change(tr, o);
  REQUIRE(m.ok());
  CHECK(m.provenance.window_end_s == Approx(2.0));
  o.dutch_roll_period_s.reset();
  CHECK(reason_code(measure_sideslip_max_change(tr, o).reason) == reason::missing_parameter);
  o.dutch_roll_period_s = 40;
  CHECK(reason_code(measure_sideslip_max_change(tr, o).reason) == reason::window_outside_record);
}

TEST_CASE("small-input bank change within the window max(periods T_d - minimum)", "[sideslip]") {
  // phi = 5 t deg: the largest change within a window of length L from t = 0 is 5 L.
  auto tr = test::make_trace(0, 20, 10, {{"phi", "deg", [](double t) { return 5 * t; }}});
  struct Row {
    double td, periods, minimum, expected;
  };
  for (const auto& r : std::vector<Row>{{4.0, 1.7, 0.0, 5 * 6.8},
                                        {4.0, 1.0, 2.0, 20.0},
                                        {1.0, 1.0, 2.0, 10.0},
                                        {4.0, 0.2, 0.0, 4.0},
                                        {4.0, 0.0, 3.0, 15.0},
                                        {2.0, 3.0, 1.0, 30.0}}) {
    SmallInputBankChangeOptions o;
    o.dutch_roll_period_s = r.td;
    o.window_dutch_roll_periods = r.periods;
    o.window_minimum_s = r.minimum;
    CAPTURE(r.td, r.periods, r.minimum);
    const auto m = measure_small_input_bank_change(tr, o);
    REQUIRE(m.ok());
    CHECK(m.value == Approx(r.expected));
    CHECK(m.provenance.window_end_s == Approx(r.expected / 5));
  }
  SmallInputBankChangeOptions o;
  CHECK(reason_code(measure_small_input_bank_change(tr, o).reason) == reason::missing_parameter);
  o.window_dutch_roll_periods = 0.0;
  o.window_minimum_s = 2.0;  // no T_d needed for a fixed window
  CHECK(measure_small_input_bank_change(tr, o).value == Approx(10.0));
  o.window_minimum_s = 0.0;
  CHECK(reason_code(measure_small_input_bank_change(tr, o).reason) == reason::missing_parameter);
}
