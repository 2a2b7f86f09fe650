// The rule engine with a fake MetricSource that counts queries. Expected values are hand
// computations from the criteria.md tables and curves, and the thesis's own judgments
// (thesis-tables.md); no value is taken from the program's output.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <string>

#include "fqcheck/criteria/engine.hpp"
#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/measure/metrics.hpp"

using namespace fqcheck;
using namespace fqcheck::criteria;
using measure::Measurement;

namespace {
class FakeSource : public MetricSource {
 public:
  std::map<std::string, double> values;
  std::map<std::string, std::string> missing;   // metric -> indeterminate reason
  std::map<double, double> k_by_time_s;         // roll_performance_ratio by requirement time
  std::map<std::string, double> uncertainties;  // metric -> expanded uncertainty
  std::vector<MetricQuery> queries;

  FakeSource& set(const std::string& m, double v) {
    values[m] = v;
    return *this;
  }
  int count(const std::string& m) const {
    int n = 0;
    for (const auto& q : queries) n += q.metric == m;
    return n;
  }
  Measurement measure(const MetricQuery& q) override {
    queries.push_back(q);
    const std::string unit(measure::find_metric(q.metric)->unit);
    if (q.metric == "roll_performance_ratio" && q.roll_performance) {
      auto it = k_by_time_s.find(q.roll_performance->time_s);
      if (it != k_by_time_s.end()) return Measurement::measured(q.metric, it->second, unit, {});
    }
    if (auto it = missing.find(q.metric); it != missing.end()) {
      return Measurement::indeterminate(q.metric, unit, it->second);
    }
    if (auto it = values.find(q.metric); it != values.end()) {
      auto m = Measurement::measured(q.metric, it->second, unit, {});
      if (auto u = uncertainties.find(q.metric); u != uncertainties.end())
        m.uncertainty = u->second;
      return m;
    }
    return Measurement::indeterminate(q.metric, unit, "fake: not provided");
  }
};

const Criteria& crit_a() {
  static const Criteria c =
      load_criteria(std::string(FQCHECK_SOURCE_DIR) + "/criteria/mil-f-8785a.toml");
  return c;
}
const Criteria& crit_c() {
  static const Criteria c =
      load_criteria(std::string(FQCHECK_SOURCE_DIR) + "/criteria/mil-f-8785c.toml");
  return c;
}

ManeuverSpec plan(const std::string& id) {
  for (const auto& m : default_test_plan()) {
    if (m.id == id) return m;
  }
  FAIL("no maneuver " << id);
  return {};
}

// Criteria with only the named requirements (so that other requirements do not query).
Criteria only(const Criteria& c, std::initializer_list<const char*> ids) {
  Criteria out = c;
  out.requirements.clear();
  for (const char* id : ids) out.requirements.push_back(*find_requirement(c, id));
  return out;
}

// The per-maneuver verdict of requirement `id` for maneuver `m` (or the aggregate if m empty).
const Verdict& find(const std::vector<Verdict>& vs, const std::string& id, const std::string& m) {
  for (const auto& v : vs) {
    if (v.requirement_id == id && v.maneuver_id == m && v.aggregate == m.empty()) return v;
  }
  FAIL("no verdict " << id << " / " << m);
  return vs.front();
}

bool has_note(const Verdict& v, const std::string& text) {
  for (const auto& n : v.notes) {
    if (n.find(text) != std::string::npos) return true;
  }
  return false;
}

std::vector<Verdict> run(const Criteria& c, const GradingContext& ctx, const ManeuverSpec& spec,
                         FakeSource& src, MetricSource* condition = nullptr) {
  std::vector<ManeuverInput> in{{spec, &src}};
  return grade(c, ctx, in, condition);
}

GradingContext ctx_c(AircraftClass cls, Category cat, int level = 1) {
  GradingContext g;
  g.aircraft_class = cls;
  g.category = cat;
  g.level = level;
  return g;
}
}  // namespace

// --- Cross-checks with the thesis's own judgments (MIL-F-8785A as applied) -----------------

TEST_CASE("engine/thesis: Cruise 1 SAS small steps pass regardless of psi_beta ('#')",
          "[engine][thesis]") {
  // Table VII: P_osc/P_av .051/.052/.065, Delta beta_max .60/.42/.20, K .200/.150/.067
  struct Row {
    const char* id;
    double posc, dbeta, k;
  };
  const Row rows[] = {{"aileron_step_6", .051, .60, .200},
                      {"aileron_step_4", .052, .42, .150},
                      {"aileron_step_2", .065, .20, .067}};
  const auto c = only(crit_a(), {"8785A-3.3.2.2.1", "8785A-3.3.2.4.1"});
  for (const auto& r : rows) {
    CAPTURE(r.id);
    FakeSource src;
    src.set("roll_rate_oscillation_ratio", r.posc)
        .set("sideslip_max_change", r.dbeta)
        .set("roll_performance_ratio", r.k)
        .set("small_input_bank_change", 10.0);
    const auto vs = run(c, {}, plan(r.id), src);
    const auto& p = find(vs, "8785A-3.3.2.2.1", r.id);
    CHECK(p.status == VerdictStatus::pass);
    CHECK(p.limit == Approx(0.10));  // curve minimum
    CHECK(p.margin == Approx(0.10 - r.posc));
    CHECK(has_note(p, "not necessary"));
    const auto& b = find(vs, "8785A-3.3.2.4.1", r.id);
    CHECK(b.status == VerdictStatus::pass);
    CHECK(b.value == Approx(r.dbeta / r.k));  // thesis: 3.00 / 2.80 / 3.00 "= x K"
    CHECK(b.value <= 3.0);
    CHECK(src.count("sideslip_phase") == 0);
    CHECK(src.count("roll_rate_sideslip_phase") == 0);
    // the roll-performance requirement of the file: 30 deg in 2 s
    REQUIRE(src.count("roll_performance_ratio") == 1);
    for (const auto& q : src.queries) {
      if (q.metric == "roll_performance_ratio") {
        CHECK(q.roll_performance == RollPerformanceRequirement{30.0, 2.0});
      }
    }
  }
}

TEST_CASE("engine/thesis: Cruise 2 SAS P_osc/P_av .111-.120 needs psi_beta", "[engine][thesis]") {
  // Table X: (P_osc/P_av, psi_beta, angle p/beta) = (.120, -304, 120), (.111, -252, 108),
  // (.116, -264, 120). Fig 4 middle at -304: .1 + (46/80) .5 = .3875; at -252, -264: .6.
  struct Row {
    const char* id;
    double posc, psi, angle, limit;
  };
  const Row rows[] = {{"aileron_step_6", .120, -304, 120, .3875},
                      {"aileron_step_4", .111, -252, 108, .60},
                      {"aileron_step_2", .116, -264, 120, .60}};
  const auto c = only(crit_a(), {"8785A-3.3.2.2.1", "8785A-3.3.2.4.1"});
  for (const auto& r : rows) {
    CAPTURE(r.id);
    FakeSource src;
    src.set("roll_rate_oscillation_ratio", r.posc)
        .set("sideslip_phase", r.psi)
        .set("roll_rate_sideslip_phase", r.angle)
        .set("sideslip_max_change", .35)
        .set("roll_performance_ratio", .167)
        .set("small_input_bank_change", 10.0);
    const auto vs = run(c, {}, plan(r.id), src);
    const auto& p = find(vs, "8785A-3.3.2.2.1", r.id);
    CHECK(p.status == VerdictStatus::pass);
    CHECK(p.limit == Approx(r.limit));
    CHECK(p.margin == Approx(r.limit - r.posc));
    CHECK(src.count("sideslip_phase") == 1);  // asked once, shared by both requirements
    CHECK(src.count("roll_rate_sideslip_phase") == 1);
    CHECK(p.measurements.size() == 4);  // bank change, p_osc/p_av, psi_beta, angle p/beta
    CHECK(find(vs, "8785A-3.3.2.4.1", r.id).status == VerdictStatus::pass);
  }
}

