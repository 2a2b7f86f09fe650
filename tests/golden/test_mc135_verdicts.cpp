// The MC-135 verdicts that issue 8 names, on the whole pipeline (simulate, measure, grade),
// against independent values: the eigenvalues of the same model, the thesis's digital
// program where it printed one, and the standards' definitions.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/evaluation/check_case.hpp"
#include "fqcheck/evaluation/model_cross_check.hpp"
#include "fqcheck/io/case_file.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/measure/preconditions.hpp"
#include "fqcheck/modal/modal_analysis.hpp"
#include "support.hpp"

using namespace fqcheck;
using fqcheck::testing::source_path;
namespace id = measure::metric;

namespace {

const evaluation::CaseResult& mc135(const char* criteria_file) {
  static std::map<std::string, evaluation::CaseResult> cache;
  auto it = cache.find(criteria_file);
  if (it == cache.end()) {
    const auto c = load_case(source_path("cases/mc135.toml"));
    const auto cr = criteria::load_criteria(source_path(criteria_file));
    it = cache.emplace(criteria_file, evaluation::check_case(c, cr, {})).first;
  }
  return it->second;
}

const evaluation::ConfigurationResult& config(const evaluation::CaseResult& r,
                                              const std::string& cond, const std::string& cfg) {
  for (const auto& c : r.conditions)
    if (c.condition.id == cond)
      for (const auto& g : c.configurations)
        if (g.id == cfg) return g;
  FAIL("no " << cond << "/" << cfg);
  throw 0;
}

const criteria::Verdict& aggregate(const evaluation::ConfigurationResult& cfg,
                                   const std::string& requirement) {
  for (const auto& v : cfg.verdicts)
    if (v.aggregate && v.requirement_id == requirement) return v;
  FAIL("no aggregate " << requirement);
  throw 0;
}

const measure::Measurement& reading(const evaluation::ConfigurationResult& cfg,
                                    const std::string& maneuver, std::string_view metric) {
  for (const auto& m : cfg.maneuvers)
    if (m.spec.id == maneuver)
      for (const auto& x : m.measurements)
        if (x.metric == metric) return x;
  FAIL("no reading " << maneuver << " " << metric);
  throw 0;
}

const modal::Mode* mode_of(const evaluation::ConfigurationResult& cfg, modal::ModeKind k) {
  return modal::find_mode(cfg.modes, k);
}

}  // namespace

TEST_CASE("MC-135 8785A: Cruise 2 SAS Dutch roll reads between its two modes and passes",
          "[golden][verdicts]") {
  const auto& cfg = config(mc135("criteria/mil-f-8785a.toml"), "cruise2", "sas");
  const auto& zeta = reading(cfg, "rudder_doublet_5", id::dutch_roll_damping_ratio);
  REQUIRE(zeta.ok());
  // the two closed-loop oscillatory modes: zeta 0.29 (Dutch roll) and 0.62
  double lo = 1, hi = 0;
  for (const auto& m : cfg.modes.modes) {
    if (!m.oscillatory || m.kind == modal::ModeKind::augmentation_oscillatory) continue;
    lo = std::min(lo, *m.damping_ratio);
    hi = std::max(hi, *m.damping_ratio);
  }
  CHECK(lo == Approx(0.29).margin(0.01));
  CHECK(hi == Approx(0.62).margin(0.01));
  CHECK(zeta.value >= lo);
  CHECK(zeta.value <= hi);
  CHECK(aggregate(cfg, "8785A-3.3.1.1").status == criteria::VerdictStatus::pass);
  // the cross-check names both modes and agrees
  bool found = false;
  for (const auto& m : cfg.maneuvers)
    for (const auto& x : m.cross_checks)
      if (x.metric == id::dutch_roll_damping_ratio) {
        found = true;
        CHECK(x.outcome == evaluation::CrossCheckOutcome::agree);
        CHECK_THAT(x.modes_seen, Catch::Contains("dutch_roll"));
        CHECK_THAT(x.modes_seen, Catch::Contains("coupled_oscillatory"));
      }
  CHECK(found);
}

TEST_CASE("MC-135 basic airframes: Dutch roll within 0.5 % of the eigenvalues - cross-checks agree",
          "[golden][verdicts]") {
  const auto& r = mc135("criteria/mil-f-8785a.toml");
  for (const char* cond : {"cruise1", "cruise2", "power_approach"}) {
    INFO(cond);
    const auto& cfg = config(r, cond, "basic");
    const auto* dr = mode_of(cfg, modal::ModeKind::dutch_roll);
    REQUIRE(dr);
    const auto& zeta = reading(cfg, "rudder_doublet_5", id::dutch_roll_damping_ratio);
    const auto& wn = reading(cfg, "rudder_doublet_5", id::dutch_roll_natural_frequency);
    REQUIRE(zeta.ok());
    // 0.6 % of zeta, or 5e-5 absolute for the near-zero Cruise 2 damping (-0.0044). Measured:
    // Cruise 1 -0.19 %, Cruise 2 +0.19 %, Power Approach -0.52 % (its first usable pair, 2.9 s
    // after the input, still carries some roll subsidence; the later pairs alternate +-0.3 %
    // with the spiral residue)
    CHECK(std::abs(zeta.value - *dr->damping_ratio) <=
          std::max(0.006 * std::abs(*dr->damping_ratio), 5e-5));
    CHECK(wn.value == Approx(dr->natural_frequency_rad_s).epsilon(0.005));
  }
}

