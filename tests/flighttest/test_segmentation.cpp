#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "fqcheck/flighttest/conditioning.hpp"
#include "fqcheck/flighttest/segmentation.hpp"
#include "fqcheck/io/csv.hpp"

using namespace fqcheck;
using namespace fqcheck::flighttest;

namespace {

// Piecewise-linear control: (time, value) breakpoints, constant outside.
double pwl(const std::vector<std::pair<double, double>>& pts, double t) {
  if (t <= pts.front().first) return pts.front().second;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (t <= pts[i].first) {
      const auto [t0, v0] = pts[i - 1];
      const auto [t1, v1] = pts[i];
      return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
    }
  }
  return pts.back().second;
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// A 200-s, 50-Hz record: rudder doublet +-5 deg (50 % at 10.1 s, removed 12.1 s), aileron
// step 4 deg (50 % at 50.15 s, removed 55.15 s), roll-in to 20 deg bank 80-83 s, release.
// Inputs have linear ramps, so the 50 % instants are known exactly; responses are analytic
// shapes of plausible size. A series yaw damper moves the rudder by up to 0.8 deg throughout.
Trace multi_maneuver_record() {
  const double dt = 0.02;
  const std::vector<std::pair<double, double>> rudder{{10.0, 0.0},  {10.2, 5.0},  {11.0, 5.0},
                                                      {11.4, -5.0}, {12.0, -5.0}, {12.2, 0.0}};
  const std::vector<std::pair<double, double>> aileron{
      {50.0, 0.0}, {50.3, 4.0},  {55.0, 4.0},  {55.3, 0.0},                             // step
      {80.0, 0.0}, {80.1, -3.0}, {81.5, -3.0}, {81.6, 3.0}, {83.0, 3.0}, {83.1, 0.0}};  // roll-in
  std::vector<double> t, beta, p, r, phi, da, dr, sas;
  const double tau_r = 0.8, p_ss = 6.0;
  // Bank at the step removal (55.15 s), then after the roll-mode decay.
  for (int i = 0; i <= 10000; ++i) {
    const double x = i * dt;
    t.push_back(x);
    const double noise = 0.05 * std::sin(37.0 * x) + 0.03 * std::sin(91.0 * x);
    da.push_back(pwl(aileron, x) + noise);
    const double dr_pilot = pwl(rudder, x) + 0.5 * noise;
    const double a = x > 10.1 ? x - 10.1 : 0.0;
    const double b = x > 50.15 ? x - 50.15 : 0.0;
    const double dutch =
        2.0 * std::exp(-0.2 * a) * std::sin(1.3 * a) + 0.4 * std::exp(-0.2 * b) * std::sin(1.3 * b);
    beta.push_back(dutch);
    r.push_back(-0.8 * dutch);
    const double s = 0.8 * std::sin(1.3 * x) * std::exp(-0.01 * x);  // yaw damper motion
    sas.push_back(s);
    dr.push_back(dr_pilot + s);
    // Roll: step response 50.15-55.15 s, decay after, roll-in 80-83 s to 20 deg, spiral.
    double pp = 0.0, ph = 0.0;
    const double t_on = 50.15, t_off = 55.15;
    const double p_off = p_ss * (1.0 - std::exp(-(t_off - t_on) / tau_r));
    const double phi_off =
        p_ss * ((t_off - t_on) - tau_r * (1.0 - std::exp(-(t_off - t_on) / tau_r)));
    const double phi_settled = phi_off + p_off * tau_r;
    if (x > t_on && x <= t_off) {
      pp = p_ss * (1.0 - std::exp(-(x - t_on) / tau_r));
      ph = p_ss * ((x - t_on) - tau_r * (1.0 - std::exp(-(x - t_on) / tau_r)));
    } else if (x > t_off && x <= 80.0) {
      pp = p_off * std::exp(-(x - t_off) / tau_r);
      ph = phi_settled - p_off * tau_r * std::exp(-(x - t_off) / tau_r);
    } else if (x > 80.0 && x <= 83.0) {
      const double phi80 = phi_settled - p_off * tau_r * std::exp(-(80.0 - t_off) / tau_r);
      const double u = (x - 80.0) / 3.0;
      ph = phi80 + (20.0 - phi80) * smoothstep(u);
      pp = (20.0 - phi80) * 6.0 * u * (1.0 - u) / 3.0;
    } else if (x > 83.0) {
      ph = 20.0 * std::exp((x - 83.0) / 80.0);  // slow spiral divergence
      pp = ph / 80.0;
    }
    p.push_back(pp);
    phi.push_back(ph);
  }
  return Trace(t,
               {{"beta", "deg", beta},
                {"p", "deg/s", p},
                {"r", "deg/s", r},
                {"phi", "deg", phi},
                {"delta_a", "deg", da},
                {"delta_r", "deg", dr},
                {"delta_r_sas", "deg", sas}},
               {{"case", "synthetic multi-maneuver record"}});
}

}  // namespace