TEST_CASE("engine/thesis: Power Approach small steps", "[engine][thesis]") {
  const auto c = only(crit_a(), {"8785A-3.3.2.2.1"});
  SECTION("MC135 .862 fails for every psi_beta ('extremely poor', Table XIV)") {
    FakeSource src;
    src.set("roll_rate_oscillation_ratio", .862).set("small_input_bank_change", 20.0);
    const auto vs = run(c, {}, plan("aileron_step_6"), src);
    const auto& v = find(vs, "8785A-3.3.2.2.1", "aileron_step_6");
    CHECK(v.status == VerdictStatus::fail);
    CHECK(v.limit == Approx(0.60));
    CHECK(v.margin == Approx(0.60 - .862));
    CHECK(src.count("sideslip_phase") == 0);
    CHECK_FALSE(v.level_achieved);
  }
  SECTION("Cruise 1 MC135 .098 passes with the reading-uncertainty note (criteria.md A.4)") {
    FakeSource src;
    src.set("roll_rate_oscillation_ratio", .098).set("small_input_bank_change", 5.0);
    const auto vs = run(c, {}, plan("aileron_step_4"), src);
    const auto& v = find(vs, "8785A-3.3.2.2.1", "aileron_step_4");
    CHECK(v.status == VerdictStatus::pass);
    CHECK(v.level_achieved == 1);
    CHECK(has_note(v, "reading uncertainty"));
    CHECK(src.count("sideslip_phase") == 0);
  }
}

TEST_CASE("engine/thesis: Dutch roll (Tables V - VIII - XII)", "[engine][thesis]") {
  const auto c = only(crit_a(), {"8785A-3.3.1.1"});
  struct Row {
    const char* what;
    double zeta, omega;
    VerdictStatus status;
    bool omega_ok, product_ok;
  };
  const Row rows[] = {
      // PA YD: "zeta and omega_n are both above minimum, however zeta omega_n is not" (l. 1178)
      {"PA YD", .230, .585, VerdictStatus::fail, true, false},
      // C1 YD: both above minimum but zeta omega_n below (Ch. IV)
      {"C1 YD", .34, .810, VerdictStatus::fail, true, false},
      // C1 SAS: zeta omega_n acceptable
      {"C1 SAS", .35, 1.190, VerdictStatus::pass, true, true},
      // C2: "both the yaw damper and the SAS meet the requirements"
      {"C2 YD", .450, .94, VerdictStatus::pass, true, true},
      {"C2 SAS", .360, 1.68, VerdictStatus::pass, true, true},
      // C2 basic airframe divergent
      {"C2 MC135", -.017, 1.04, VerdictStatus::fail, true, false},
      // PA K_A = 125: zeta and omega_n above minimum, zeta omega_n .236 below (Table XI)
      {"PA K_A 125", .30, .786, VerdictStatus::fail, true, false},
  };
  for (const auto& r : rows) {
    CAPTURE(r.what);
    FakeSource src;
    src.set("dutch_roll_damping_ratio", r.zeta).set("dutch_roll_natural_frequency", r.omega);
    const auto vs = run(c, {}, plan("rudder_doublet_5"), src);
    const auto& v = find(vs, "8785A-3.3.1.1", "rudder_doublet_5");
    CHECK(v.status == r.status);
    REQUIRE(v.checks.size() == 4);
    CHECK(v.checks[1].name == "natural frequency");
    CHECK(v.checks[1].passed == r.omega_ok);
    CHECK(v.checks[1].limit == 0.4);
    CHECK(v.checks[3].passed == r.product_ok);
    CHECK(v.checks[3].value == Approx(r.zeta * r.omega));
    // governing zeta = max(.19, .35 / omega_n)
    CHECK(v.checks[0].limit == Approx(std::max(0.19, 0.35 / r.omega)));
    CHECK(src.count("dutch_roll_bank_sideslip_ratio") == 0);  // no increment in 8785A
  }
  // PA YD in detail: required zeta .35/.585 = .598, margin .23 - .598
  FakeSource src;
  src.set("dutch_roll_damping_ratio", .230).set("dutch_roll_natural_frequency", .585);
  const auto v =
      find(run(c, {}, plan("rudder_doublet_5"), src), "8785A-3.3.1.1", "rudder_doublet_5");
  CHECK(v.metric == "dutch_roll_damping_ratio");
  CHECK(v.limit == Approx(0.35 / 0.585));
  CHECK(v.margin == Approx(0.230 - 0.35 / 0.585));
  CHECK(v.checks[2].passed);  // .23 >= .19 (table minimum)
}

TEST_CASE("engine/thesis: large steps (Tables VI - XIII)", "[engine][thesis]") {
  const auto c = only(crit_a(), {"8785A-3.3.2.2", "8785A-3.3.2.4"});
  struct Row {
    const char* what;
    double p2, beta, k;
    VerdictStatus roll, sideslip;
  };
  const Row rows[] = {
      {"C1 MC135 20", 82.5, 3.50, .351, VerdictStatus::pass, VerdictStatus::pass},  // 9.97 K
      {"PA MC135 20", 25.0, 16.50, .734, VerdictStatus::pass,
       VerdictStatus::fail},  // 25 % at limit; 22.5 K
      {"PA YD 20", 7.3, 17.00, 1.000, VerdictStatus::fail, VerdictStatus::fail},
      {"PA SAS 15", 96.7, 5.50, .735, VerdictStatus::pass, VerdictStatus::pass},
  };
  for (const auto& r : rows) {
    CAPTURE(r.what);
    FakeSource src;
    src.set("roll_rate_first_minimum_ratio", r.p2)
        .set("sideslip_at_90deg_bank_change", r.beta)
        .set("roll_performance_ratio", r.k);
    const auto vs = run(c, {}, plan("aileron_step_20"), src);
    const auto& roll = find(vs, "8785A-3.3.2.2", "aileron_step_20");
    CHECK(roll.status == r.roll);
    CHECK(roll.margin == Approx(r.p2 - 25.0));
    const auto& beta = find(vs, "8785A-3.3.2.4", "aileron_step_20");
    CHECK(beta.status == r.sideslip);
    CHECK(beta.value == Approx(r.beta / r.k));
    CHECK(beta.margin == Approx(10.0 - r.beta / r.k));
    CHECK(beta.unit == "deg");
  }
  // 8785A: one limit regardless of direction (decision): a proverse 4 deg / .5 = 8 passes
  FakeSource src;
  src.set("sideslip_at_90deg_bank_change", -4.0)
      .set("roll_performance_ratio", .5)
      .set("roll_rate_first_minimum_ratio", 50);
  const auto v = find(run(c, {}, plan("aileron_step_15"), src), "8785A-3.3.2.4", "aileron_step_15");
  CHECK(v.status == VerdictStatus::pass);
  CHECK(v.value == Approx(8.0));
}

