// The equivalent-system fit in the recorded-data path (evaluation/recorded.hpp): a recorder
// file made from a published airplane's state space (the Navion, NASA CR-96008 Table X-E,
// tests/data/airplanes/navion.toml), simulated by the library's own closed-loop simulation,
// written as CSV with seeded sensor noise and constant biases, read back through a trace
// description and analyzed. The truth is the eigenvalues of the airplane's linear model
// (modal::analyze_modes), not anything the fit or the readings compute.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/evaluation/recorded.hpp"
#include "fqcheck/io/case_file.hpp"
#include "fqcheck/io/trace_description.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/modal/modal_analysis.hpp"
#include "fqcheck/sim/simulate.hpp"
#include "support.hpp"

using namespace fqcheck;
namespace id = measure::metric;
using evaluation::CrossCheckOutcome;

namespace {

struct Truth {
  double zeta = 0, omega = 0, tau_r = 0, spiral = 0;
};

Truth navion_truth() {
  const auto c = load_case(testing::data_path("airplanes/navion.toml"));
  const auto modes = modal::analyze_modes(build_system(c, "fc1_dimensional", "basic").linear());
  const auto* dr = modal::find_mode(modes, modal::ModeKind::dutch_roll);
  const auto* roll = modal::find_mode(modes, modal::ModeKind::roll);
  REQUIRE(dr);
  REQUIRE(roll);
  const auto* spiral = modal::find_mode(modes, modal::ModeKind::spiral);
  REQUIRE(spiral);
  return {*dr->damping_ratio, dr->natural_frequency_rad_s, -1.0 / roll->real_part_per_s,
          spiral->real_part_per_s};
}

ManeuverSpec doublet(double magnitude_deg) {
  ManeuverSpec s;
  s.id = "doublet";
  s.kind = ManeuverKind::rudder_doublet;
  s.magnitude_deg = magnitude_deg;
  s.start_s = 1.0;
  s.hold_s = 0.7;
  s.second_hold_s = 0.7;
  s.duration_s = 14.0;
  return s;
}

ManeuverSpec pulse() {
  ManeuverSpec s;
  s.id = "pulse";
  s.kind = ManeuverKind::aileron_pulse;
  s.magnitude_deg = 3.0;
  s.start_s = 1.0;
  s.hold_s = 0.5;
  s.duration_s = 8.0;
  return s;
}

// The maneuvers one after the other, each preceded by `lead_s` of trimmed flight, at 100 Hz,
// written as a recorder would: noise 0.05 deg on beta and phi, 0.1 deg/s on p and r
// (std::mt19937, fixed seed), biases 0.2 deg on beta and 0.3 deg/s on p.
std::string recorder_csv(const std::vector<ManeuverSpec>& plan, double lead_s, unsigned seed) {
  const auto c = load_case(testing::data_path("airplanes/navion.toml"));
  const auto sys = build_system(c, "fc1_dimensional", "basic");
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::ostringstream out;
  out.precision(10);
  out << "TIME,BETA,P,R,PHI,AIL,RUD\n";
  double t0 = 0.0;
  const char* names[] = {"beta", "p", "r", "phi", "delta_a", "delta_r"};
  const double noise[] = {0.05, 0.1, 0.1, 0.05, 0.0, 0.0};
  const double bias[] = {0.2, 0.3, 0.0, 0.0, 0.0, 0.0};
  for (const auto& spec : plan) {
    const Trace tr = simulate(sys, spec).trace;
    const int lead = static_cast<int>(lead_s * 100);
    for (int k = 0; k < lead + static_cast<int>(tr.size()); ++k) {
      const bool in_lead = k < lead;
      const auto i = static_cast<std::size_t>(in_lead ? 0 : k - lead);
      out << t0 + 0.01 * k;
      for (int j = 0; j < 6; ++j) {
        const double x = in_lead && j != 3 ? 0.0 : tr.values(names[j])[i];
        out << "," << x + bias[j] + noise[j] * unit(rng);
      }
      out << "\n";
    }
    t0 += 0.01 * (lead + static_cast<int>(tr.size()));
  }
  return out.str();
}

const char* kDescription = R"(
[time]
column = "TIME"
unit = "s"
[channels.beta]
column = "BETA"
unit = "deg"
[channels.p]
column = "P"
unit = "deg/s"
[channels.r]
column = "R"
unit = "deg/s"
[channels.phi]
column = "PHI"
unit = "deg"
[channels.delta_a]
column = "AIL"
unit = "deg"
[channels.delta_r]
column = "RUD"
unit = "deg"
%SEGMENTS%
[metadata]
true_airspeed_ft_s = "176.0"
theta0_deg = "0.0"
axes = "stability"
)";

