#pragma once
// A small CheckResult built by hand for the report tests (no simulation), and helpers to run
// the external validators (python3 jsonschema, xmllint).
//
// Case cases/mc135.toml (MC-135, Class III), condition cruise1 (Category B), two
// configurations:
//   sas    gated      aggregates: 3.3.1.1 pass, 3.3.1.3 pass (T_2 = +inf), 3.3.2.2
//                     indeterminate (reason contains <&">), 3.3.4 fail, 3.3.2.4 not_applicable
//   basic  not gated  aggregate 3.3.1.1 fail
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "fqcheck/evaluation/check_case.hpp"
#include "fqcheck/measure/metrics.hpp"

namespace fqcheck::testing {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr const char* kAwkwardReason =
    "too_few_extrema: fewer than 2 peaks <&\"> after 'input end'";

inline measure::Measurement sample_measured(std::string metric, double value, std::string unit) {
  measure::Provenance p;
  p.definition = "definition of " + metric;
  p.source = "thesis eq 3-1; MIL-F-8785C 3.3.1.1";
  p.channel = "beta";
  p.window_start_s = 2.0;
  p.window_end_s = 40.0;
  return measure::Measurement::measured(std::move(metric), value, std::move(unit), p);
}

inline criteria::Verdict sample_verdict(std::string requirement_id, std::string paragraph,
                                        std::string title, std::string maneuver_id,
                                        criteria::VerdictStatus status) {
  criteria::Verdict v;
  v.requirement_id = std::move(requirement_id);
  v.spec = "MIL-F-8785C";
  v.paragraph = std::move(paragraph);
  v.title = std::move(title);
  v.aggregate = maneuver_id.empty();
  v.maneuver_id = std::move(maneuver_id);
  v.status = status;
  v.aircraft_class = AircraftClass::III;
  v.category = FlightPhaseCategory::B;
  v.level_evaluated = 1;
  return v;
}

// A per-maneuver verdict and its aggregate (a copy with maneuver id cleared).
inline void add_with_aggregate(evaluation::ConfigurationResult& cfg, const criteria::Verdict& v) {
  cfg.verdicts.push_back(v);
  criteria::Verdict a = v;
  a.maneuver_id.clear();
  a.aggregate = true;
  a.notes.insert(a.notes.begin(), "worst of 1 maneuver(s) (" + v.maneuver_id + ": " +
                                      std::string(criteria::verdict_status_name(v.status)) +
                                      "); governing: " + v.maneuver_id);
  cfg.verdicts.push_back(a);
}

inline evaluation::CheckResult sample_check_result() {
  using criteria::Comparator;
  using criteria::VerdictStatus;
  namespace m = measure::metric;
  evaluation::CheckResult r;
  r.criteria_file = "criteria/mil-f-8785c.toml";
  r.criteria_spec = "MIL-F-8785C";
  r.criteria_title = "MIL-F-8785C lateral-directional";
  r.fqcheck_version = "0.1.0";
  r.level = 1;

  evaluation::CaseResult c;
  c.case_file.path = "cases/mc135.toml";
  c.case_file.aircraft_name = "MC-135";
  c.case_file.aircraft_class = AircraftClass::III;
  evaluation::ConditionResult cond;
  cond.condition.id = "cruise1";
  cond.condition.name = "Cruise 1";
  cond.condition.category = FlightPhaseCategory::B;
  cond.condition.true_airspeed_ft_s = 800.0;
  cond.condition.altitude_ft = 30000.0;

  // --- sas (gated) -------------------------------------------------------------------
  evaluation::ConfigurationResult sas;
  sas.id = "sas";
  sas.name = "Yaw damper";
  sas.gated = true;
  {
    modal::Mode dr;
    dr.kind = modal::ModeKind::dutch_roll;
    dr.real_part_per_s = -0.45;
    dr.imaginary_part_rad_s = 1.431;
    dr.oscillatory = true;
    dr.natural_frequency_rad_s = 1.5;
    dr.damping_ratio = 0.3;
    dr.period_s = 4.39;
    dr.phi_to_beta_ratio = 1.2;
    modal::Mode roll;
    roll.kind = modal::ModeKind::roll;
    roll.real_part_per_s = -1.25;
    roll.natural_frequency_rad_s = 1.25;
    roll.damping_ratio = 1.0;
    roll.time_constant_s = 0.8;
    roll.time_to_half_s = std::log(2.0) / 1.25;
    sas.modes.modes = {dr, roll};
    sas.modes.dutch_roll = 0;
    sas.modes.roll = 1;  // no spiral identified: written as null
  }
  sas.context.dutch_roll_period_s = evaluation::ContextValue{4.4, "trace: rudder_doublet_5"};
  sas.context.dutch_roll_damping_ratio =
      evaluation::ContextValue{0.3, "eigenvalue of the Dutch-roll mode"};

  evaluation::ManeuverResult doublet;
  doublet.spec.id = "rudder_doublet_5";
  doublet.spec.kind = ManeuverKind::rudder_doublet;
  doublet.spec.purpose = ManeuverPurpose::dutch_roll;
  doublet.spec.magnitude_deg = 5.0;
  doublet.spec.hold_s = 1.0;
  doublet.spec.second_hold_s = 1.0;
  doublet.spec.duration_s = 40.0;
  doublet.timing = {0.0, 2.0};
  auto zeta = sample_measured(std::string(m::dutch_roll_damping_ratio), 0.31, "1");
  zeta.provenance.points = {{"peak 1", 3.1, 1.2, "beta"}, {"peak 2", 7.5, 0.21, "beta"}};
  zeta.provenance.parameters = {{"ripple_fraction", 0.03}, {"log_decrement", 1.95}};
  zeta.provenance.tables = {
      {"peak pairs", {"t1_s", "t2_s", "ratio"}, {{3.1, 7.5, 5.7}, {7.5, kInf, kNaN}}}};
  doublet.measurements = {
      zeta, sample_measured(std::string(m::dutch_roll_natural_frequency), 1.52, "rad/s")};

  evaluation::ManeuverResult release;
  release.spec.id = "bank_release_20";
  release.spec.kind = ManeuverKind::bank_release;
  release.spec.purpose = ManeuverPurpose::spiral;
  release.spec.initial_bank_deg = 20.0;  // hold_s infinite, stop rule NaN (defaults)
  release.spec.duration_s = 60.0;
  release.timing = {0.0, kNaN};
  auto t2 = sample_measured(std::string(m::spiral_time_to_double), kInf, "s");
  t2.provenance.notes = {"convergent spiral: time to double is +inf"};
  release.measurements = {t2};

  evaluation::ManeuverResult step;
  step.spec.id = "aileron_step_20";
  step.spec.kind = ManeuverKind::aileron_step;
  step.spec.purpose = ManeuverPurpose::large_roll;
  step.spec.magnitude_deg = 20.0;
  step.spec.initial_bank_deg = -45.0;
  step.spec.stop_bank_change_deg = 90.0;
  step.spec.duration_s = 20.0;
  step.simulation.input_removed_s = 3.2;
  step.simulation.clipped = {{"rudder_limiter", 0.5, 1.25, +1}};
  step.timing = {0.0, 3.2};
  const auto k1 = sample_measured(std::string(m::roll_performance_ratio), 1.1, "1");
  auto k2 = sample_measured(std::string(m::roll_performance_ratio), 0.9, "1");
  k2.provenance.parameters = {{"bank_deg", 30.0}, {"time_s", 2.3}};
  const auto posc = measure::Measurement::indeterminate(std::string(m::roll_rate_oscillation_ratio),
                                                        "1", kAwkwardReason);
  step.measurements = {k1, k2, posc};
  sas.maneuvers = {doublet, release, step};

  const auto phi_beta = sample_measured(std::string(m::dutch_roll_bank_sideslip_ratio), 1.2, "1");

  auto v1 =
      sample_verdict("8785C-3.3.1.1", "3.3.1.1", "Lateral-directional oscillations (Dutch roll)",
                     "rudder_doublet_5", VerdictStatus::pass);
  v1.metric = std::string(m::dutch_roll_damping_ratio);
  v1.unit = "1";
  v1.value = 0.31;
  v1.limit = 0.08;
  v1.margin = 0.23;
  v1.level_achieved = 1;
  v1.limit_description = "Table VI, Level 1, Class III, Category B";
  v1.checks = {{"damping ratio (governing)", v1.metric, 0.31, "1", Comparator::at_least, 0.08, 0.23,
                true, true},
               {"natural frequency", std::string(m::dutch_roll_natural_frequency), 1.52, "rad/s",
                Comparator::at_least, 0.4, 1.12, true, true}};
  v1.measurements = {zeta, doublet.measurements[1], phi_beta};
  add_with_aggregate(sas, v1);

  auto v2 = sample_verdict("8785C-3.3.1.3", "3.3.1.3", "Spiral stability", "bank_release_20",
                           VerdictStatus::pass);
  v2.metric = std::string(m::spiral_time_to_double);
  v2.unit = "s";
  v2.value = kInf;
  v2.comparator = Comparator::greater_than;
  v2.limit = 20.0;
  v2.margin = kInf;
  v2.level_achieved = 1;
  v2.measurements = {t2};
  add_with_aggregate(sas, v2);

  auto v3 = sample_verdict("8785C-3.3.2.2", "3.3.2.2", "Roll rate oscillations <p_osc/p_av>",
                           "aileron_step_20", VerdictStatus::indeterminate);
  v3.metric = std::string(m::roll_rate_oscillation_ratio);
  v3.unit = "1";
  v3.comparator = Comparator::at_most;
  v3.reason = kAwkwardReason;
  v3.measurements = {posc};
  add_with_aggregate(sas, v3);

  auto v4 = sample_verdict("8785C-3.3.4", "3.3.4", "Roll control effectiveness", "aileron_step_20",
                           VerdictStatus::fail);
  v4.metric = std::string(m::roll_performance_ratio);
  v4.unit = "1";
  v4.value = 0.9;
  v4.limit = 1.0;
  v4.margin = -0.1;
  v4.measurements = {k2};
  add_with_aggregate(sas, v4);

  auto v5 = sample_verdict("8785C-3.3.2.4", "3.3.2.4", "Sideslip excursions", "",
                           VerdictStatus::not_applicable);
  v5.reason = "bank change 75 deg > 60 deg within max(T_d, 2 s): not a small input";
  sas.verdicts.push_back(v5);

  // --- basic (not gated) ------------------------------------------------------------
  evaluation::ConfigurationResult basic;
  basic.id = "basic";
  basic.name = "Basic airframe";
  basic.gated = false;
  evaluation::ManeuverResult doublet_basic = doublet;
  const auto zeta_basic = sample_measured(std::string(m::dutch_roll_damping_ratio), 0.05, "1");
  doublet_basic.measurements = {zeta_basic};
  basic.maneuvers = {doublet_basic};
  auto b1 =
      sample_verdict("8785C-3.3.1.1", "3.3.1.1", "Lateral-directional oscillations (Dutch roll)",
                     "rudder_doublet_5", VerdictStatus::fail);
  b1.metric = std::string(m::dutch_roll_damping_ratio);
  b1.unit = "1";
  b1.value = 0.05;
  b1.limit = 0.08;
  b1.margin = -0.03;
  b1.measurements = {zeta_basic};
  add_with_aggregate(basic, b1);

  cond.configurations = {sas, basic};
  c.conditions = {cond};
  r.cases = {c};
  return r;
}

// --- external validators -----------------------------------------------------------------

struct CommandResult {
  int exit_code = -1;  // -1: could not run / killed
  std::string output;  // stdout + stderr
};

inline std::filesystem::path scratch_dir() {
  static int counter = 0;
  auto d = std::filesystem::temp_directory_path() /
           ("fqcheck_report_tests_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::create_directories(d);
  return d;
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

inline CommandResult run_command(const std::string& command, const std::filesystem::path& dir) {
  const auto log = dir / "command_output.txt";
  const int rc = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  CommandResult r;
  if (rc != -1 && WIFEXITED(rc)) r.exit_code = WEXITSTATUS(rc);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  return r;
}

}  // namespace fqcheck::testing