TEST_CASE("segmentation: a multi-maneuver record through CSV - conditioning - segmentation",
          "[flighttest][seg]") {
  const auto path = std::filesystem::temp_directory_path() / "fqcheck_flighttest_multi.csv";
  {
    std::ofstream out(path);
    io::write_trace_csv(multi_maneuver_record(), out);
  }
  const Trace recorded = io::read_trace_csv_file(path);
  const auto conditioned = condition_trace(recorded);
  SegmentationOptions o;
  o.gaps = conditioned.report.sampling.gaps;
  const auto result = segment_maneuvers(conditioned.trace, o);
  INFO(segmentation_summary(result));
  // doublet, step, the quiet banked stretch after the step (a bank-and-release whose roll-in is
  // the step), the bank-and-release after the roll-in doublet
  REQUIRE(result.segments.size() == 4);
  const auto& d = result.segments[0];
  const auto& s = result.segments[1];
  const auto& b1 = result.segments[2];
  const auto& b = result.segments[3];
  // Rudder doublet: 50 % of +5 deg at 10.1 s, removal (50 % of -5 deg back to 0) at 12.1 s.
  REQUIRE(d.kind == ManeuverKind::rudder_doublet);
  CHECK(d.control_channel == "delta_r - delta_r_sas");
  CHECK(d.magnitude_deg == Approx(5.0).margin(0.05));
  CHECK(d.time_origin_s == Approx(10.1).margin(0.005));
  CHECK(d.input_start_s == Approx(10.1).margin(0.005));
  CHECK(d.input_end_s == Approx(12.1).margin(0.005));
  REQUIRE(d.lobes.size() == 2);
  CHECK(d.lobes[1].level_deg == Approx(-5.0).margin(0.05));
  // Next input's first sample beyond 0.5 deg: on the 13.3 deg/s ramp from 50.0 s at 50.0375 s,
  // moved by at most one sample and the noise.
  CHECK(d.window_end_s == Approx(50.0375).margin(0.03));
  CHECK(d.usable);
  // Aileron step: 4 deg, 50 % at 50.15 s, removed (50 %) at 55.15 s: a 5-s hold (> 2.5 s) and
  // 6.25 roll time constants (tau_R 0.8 s), a step by two criteria.
  REQUIRE(s.kind == ManeuverKind::aileron_step);
  CHECK(s.magnitude_deg == Approx(4.0).margin(0.05));
  // The noise (at most 0.08 deg) on the 13.3 deg/s ramp moves the 50 % instant by <= 0.006 s.
  CHECK(s.time_origin_s == Approx(50.15).margin(0.007));
  CHECK(s.input_end_s == Approx(55.15).margin(0.007));
  CHECK(s.initial_bank_deg == Approx(0.0).margin(0.01));
  CHECK(s.window_end_s == Approx(80.0).margin(0.05));
  CHECK(s.trim_end_s == Approx(s.activity_start_s - 0.5));
  CHECK(s.roll_time_constant_fit_s == Approx(0.8).epsilon(0.05));  // p rises as 1 - e^{-t/0.8}
  CHECK_FALSE(s.close_call);
  // After the step the controls are neutral for 24.7 s at the settled bank p_ss (T - tau) +
  // p_off tau = 6 (5 - 0.8) + 6 (1 - e^{-6.25}) 0.8 = 30.0 deg: a bank-and-release.
  REQUIRE(b1.kind == ManeuverKind::bank_release);
  CHECK(b1.time_origin_s == Approx(55.3).margin(0.05));
  CHECK(b1.window_end_s == Approx(80.0).margin(0.05));
  // Bank and release after the roll-in (the roll-in doublet is not a maneuver).
  REQUIRE(b.kind == ManeuverKind::bank_release);
  CHECK(b.time_origin_s == Approx(83.1).margin(0.1));
  CHECK(b.initial_bank_deg == Approx(20.0).margin(0.2));
  CHECK(std::isnan(b.magnitude_deg));
  CHECK(b.window_end_s == conditioned.trace.time().back());
  REQUIRE(result.roll_in_inputs.size() == 2);
  CHECK(result.roll_in_inputs[0].kind == ManeuverKind::aileron_step);  // also a maneuver
  CHECK(result.roll_in_inputs[1].kind == ManeuverKind::aileron_doublet);
  CHECK(result.roll_in_inputs[1].magnitude_deg == Approx(-3.0).margin(0.05));
  // The spec form of the doublet: +5 for 1.1 s to the zero crossing, -5 until 12.1 s.
  const auto spec = to_maneuver_spec(d);
  CHECK(spec.kind == ManeuverKind::rudder_doublet);
  CHECK(spec.start_s == Approx(0.0).margin(1e-12));
  CHECK(spec.hold_s == Approx(1.1).margin(0.01));
  CHECK(spec.second_hold_s == Approx(0.9).margin(0.01));
  std::filesystem::remove(path);
}

namespace {
Trace controls_only(const std::vector<std::pair<double, double>>& aileron, double duration_s,
                    double dt = 0.05) {
  std::vector<double> t, da;
  for (int i = 0; i * dt <= duration_s + 1e-9; ++i) {
    t.push_back(i * dt);
    da.push_back(pwl(aileron, i * dt));
  }
  return Trace(t, {{"delta_a", "deg", da}});
}
}  // namespace

