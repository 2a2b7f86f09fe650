// The case owns its test plan and envelope (issue 9): [[test_plan]] replaces the criteria's
// plan, entries sized to the airplane, flight phase / speed range reach the rules, waivers
// are attached and left out of the gate, check's scope, and the criteria's applicability
// window reaches the measurement.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/evaluation/check_case.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "support.hpp"

using namespace fqcheck;
using fqcheck::testing::data_path;
using fqcheck::testing::source_path;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The Navion of tests/data (Teper 1969, Table X-E), one condition, with extra TOML appended.
CaseFile navion(const std::string& extra, const std::string& aircraft_extra = "") {
  std::string text = read_text(data_path("airplanes/navion.toml"));
  const auto cut = text.find("[[condition]]\nid = \"fc1_nondim\"");
  REQUIRE(cut != std::string::npos);
  text = text.substr(0, cut);
  const auto ac = text.find("[aircraft]\n");
  text.insert(ac + 11, aircraft_extra);
  return parse_case(text + extra, "navion_plan.toml");
}

const criteria::Criteria& c_criteria() {
  static const auto cr = criteria::load_criteria(source_path("criteria/mil-f-8785c.toml"));
  return cr;
}

const criteria::Verdict* aggregate(const evaluation::ConfigurationResult& r,
                                   std::string_view paragraph) {
  for (const auto& v : r.verdicts) {
    if (v.aggregate && v.paragraph == paragraph) return &v;
  }
  return nullptr;
}

// Eigenvalues of the closed loop's A, solved here with Eigen (independent of modal/).
std::vector<std::complex<double>> eigenvalues(const CaseFile& c) {
  const auto sys = build_system(c, c.conditions.front().condition.id, c.configurations.front().id);
  Eigen::EigenSolver<Eigen::MatrixXd> es(sys.linear().A);
  std::vector<std::complex<double>> out;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) out.push_back(es.eigenvalues()(i));
  return out;
}

}  // namespace

TEST_CASE("a case's test plan replaces the criteria's plan", "[evaluation][plan]") {
  const auto c = navion(R"(
[[test_plan]]
id = "my_doublet"
kind = "rudder-doublet"
purpose = "dutch_roll"
magnitude_deg = 2.0
hold_s = 0.5
second_hold_s = 0.5
duration_s = 25.0

[[test_plan]]
id = "my_pulse"
kind = "aileron-pulse"
purpose = "roll_mode"
magnitude_deg = 3.0
hold_s = 1.0
duration_s = 6.0
)");
  REQUIRE(c.test_plan);
  REQUIRE(c.test_plan->size() == 2);
  const auto r = evaluation::check_case(c, c_criteria(), {});
  const auto& cfg = r.conditions.front().configurations.front();
  REQUIRE(cfg.maneuvers.size() == 2);  // not the criteria's nine
  CHECK(cfg.maneuvers[0].spec.id == "my_doublet");
  CHECK(cfg.maneuvers[1].spec.id == "my_pulse");
  // The record is the plan's: 25 s at 100 Hz.
  CHECK(cfg.maneuvers[0].simulation.trace.time().back() == Approx(25.0));
  CHECK(cfg.maneuvers[1].simulation.trace.time().back() == Approx(6.0));
  // A requirement no plan entry is flown for says so.
  const auto* v = aggregate(cfg, "3.3.2.4");
  REQUIRE(v);
  CHECK(v->status == criteria::VerdictStatus::indeterminate);
  CHECK_THAT(v->reason, Catch::Contains("no maneuver in the plan"));
}

