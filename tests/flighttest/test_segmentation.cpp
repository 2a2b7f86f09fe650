#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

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
  REQUIRE(result.segments.size() == 3);
  const auto& d = result.segments[0];
  const auto& s = result.segments[1];
  const auto& b = result.segments[2];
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
  // Aileron step: 4 deg, 50 % at 50.15 s, removed (50 %) at 55.15 s.
  REQUIRE(s.kind == ManeuverKind::aileron_step);
  CHECK(s.magnitude_deg == Approx(4.0).margin(0.05));
  // The noise (at most 0.08 deg) on the 13.3 deg/s ramp moves the 50 % instant by <= 0.006 s.
  CHECK(s.time_origin_s == Approx(50.15).margin(0.007));
  CHECK(s.input_end_s == Approx(55.15).margin(0.007));
  CHECK(s.initial_bank_deg == Approx(0.0).margin(0.01));
  CHECK(s.window_end_s == Approx(80.0).margin(0.05));
  CHECK(s.trim_end_s == Approx(s.activity_start_s - 0.5));
  // Bank and release after the roll-in (the roll-in is not a maneuver).
  REQUIRE(b.kind == ManeuverKind::bank_release);
  CHECK(b.time_origin_s == Approx(83.1).margin(0.1));
  CHECK(b.initial_bank_deg == Approx(20.0).margin(0.2));
  CHECK(std::isnan(b.magnitude_deg));
  CHECK(b.window_end_s == conditioned.trace.time().back());
  REQUIRE(result.roll_in_inputs.size() == 1);
  CHECK(result.roll_in_inputs[0].kind == ManeuverKind::aileron_doublet);
  CHECK(result.roll_in_inputs[0].magnitude_deg == Approx(-3.0).margin(0.05));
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
      // a 3-s hold is a step, not a pulse (pulse_max_hold_s = 2.5)
      {"removed step",
       {{2.0, 0}, {2.2, 2}, {5.0, 2}, {5.2, 0}},
       ManeuverKind::aileron_step,
       2,
       2.1,
       5.1,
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