TEST_CASE("segmentation: kinds and 8785C time origins - table-driven", "[flighttest][seg]") {
  struct Row {
    std::string label;
    std::vector<std::pair<double, double>> aileron;
    std::optional<ManeuverKind> kind;
    double magnitude, start50, end50, origin;
    bool held;
  };
  const std::vector<Row> rows{
      // pulse: time zero at the middle (8785C [C-p81])
      {"pulse",
       {{3.0, 0}, {3.2, 5}, {5.0, 5}, {5.2, 0}},
       ManeuverKind::aileron_pulse,
       5,
       3.1,
       5.1,
       4.1,
       false},
      // negative step held to the end of data
      {"held step", {{2.0, 0}, {2.4, -6}}, ManeuverKind::aileron_step, -6, 2.2, 20.0, 2.2, true},
      // a 3.5-s hold is a step, not a pulse (pulse_max_hold_s = 2.5; no roll channels here)
      {"removed step",
       {{2.0, 0}, {2.2, 2}, {5.5, 2}, {5.7, 0}},
       ManeuverKind::aileron_step,
       2,
       2.1,
       5.6,
       2.1,
       false},
      {"doublet",
       {{1.0, 0}, {1.1, -30}, {2.0, -30}, {2.2, 30}, {3.0, 30}, {3.1, 0}},
       ManeuverKind::aileron_doublet,
       -30,
       1.05,
       3.05,
       1.05,
       false},
      // three lobes: reported, not classified
      {"triplet",
       {{1.0, 0}, {1.1, 3}, {2.0, 3}, {2.1, -3}, {3.0, -3}, {3.1, 3}, {4.0, 3}, {4.1, 0}},
       std::nullopt,
       3,
       1.05,
       4.05,
       1.05,
       false},
  };
  for (const auto& row : rows) {
    INFO(row.label);
    const auto r = segment_maneuvers(controls_only(row.aileron, 20.0));
    INFO(segmentation_summary(r));
    REQUIRE(r.segments.size() == 1);
    const auto& s = r.segments[0];
    CHECK(s.kind == row.kind);
    CHECK(s.magnitude_deg == Approx(row.magnitude).margin(1e-9));
    CHECK(s.input_start_s == Approx(row.start50).margin(1e-9));
    CHECK(s.input_end_s == Approx(row.end50).margin(1e-9));
    CHECK(s.time_origin_s == Approx(row.origin).margin(1e-9));
    CHECK(s.held_to_end == row.held);
    // Unclassified: reported with its times and why, not usable; the others usable.
    CHECK(s.usable == row.kind.has_value());
    if (!row.kind) CHECK_THAT(s.reason, Catch::Contains("unclassified input: 3 lobes"));
  }
}

TEST_CASE("segmentation: gaps - quiet records and bad data", "[flighttest][seg]") {
  // A gap inside the window makes the maneuver unusable.
  const auto trace = controls_only({{3.0, 0}, {3.2, 5}, {5.0, 5}, {5.2, 0}}, 20.0);
  SegmentationOptions o;
  o.gaps = {DataGap{8.0, 9.0}};
  auto r = segment_maneuvers(trace, o);
  REQUIRE(r.segments.size() == 1);
  CHECK_FALSE(r.segments[0].usable);
  CHECK_THAT(r.segments[0].reason, Catch::Contains("gap"));
  o.gaps = {DataGap{1.0, 2.0}};  // before the input: fine
  CHECK(segment_maneuvers(trace, o).segments[0].usable);
  // NaN in the control during the input.
  std::vector<double> t, da;
  for (int i = 0; i <= 200; ++i) {
    t.push_back(i * 0.05);
    da.push_back(i >= 60 && i < 100 ? (i == 70 ? std::nan("") : 4.0) : 0.0);
  }
  r = segment_maneuvers(Trace(t, {{"delta_a", "deg", da}}));
  REQUIRE(r.segments.size() == 1);
  CHECK_FALSE(r.segments[0].usable);
  // A record that starts banked with controls free is a bank-and-release from its start.
  std::vector<double> phi(t.size()), zero(t.size(), 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) phi[i] = 20.0 * std::exp(-t[i] / 30.0);
  r = segment_maneuvers(
      Trace(t, {{"phi", "deg", phi}, {"p", "deg/s", zero}, {"delta_a", "deg", zero}}));
  REQUIRE(r.segments.size() == 1);
  CHECK(r.segments[0].kind == ManeuverKind::bank_release);
  CHECK(r.segments[0].time_origin_s == 0.0);
  CHECK(r.segments[0].initial_bank_deg == 20.0);
  // Wings level and quiet: nothing.
  CHECK(segment_maneuvers(Trace(t, {{"phi", "deg", zero}, {"delta_a", "deg", zero}}))
            .segments.empty());
  // Bad data: no throw, a note.
  CHECK(segment_maneuvers(Trace()).segments.empty());
  CHECK_FALSE(segment_maneuvers(Trace()).notes.empty());
  CHECK(
      segment_maneuvers(Trace({0.0, 1.0, 0.5}, {{"delta_a", "deg", {0, 5, 5}}})).segments.empty());
  CHECK_FALSE(segment_maneuvers(Trace(t, {{"phi", "deg", phi}})).notes.empty());  // no controls
  // Total rudder without the SAS channel: noted.
  const auto rr = segment_maneuvers(Trace(t, {{"delta_r", "deg", da}}));
  CHECK_THAT(rr.notes.front(), Catch::Contains("total rudder"));
}