TEST_CASE("bad case test plans are refused with a located message", "[evaluation][plan]") {
  struct Row {
    std::string toml, key, message;
  };
  const std::vector<Row> rows{
      {"[[test_plan]]\nid = \"x\"\nkind = \"bogus\"\npurpose = \"custom\"\nmagnitude_deg = 1\n"
       "duration_s = 5\n",
       "test_plan.x.kind", "unknown maneuver kind"},
      {"[[test_plan]]\nid = \"x\"\nkind = \"aileron-step\"\npurpose = \"custom\"\n"
       "magnitude_deg = 1\nduration_s = 5\nfoo = 1\n",
       "test_plan.x.foo", "unknown key"},
      {"[[test_plan]]\nid = \"x\"\nkind = \"aileron-step\"\npurpose = \"custom\"\n"
       "magnitude_fraction_of_travel = 0.5\nduration_s = 5\n",
       "test_plan.x.magnitude_fraction_of_travel", "aileron_travel_deg"},
      {"[[test_plan]]\nid = \"x\"\nkind = \"aileron-step\"\npurpose = \"custom\"\n"
       "hold_roll_time_constants = 2\nmagnitude_deg = 1\nduration_s = 5\n",
       "test_plan.x.hold_roll_time_constants", "only a pulse"},
      {"[[test_plan]]\nid = \"x\"\nkind = \"aileron-step\"\npurpose = \"custom\"\n"
       "magnitude_deg = 1\nduration_s = 4e5\n",
       "test_plan.x.duration_s", "longer than"},
      {"[[waiver]]\nrequirement = \"3.3.2.4\"\nreason = \"r\"\n", "waiver[0].reference",
       "missing required key"},
      {"[[waiver]]\nrequirement = \"3.3.2.4\"\nreason = \" \"\nreference = \"DR-1\"\n",
       "waiver[0].reason", "reason"},
      {"[[waiver]]\nrequirement = \"3.3.2.4\"\nreason = \"r\"\nreference = \"DR-1\"\n"
       "configuration = \"sas\"\n",
       "waiver[0].configuration", "no configuration 'sas'"},
  };
  for (const auto& r : rows) {
    CAPTURE(r.toml);
    try {
      (void)navion(r.toml);
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(e.where().file == "navion_plan.toml");
      CHECK(e.where().line > 0);
      CHECK(e.where().key == r.key);
      CHECK_THAT(e.what(), Catch::Contains(r.message));
    }
  }
}

TEST_CASE("plan entries sized to the airplane use its travel and its modes", "[evaluation][plan]") {
  const auto c = navion(R"(
[[test_plan]]
id = "pulse"
kind = "aileron-pulse"
purpose = "roll_mode"
magnitude_fraction_of_travel = 0.25
hold_roll_time_constants = 3.0
duration_dutch_roll_periods = 4.0

[[test_plan]]
id = "doublet"
kind = "rudder-doublet"
purpose = "dutch_roll"
magnitude_fraction_of_travel = -0.5
hold_s = 0.5
second_hold_s = 0.5
duration_dutch_roll_periods = 8.0
duration_s = 5.0
)",
                        "aileron_travel_deg = 16.0\nrudder_travel_deg = 24.0\n");
  // The roll root (largest real |lambda|) and the Dutch-roll pair from Eigen; the Navion's
  // published 1/T_R = 8.435 and omega_d = 2.385 (Teper Tables X-G/X-H) bound them.
  double roll = 0.0, omega_d = 0.0;
  for (const auto& l : eigenvalues(c)) {
    if (std::abs(l.imag()) < 1e-9 && -l.real() > -roll) roll = l.real();
    if (l.imag() > 1e-6) omega_d = l.imag();
  }
  REQUIRE(-roll == Approx(8.435).epsilon(0.03));
  REQUIRE(omega_d == Approx(2.385).epsilon(0.03));
  const double tau_r = -1.0 / roll, td = 2 * M_PI / omega_d;
  const auto r = evaluation::check_case(c, c_criteria(), {});
  const auto& m = r.conditions.front().configurations.front().maneuvers;
  REQUIRE(m.size() == 2);
  CHECK(m[0].spec.magnitude_deg == Approx(4.0));  // 0.25 x 16 deg
  CHECK(m[0].spec.hold_s == Approx(3.0 * tau_r).epsilon(1e-9));
  CHECK(m[0].spec.duration_s == Approx(3.0 * tau_r + 4.0 * td).epsilon(1e-9));
  CHECK_THAT(m[0].spec.note, Catch::Contains("sized to the airplane"));
  CHECK(m[1].spec.magnitude_deg == Approx(-12.0));  // -0.5 x 24 deg
  CHECK(m[1].spec.duration_s == Approx(1.0 + 8.0 * td).epsilon(1e-9));
  // The simulated input is the sized one: the pulse's aileron is 4 deg until 3 tau_R.
  const auto& tr = m[0].simulation.trace;
  const auto& da = tr.channel("delta_a").values;
  const auto& t = tr.time();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] > 0.01 && t[i] < 3.0 * tau_r - 0.01) CHECK(da[i] == Approx(4.0));
    if (t[i] > 3.0 * tau_r + 0.01) CHECK(da[i] == Approx(0.0).margin(1e-12));
  }
}