TEST_CASE("engine/thesis: roll mode and spiral thresholds", "[engine][thesis]") {
  const auto c = only(crit_a(), {"8785A-3.3.1.2", "8785A-3.3.1.3"});
  struct Row {
    double tau, t2;
    VerdictStatus roll, spiral;
  };
  const Row rows[] = {
      {1.1, INFINITY, VerdictStatus::pass, VerdictStatus::pass},  // cruise; convergent spiral
      {0.75, 40.0, VerdictStatus::pass, VerdictStatus::pass},     // PA; "almost forty seconds"
      {1.4, 20.0, VerdictStatus::pass, VerdictStatus::pass},      // at the limits (>=, <=)
      {1.41, 19.9, VerdictStatus::fail, VerdictStatus::fail},
  };
  for (const auto& r : rows) {
    CAPTURE(r.tau, r.t2);
    FakeSource roll, spiral;
    roll.set("roll_mode_time_constant", r.tau);
    spiral.set("spiral_time_to_double", r.t2);
    std::vector<ManeuverInput> in{{plan("aileron_pulse_5"), &roll},
                                  {plan("bank_release_20"), &spiral}};
    const auto vs = grade(c, {}, in, nullptr);
    CHECK(find(vs, "8785A-3.3.1.2", "aileron_pulse_5").status == r.roll);
    CHECK(find(vs, "8785A-3.3.1.3", "bank_release_20").status == r.spiral);
    CHECK(roll.count("spiral_time_to_double") == 0);  // purposes select the maneuvers
    CHECK(spiral.count("roll_mode_time_constant") == 0);
  }
}

// --- MIL-F-8785C ------------------------------------------------------------------------

TEST_CASE("engine/8785C: Level selection by Class and Category (Table VII)", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.1.2"});
  using AC = AircraftClass;
  struct Row {
    double tau;
    AC cls;
    Category cat;
    VerdictStatus status;
    std::optional<int> achieved;
    double limit;
  };
  const Row rows[] = {
      {1.2, AC::IV, Category::A, VerdictStatus::fail, 2, 1.0},
      {1.2, AC::III, Category::A, VerdictStatus::pass, 1, 1.4},
      {1.2, AC::II_C, Category::C, VerdictStatus::fail, 2, 1.0},
      {1.2, AC::II_L, Category::C, VerdictStatus::pass, 1, 1.4},
      {1.0, AC::I, Category::A, VerdictStatus::pass, 1, 1.0},
      {2.9, AC::III, Category::B, VerdictStatus::fail, 2, 1.4},
      {10.0, AC::III, Category::B, VerdictStatus::fail, 3, 1.4},
      {10.5, AC::III, Category::B, VerdictStatus::fail, std::nullopt, 1.4},
  };
  for (const auto& r : rows) {
    CAPTURE(r.tau, aircraft_class_name(r.cls), category_name(r.cat));
    FakeSource src;
    src.set("roll_mode_time_constant", r.tau);
    const auto vs = run(c, ctx_c(r.cls, r.cat), plan("aileron_pulse_5"), src);
    const auto& v = find(vs, "8785C-3.3.1.2", "aileron_pulse_5");
    CHECK(v.status == r.status);
    CHECK(v.level_achieved == r.achieved);
    CHECK(v.limit == r.limit);
    CHECK(v.level_evaluated == 1);
    CHECK(v.aircraft_class == r.cls);
    CHECK(v.paragraph == "3.3.1.2");
    CHECK(v.spec == "MIL-F-8785C");
    CHECK(src.count("roll_mode_time_constant") == 1);  // cached across Levels
  }
  // evaluated at Level 2
  FakeSource src;
  src.set("roll_mode_time_constant", 2.9);
  const auto v = find(run(c, ctx_c(AC::III, Category::B, 2), plan("aileron_pulse_5"), src),
                      "8785C-3.3.1.2", "aileron_pulse_5");
  CHECK(v.status == VerdictStatus::pass);
  CHECK(v.limit == 3.0);
  CHECK(v.level_evaluated == 2);
  CHECK(v.level_achieved == 2);
}

TEST_CASE("engine/8785C: governing damping with the Class III 0.7 cap", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.1.1"});
  // Category A Level 1: min zeta .19, min zeta omega .35. omega = .45 -> .35/.45 = .7778
  struct Row {
    AircraftClass cls;
    double zeta;
    VerdictStatus status;
    double required;
  };
  const Row rows[] = {
      {AircraftClass::III, 0.72, VerdictStatus::pass, 0.7},
      {AircraftClass::III, 0.70, VerdictStatus::pass, 0.7},
      {AircraftClass::III, 0.69, VerdictStatus::fail, 0.7},
      {AircraftClass::II_L, 0.72, VerdictStatus::fail, 0.35 / 0.45},
      {AircraftClass::II_L, 0.78, VerdictStatus::pass, 0.35 / 0.45},
  };
  for (const auto& r : rows) {
    CAPTURE(aircraft_class_name(r.cls), r.zeta);
    FakeSource src, cond;
    src.set("dutch_roll_damping_ratio", r.zeta).set("dutch_roll_natural_frequency", 0.45);
    cond.set("dutch_roll_bank_sideslip_ratio", 1.0);  // omega^2 |phi/beta| = .2 < 20
    const auto vs = run(c, ctx_c(r.cls, Category::A), plan("rudder_doublet_5"), src, &cond);
    const auto& v = find(vs, "8785C-3.3.1.1", "rudder_doublet_5");
    CHECK(v.status == r.status);
    CHECK(v.checks[0].limit == Approx(r.required));
    CHECK(has_note(v, "capped") == (r.cls == AircraftClass::III));
    if (r.cls == AircraftClass::III && r.status == VerdictStatus::pass) {
      CHECK_FALSE(v.checks[3].passed);  // zeta omega below .35, cap governs
      CHECK(has_note(v, "cap"));
    }
  }
}