TEST_CASE("segmentation: segments named in a trace description", "[flighttest][seg]") {
  const auto trace =
      controls_only({{3.0, 0}, {3.2, 5}, {5.0, 5}, {5.2, 0}, {12.0, 0}, {12.4, -2}}, 20.0);
  std::vector<io::DescribedSegment> described(3);
  described[0].id = "pulse";
  described[0].kind = ManeuverKind::aileron_pulse;
  described[0].start_s = 0.0;
  described[0].end_s = 10.0;
  described[0].magnitude_deg = 5.0;
  described[1].id = "step";
  described[1].kind = ManeuverKind::aileron_step;
  described[1].start_s = 10.0;
  described[2].id = "nothing";
  described[2].kind = ManeuverKind::rudder_doublet;
  described[2].start_s = 0.0;
  const auto segs = segments_from_description(trace, described);
  REQUIRE(segs.size() == 3);
  CHECK(segs[0].id == "pulse");
  CHECK(segs[0].time_origin_s == Approx(4.1).margin(1e-9));
  CHECK(segs[0].window_end_s == 10.0);
  CHECK(segs[0].usable);
  CHECK(segs[1].kind == ManeuverKind::aileron_step);
  CHECK(segs[1].input_start_s == Approx(12.2).margin(1e-9));
  CHECK(segs[1].magnitude_deg == Approx(-2.0).margin(1e-9));
  CHECK_FALSE(segs[2].usable);  // no rudder channel
  CHECK_THAT(segs[2].reason, Catch::Contains("no control channel"));
}

namespace {

// Hours of 100-Hz data with a +-5-deg rudder doublet every 42 s (50 % at 10.1 + 42 k s,
// removed at 12.1 + 42 k s) and a slow bank oscillation recorded in rad.
Trace long_doublet_record(double hours) {
  const double dt = 0.01;
  const auto n = static_cast<std::size_t>(hours * 3600.0 / dt) + 1;
  std::vector<double> t(n), dr(n), da(n, 0.0), phi(n), p(n, 0.0);
  const std::vector<std::pair<double, double>> doublet{{0.0, 0.0},  {0.2, 5.0},  {1.0, 5.0},
                                                       {1.4, -5.0}, {2.0, -5.0}, {2.2, 0.0}};
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) * dt;
    t[i] = x;
    const double local = x < 10.0 ? -1.0 : std::fmod(x - 10.0, 42.0);
    dr[i] = local < 0.0 ? 0.0 : pwl(doublet, local);
    phi[i] = 0.05 * std::sin(0.01 * x);  // rad
  }
  return Trace(std::move(t), {{"phi", "rad", std::move(phi)},
                              {"p", "deg/s", std::move(p)},
                              {"delta_a", "deg", std::move(da)},
                              {"delta_r_pilot", "deg", std::move(dr)}});
}

}  // namespace

TEST_CASE("segmentation: a long record with many doublets", "[flighttest][seg]") {
  // 2 h at 100 Hz (720 001 samples): doublets at 10 + 42 k s, k = 0 .. 171. Segmentation is
  // linear in the record length (no full-length work per input or per segment).
  const auto trace = long_doublet_record(2.0);
  const auto r = segment_maneuvers(trace);
  const std::size_t expected = static_cast<std::size_t>((7200.0 - 10.0 - 2.2) / 42.0) + 1;
  REQUIRE(expected == 172);
  REQUIRE(r.segments.size() == expected);
  CHECK(r.roll_in_inputs.empty());
  for (std::size_t k = 0; k < r.segments.size(); ++k) {
    const auto& s = r.segments[k];
    INFO("segment " << s.id);
    const double start = 10.0 + 42.0 * static_cast<double>(k);
    REQUIRE(s.kind == ManeuverKind::rudder_doublet);
    CHECK(s.id == std::to_string(k + 1));
    CHECK(s.control_channel == "delta_r_pilot");
    CHECK(s.magnitude_deg == Approx(5.0).margin(1e-9));
    CHECK(s.time_origin_s == Approx(start + 0.1).margin(1e-6));
    CHECK(s.input_end_s == Approx(start + 2.1).margin(1e-6));
    CHECK(s.initial_bank_deg ==
          Approx(0.05 * std::sin(0.01 * (start + 0.1)) * 180.0 / 3.14159265358979323846)
              .margin(1e-6));
    // Window to the next input's first active sample (or the end of data); trim before it.
    const double next = k + 1 < r.segments.size() ? start + 42.0 + 0.02 : 7200.0;
    CHECK(s.window_end_s == Approx(next).margin(0.011));
    CHECK(s.trim_end_s == Approx(s.activity_start_s - 0.5));
    CHECK(s.usable);
  }
}