TEST_CASE("the speed range and flight phase of a condition reach the rules",
          "[evaluation][envelope]") {
  // A Class III airplane in Category B: 3.3.2.4's k needs Table IXf's row, which depends on
  // the speed range (8785C 3.3.4.2).
  std::string text = read_text(data_path("airplanes/b747.toml"));
  const auto only = [&](const std::string& extra) {
    auto c = parse_case(text + extra, "b747.toml");
    c.conditions = {c.condition("fc5")};
    return c;
  };
  const std::string plan = R"(
[[test_plan]]
id = "large_step"
kind = "aileron-step"
purpose = "large_roll"
magnitude_deg = 20.0
initial_bank_deg = -45.0
stop_bank_change_deg = 90.0
duration_s = 40.0
)";
  auto without = evaluation::check_case(only(plan), c_criteria(), {});
  const auto* v = aggregate(without.conditions.front().configurations.front(), "3.3.2.4");
  REQUIRE(v);
  CHECK(v->status == criteria::VerdictStatus::indeterminate);
  CHECK_THAT(v->reason, Catch::Contains("speed range"));

  const auto pos = text.find("id = \"fc5\"");
  REQUIRE(pos != std::string::npos);
  text.insert(text.find("category = \"B\"\n", pos) + 15,
              "speed_range = \"M\"\nflight_phase = \"CR\"\n");
  const auto c = only(plan);
  CHECK(c.conditions.front().condition.speed_range == SpeedRange::M);
  CHECK(c.conditions.front().condition.flight_phase == "CR");
  auto with = evaluation::check_case(c, c_criteria(), {});
  v = aggregate(with.conditions.front().configurations.front(), "3.3.2.4");
  REQUIRE(v);
  CHECK(v->status != criteria::VerdictStatus::indeterminate);
  bool noted_row = false;  // Table IXf, Class III Category B speed range M: 30 deg in 2.0 s
  for (const auto& n : v->notes)
    noted_row = noted_row || n.find("30 deg in 2 s") != std::string::npos;
  CHECK(noted_row);

  // A phase of another Category is refused where it is written.
  std::string bad = read_text(data_path("airplanes/b747.toml"));
  bad.insert(bad.find("category = \"B\"\n", bad.find("id = \"fc5\"")) + 15,
             "flight_phase = \"PA\"\n");
  try {
    (void)parse_case(bad, "b747.toml");
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(e.where().key == "condition.fc5.flight_phase");
    CHECK_THAT(e.what(), Catch::Contains("Category C"));
  }
}