TEST_CASE("engine/8785C: omega^2 |phi/beta| > 20 raises the minimum zeta omega", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.1.1"});
  const auto ctx = ctx_c(AircraftClass::III, Category::A);
  // omega = 2 rad/s. |phi/beta| = 10 -> 40 (rad/s)^2: L1 zeta omega = .35 + .014 (40 - 20) = .63,
  // required zeta = .63 / 2 = .315; L2: .05 + .009 * 20 = .23 -> .115.
  struct Row {
    double zeta, ratio;
    VerdictStatus status;
    double required;
    std::optional<int> achieved;
  };
  const Row rows[] = {
      {0.30, 10.0, VerdictStatus::fail, 0.315, 2},
      {0.32, 10.0, VerdictStatus::pass, 0.315, 1},
      {0.30, 4.0, VerdictStatus::pass, 0.19, 1},     // 16 < 20: no increment
      {0.30, -10.0, VerdictStatus::fail, 0.315, 2},  // |phi/beta|
  };
  for (const auto& r : rows) {
    CAPTURE(r.zeta, r.ratio);
    FakeSource src, cond;
    src.set("dutch_roll_damping_ratio", r.zeta).set("dutch_roll_natural_frequency", 2.0);
    cond.set("dutch_roll_bank_sideslip_ratio", r.ratio);
    const auto vs = run(c, ctx, plan("rudder_doublet_5"), src, &cond);
    const auto& v = find(vs, "8785C-3.3.1.1", "rudder_doublet_5");
    CHECK(v.status == r.status);
    CHECK(v.checks[0].limit == Approx(r.required));
    CHECK(v.level_achieved == r.achieved);
    CHECK(cond.count("dutch_roll_bank_sideslip_ratio") == 1);
    CHECK(src.count("dutch_roll_bank_sideslip_ratio") == 0);
  }
  SECTION("no condition source: graded without the increment, and said so") {
    FakeSource src;
    src.set("dutch_roll_damping_ratio", 0.30).set("dutch_roll_natural_frequency", 2.0);
    const auto v = find(run(c, ctx, plan("rudder_doublet_5"), src, nullptr), "8785C-3.3.1.1",
                        "rudder_doublet_5");
    CHECK(v.status == VerdictStatus::pass);
    CHECK(has_note(v, "not checked"));
  }
  SECTION("indeterminate |phi/beta|: said so") {
    FakeSource src, cond;
    src.set("dutch_roll_damping_ratio", 0.30).set("dutch_roll_natural_frequency", 2.0);
    cond.missing["dutch_roll_bank_sideslip_ratio"] = "no model";
    const auto v = find(run(c, ctx, plan("rudder_doublet_5"), src, &cond), "8785C-3.3.1.1",
                        "rudder_doublet_5");
    CHECK(has_note(v, "not checked"));
    CHECK(has_note(v, "no model"));
  }
}

TEST_CASE("engine/8785C: Table VI rows by Class - Category and flight phase", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.1.1"});
  struct Row {
    AircraftClass cls;
    Category cat;
    std::optional<std::string> phase;
    double zeta, omega;
    VerdictStatus status;
    double required, min_omega;
  };
  const Row rows[] = {
      {AircraftClass::IV, Category::A, std::string("CO"), 0.38, 1.2, VerdictStatus::fail, 0.4, 1.0},
      {AircraftClass::IV, Category::A, std::string("RC"), 0.38, 1.2, VerdictStatus::pass,
       0.35 / 1.2, 1.0},
      {AircraftClass::IV, Category::C, std::nullopt, 0.2, 0.9, VerdictStatus::fail, 0.15 / 0.9,
       1.0},
      {AircraftClass::III, Category::C, std::nullopt, 0.2, 0.9, VerdictStatus::pass, 0.10 / 0.9,
       0.4},
      {AircraftClass::III, Category::B, std::nullopt, 0.1, 0.35, VerdictStatus::fail, 0.15 / 0.35,
       0.4},
  };
  for (const auto& r : rows) {
    CAPTURE(aircraft_class_name(r.cls), category_name(r.cat), r.zeta, r.omega);
    FakeSource src, cond;
    src.set("dutch_roll_damping_ratio", r.zeta).set("dutch_roll_natural_frequency", r.omega);
    cond.set("dutch_roll_bank_sideslip_ratio", 1.0);
    auto ctx = ctx_c(r.cls, r.cat);
    ctx.flight_phase = r.phase;
    const auto v = find(run(c, ctx, plan("rudder_doublet_5"), src, &cond), "8785C-3.3.1.1",
                        "rudder_doublet_5");
    CHECK(v.status == r.status);
    CHECK(v.checks[0].limit == Approx(r.required));
    CHECK(v.checks[1].limit == r.min_omega);
  }
}

TEST_CASE("engine/8785C: first-minimum ratio and spiral comparators at the limit", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.2.2", "8785C-3.3.1.3"});
  struct Row {
    double ratio, t2;
    VerdictStatus roll;
    std::optional<int> roll_level;
    VerdictStatus spiral;
    std::optional<int> spiral_level;
  };
  const Row rows[] = {
      {25.0, 20.0, VerdictStatus::pass, 1, VerdictStatus::fail, 2},  // >= 25 %; > 20 s strict
      {24.9, 20.1, VerdictStatus::fail, 2, VerdictStatus::pass, 1},
      {-5.0, 8.0, VerdictStatus::fail, std::nullopt, VerdictStatus::fail, 3},  // wrong sign
      {0.0, 4.0, VerdictStatus::fail, 2, VerdictStatus::fail, std::nullopt},
  };
  for (const auto& r : rows) {
    CAPTURE(r.ratio, r.t2);
    FakeSource roll, spiral;
    roll.set("roll_rate_first_minimum_ratio", r.ratio);
    spiral.set("spiral_time_to_double", r.t2);
    std::vector<ManeuverInput> in{{plan("aileron_step_20"), &roll},
                                  {plan("bank_release_20"), &spiral}};
    const auto vs = grade(c, ctx_c(AircraftClass::III, Category::B), in, nullptr);
    const auto& vr = find(vs, "8785C-3.3.2.2", "aileron_step_20");
    CHECK(vr.status == r.roll);
    CHECK(vr.level_achieved == r.roll_level);
    const auto& vsp = find(vs, "8785C-3.3.1.3", "bank_release_20");
    CHECK(vsp.status == r.spiral);
    CHECK(vsp.level_achieved == r.spiral_level);
  }
  // 3.3.2.2 has no Level 3 limit
  FakeSource roll;
  roll.set("roll_rate_first_minimum_ratio", 30.0);
  const auto v =
      find(run(c, ctx_c(AircraftClass::III, Category::B, 3), plan("aileron_step_20"), roll),
           "8785C-3.3.2.2", "aileron_step_20");
  CHECK(v.status == VerdictStatus::not_applicable);
  CHECK_THAT(v.reason, Catch::Contains("no limit"));
}

TEST_CASE("engine/8785C: Figure 4 axis shift and wrap-around", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.2.2.1"});
  const auto ctx = ctx_c(AircraftClass::III, Category::B);  // middle curve at Level 1
  struct Row {
    double y, psi, angle;
    double limit;
    VerdictStatus status;
  };
  const Row rows[] = {
      {0.3, -100, 100, 0.10, VerdictStatus::fail},    // upper scale, flat part
      {0.3, -100, 300, 0.5375, VerdictStatus::pass},  // lower: x = -280
      {0.3, -100, -60, 0.5375, VerdictStatus::pass},  // -60 = 300 deg lead
      {0.3, -100, 45, 0.10, VerdictStatus::fail},     // boundary: upper scale
      {0.3, -100, 44, 0.5375, VerdictStatus::pass},
      {0.15, 20, 100, 0.1625, VerdictStatus::pass},  // +20 wraps to -340
      {0.17, 20, 100, 0.1625, VerdictStatus::fail},
      {0.15, -380, 100, 0.10, VerdictStatus::fail},  // -380 wraps to -20
      {0.6, -235, 100, 0.60, VerdictStatus::pass},   // on the plateau: on the curve passes
  };
  for (const auto& r : rows) {
    CAPTURE(r.y, r.psi, r.angle);
    FakeSource src;
    src.set("roll_rate_oscillation_ratio", r.y)
        .set("sideslip_phase", r.psi)
        .set("roll_rate_sideslip_phase", r.angle)
        .set("small_input_bank_change", 30.0);
    const auto v =
        find(run(c, ctx, plan("aileron_step_6"), src), "8785C-3.3.2.2.1", "aileron_step_6");
    CHECK(v.status == r.status);
    CHECK(v.limit == Approx(r.limit));
    CHECK(v.margin == Approx(r.limit - r.y));
    CHECK(src.count("sideslip_phase") == 1);
    CHECK(src.count("roll_rate_sideslip_phase") == 1);
  }
}