// ---------------------------------------------------------------------------------------------
// Synthetic records with known truth: a first-order roll mode plus a Dutch roll, driven by
// known piecewise-linear inputs (the 50 % instants and levels are known exactly), integrated
// by RK4 at 2 ms and sampled at 50 Hz with seeded sensor noise.
//   roll mode:  tau_R p_r' = -p_r + L delta_a            (p_ss = L delta_a, deg/s)
//   Dutch roll: beta'' + 2 zeta w beta' + w^2 beta = w^2 (b_r delta_r + b_a delta_a)
//   roll rate:  p = p_r + k beta'  (the Dutch roll seen in p);   phi' = p + lambda_s phi
namespace {

struct Airplane {
  double tau_r_s = 1.0;
  double roll_gain_1_s = 2.0;  // L: steady roll rate per deg of aileron
  double spiral_1_s = 0.0;     // lambda_s
  double zeta_d = 0.1;
  double omega_d_rad_s = 1.3;
  double beta_per_rudder = 0.5;
  double beta_per_aileron = -0.05;  // adverse yaw
  double p_per_beta_rate = 0.5;     // k
};

struct Inputs {
  std::vector<std::pair<double, double>> aileron{{0.0, 0.0}};
  std::vector<std::pair<double, double>> rudder{{0.0, 0.0}};
};

struct SimulatedRecord {
  Trace trace;
  std::vector<double> t, phi_true, p_true;  // noise-free truth at the samples
};

SimulatedRecord simulate(const Airplane& a, const Inputs& in, double duration_s,
                         bool roll_channels = true, unsigned seed = 11) {
  const double h = 0.002;
  const int per_sample = 10;  // 50 Hz
  // state: p_r, beta, beta', phi
  std::array<double, 4> x{0.0, 0.0, 0.0, 0.0};
  const auto deriv = [&](double time, const std::array<double, 4>& s) {
    const double da = pwl(in.aileron, time), dr = pwl(in.rudder, time);
    const double w2 = a.omega_d_rad_s * a.omega_d_rad_s;
    const double p = s[0] + a.p_per_beta_rate * s[2];
    return std::array<double, 4>{(-s[0] + a.roll_gain_1_s * da) / a.tau_r_s, s[2],
                                 -2.0 * a.zeta_d * a.omega_d_rad_s * s[2] - w2 * s[1] +
                                     w2 * (a.beta_per_rudder * dr + a.beta_per_aileron * da),
                                 p + a.spiral_1_s * s[3]};
  };
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  SimulatedRecord r;
  std::vector<double> beta, p, phi, da, dr;
  const int steps = static_cast<int>(std::round(duration_s / h));
  for (int i = 0; i <= steps; ++i) {
    const double time = i * h;
    if (i % per_sample == 0) {
      const double pp = x[0] + a.p_per_beta_rate * x[2];
      r.t.push_back(time);
      r.p_true.push_back(pp);
      r.phi_true.push_back(x[3]);
      beta.push_back(x[1] + 0.05 * n01(rng));
      p.push_back(pp + 0.1 * n01(rng));
      phi.push_back(x[3] + 0.05 * n01(rng));
      da.push_back(pwl(in.aileron, time) + 0.05 * n01(rng));
      dr.push_back(pwl(in.rudder, time) + 0.05 * n01(rng));
    }
    const auto add = [](const std::array<double, 4>& s, const std::array<double, 4>& k, double f) {
      return std::array<double, 4>{s[0] + f * k[0], s[1] + f * k[1], s[2] + f * k[2],
                                   s[3] + f * k[3]};
    };
    const auto k1 = deriv(time, x);
    const auto k2 = deriv(time + 0.5 * h, add(x, k1, 0.5 * h));
    const auto k3 = deriv(time + 0.5 * h, add(x, k2, 0.5 * h));
    const auto k4 = deriv(time + h, add(x, k3, h));
    for (int j = 0; j < 4; ++j) x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
  }
  std::vector<Channel> ch{{"delta_a", "deg", da}, {"delta_r_pilot", "deg", dr}};
  if (roll_channels) {
    ch.push_back({"beta", "deg", beta});
    ch.push_back({"p", "deg/s", p});
    ch.push_back({"phi", "deg", phi});
  }
  r.trace = Trace(r.t, std::move(ch));
  return r;
}

// One lobe: 0.2-s ramps, 50 % rise at on_s + 0.1, 50 % fall at on_s + 0.1 + hold_s.
std::vector<std::pair<double, double>> lobe(double on_s, double level, double hold_s) {
  return {{0.0, 0.0},
          {on_s, 0.0},
          {on_s + 0.2, level},
          {on_s + hold_s, level},
          {on_s + hold_s + 0.2, 0.0}};
}

double interp_truth(const std::vector<double>& t, const std::vector<double>& y, double at) {
  const auto j = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), at) - t.begin());
  if (j == 0) return y.front();
  if (j >= t.size()) return y.back();
  return y[j - 1] + (y[j] - y[j - 1]) * (at - t[j - 1]) / (t[j] - t[j - 1]);
}