// The two-maneuver file's segments named by hand (its layout is known: the doublet block
// ends at 19.0 s, the pulse block follows), so that the test does not depend on the automatic
// segmentation's classification.
const char* kTwoSegments = R"(
[[segments]]
id = "doublet"
kind = "rudder-doublet"
start_s = 0.0
end_s = 19.0
[[segments]]
id = "pulse"
kind = "aileron-pulse"
start_s = 19.0
)";

// MIL-F-8785C with its modal requirements (3.3.1.1-3.3.1.4, basis = equivalent_system in the
// file) named `basis` instead, from the file's text (the loader's parsing of each basis).
criteria::Criteria criteria_8785c_with_modal_basis(const std::string& basis) {
  std::ifstream in(testing::source_path("criteria/mil-f-8785c.toml"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string from = "\nbasis = \"equivalent_system\"", to = "\nbasis = \"" + basis + "\"";
  int replaced = 0;
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
    ++replaced;
  }
  REQUIRE(replaced == 4);
  const auto path = std::filesystem::temp_directory_path() / ("fqcheck-8785c-" + basis + ".toml");
  std::ofstream(path) << text;
  return criteria::load_criteria(path);
}

criteria::Criteria criteria_8785c_equivalent_system() {
  return criteria_8785c_with_modal_basis("equivalent_system");
}

struct Recording {
  Trace trace;
  evaluation::RecordedOptions options;
};

Recording read_recording(const std::string& csv_text, const std::string& name,
                         const char* segments = "") {
  const auto dir = std::filesystem::temp_directory_path() / "fqcheck-recorded-cross-check";
  std::filesystem::create_directories(dir);
  const auto csv = dir / name;
  std::ofstream(csv) << csv_text;
  std::string text = kDescription;
  text.replace(text.find("%SEGMENTS%"), 10, segments);
  const auto desc = io::parse_trace_description(text, "recording.toml");
  Recording r{io::read_described_trace(desc, csv), {}};
  r.options.aircraft_class = AircraftClass::I;
  r.options.category = FlightPhaseCategory::B;
  r.options.described_segments = desc.segments;
  return r;
}

const evaluation::CrossCheck* find_check(const evaluation::ManeuverResult& m,
                                         std::string_view metric) {
  for (const auto& c : m.cross_checks)
    if (c.metric == metric) return &c;
  return nullptr;
}

const criteria::Verdict* aggregate_of(const evaluation::ConfigurationResult& cfg,
                                      std::string_view paragraph) {
  for (const auto& v : cfg.verdicts)
    if (v.aggregate && v.paragraph == paragraph) return &v;
  return nullptr;
}

}  // namespace