TEST_CASE("engine/8785C: the '#' logic queries psi_beta only when needed", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.2.2.1"});
  struct Row {
    Category cat;
    double y;
    int psi_queries;
    VerdictStatus status;
    std::optional<int> achieved;
  };
  const Row rows[] = {
      {Category::B, 0.05, 0, VerdictStatus::pass, 1},   // <= .10: every psi_beta
      {Category::B, 0.10, 0, VerdictStatus::pass, 1},   // at the minimum
      {Category::B, 0.101, 1, VerdictStatus::fail, 2},  // psi -60 (flat): fails L1, L2 top .2
      {Category::B, 1.10, 0, VerdictStatus::fail, std::nullopt},  // > every curve's max
      // > .6 fails L1 for every psi; the Level 2 top curve (.2 .. 1.0) then needs psi
      {Category::B, 0.70, 1, VerdictStatus::fail, std::nullopt},
      // Category C: bottom curve (.05 .. .25) at L1, middle at L2
      {Category::C, 0.04, 0, VerdictStatus::pass, 1},
      {Category::C, 0.30, 1, VerdictStatus::fail,
       std::nullopt},  // > .25: L1 all; L2 needs psi (.1 at -60)
  };
  for (const auto& r : rows) {
    CAPTURE(category_name(r.cat), r.y);
    FakeSource src;
    src.set("roll_rate_oscillation_ratio", r.y)
        .set("sideslip_phase", -60)
        .set("roll_rate_sideslip_phase", 100)
        .set("small_input_bank_change", 30.0);
    const auto v = find(run(c, ctx_c(AircraftClass::III, r.cat), plan("aileron_step_2"), src),
                        "8785C-3.3.2.2.1", "aileron_step_2");
    CHECK(v.status == r.status);
    CHECK(v.level_achieved == r.achieved);
    CHECK(src.count("sideslip_phase") == r.psi_queries);
    CHECK(src.count("roll_rate_sideslip_phase") == r.psi_queries);
  }
}

TEST_CASE("engine: indeterminate measurements never pass", "[engine]") {
  SECTION("the graded metric") {
    const auto c = only(crit_c(), {"8785C-3.3.1.2"});
    FakeSource src;
    src.missing["roll_mode_time_constant"] = "no decay found";
    const auto vs = run(c, ctx_c(AircraftClass::III, Category::B), plan("aileron_pulse_5"), src);
    const auto& v = find(vs, "8785C-3.3.1.2", "aileron_pulse_5");
    CHECK(v.status == VerdictStatus::indeterminate);
    CHECK_THAT(v.reason, Catch::Contains("no decay found"));
    CHECK_FALSE(v.level_achieved);
    CHECK(find(vs, "8785C-3.3.1.2", "").status == VerdictStatus::indeterminate);
  }
  SECTION("psi_beta when it is needed, and not when it is not") {
    const auto c = only(crit_a(), {"8785A-3.3.2.2.1"});
    FakeSource src;
    src.set("roll_rate_oscillation_ratio", 0.3).set("small_input_bank_change", 10);
    src.missing["sideslip_phase"] = "oscillation not observable";
    auto v = find(run(c, {}, plan("aileron_step_6"), src), "8785A-3.3.2.2.1", "aileron_step_6");
    CHECK(v.status == VerdictStatus::indeterminate);
    CHECK_THAT(v.reason, Catch::Contains("oscillation not observable"));
    FakeSource small;
    small.set("roll_rate_oscillation_ratio", 0.05).set("small_input_bank_change", 10);
    small.missing["sideslip_phase"] = "oscillation not observable";
    v = find(run(c, {}, plan("aileron_step_6"), small), "8785A-3.3.2.2.1", "aileron_step_6");
    CHECK(v.status == VerdictStatus::pass);  // the thesis's SAS case: '#'
  }
  SECTION("angle p/beta when psi_beta is needed") {
    const auto c = only(crit_a(), {"8785A-3.3.2.2.1"});
    FakeSource src;
    src.set("roll_rate_oscillation_ratio", 0.3)
        .set("sideslip_phase", -235)
        .set("small_input_bank_change", 10);
    const auto v =
        find(run(c, {}, plan("aileron_step_6"), src), "8785A-3.3.2.2.1", "aileron_step_6");
    CHECK(v.status == VerdictStatus::indeterminate);
  }
  SECTION("k, or a non-positive k") {
    const auto c = only(crit_a(), {"8785A-3.3.2.4"});
    for (double k : {0.0, -0.2}) {
      FakeSource src;
      src.set("sideslip_at_90deg_bank_change", 1.0).set("roll_performance_ratio", k);
      const auto v =
          find(run(c, {}, plan("aileron_step_20"), src), "8785A-3.3.2.4", "aileron_step_20");
      CHECK(v.status == VerdictStatus::indeterminate);
    }
    FakeSource src;
    src.set("sideslip_at_90deg_bank_change", 1.0);
    const auto v =
        find(run(c, {}, plan("aileron_step_20"), src), "8785A-3.3.2.4", "aileron_step_20");
    CHECK(v.status == VerdictStatus::indeterminate);
  }
  SECTION("a damping ratio, a null source, a NaN reported as measured") {
    const auto c = only(crit_a(), {"8785A-3.3.1.1"});
    FakeSource src;
    src.set("dutch_roll_natural_frequency", 1.0);
    auto v = find(run(c, {}, plan("rudder_doublet_5"), src), "8785A-3.3.1.1", "rudder_doublet_5");
    CHECK(v.status == VerdictStatus::indeterminate);
    std::vector<ManeuverInput> in{{plan("rudder_doublet_5"), nullptr}};
    v = find(grade(c, {}, in, nullptr), "8785A-3.3.1.1", "rudder_doublet_5");
    CHECK(v.status == VerdictStatus::indeterminate);
    CHECK_THAT(v.reason, Catch::Contains("no metric source"));
    FakeSource nan;
    nan.set("dutch_roll_damping_ratio", std::nan("")).set("dutch_roll_natural_frequency", 1.0);
    v = find(run(c, {}, plan("rudder_doublet_5"), nan), "8785A-3.3.1.1", "rudder_doublet_5");
    CHECK(v.status == VerdictStatus::indeterminate);
  }
}