TEST_CASE("a waiver keeps the status - is counted apart and leaves the gate",
          "[evaluation][waiver]") {
  // The MC-135 basic airframe in Power Approach fails 8785A 3.3.1.1 (thesis Table V: zeta_d
  // 0.0417 < 0.08); waive every failing or indeterminate requirement of it and gate on it.
  auto c = load_case(source_path("cases/mc135.toml"));
  const auto cr = criteria::load_criteria(source_path("criteria/mil-f-8785a.toml"));
  c.conditions = {c.condition("power_approach")};
  evaluation::CheckOptions opt;
  opt.gate = {"basic"};
  opt.configurations = {"basic"};
  evaluation::CheckResult before;
  before.cases.push_back(evaluation::check_case(c, cr, opt));
  REQUIRE_FALSE(before.gated_pass());
  const auto& cfg0 = before.cases.front().conditions.front().configurations.front();
  REQUIRE(aggregate(cfg0, "3.3.1.1"));
  CHECK(aggregate(cfg0, "3.3.1.1")->status == criteria::VerdictStatus::fail);
  for (const auto& v : cfg0.verdicts) {
    if (v.aggregate && (v.status == criteria::VerdictStatus::fail ||
                        v.status == criteria::VerdictStatus::indeterminate)) {
      Waiver w;
      w.requirement = v.paragraph;
      w.configuration = "basic";
      w.condition = "power_approach";
      w.reason = "basic airframe: not flown";
      w.reference = "DR-0001";
      c.waivers.push_back(w);
    }
  }
  evaluation::CheckResult after;
  after.cases.push_back(evaluation::check_case(c, cr, opt));
  CHECK(after.gated_pass());
  const auto& cfg = after.cases.front().conditions.front().configurations.front();
  const auto* v = aggregate(cfg, "3.3.1.1");
  REQUIRE(v);
  CHECK(v->status == criteria::VerdictStatus::fail);  // never read as a pass
  REQUIRE(v->waiver);
  CHECK(v->waiver->reference == "DR-0001");
  // Only the waived requirements carry it.
  for (const auto& x : cfg.verdicts) {
    if (x.aggregate && x.status == criteria::VerdictStatus::pass) CHECK_FALSE(x.waiver);
  }
  // A waiver naming no requirement of the criteria is refused.
  c.waivers.back().requirement = "9.9.9";
  CHECK_THROWS_AS(evaluation::check_case(c, cr, opt), InputError);
}

TEST_CASE("check's scope selects conditions and configurations", "[evaluation][scope]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  auto cr = criteria::load_criteria(source_path("criteria/mil-f-8785a.toml"));
  cr.test_plan.resize(1);  // the doublet only: this is about scope
  evaluation::CheckOptions opt;
  opt.conditions = {"cruise2"};
  opt.configurations = {"yd", "sas"};
  const auto r = evaluation::check_case(c, cr, opt);
  REQUIRE(r.conditions.size() == 1);
  CHECK(r.conditions.front().condition.id == "cruise2");
  REQUIRE(r.conditions.front().configurations.size() == 2);
  CHECK(r.conditions.front().configurations[0].id == "yd");
  CHECK(r.conditions.front().configurations[1].id == "sas");
}

TEST_CASE("the criteria's applicability window reaches the measurement", "[evaluation][criteria]") {
  // 3.3.2.4.1's window max(1 T_d, 2 s) in mil-f-8785c.toml; changed to max(0.2 T_d, 0.5 s),
  // the bank change is read over the shorter window, and it is smaller.
  std::string text = read_text(source_path("criteria/mil-f-8785c.toml"));
  const std::string from = "window_dutch_roll_periods = 1.0, window_minimum_s = 2.0";
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  const auto shipped = criteria::parse_criteria(text, "c.toml");
  text.replace(at, from.size(), "window_dutch_roll_periods = 0.2, window_minimum_s = 0.5");
  const auto changed = criteria::parse_criteria(text, "c.toml");
  auto c = load_case(source_path("cases/mc135.toml"));
  c.conditions = {c.condition("cruise1")};
  evaluation::CheckOptions opt;
  opt.configurations = {"basic"};
  auto window_of = [&](const criteria::Criteria& cr) {
    const auto r = evaluation::check_case(c, cr, opt);
    const auto& cfg = r.conditions.front().configurations.front();
    for (const auto& v : cfg.verdicts) {
      if (v.paragraph != "3.3.2.4.1" || v.aggregate) continue;
      for (const auto& m : v.measurements) {
        if (m.metric != measure::metric::small_input_bank_change || !m.ok()) continue;
        return std::pair{m.provenance.window_end_s - m.provenance.window_start_s, m.value};
      }
    }
    FAIL("no bank-change reading under 3.3.2.4.1");
    return std::pair{0.0, 0.0};
  };
  const double td = [&] {
    const auto r = evaluation::check_case(c, shipped, opt);
    return r.conditions.front().configurations.front().context.dutch_roll_period_s->value;
  }();
  const auto [len_shipped, bank_shipped] = window_of(shipped);
  const auto [len_changed, bank_changed] = window_of(changed);
  CHECK(len_shipped == Approx(std::max(td, 2.0)));
  CHECK(len_changed == Approx(std::max(0.2 * td, 0.5)));
  CHECK(bank_changed < bank_shipped);
}