TEST_CASE(
    "recorded Navion doublet and pulse: fitted modes within 10 and 5 percent of the eigenvalues",
    "[evaluation][recorded][equivalent]") {
  const Truth truth = navion_truth();
  const auto cr = criteria_8785c_equivalent_system();
  for (const unsigned seed : {7u, 8u, 9u}) {
    INFO("seed " << seed);
    const auto rec = read_recording(recorder_csv({doublet(5.0), pulse()}, 5.0, seed), "navion.csv",
                                    kTwoSegments);
    const auto a = evaluation::analyze_recorded(rec.trace, "navion.csv", &cr, rec.options);
    const auto& cfg = a.result.conditions.front().configurations.front();
    REQUIRE(cfg.maneuvers.size() == 2);
    REQUIRE(a.fits.size() == 2);
    CHECK(cfg.maneuvers[0].spec.kind == ManeuverKind::rudder_doublet);
    CHECK(cfg.maneuvers[1].spec.kind == ManeuverKind::aileron_pulse);
    const auto& fd = a.fits[0];
    const auto& fp = a.fits[1];
    INFO(fd.summary.FullReport());
    INFO(fp.summary.FullReport());
    REQUIRE(fd.attempted);
    REQUIRE(fp.attempted);
    CHECK(fd.rudder_input == "delta_r");
    // Dutch roll from the doublet's fit, roll mode from the pulse's.
    const auto& md = fd.summary.modes;
    const auto& mp = fp.summary.modes;
    REQUIRE(md.dutch_roll_damping_ratio.identifiable);
    REQUIRE(md.dutch_roll_natural_frequency.identifiable);
    REQUIRE(mp.roll_mode_time_constant.identifiable);
    CHECK(std::abs(md.dutch_roll_damping_ratio.value - truth.zeta) <= 0.10 * truth.zeta);
    CHECK(std::abs(md.dutch_roll_natural_frequency.value - truth.omega) <= 0.05 * truth.omega);
    CHECK(std::abs(mp.roll_mode_time_constant.value - truth.tau_r) <= 0.05 * truth.tau_r);
    // The doublet's rudder-only window cannot support the roll mode, the pulse's aileron-only
    // window not the Dutch roll: both fits say so.
    CHECK_FALSE(fd.summary.valid);
    CHECK_FALSE(md.roll_mode_time_constant.identifiable);
    CHECK_FALSE(mp.dutch_roll_damping_ratio.identifiable);
    CHECK(fd.fit_time_s > 0.0);
    CHECK(fd.fit_time_s < 5.0);

    // The doublet's zeta_d reading is cross-checked against the doublet's fit, and agrees.
    const auto* xz = find_check(cfg.maneuvers[0], id::dutch_roll_damping_ratio);
    REQUIRE(xz);
    CHECK(xz->counterpart == "equivalent system fitted to " + cfg.maneuvers[0].spec.id);
    CHECK(xz->model == Approx(md.dutch_roll_damping_ratio.value));
    CHECK(std::isfinite(xz->counterpart_standard_error));
    CHECK(xz->outcome == CrossCheckOutcome::agree);
    // The pulse's tau_R reading against the pulse's fit: compared (agree or disagree), never
    // left out.
    const auto* xt = find_check(cfg.maneuvers[1], id::roll_mode_time_constant);
    REQUIRE(xt);
    CHECK(xt->outcome != CrossCheckOutcome::not_comparable);
    CHECK(xt->model == Approx(mp.roll_mode_time_constant.value));

    // 8785C names basis = equivalent_system for 3.3.1.1 and 3.3.1.2: graded once on the fit.
    const auto* v1 = aggregate_of(cfg, "3.3.1.1");
    const auto* v2 = aggregate_of(cfg, "3.3.1.2");
    const auto* v3 = aggregate_of(cfg, "3.3.1.3");
    REQUIRE(v1);
    REQUIRE(v2);
    REQUIRE(v3);
    CHECK(v1->basis == "equivalent_system");
    CHECK(v1->governing_maneuver_id == "equivalent_system");
    CHECK(v2->basis == "equivalent_system");
    // The 3.3.1.2 value is the pulse fit's tau_R (the best-supported roll mode of the file).
    CHECK(v2->value == Approx(mp.roll_mode_time_constant.value));
    // 3.3.1.3: on a fit that identifies the spiral root (2 sigma excludes 0), else on the
    // readings (there is no bank-and-release: indeterminate). The Navion's spiral is
    // convergent (eigenvalue < 0): T_2 = +inf.
    const double lam = md.spiral_root.value;
    INFO("spiral: true " << truth.spiral << " 1/s, doublet fit " << lam << " +- "
                         << md.spiral_root.standard_error << ", pulse fit "
                         << mp.spiral_root.value);
    if (v3->basis == "equivalent_system") {
      CHECK(std::isinf(v3->value));
      CHECK(v3->status == criteria::VerdictStatus::pass);
    } else {
      CHECK(v3->basis == "time_history (equivalent system not valid)");
      CHECK(v3->status == criteria::VerdictStatus::indeterminate);
    }
    CHECK(lam < 0.0);
    CHECK(std::abs(lam - truth.spiral) <= 0.3 * std::abs(truth.spiral));
  }
}