TEST_CASE("engine: small-input applicability and not_applicable", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.2.2.1", "8785C-3.3.2.4.1"});
  const auto ctx = ctx_c(AircraftClass::III, Category::B);
  SECTION("more than 60 deg: not applicable, nothing else is measured") {
    FakeSource src;
    src.set("small_input_bank_change", 65.0).set("roll_rate_oscillation_ratio", 0.9);
    const auto vs = run(c, ctx, plan("aileron_step_6"), src);
    const auto& v = find(vs, "8785C-3.3.2.2.1", "aileron_step_6");
    CHECK(v.status == VerdictStatus::not_applicable);
    CHECK_THAT(v.reason, Catch::Contains("65"));
    CHECK(v.value == 65.0);
    CHECK(src.count("roll_rate_oscillation_ratio") == 0);
    // the two requirements ask with their own windows: 1.7 T_d and max(T_d, 2 s)
    REQUIRE(src.count("small_input_bank_change") == 2);
    CHECK(src.queries[0].bank_change_window == BankChangeWindow{1.7, 0.0});
    CHECK(src.queries[1].bank_change_window == BankChangeWindow{1.0, 2.0});
    CHECK(find(vs, "8785C-3.3.2.2.1", "").status == VerdictStatus::not_applicable);
  }
  SECTION("exactly 60 deg: applicable") {
    FakeSource src;
    src.set("small_input_bank_change", 60.0).set("roll_rate_oscillation_ratio", 0.05);
    const auto v =
        find(run(c, ctx, plan("aileron_step_6"), src), "8785C-3.3.2.2.1", "aileron_step_6");
    CHECK(v.status == VerdictStatus::pass);
  }
  SECTION("applicability unknown: graded, and said so") {
    FakeSource src;
    src.set("roll_rate_oscillation_ratio", 0.05);
    const auto v =
        find(run(c, ctx, plan("aileron_step_6"), src), "8785C-3.3.2.2.1", "aileron_step_6");
    CHECK(v.status == VerdictStatus::pass);
    CHECK(has_note(v, "applicability not established"));
  }
  SECTION("no Level 3 limit on Figure 4; Level 2 not defined in 8785A") {
    FakeSource src;
    src.set("small_input_bank_change", 10.0).set("roll_rate_oscillation_ratio", 0.05);
    auto v = find(run(c, ctx_c(AircraftClass::III, Category::B, 3), plan("aileron_step_6"), src),
                  "8785C-3.3.2.2.1", "aileron_step_6");
    CHECK(v.status == VerdictStatus::not_applicable);
    CHECK_THAT(v.reason, Catch::Contains("no limit curve"));
    const auto a = only(crit_a(), {"8785A-3.3.2.2.1"});
    GradingContext l2;
    l2.level = 2;
    v = find(run(a, l2, plan("aileron_step_6"), src), "8785A-3.3.2.2.1", "aileron_step_6");
    CHECK(v.status == VerdictStatus::not_applicable);
  }
}

TEST_CASE("engine/8785C: k uses the roll performance of the Class - Category - Level", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.2.4"});
  SECTION("Class III Category B speed M: 30 deg in 2.0 s (L1), 3.3 s (L2)") {
    auto ctx = ctx_c(AircraftClass::III, Category::B);
    ctx.speed_range = SpeedRange::M;
    FakeSource src;
    src.set("sideslip_at_90deg_bank_change", 3.0);
    src.k_by_time_s = {{2.0, 0.25}, {3.3, 0.4}};  // L1: 3/.25 = 12 > 10; L2: 3/.4 = 7.5 < 15
    const auto v =
        find(run(c, ctx, plan("aileron_step_20"), src), "8785C-3.3.2.4", "aileron_step_20");
    CHECK(v.status == VerdictStatus::fail);
    CHECK(v.value == Approx(12.0));
    CHECK(v.limit == 10.0);
    CHECK(v.level_achieved == 2);
    std::vector<RollPerformanceRequirement> asked;
    for (const auto& q : src.queries) {
      if (q.roll_performance) asked.push_back(*q.roll_performance);
    }
    REQUIRE(asked.size() == 2);
    CHECK(asked[0] == RollPerformanceRequirement{30.0, 2.0});
    CHECK(asked[1] == RollPerformanceRequirement{30.0, 3.3});
  }
  SECTION("Class IV Category B speed L: 90 deg in 1.7 s") {
    auto ctx = ctx_c(AircraftClass::IV, Category::B);
    ctx.speed_range = SpeedRange::L;
    FakeSource src;
    src.set("sideslip_at_90deg_bank_change", 3.0);
    src.k_by_time_s = {{1.7, 0.5}};
    const auto v =
        find(run(c, ctx, plan("aileron_step_20"), src), "8785C-3.3.2.4", "aileron_step_20");
    CHECK(v.status == VerdictStatus::pass);
    CHECK(src.queries[1].roll_performance == RollPerformanceRequirement{90.0, 1.7});
  }
  SECTION("Class III without a speed range: indeterminate, names the reason") {
    FakeSource src;
    src.set("sideslip_at_90deg_bank_change", 3.0).set("roll_performance_ratio", 0.5);
    const auto v =
        find(run(c, ctx_c(AircraftClass::III, Category::B), plan("aileron_step_20"), src),
             "8785C-3.3.2.4", "aileron_step_20");
    CHECK(v.status == VerdictStatus::indeterminate);
    CHECK_THAT(v.reason, Catch::Contains("speed range"));
    CHECK(src.count("roll_performance_ratio") == 0);
  }
  SECTION("Category C needs no speed range (Table IXf: 2.5 s at every speed)") {
    FakeSource src;
    src.set("sideslip_at_90deg_bank_change", 3.0);
    src.k_by_time_s = {{2.5, 0.5}};
    const auto v =
        find(run(c, ctx_c(AircraftClass::III, Category::C), plan("aileron_step_20"), src),
             "8785C-3.3.2.4", "aileron_step_20");
    CHECK(v.status == VerdictStatus::pass);
    CHECK(v.value == Approx(6.0));
  }
}

TEST_CASE("engine/8785C: adverse and proverse sideslip limits (3.3.2.4)", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.2.4"});
  struct Row {
    double command, beta;
    VerdictStatus status;
    double limit;
    std::optional<int> achieved;
  };
  // k = .5 (Category C: 30 deg in 2.5 s at every Level... L2 4.0 s also .5 here)
  const Row rows[] = {
      {20, 2.5, VerdictStatus::pass, 10.0, 1},             // adverse 5 < 10
      {20, -2.5, VerdictStatus::fail, 3.0, std::nullopt},  // proverse 5 > 3 (L2 4)
      {20, -1.0, VerdictStatus::pass, 3.0, 1},             // proverse 2 < 3
      {-20, -2.5, VerdictStatus::pass, 10.0, 1},           // left command, left sideslip: adverse
      {20, 5.0, VerdictStatus::fail, 10.0, 2},             // adverse 10, strict "<"; L2 15
  };
  for (const auto& r : rows) {
    CAPTURE(r.command, r.beta);
    auto spec = plan("aileron_step_20");
    spec.magnitude_deg = r.command;
    FakeSource src;
    src.set("sideslip_at_90deg_bank_change", r.beta);
    src.k_by_time_s = {{2.5, 0.5}, {4.0, 0.5}};
    const auto v = find(run(c, ctx_c(AircraftClass::III, Category::C), spec, src), "8785C-3.3.2.4",
                        "aileron_step_20");
    CHECK(v.status == r.status);
    CHECK(v.limit == r.limit);
    CHECK(v.value == Approx(std::abs(r.beta) / 0.5));
    CHECK(v.level_achieved == r.achieved);
  }
}

