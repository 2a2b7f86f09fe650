// Recorded flight-test traces: MC-135 simulations disguised as recorder files (another column
// order, radians, 50 Hz with jitter, biases, seeded noise) measure and grade like the clean
// simulation; a file with several maneuvers is segmented and each is measured.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/evaluation/recorded.hpp"
#include "fqcheck/io/case_file.hpp"
#include "fqcheck/io/trace_description.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/sim/simulate.hpp"
#include "support.hpp"

using namespace fqcheck;
using fqcheck::testing::source_path;
namespace id = measure::metric;

namespace {

ManeuverSpec plan_item(const std::string& id) {
  for (const auto& m : default_test_plan()) {
    if (m.id == id) return m;
  }
  FAIL("no plan item " << id);
  return {};
}

// Concatenates simulated maneuvers, each after `lead_s` of quiet flight, on one time base.
struct Recording {
  std::vector<double> t;
  std::map<std::string, std::vector<double>> ch;  // canonical units
};
// roll_in: a small aileron doublet 2-4 s into the lead-in, as a pilot sets up a bank before
// releasing the controls (the segmenter then reads the quiet stretch after it as the release).
void append(Recording& rec, const Trace& tr, double lead_s, bool roll_in = false) {
  const double t0 = rec.t.empty() ? 0.0 : rec.t.back() + 0.01;
  const auto names = {"beta", "p", "r", "phi", "psi", "ay", "delta_a", "delta_r", "delta_r_sas"};
  for (int k = 0; k < static_cast<int>(lead_s * 100); ++k) {
    rec.t.push_back(t0 + k * 0.01);
    for (const char* n : names) {
      const auto& v = tr.values(n);
      double x = std::string(n) == "phi" || std::string(n) == "psi" ? v.front() : 0.0;
      if (roll_in && std::string(n) == "delta_a" && k >= 200 && k < 400) x = k < 300 ? 3.0 : -3.0;
      rec.ch[n].push_back(x);
    }
  }
  const double t1 = t0 + lead_s;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    rec.t.push_back(t1 + tr.time()[i]);
    for (const char* n : names) rec.ch[n].push_back(tr.values(n)[i]);
  }
}

// Writes the recording like a data-acquisition system would: shuffled columns, radians,
// resampled to 50 Hz with timestamp jitter, constant biases, seeded noise of 1 % of peak.
std::string disguise(const Recording& rec, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  const double d2r = 3.14159265358979323846 / 180.0;
  std::map<std::string, double> peak;
  for (const auto& [n, v] : rec.ch) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    peak[n] = m;
  }
  std::ostringstream out;
  out << "# recorder export\nRUDDER [rad];P [rad/s];TIME [s];BETA [rad];PHI [rad];AIL [rad];R "
         "[rad/s];"
         "SAS_RUDDER [rad]\n";
  out.precision(10);
  for (std::size_t i = 0; i < rec.t.size(); i += 2) {  // 50 Hz
    const double t = rec.t[i] + (i > 0 ? jitter(rng) : 0.0);
    auto noisy = [&](const char* n, double bias) {
      return rec.ch.at(n)[i] + bias + 0.01 * peak[n] * unit(rng);
    };
    out << rec.ch.at("delta_r")[i] * d2r << ";" << noisy("p", 0.3) * d2r << ";" << t << ";"
        << noisy("beta", 0.2) * d2r << ";" << noisy("phi", 0.0) * d2r << ";"
        << rec.ch.at("delta_a")[i] * d2r << ";" << noisy("r", 0.0) * d2r << ";"
        << rec.ch.at("delta_r_sas")[i] * d2r << "\n";
  }
  return out.str();
}

const char* kDescription = R"(
[time]
column = "TIME"
unit = "s"
[channels.beta]
column = "BETA"
[channels.p]
column = "P"
[channels.r]
column = "R"
[channels.phi]
column = "PHI"
[channels.delta_a]
column = "AIL"
[channels.delta_r]
column = "RUDDER"
[channels.delta_r_sas]
column = "SAS_RUDDER"
)";