bool has_note(const Segment& s, const std::string& text) {
  for (const auto& n : s.notes) {
    if (n.find(text) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("segmentation: step or pulse from hold - bank change and steady roll rate",
          "[flighttest][seg][step_pulse]") {
  Airplane fast;  // tau_R 0.456 s (the airplane), 40 deg/s for 20 deg
  fast.tau_r_s = 0.456;
  fast.roll_gain_1_s = 2.0;
  Airplane transport = fast;  // same roll mode, 20 deg/s for 20 deg
  transport.roll_gain_1_s = 1.0;
  Airplane medium;
  medium.tau_r_s = 0.8;
  Airplane slow;  // tau_R 1.2 s (thesis-like: 1.1 s measured in cruise)
  slow.tau_r_s = 1.2;
  slow.roll_gain_1_s = 2.0;
  struct Row {
    std::string label;
    Airplane airplane;
    ControlAxis axis;
    double level_deg, hold_s;
    bool roll_channels;
    ManeuverKind kind;
    bool close_call;
  };
  // Expected from the rule's physics with the model's tau_R and p_ss (header), e.g. the 1.5-s
  // large step: bank change p_ss (T - tau (1 - e^{-T/tau})) = 40 (1.5 - 0.439) = 42 deg > 30
  // (factor 1.41: clear); the transport's 21 deg < 30, but T / tau = 3.29 > 3 (factor 1.10:
  // a step, close call).
  const std::vector<Row> rows{
      {"large step held 1.5 s", fast, ControlAxis::aileron, 20, 1.5, true,
       ManeuverKind::aileron_step, false},
      {"large step held 2 s", fast, ControlAxis::aileron, 20, 2.0, true, ManeuverKind::aileron_step,
       false},
      {"large step held 3 s", fast, ControlAxis::aileron, -20, 3.0, true,
       ManeuverKind::aileron_step, false},
      // 2 s: hold factor 2.5/2 = 1.25; bank 10 (2 - 1.2 (1 - e^{-1.67})) = 10.3 deg; 1.67 tau
      {"2-s pulse tau_R 1.2 s", slow, ControlAxis::aileron, 5, 2.0, true,
       ManeuverKind::aileron_pulse, false},
      // 1 s = 1.25 tau (factor 2.4 below 3); bank 10 (1 - 0.8 (1 - e^{-1.25})) = 4.3 deg
      {"1-s pulse tau_R 0.8 s", medium, ControlAxis::aileron, 5, 1.0, true,
       ManeuverKind::aileron_pulse, false},
      // 1.5 s = 3.29 tau_R (factor 1.10 above 3); bank 21 deg (factor 1.4 below 30)
      {"close call large step 1.5 s on a transport", transport, ControlAxis::aileron, 20, 1.5, true,
       ManeuverKind::aileron_step, true},
      // hold only: 2.3 / 2.5 = 0.92 (factor 1.09)
      {"close call 2.3-s pulse without roll channels", slow, ControlAxis::aileron, 5, 2.3, false,
       ManeuverKind::aileron_pulse, true},
      {"rudder pulse 2 s (hold only)", slow, ControlAxis::rudder, 5, 2.0, true,
       ManeuverKind::rudder_pulse, false},
      {"rudder step removed after 4 s", slow, ControlAxis::rudder, 5, 4.0, true,
       ManeuverKind::rudder_step, false},
  };
  for (const auto& row : rows) {
    INFO(row.label);
    Inputs in;
    (row.axis == ControlAxis::aileron ? in.aileron : in.rudder) =
        lobe(5.0, row.level_deg, row.hold_s);
    const auto rec = simulate(row.airplane, in, 30.0, row.roll_channels);
    const auto r = segment_maneuvers(rec.trace);
    INFO(segmentation_summary(r));
    // The input, then (when it leaves the airplane banked >= 10 deg with the controls neutral)
    // a bank-and-release.
    REQUIRE(!r.segments.empty());
    REQUIRE(r.segments.size() <= 2);
    if (r.segments.size() == 2) CHECK(r.segments[1].kind == ManeuverKind::bank_release);
    const auto& s = r.segments[0];
    CHECK(s.kind == row.kind);
    CHECK(s.usable);
    CHECK(s.magnitude_deg == Approx(row.level_deg).margin(0.1));
    CHECK(s.input_start_s == Approx(5.1).margin(0.005));
    CHECK(s.input_end_s == Approx(5.1 + row.hold_s).margin(0.005));
    CHECK(s.hold_s == Approx(row.hold_s).margin(0.01));
    CHECK(s.close_call == row.close_call);
    CHECK(has_note(s, "close call") == row.close_call);
    CHECK(s.classification_margin >= 1.0);
    CHECK((s.classification_margin < 1.2) == row.close_call);
    const bool pulse =
        row.kind == ManeuverKind::aileron_pulse || row.kind == ManeuverKind::rudder_pulse;
    CHECK(s.time_origin_s == Approx(pulse ? 5.1 + 0.5 * row.hold_s : 5.1).margin(0.005));
    if (row.axis == ControlAxis::aileron && row.roll_channels) {
      // The fitted time constant is the model's (the ramp shifts the response by < 1 %; noise
      // and the Dutch roll in p are small) when the hold covers at least 2 tau_R; a shorter
      // hold sees only the start of the rise (nearly a line: tau poorly determined, but
      // never "steady").
      const double tau = row.airplane.tau_r_s;
      if (row.hold_s >= 2.0 * tau) {
        CHECK(s.roll_time_constant_fit_s == Approx(tau).epsilon(0.1));
      } else {
        CHECK(row.hold_s / s.roll_time_constant_fit_s < 0.8 * 3.0);
      }
      const double p_ss = row.airplane.roll_gain_1_s * std::abs(row.level_deg);
      const double bank = p_ss * (row.hold_s - tau * (1.0 - std::exp(-row.hold_s / tau)));
      // + the Dutch roll's share k delta_beta (< 1 deg) and the ramps
      CHECK(s.bank_change_during_hold_deg == Approx(bank).margin(0.05 * bank + 1.0));
    } else {
      CHECK(std::isnan(s.bank_change_during_hold_deg));
      CHECK(std::isnan(s.roll_time_constant_fit_s));
    }
  }
}

TEST_CASE("segmentation: bank-and-release after a roll-in with residual roll rate",
          "[flighttest][seg][release]") {
  Airplane a;  // tau_R 1 s, 12 deg/s for 6 deg, slowly divergent spiral
  a.tau_r_s = 1.0;
  a.roll_gain_1_s = 2.0;
  a.spiral_1_s = 0.02;
  struct Row {
    std::string label;
    double level_deg, hold_s;
    bool release_expected;
  };
  // Released at 7.2 / 6.7 s with p = 12 (1 - e^{-T}) = 10.4 / 9.3 deg/s and bank 13.6 / 8.7 deg
  // (the 1.5-s roll-in reaches 10 deg only after the release: 8.7 + 9.3 (1 - e^{-2}) = 16.7).
  const std::vector<Row> rows{
      {"roll-in 2 s then neutral controls", 6.0, 2.0, true},
      {"roll-in 1.5 s - bank reaches 10 deg after the release", 6.0, 1.5, true},
      {"small roll-in - bank stays below 10 deg", 2.0, 1.5, false},
  };
  for (const auto& row : rows) {
    INFO(row.label);
    Inputs in;
    in.aileron = lobe(5.0, row.level_deg, row.hold_s);
    const auto rec = simulate(a, in, 35.0);
    const auto r = segment_maneuvers(rec.trace);
    INFO(segmentation_summary(r));
    const Segment* release = nullptr;
    for (const auto& s : r.segments) {
      if (s.kind == ManeuverKind::bank_release) release = &s;
    }
    if (!row.release_expected) {
      CHECK(release == nullptr);
      CHECK(r.roll_in_inputs.empty());
      continue;
    }
    REQUIRE(release != nullptr);
    // First quiet sample: the down-ramp is within 0.5 deg of trim from 0.2 - 0.2 / 12 s after
    // its start, the next 50-Hz sample (noise: one sample either way).
    const double ramp_end = 5.0 + row.hold_s + 0.2;
    CHECK(release->time_origin_s == Approx(ramp_end).margin(0.03));
    const double bank_true = interp_truth(rec.t, rec.phi_true, release->time_origin_s);
    const double p_true = interp_truth(rec.t, rec.p_true, release->time_origin_s);
    REQUIRE(std::abs(p_true) > 2.0);  // the old rule (|p| <= 2 deg/s) would have missed it
    CHECK(release->initial_bank_deg == Approx(bank_true).margin(0.3));
    CHECK(has_note(*release, "residual roll rate"));
    CHECK(release->usable);
    CHECK(release->window_end_s == rec.t.back());
    // The roll-in is listed, and (a single lobe) also a maneuver in its own right.
    REQUIRE(r.roll_in_inputs.size() == 1);
    REQUIRE(r.segments.size() == 2);
    CHECK(r.segments[0].kind == ManeuverKind::aileron_pulse);  // 2 s: factor 1.25 below 2.5 s
    CHECK(has_note(r.segments[0], "roll-in"));
  }
}

TEST_CASE("segmentation: described windows find their own trim baseline",
          "[flighttest][seg][described]") {
  // 6-deg aileron step: ramp 10.0-10.2 s (50 % at 10.1 s), removed at 16.0-16.2 s (16.1 s).
  Airplane a;
  Inputs in;
  in.aileron = lobe(10.0, 6.0, 6.0);
  const auto rec = simulate(a, in, 40.0);
  struct Row {
    std::string label;
    double start_s;
    double trim_start_s, trim_end_max_s;  // trim window expected in [start, <= end max]
    std::string note;                     // expected note ("" = no short-trim note)
  };
  const std::vector<Row> rows{
      {"window from 5 s before the step", 5.0, 5.0, 9.55, ""},
      {"window from 0.5 s before the step", 9.5, 9.5, 10.0, "short trim window"},
      {"window from 0.2 s before the step (short trim)", 9.8, 9.8, 10.0, "short trim window"},
      {"window starting inside the input", 12.0, 4.52, 9.55, "starts inside the input"},
  };
  for (const auto& row : rows) {
    INFO(row.label);
    std::vector<io::DescribedSegment> described(1);
    described[0].id = "step";
    described[0].kind = ManeuverKind::aileron_step;
    described[0].start_s = row.start_s;
    described[0].end_s = 30.0;
    const auto segs = segments_from_description(rec.trace, described);
    REQUIRE(segs.size() == 1);
    const auto& s = segs[0];
    for (const auto& n : s.notes) INFO("note: " << n);
    CHECK(s.usable);
    CHECK(s.magnitude_deg == Approx(6.0).margin(0.1));
    CHECK(s.baseline_deg == Approx(0.0).margin(0.1));
    CHECK(s.input_start_s == Approx(10.1).margin(0.005));
    CHECK(s.time_origin_s == Approx(10.1).margin(0.005));
    CHECK(s.input_end_s == Approx(16.1).margin(0.005));
    CHECK_FALSE(s.held_to_end);
    CHECK(s.window_end_s == 30.0);
    REQUIRE(std::isfinite(s.trim_start_s));
    CHECK(s.trim_start_s == Approx(row.trim_start_s).margin(0.021));
    CHECK(s.trim_end_s <= row.trim_end_max_s);
    CHECK(s.trim_end_s >= s.trim_start_s);
    if (row.note.empty()) {
      CHECK_FALSE(has_note(s, "short trim window"));
    } else {
      CHECK(has_note(s, row.note));
    }
  }
  // Truly no pre-input data: the record starts inside a 0.4-s pulse (the whole record's
  // baseline, the median of its first second, is the trim 0 deg).
  std::vector<io::DescribedSegment> described(1);
  described[0].kind = ManeuverKind::aileron_pulse;
  const auto refused = segments_from_description(
      controls_only({{0.0, 5.0}, {0.4, 5.0}, {0.5, 0.0}}, 20.0), described);
  REQUIRE(refused.size() == 1);
  CHECK_FALSE(refused[0].usable);
  CHECK_THAT(refused[0].reason, Catch::Contains("no pre-input data"));
  // The record's first sample is trim, the control moves from the next one: what there is.
  const auto one_sample = segments_from_description(
      controls_only({{0.0, 0.0}, {0.05, 0.0}, {0.25, 5.0}, {1.0, 5.0}, {1.2, 0.0}}, 20.0),
      described);
  REQUIRE(one_sample.size() == 1);
  CHECK(one_sample[0].usable);
  CHECK(one_sample[0].magnitude_deg == Approx(5.0).margin(1e-9));
  CHECK(one_sample[0].input_start_s == Approx(0.15).margin(1e-9));
  CHECK(has_note(one_sample[0], "short trim window"));
}

TEST_CASE("segmentation: an input with no pre-input data is reported as not usable",
          "[flighttest][seg]") {
  // The record starts inside a 0.4-s pulse (the first second's median is the trim).
  const auto trace = controls_only({{0.0, 5.0}, {0.4, 5.0}, {0.5, 0.0}}, 20.0);
  const auto r = segment_maneuvers(trace);
  INFO(segmentation_summary(r));
  REQUIRE(r.segments.size() == 1);
  CHECK_FALSE(r.segments[0].usable);
  CHECK_THAT(r.segments[0].reason, Catch::Contains("no pre-input data"));
  // Two pulses 0.7 s apart (0.02-s samples): the second one's trim is the quiet data between
  // them, used with a note. The first is active (> 0.5 deg) up to 3.16 s (its ramp is below
  // 0.5 deg from 3.2 - 0.5/15 = 3.167 s), the second from 3.94 s (above 0.5 deg from 3.933 s).
  const auto close = segment_maneuvers(controls_only(
      {{2.0, 0}, {2.2, 3}, {3.0, 3}, {3.2, 0}, {3.9, 0}, {4.1, -3}, {5.0, -3}, {5.2, 0}}, 20.0,
      0.02));
  INFO(segmentation_summary(close));
  REQUIRE(close.segments.size() == 2);
  const auto& second = close.segments[1];
  CHECK(second.usable);
  CHECK(second.kind == ManeuverKind::aileron_pulse);
  CHECK(second.trim_start_s == Approx(3.18).margin(1e-9));  // first quiet sample after the first
  CHECK(second.trim_end_s == Approx(3.92).margin(1e-9));    // last quiet sample before it
  CHECK(has_note(second, "short trim window"));
  CHECK_FALSE(has_note(close.segments[0], "short trim window"));
}