TEST_CASE("engine: curve reading band policy (criteria.md B.8)", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.2.2.1"});
  struct Row {
    CurveBandPolicy policy;
    double y;
    VerdictStatus status;
    int psi_queries;
  };
  const Row rows[] = {
      {CurveBandPolicy::grade_nominal, 0.105, VerdictStatus::fail, 1},
      {CurveBandPolicy::indeterminate_within_band, 0.105, VerdictStatus::indeterminate, 1},
      {CurveBandPolicy::grade_nominal, 0.095, VerdictStatus::pass, 0},
      {CurveBandPolicy::indeterminate_within_band, 0.095, VerdictStatus::indeterminate, 1},
      {CurveBandPolicy::indeterminate_within_band, 0.085, VerdictStatus::pass, 0},
      {CurveBandPolicy::indeterminate_within_band, 0.125, VerdictStatus::fail, 1},
  };
  for (const auto& r : rows) {
    CAPTURE(static_cast<int>(r.policy), r.y);
    auto ctx = ctx_c(AircraftClass::III, Category::B);
    ctx.band_policy = r.policy;
    FakeSource src;
    src.set("roll_rate_oscillation_ratio", r.y)
        .set("sideslip_phase", -60)  // flat part of the middle curve, .10
        .set("roll_rate_sideslip_phase", 100)
        .set("small_input_bank_change", 10);
    const auto v =
        find(run(c, ctx, plan("aileron_step_6"), src), "8785C-3.3.2.2.1", "aileron_step_6");
    CHECK(v.status == r.status);
    CHECK(src.count("sideslip_phase") == r.psi_queries);
    if (r.policy == CurveBandPolicy::grade_nominal) CHECK(has_note(v, "uncertainty"));
  }
}

TEST_CASE("engine/8785C: Figure 6 - Delta beta / k by Category", "[engine]") {
  const auto c = only(crit_c(), {"8785C-3.3.2.4.1"});
  struct Row {
    Category cat;
    double dbeta, psi;
    VerdictStatus status;
    double limit;
    int psi_queries;
  };
  // k = .2: Delta beta .5 -> 2.5. Category A L1 bottom (2 .. 6), B middle (3 .. 10).
  const Row rows[] = {
      {Category::B, 0.5, -235, VerdictStatus::pass, 3.0, 0},
      {Category::A, 0.5, -60, VerdictStatus::fail, 2.0, 1},
      {Category::A, 0.5, -235, VerdictStatus::pass, 6.0, 1},
      {Category::A, 0.5, -165, VerdictStatus::pass, 2.0 + 35.0 / 70.0 * 4.0, 1},  // rise -130..-200
      {Category::B, -0.5, -235, VerdictStatus::pass, 3.0, 0},                     // |Delta beta|
  };
  for (const auto& r : rows) {
    CAPTURE(category_name(r.cat), r.dbeta, r.psi);
    FakeSource src;
    src.set("sideslip_max_change", r.dbeta)
        .set("sideslip_phase", r.psi)
        .set("small_input_bank_change", 10);
    src.k_by_time_s = {{1.5, 0.2}, {2.0, 0.2}, {2.5, 0.2}};
    auto ctx = ctx_c(AircraftClass::III, r.cat);
    ctx.speed_range = SpeedRange::M;
    const auto v =
        find(run(c, ctx, plan("aileron_step_6"), src), "8785C-3.3.2.4.1", "aileron_step_6");
    CHECK(v.status == r.status);
    CHECK(v.limit == Approx(r.limit));
    CHECK(v.value == Approx(2.5));
    CHECK(src.count("sideslip_phase") == r.psi_queries);
    CHECK(src.count("roll_rate_sideslip_phase") == 0);  // single scale on Figure 6
  }
}

TEST_CASE("engine: aggregates - missing maneuvers and not-graded requirements", "[engine]") {
  const auto& c = crit_c();
  const auto ctx = ctx_c(AircraftClass::III, Category::B);
  FakeSource s6, s4, s2;
  s6.set("small_input_bank_change", 70).set("roll_rate_oscillation_ratio", 0.05);  // n/a
  s4.set("small_input_bank_change", 10).set("roll_rate_oscillation_ratio", 0.05);  // pass L1
  s2.set("small_input_bank_change", 10)
      .set("roll_rate_oscillation_ratio", 0.15)  // L1 fail
      .set("sideslip_phase", -60)
      .set("roll_rate_sideslip_phase", 100);  // L2 pass
  std::vector<ManeuverInput> in{
      {plan("aileron_step_6"), &s6}, {plan("aileron_step_4"), &s4}, {plan("aileron_step_2"), &s2}};
  const auto only4 = only(c, {"8785C-3.3.2.2.1"});
  auto vs = grade(only4, ctx, in, nullptr);
  REQUIRE(vs.size() == 4);  // three maneuvers and the aggregate
  const auto& agg = find(vs, "8785C-3.3.2.2.1", "");
  CHECK(agg.aggregate);
  CHECK(agg.status == VerdictStatus::fail);
  CHECK(agg.level_achieved == 2);  // worst over the applicable maneuvers
  CHECK(agg.value == Approx(0.15));
  CHECK(has_note(agg, "aileron_step_2"));
  // pass + n/a -> pass
  std::vector<ManeuverInput> two{in[0], in[1]};
  vs = grade(only4, ctx, two, nullptr);
  CHECK(find(vs, "8785C-3.3.2.2.1", "").status == VerdictStatus::pass);
  CHECK(find(vs, "8785C-3.3.2.2.1", "").level_achieved == 1);
  // pass + indeterminate -> indeterminate
  FakeSource bad;
  std::vector<ManeuverInput> mixed{in[1], {plan("aileron_step_2"), &bad}};
  vs = grade(only4, ctx, mixed, nullptr);
  CHECK(find(vs, "8785C-3.3.2.2.1", "").status == VerdictStatus::indeterminate);
  // requirements no maneuver serves (3.3.1.3, and 3.3.1.4 without a linear model)
  vs = grade(only(c, {"8785C-3.3.1.3", "8785C-3.3.1.4"}), ctx, in, nullptr);
  REQUIRE(vs.size() == 2);
  CHECK(vs[0].status == VerdictStatus::indeterminate);
  CHECK_THAT(vs[0].reason, Catch::Contains("spiral"));
  CHECK(vs[1].status == VerdictStatus::indeterminate);
  CHECK_THAT(vs[1].reason, Catch::Contains("no maneuver"));
}

TEST_CASE(
    "engine: basis = modes grades once on the model - 3.3.1.4 not applicable without "
    "a coupled roll-spiral mode",
    "[engine]") {
  const auto& c = crit_c();
  const auto ctx = ctx_c(AircraftClass::III, Category::B);
  FakeSource pulse;  // the time-history reading, must not be asked
  pulse.set("roll_mode_time_constant", 1.01);
  FakeSource model;
  model.set("roll_mode_time_constant", 1.61);
  model.missing["roll_spiral_damping_frequency_product"] =
      "mode_absent: no coupled roll-spiral oscillation: the spiral root is real";
  std::vector<ManeuverInput> in{{plan("aileron_pulse_5"), &pulse}};
  auto vs = grade(only(c, {"8785C-3.3.1.2", "8785C-3.3.1.4"}), ctx, in, nullptr, &model);
  REQUIRE(vs.size() == 4);  // one modal verdict and its aggregate per requirement
  const auto& tau = find(vs, "8785C-3.3.1.2", "");
  CHECK(tau.status == VerdictStatus::fail);  // 1.61 s > 1.4 s (Class III, Category B, L1)
  CHECK(tau.value == Approx(1.61));
  CHECK(tau.basis == "modes");
  CHECK(tau.governing_maneuver_id == std::string(kLinearModelManeuverId));
  CHECK(tau.level_achieved == 2);
  CHECK(pulse.count("roll_mode_time_constant") == 0);
  const auto& rs = find(vs, "8785C-3.3.1.4", "");
  CHECK(rs.status == VerdictStatus::not_applicable);
  CHECK_THAT(rs.reason, Catch::Contains("spiral root is real"));
  // a coupled roll-spiral oscillation is graded: 0.4 rad/s fails Level 1 (0.5), meets Level 2
  model.missing.clear();
  model.set("roll_spiral_damping_frequency_product", 0.4);
  vs = grade(only(c, {"8785C-3.3.1.4"}), ctx, in, nullptr, &model);
  CHECK(find(vs, "8785C-3.3.1.4", "").status == VerdictStatus::fail);
  CHECK(find(vs, "8785C-3.3.1.4", "").level_achieved == 2);
  // Category A: not permitted at all
  vs =
      grade(only(c, {"8785C-3.3.1.4"}), ctx_c(AircraftClass::IV, Category::A), in, nullptr, &model);
  CHECK(find(vs, "8785C-3.3.1.4", "").status == VerdictStatus::fail);
  CHECK_FALSE(find(vs, "8785C-3.3.1.4", "").level_achieved.has_value());
  // no model (recorded data): graded on the reading, and the verdict says so
  vs = grade(only(c, {"8785C-3.3.1.2"}), ctx, in, nullptr, nullptr);
  const auto& rec = find(vs, "8785C-3.3.1.2", "aileron_pulse_5");
  CHECK(rec.status == VerdictStatus::pass);
  CHECK(rec.value == Approx(1.01));
  CHECK(rec.basis == "time_history (modes unavailable)");
  CHECK(has_note(rec, "no linear model"));
}