const measure::Measurement* get(const evaluation::ConfigurationResult& cfg, ManeuverPurpose p,
                                std::string_view metric) {
  for (const auto& m : cfg.maneuvers) {
    if (m.spec.purpose != p) continue;
    for (const auto& x : m.measurements) {
      if (x.metric == metric) return &x;
    }
  }
  return nullptr;
}

}  // namespace

TEST_CASE("a disguised MC-135 recording measures and grades like the clean simulation",
          "[evaluation][recorded]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  const auto cr = criteria::load_criteria(source_path("criteria/mil-f-8785a.toml"));
  // Cruise 1 yaw damper: a measurable p_osc/p_av (0.17) and psi_beta. (Near roll-rate
  // reversal, e.g. Power Approach YD at 0.95, p_osc/p_av is ill-conditioned: P2 ~ 0.)
  const auto sys = build_system(c, "cruise1", "yd");
  const auto doublet = plan_item("rudder_doublet_5");
  const auto step = plan_item("aileron_step_4");  // 6 deg sits at the 60-deg applicability edge
  Recording rec;
  append(rec, simulate(sys, doublet).trace, 5.0);
  append(rec, simulate(sys, step).trace, 8.0);

  // Clean reference: the undisguised recording through the same pipeline.
  std::vector<Channel> clean_channels;
  for (const auto& [n, v] : rec.ch) {
    const std::string unit = n == "p" || n == "r" ? "deg/s" : n == "ay" ? "ft/s^2" : "deg";
    clean_channels.push_back({n, unit, v});
  }
  const Trace clean_trace(rec.t, clean_channels);
  evaluation::RecordedOptions ropt;
  ropt.category = FlightPhaseCategory::B;
  const auto clean_analysis = evaluation::analyze_recorded(clean_trace, "clean", &cr, ropt);
  const auto* clean = &clean_analysis.result.conditions.front().configurations.front();
  REQUIRE(clean_analysis.segmentation.segments.size() == 2);

  const auto dir = std::filesystem::temp_directory_path() / "fqcheck-recorded";
  std::filesystem::create_directories(dir);
  const auto csv = dir / "recording.csv";
  for (const unsigned seed : {42u, 1u, 2u}) {
    INFO("noise seed " << seed);
    std::ofstream(csv) << disguise(rec, seed);
    const auto desc = io::parse_trace_description(kDescription, "recording.toml");
    const auto trace = io::read_described_trace(desc, csv);

    const auto analysis = evaluation::analyze_recorded(trace, "recording.csv", &cr, ropt);
    const auto& segments = analysis.segmentation.segments;
    REQUIRE(segments.size() == 2);
    CHECK(segments[0].kind == ManeuverKind::rudder_doublet);
    CHECK(segments[1].kind == ManeuverKind::aileron_step);
    const auto& got = analysis.result.conditions.front().configurations.front();

    struct Tol {
      ManeuverPurpose purpose;
      std::string_view metric;
      double relative, absolute;
    };
    const Tol checks[] = {
        {ManeuverPurpose::dutch_roll, id::dutch_roll_damping_ratio, 0.05, 0},
        {ManeuverPurpose::dutch_roll, id::dutch_roll_natural_frequency, 0.02, 0},
        {ManeuverPurpose::dutch_roll, id::dutch_roll_period, 0.02, 0},
        {ManeuverPurpose::small_roll, id::roll_rate_oscillation_ratio, 0.05, 0},
        {ManeuverPurpose::small_roll, id::sideslip_max_change, 0.05, 0},
        {ManeuverPurpose::small_roll, id::sideslip_phase, 0, 5.0},
        {ManeuverPurpose::small_roll, id::roll_rate_sideslip_phase, 0, 5.0},
    };
    for (const auto& t : checks) {
      INFO(t.metric);
      const auto* a = get(*clean, t.purpose, t.metric);
      const auto* b = get(got, t.purpose, t.metric);
      REQUIRE(a);
      REQUIRE(b);
      REQUIRE(a->ok());
      INFO("recorded: " << b->reason);
      REQUIRE(b->ok());
      const double tol = t.absolute > 0 ? t.absolute : t.relative * std::abs(a->value);
      CHECK(std::abs(a->value - b->value) <= tol);
    }
    // Same verdicts for every requirement served by these maneuvers.
    for (const auto& v : got.verdicts) {
      if (!v.aggregate) continue;
      for (const auto& w : clean->verdicts) {
        if (!w.aggregate || w.requirement_id != v.requirement_id) continue;
        INFO(v.requirement_id << " clean " << criteria::verdict_status_name(w.status)
                              << " recorded " << criteria::verdict_status_name(v.status));
        CHECK(v.status == w.status);
      }
    }
  }
}