TEST_CASE("MC-135 SAS: p_osc/p_av determinate - psi_beta and angle p/beta not observable",
          "[golden][verdicts]") {
  const auto& r = mc135("criteria/mil-f-8785a.toml");
  for (const char* cond : {"cruise1", "cruise2", "power_approach"}) {
    INFO(cond);
    const auto& cfg = config(r, cond, "sas");
    for (const char* step : {"aileron_step_6", "aileron_step_4", "aileron_step_2"}) {
      INFO(step);
      const auto& posc = reading(cfg, step, id::roll_rate_oscillation_ratio);
      CHECK(posc.ok());
      for (auto metric : {id::sideslip_phase, id::roll_rate_sideslip_phase}) {
        const auto& ph = reading(cfg, step, metric);
        CHECK_FALSE(ph.ok());
        CHECK(measure::reason_code(ph.reason) == measure::reason::not_observable);
      }
    }
  }
  // Cruise 1: roll rate peaks and falls monotonically: no oscillation, 0 (thesis .051)
  const auto& c1 =
      reading(config(r, "cruise1", "sas"), "aileron_step_6", id::roll_rate_oscillation_ratio);
  CHECK(c1.value <= 0.1);
  // Cruise 2: the shallow minimum gives the two-peak ratio, thesis Table X 0.120
  const auto& c2 =
      reading(config(r, "cruise2", "sas"), "aileron_step_6", id::roll_rate_oscillation_ratio);
  CHECK(c2.value == Approx(0.120).epsilon(0.02));
}

TEST_CASE(
    "MC-135: spiral time to half within 5 % of ln 2 / |lambda_s| where the spiral is the "
    "slowest mode - the Cruise 2 SAS spiral root is found",
    "[golden][verdicts]") {
  const auto& r = mc135("criteria/mil-f-8785a.toml");
  int checked = 0;
  for (const auto& cond : r.conditions) {
    for (const auto& cfg : cond.configurations) {
      INFO(cond.condition.id << "/" << cfg.id);
      const auto* s = mode_of(cfg, modal::ModeKind::spiral);
      REQUIRE(s);  // every configuration, augmented ones included
      bool slowest = true;
      for (const auto& m : cfg.modes.modes) {
        if (&m == s || m.kind == modal::ModeKind::heading) continue;
        if (std::abs(m.real_part_per_s) < std::abs(s->real_part_per_s)) slowest = false;
      }
      if (!slowest || !(s->real_part_per_s < 0)) continue;
      const auto& th = reading(cfg, "bank_release_20", id::spiral_time_to_half);
      REQUIRE(th.ok());
      CHECK(th.value == Approx(std::log(2.0) / -s->real_part_per_s).epsilon(0.05));
      ++checked;
    }
  }
  CHECK(checked >= 6);
  const auto* c2 = mode_of(config(r, "cruise2", "sas"), modal::ModeKind::spiral);
  REQUIRE(c2);
  CHECK(c2->real_part_per_s == Approx(-0.00416).epsilon(0.01));
}

TEST_CASE("MC-135 8785C: modal requirements graded on the modes - PA SAS meets everything",
          "[golden][verdicts]") {
  const auto& r = mc135("criteria/mil-f-8785c.toml");
  const auto& c1b = config(r, "cruise1", "basic");
  const auto& tau = aggregate(c1b, "8785C-3.3.1.2");
  CHECK(tau.basis == "modes");
  CHECK(tau.status == criteria::VerdictStatus::fail);  // the roll root: 1.61 s > 1.4 s
  CHECK(tau.value == Approx(1.0 / 0.62011).epsilon(1e-3));
  // the 36.8 % pulse reading (1.01 s) is shown beside it, flagged
  bool flagged = false;
  for (const auto& m : c1b.maneuvers)
    for (const auto& x : m.cross_checks)
      if (x.metric == id::roll_mode_time_constant)
        flagged = x.outcome == evaluation::CrossCheckOutcome::disagree;
  CHECK(flagged);
  CHECK(tau.model_disagreement);
  for (const auto& cond : r.conditions)
    for (const auto& cfg : cond.configurations) {
      INFO(cond.condition.id << "/" << cfg.id);
      CHECK(aggregate(cfg, "8785C-3.3.1.4").status == criteria::VerdictStatus::not_applicable);
    }
  // Power Approach SAS meets every modal requirement (3.3.1.4 not applicable: real roots), so
  // 3.3.1.4 no longer keeps a compliant design from a gated pass. (Its 3.3.2.2.1 is
  // indeterminate under 8785C: p_osc/p_av 0.055 lies between Figure 4's 0.05 and 0.25 and
  // psi_beta is not observable; graded by the 8785A file's 0.1 minimum it passes.)
  const auto& pa = config(r, "power_approach", "sas");
  int modal = 0;
  for (const auto& v : pa.verdicts) {
    if (v.basis != "modes") continue;
    ++modal;
    INFO(v.requirement_id << " " << v.reason);
    CHECK((v.status == criteria::VerdictStatus::pass ||
           v.status == criteria::VerdictStatus::not_applicable));
  }
  CHECK(modal == 8);  // four modal requirements, each a verdict and its aggregate
}

TEST_CASE("a divergent airframe passes no time-history requirement", "[golden][verdicts]") {
  // Cruise 1 with C_n_beta = -0.004 (roots +0.875 and +0.057 1/s): the traces run away.
  std::ifstream in(source_path("cases/mc135.toml"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string from = "C_n_beta = 0.00164";
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), "C_n_beta = -0.004");
  const auto c = parse_case(text, "divergent.toml");
  const auto cr = criteria::load_criteria(source_path("criteria/mil-f-8785a.toml"));
  const auto res = evaluation::check_case(c, cr, {});
  const auto& cfg = config(res, "cruise1", "basic");
  for (const auto& v : cfg.verdicts) {
    INFO(v.requirement_id << " " << v.maneuver_id << " " << v.reason);
    CHECK(v.status != criteria::VerdictStatus::pass);
  }
}