TEST_CASE("a deliberately wrong reading is flagged by the fit cross-check",
          "[evaluation][recorded][equivalent]") {
  const auto cr = criteria_8785c_equivalent_system();
  const auto rec =
      read_recording(recorder_csv({doublet(5.0), pulse()}, 5.0, 11u), "wrong.csv", kTwoSegments);
  auto a = evaluation::analyze_recorded(rec.trace, "wrong.csv", &cr, rec.options);
  auto& cfg = a.result.conditions.front().configurations.front();
  auto& m = cfg.maneuvers[0];
  const auto* v1 = aggregate_of(cfg, "3.3.1.1");
  REQUIRE(v1);
  CHECK_FALSE(v1->model_disagreement);
  // zeta_d read 40 % high (as a truncated or contaminated record would give it).
  auto wrong = m.measurements;
  bool changed = false;
  for (auto& r : wrong) {
    if (r.metric == id::dutch_roll_damping_ratio && r.ok()) {
      r.value *= 1.4;
      changed = true;
    }
  }
  REQUIRE(changed);
  m.cross_checks = evaluation::cross_check_readings_against_fit(
      m.simulation.trace, m.spec, m.timing, wrong, a.fits[0].summary, m.spec.id);
  const auto* x = find_check(m, id::dutch_roll_damping_ratio);
  REQUIRE(x);
  CHECK(x->outcome == CrossCheckOutcome::disagree);
  evaluation::mark_model_disagreements(cfg);
  v1 = aggregate_of(cfg, "3.3.1.1");
  CHECK(v1->model_disagreement);
  bool named = false;
  for (const auto& n : v1->notes)
    named = named || n.find("the equivalent system fitted to") != std::string::npos;
  CHECK(named);
}

TEST_CASE("an under-excited record gives an invalid fit and no false flag",
          "[evaluation][recorded][equivalent]") {
  const auto cr = criteria_8785c_equivalent_system();

  // A 0.2-deg doublet: 0.4 deg peak to peak, under the fit's 0.5-deg excitation threshold.
  auto rec = read_recording(recorder_csv({doublet(0.2)}, 2.0, 21u), "under_excited.csv");
  rec.options.whole_trace_kind = ManeuverKind::rudder_doublet;
  auto a = evaluation::analyze_recorded(rec.trace, "under_excited.csv", &cr, rec.options);
  auto& cfg = a.result.conditions.front().configurations.front();
  REQUIRE(a.fits.size() == 1);
  REQUIRE(a.fits[0].attempted);
  const auto& fit = a.fits[0].summary;
  CHECK_FALSE(fit.valid);
  bool flagged = false;
  for (const auto& f : fit.flags) flagged = flagged || f.code == "no_rudder_excitation";
  CHECK(flagged);
  // Every Dutch-roll cross-check is not comparable, whatever the reading.
  auto& m = cfg.maneuvers[0];
  const auto* x = find_check(m, id::dutch_roll_damping_ratio);
  REQUIRE(x);
  CHECK(x->outcome == CrossCheckOutcome::not_comparable);
  CHECK(x->counterpart_validity.rfind("not valid", 0) == 0);
  for (const auto& v : cfg.verdicts) CHECK_FALSE(v.model_disagreement);
  const auto* v1 = aggregate_of(cfg, "3.3.1.1");
  REQUIRE(v1);
  CHECK(v1->basis == "time_history (equivalent system not valid)");
  // Even a reading made deliberately wrong raises no flag against this fit.
  auto wrong = m.measurements;
  for (auto& r : wrong) {
    if (r.metric == id::dutch_roll_damping_ratio) {
      r = measure::Measurement::measured(r.metric, 3.0, r.unit, r.provenance);
    }
  }
  m.cross_checks = evaluation::cross_check_readings_against_fit(m.simulation.trace, m.spec,
                                                                m.timing, wrong, fit, "1");
  for (const auto& c : m.cross_checks) CHECK(c.outcome != CrossCheckOutcome::disagree);
  evaluation::mark_model_disagreements(cfg);
  for (const auto& v : cfg.verdicts) CHECK_FALSE(v.model_disagreement);
}

TEST_CASE("no true airspeed: the fit is not attempted and the cross-checks say why",
          "[evaluation][recorded][equivalent]") {
  std::string why;
  const Trace bare({0.0, 1.0}, {{"beta", "deg", {0.0, 0.0}}});
  CHECK_FALSE(evaluation::equivalent_system_condition_from_metadata(bare, &why));
  CHECK(why.find("true_airspeed_ft_s") != std::string::npos);
  const auto c = evaluation::equivalent_system_condition_from_metadata(
      bare.with_metadata("true_airspeed_ft_s", "774")
          .with_metadata("axes", "body")
          .with_metadata("theta0_deg", "6.8"),
      &why);
  REQUIRE(c);
  CHECK(c->true_airspeed_ft_s == 774.0);
  CHECK(c->axes == DerivativeAxes::body);
  CHECK(c->theta0_deg == 6.8);
  CHECK_FALSE(evaluation::equivalent_system_condition_from_metadata(
      bare.with_metadata("true_airspeed_ft_s", "fast"), &why));
}