TEST_CASE("recorded purposes follow the documented rule", "[evaluation][recorded]") {
  using evaluation::recorded_purpose;
  CHECK(recorded_purpose(ManeuverKind::rudder_doublet, 5, 10) == ManeuverPurpose::dutch_roll);
  CHECK(recorded_purpose(ManeuverKind::aileron_pulse, 5, 10) == ManeuverPurpose::roll_mode);
  CHECK(recorded_purpose(ManeuverKind::bank_release, NAN, 10) == ManeuverPurpose::spiral);
  CHECK(recorded_purpose(ManeuverKind::aileron_step, 20, 10) == ManeuverPurpose::large_roll);
  CHECK(recorded_purpose(ManeuverKind::aileron_step, -15, 10) == ManeuverPurpose::large_roll);
  CHECK(recorded_purpose(ManeuverKind::aileron_step, 6, 10) == ManeuverPurpose::small_roll);
  CHECK(recorded_purpose(ManeuverKind::aileron_doublet, 30, 10) == ManeuverPurpose::excitation);
}

TEST_CASE(
    "doublet - aileron step and bank-and-release in one file: three maneuvers - each measured",
    "[evaluation][recorded]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  const auto sys = build_system(c, "cruise1", "sas");
  Recording rec;
  append(rec, simulate(sys, plan_item("rudder_doublet_5")).trace, 5.0);
  append(rec, simulate(sys, plan_item("aileron_step_4")).trace, 8.0);
  append(rec, simulate(sys, plan_item("bank_release_20")).trace, 14.0, true);
  std::vector<Channel> channels;
  for (const auto& [n, v] : rec.ch) {
    channels.push_back({n, n == "p" || n == "r" ? "deg/s" : n == "ay" ? "ft/s^2" : "deg", v});
  }
  const Trace trace(rec.t, channels);
  const auto a = evaluation::analyze_recorded(trace, "three.csv", nullptr, {});
  const auto& seg = a.segmentation.segments;
  INFO(flighttest::segmentation_summary(a.segmentation));
  REQUIRE(seg.size() == 3);
  CHECK(seg[0].kind == ManeuverKind::rudder_doublet);
  CHECK(seg[1].kind == ManeuverKind::aileron_step);
  CHECK(seg[2].kind == ManeuverKind::bank_release);
  CHECK(seg[0].time_origin_s == Approx(5.0).margin(0.01));
  CHECK(a.segmentation.roll_in_inputs.size() == 1);
  const auto& cfg = a.result.conditions.front().configurations.front();
  const auto* zeta = get(cfg, ManeuverPurpose::dutch_roll, id::dutch_roll_damping_ratio);
  const auto* k = get(cfg, ManeuverPurpose::small_roll, id::roll_performance_ratio);
  const auto* spiral = get(cfg, ManeuverPurpose::spiral, id::spiral_time_to_double);
  REQUIRE(zeta);
  REQUIRE(k);
  REQUIRE(spiral);
  CHECK(zeta->ok());
  CHECK(k->ok());
  CHECK(spiral->ok());
  CHECK(std::isinf(spiral->value));  // Cruise 1 SAS spiral root -0.0053: convergent
}