TEST_CASE("engine: an implausible k is not divided by", "[engine]") {
  // A violently divergent airframe: k = 2.2e24 made Delta beta = 41.5 deg read 1.9e-23 deg.
  const auto c = only(crit_c(), {"8785C-3.3.2.4"});
  FakeSource src;
  src.set("sideslip_at_90deg_bank_change", 41.5).set("roll_performance_ratio", 2.2e24);
  auto ctx = ctx_c(AircraftClass::III, Category::C);
  const auto vs = run(c, ctx, plan("aileron_step_20"), src);
  const auto& v = find(vs, "8785C-3.3.2.4", "aileron_step_20");
  CHECK(v.status == VerdictStatus::indeterminate);
  CHECK_THAT(v.reason, Catch::Contains("implausible"));
  src.set("roll_performance_ratio", 1.2);  // a plausible k grades as before
  const auto ok = run(c, ctx, plan("aileron_step_20"), src);
  CHECK(find(ok, "8785C-3.3.2.4", "aileron_step_20").status != VerdictStatus::indeterminate);
}

TEST_CASE("engine: the whole 8785C file on the default plan", "[engine]") {
  // Every requirement yields verdicts; nothing passes without measurements.
  std::vector<FakeSource> sources(default_test_plan().size());
  std::vector<ManeuverInput> in;
  const auto plan_all = default_test_plan();
  for (std::size_t i = 0; i < plan_all.size(); ++i) in.push_back({plan_all[i], &sources[i]});
  auto ctx = ctx_c(AircraftClass::III, Category::B);
  ctx.speed_range = SpeedRange::M;
  const auto vs = grade(crit_c(), ctx, in, nullptr);
  int aggregates = 0;
  for (const auto& v : vs) {
    CAPTURE(v.requirement_id, v.maneuver_id);
    CHECK(v.status == VerdictStatus::indeterminate);
    aggregates += v.aggregate;
  }
  CHECK(aggregates == 9);
}

TEST_CASE("engine: a reading within its uncertainty of a limit is graded within uncertainty",
          "[engine][uncertainty]") {
  // 8785C Table VI, Category B, Class III, omega_nd = 2 rad/s: Level 1 governing zeta_d =
  // max(0.08, 0.15 / 2) = 0.08; Level 2 max(0.02, 0.05 / 2) = 0.025; omega_nd >= 0.4.
  auto c = only(crit_c(), {"8785C-3.3.1.1"});
  for (auto& q : c.requirements) q.basis = GradingBasis::time_history;
  struct Row {
    double zeta, u_zeta;
    VerdictStatus status;
    bool within;
    std::optional<int> level;
  };
  const Row rows[] = {
      {0.085, 0.010, VerdictStatus::indeterminate, true, std::nullopt},  // margin .005 < .010
      {0.075, 0.010, VerdictStatus::indeterminate, true, std::nullopt},  // misses by .005 < .010
      {0.100, 0.010, VerdictStatus::pass, false, 1},                     // margin .02 > .01
      {0.050, 0.010, VerdictStatus::fail, false, 2},                     // fails L1 by .03
      {0.085, NAN, VerdictStatus::pass, false, 1},                       // no uncertainty
      {0.021, 0.010, VerdictStatus::fail, false, std::nullopt},          // L1 fails, L2 within
  };
  for (const auto& r : rows) {
    CAPTURE(r.zeta, r.u_zeta);
    FakeSource src, cond;
    src.set("dutch_roll_damping_ratio", r.zeta).set("dutch_roll_natural_frequency", 2.0);
    if (std::isfinite(r.u_zeta)) {
      src.uncertainties["dutch_roll_damping_ratio"] = r.u_zeta;
      src.uncertainties["dutch_roll_natural_frequency"] = 0.01;
    }
    cond.set("dutch_roll_bank_sideslip_ratio", 1.0);  // omega^2 |phi/beta| = 4 < 20
    const auto vs =
        run(c, ctx_c(AircraftClass::III, Category::B), plan("rudder_doublet_5"), src, &cond);
    const auto& v = find(vs, "8785C-3.3.1.1", "rudder_doublet_5");
    CHECK(v.status == r.status);
    CHECK(v.within_uncertainty == r.within);
    CHECK(v.level_achieved == r.level);
    REQUIRE_FALSE(v.checks.empty());
    CHECK(v.checks[0].limit == Approx(0.08));
    if (r.within) {
      CHECK_THAT(v.reason, Catch::Contains("within uncertainty"));
      CHECK(v.uncertainty == Approx(r.u_zeta).epsilon(0.01));
      CHECK(has_note(v, "Level 2 is met, Level(s) 1 within uncertainty"));
    }
    if (r.zeta == 0.021) CHECK(has_note(v, "within uncertainty"));
    const auto& agg = find(vs, "8785C-3.3.1.1", "");
    CHECK(agg.within_uncertainty == r.within);
  }
}

TEST_CASE("engine: threshold reading within uncertainty", "[engine][uncertainty]") {
  // 8785A as applied: tau_R <= 1.4 s (Table III); 1.35 +- 0.1 straddles it, 1.2 +- 0.1 passes.
  const auto c = only(crit_a(), {"8785A-3.3.1.2"});
  for (const auto& [value, u, status] : std::vector<std::tuple<double, double, VerdictStatus>>{
           {1.35, 0.1, VerdictStatus::indeterminate},
           {1.2, 0.1, VerdictStatus::pass},
           {1.6, 0.1, VerdictStatus::fail}}) {
    FakeSource src;
    src.set("roll_mode_time_constant", value);
    src.uncertainties["roll_mode_time_constant"] = u;
    const auto vs = run(c, ctx_c(AircraftClass::III, Category::B), plan("aileron_pulse_5"), src);
    const auto& v = find(vs, "8785A-3.3.1.2", "aileron_pulse_5");
    CHECK(v.status == status);
    CHECK(v.within_uncertainty == (status == VerdictStatus::indeterminate));
  }
}