TEST_CASE("criteria basis equivalent_system is parsed and grades a simulated airplane as modes",
          "[evaluation][recorded][equivalent]") {
  const auto eq = criteria::load_criteria(testing::source_path("criteria/mil-f-8785c.toml"));
  const auto modes = criteria_8785c_with_modal_basis("modes");
  int n = 0;
  for (const auto& q : eq.requirements) n += q.basis == criteria::GradingBasis::equivalent_system;
  CHECK(n == 4);  // 3.3.1.1 - 3.3.1.4
  CHECK(criteria::grading_basis_name(criteria::GradingBasis::equivalent_system) ==
        "equivalent_system");
  // Simulated data: exactly the verdicts of basis = modes (status, value, basis, notes).
  const auto c = load_case(testing::data_path("airplanes/navion.toml"));
  evaluation::CheckOptions opt;
  opt.conditions = {"fc1_dimensional"};
  const auto a = evaluation::check_case(c, eq, opt);
  const auto b = evaluation::check_case(c, modes, opt);
  const auto& va = a.conditions.front().configurations.front().verdicts;
  const auto& vb = b.conditions.front().configurations.front().verdicts;
  REQUIRE(va.size() == vb.size());
  int modal = 0;
  for (std::size_t i = 0; i < va.size(); ++i) {
    INFO(va[i].requirement_id);
    CHECK(va[i].requirement_id == vb[i].requirement_id);
    CHECK(va[i].status == vb[i].status);
    CHECK(va[i].basis == vb[i].basis);
    CHECK(va[i].notes == vb[i].notes);
    CHECK((va[i].value == vb[i].value || (std::isnan(va[i].value) && std::isnan(vb[i].value))));
    modal += va[i].basis == "modes";
  }
  CHECK(modal >= 8);  // four modal requirements, per maneuver "linear_model" and aggregate
}

TEST_CASE(
    "corpus 747 approach: a doublet followed by a bank-and-release is fitted over its whole "
    "free response and recovers the Dutch roll",
    "[evaluation][recorded][equivalent]") {
  // tests/data/recorded-corpus/b747_fc2_approach_20hz: 20 Hz, noise and biases, an 8-deg
  // rudder doublet that leaves the bank to the spiral (a bank-and-release segment follows
  // it without a new input). Truth: the eigenvalues of the generator's own state space
  // (b747_fc2_approach_20hz.truth.json, NASA CR-2144 derivatives): zeta_d 0.10645, omega_nd
  // 0.74706 rad/s. The release is not a new excitation, so it must not end the fit window
  // (it did: a 14-s window, under two Dutch-roll periods, and no Dutch-roll support).
  const std::filesystem::path dir = testing::source_path("tests/data/recorded-corpus");
  const auto desc = io::read_trace_description_file(dir / "b747_fc2_approach_20hz.toml");
  const Trace trace = io::read_described_trace(desc, dir / "b747_fc2_approach_20hz.csv");
  const auto a = evaluation::analyze_recorded(trace, "b747_fc2_approach_20hz.csv", nullptr, {});
  const auto& segments = a.segmentation.segments;
  REQUIRE(segments.size() >= 2);
  REQUIRE(segments[0].kind == ManeuverKind::rudder_doublet);
  REQUIRE(segments[1].kind == ManeuverKind::bank_release);
  REQUIRE(a.fits.size() == segments.size());
  const auto& fit = a.fits[0];
  INFO(fit.summary.FullReport());
  REQUIRE(fit.attempted);
  CHECK(fit.window_end_s - segments[0].input_end_s > 2.0 * 8.4586);  // two periods after
  const auto& m = fit.summary.modes;
  REQUIRE(m.dutch_roll_damping_ratio.identifiable);
  REQUIRE(m.dutch_roll_natural_frequency.identifiable);
  CHECK(std::abs(m.dutch_roll_damping_ratio.value - 0.10645) <= 0.10 * 0.10645);
  CHECK(std::abs(m.dutch_roll_natural_frequency.value - 0.74706) <= 0.05 * 0.74706);
}
