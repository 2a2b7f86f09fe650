#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "fqcheck/flighttest/equivalent_system.hpp"
#include "fqcheck/io/case_file.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::flighttest;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;
using V = DerivativeVariable;

// The generating ("true") model, written out here from the case file's numbers, independently
// of the builder the fit uses (model/airframe.hpp):
//   stability axes: beta' = Y_beta/U beta + Y_dr/U dr + Y_da/U da - r + g cos(theta0)/U phi,
//                   phi' = p
//   body axes:      beta' = ... + sin(alpha0) p - cos(alpha0) r + g cos(theta0)/U phi,
//                   phi' = p + tan(theta0) r,  theta0 = gamma0 + alpha0
//   p' = L_beta beta + L_p p + L_r r + L_da da + L_dr dr,  r' likewise with N
struct Truth {
  std::string name;
  PrimedDerivatives d;
  EquivalentSystemCondition cond;
  Eigen::Matrix4d A;
  Eigen::Matrix<double, 4, 2> B;
};

Truth truth_from_case(const std::string& file, const std::string& condition_id) {
  const CaseFile cf = load_case(testing::data_path("airplanes/" + file));
  const FlightCondition& fc = cf.condition(condition_id).condition;
  Truth t;
  t.name = file + " " + condition_id;
  t.d = fc.derivatives;
  const bool body = fc.axes == DerivativeAxes::body;
  t.cond.true_airspeed_ft_s = fc.true_airspeed_ft_s;
  t.cond.gravity_ft_s2 = fc.gravity_ft_s2;
  t.cond.axes = fc.axes;
  t.cond.trim_alpha_deg = body ? fc.trim_alpha_deg : 0.0;
  t.cond.theta0_deg = fc.flight_path_angle_deg + t.cond.trim_alpha_deg;
  const double U = fc.true_airspeed_ft_s, g = fc.gravity_ft_s2;
  const double th = t.cond.theta0_deg / kDeg, al = t.cond.trim_alpha_deg / kDeg;
  const auto& d = t.d;
  t.A.setZero();
  t.B.setZero();
  t.A(0, 0) = d.y(V::beta) / U;
  t.A(0, 1) = body ? std::sin(al) : 0.0;
  t.A(0, 2) = body ? -std::cos(al) : -1.0;
  t.A(0, 3) = g * std::cos(th) / U;
  t.B(0, 0) = d.y(V::da) / U;
  t.B(0, 1) = d.y(V::dr) / U;
  t.A.row(1) << d.l(V::beta), d.l(V::p), d.l(V::r), 0.0;
  t.A.row(2) << d.n(V::beta), d.n(V::p), d.n(V::r), 0.0;
  t.B.row(1) << d.l(V::da), d.l(V::dr);
  t.B.row(2) << d.n(V::da), d.n(V::dr);
  t.A(3, 1) = 1.0;
  t.A(3, 2) = body ? std::tan(th) : 0.0;
  return t;
}

// The true modes: eigenvalues of the generating A (Eigen's EigenSolver), not the fit's.
struct TrueModes {
  double zeta = 0, omega = 0, tau_r = 0, spiral = 0;
};
TrueModes true_modes(const Eigen::Matrix4d& A) {
  Eigen::EigenSolver<Eigen::Matrix4d> es(A);
  TrueModes m;
  std::vector<double> reals;
  for (int i = 0; i < 4; ++i) {
    const auto l = es.eigenvalues()(i);
    if (std::abs(l.imag()) > 1e-9) {
      m.omega = std::abs(l);
      m.zeta = -l.real() / std::abs(l);
    } else {
      reals.push_back(l.real());
    }
  }
  REQUIRE(reals.size() == 2);
  const bool first_fast = std::abs(reals[0]) > std::abs(reals[1]);
  m.tau_r = -1.0 / (first_fast ? reals[0] : reals[1]);
  m.spiral = first_fast ? reals[1] : reals[0];
  return m;
}

struct Doublet {
  double start_s, half_s, amplitude_deg;
};
double doublet_at(const Doublet& d, double t) {
  if (t >= d.start_s && t < d.start_s + d.half_s) return d.amplitude_deg;
  if (t >= d.start_s + d.half_s && t < d.start_s + 2.0 * d.half_s) return -d.amplitude_deg;
  return 0.0;
}

struct RecordSpec {
  double rate_hz = 50.0;
  double duration_s = 16.0;
  Doublet rudder{1.0, 0.7, 5.0};
  Doublet aileron{8.0, 0.5, 3.0};
  bool with_rudder = true;
  bool aileron_equals_rudder = false;          // both surfaces driven by the rudder doublet
  Eigen::Vector4d noise{0.0, 0.0, 0.0, 0.0};   // deg, deg/s, deg/s, deg (1 sigma)
  Eigen::Vector4d bias{0.0, 0.0, 0.0, 0.0};    // deg, deg/s, deg/s, deg
  Eigen::Vector4d x0_deg{0.0, 0.0, 0.0, 0.0};  // initial state, deg, deg/s
  unsigned seed = 1;
};

// Time history of the true model: the inputs are the sampled doublets held over each sample
// interval (what the fit assumes), integrated by classical RK4 with 40 substeps per interval
// (an integrator independent of the fit's matrix exponential).
Trace make_record(const Truth& truth, const RecordSpec& s) {
  const double dt = 1.0 / s.rate_hz;
  const auto n = static_cast<std::size_t>(std::llround(s.duration_s * s.rate_hz)) + 1;
  std::vector<double> t(n), da(n), dr(n);
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = static_cast<double>(k) * dt;
    // Sample-aligned edges: evaluate the doublet a hair inside the interval.
    da[k] = doublet_at(s.aileron, t[k] + 1e-9);
    dr[k] = s.with_rudder ? doublet_at(s.rudder, t[k] + 1e-9) : 0.0;
    if (s.aileron_equals_rudder) da[k] = dr[k];
  }
  std::vector<std::vector<double>> y(4, std::vector<double>(n));
  Eigen::Vector4d x = s.x0_deg / kDeg;
  const int sub = 40;
  const double h = dt / sub;
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t k = 0; k < n; ++k) {
    for (int j = 0; j < 4; ++j) y[static_cast<std::size_t>(j)][k] = x(j) * kDeg;
    const Eigen::Vector2d u(da[k] / kDeg, dr[k] / kDeg);
    const Eigen::Vector4d bu = truth.B * u;
    auto f = [&](const Eigen::Vector4d& xx) -> Eigen::Vector4d { return truth.A * xx + bu; };
    for (int i = 0; i < sub; ++i) {
      const Eigen::Vector4d k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                            k4 = f(x + h * k3);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  // Sensor noise and biases, channel by channel in a fixed order (reproducible per seed).
  for (int j = 0; j < 4; ++j)
    for (std::size_t k = 0; k < n; ++k)
      y[static_cast<std::size_t>(j)][k] += s.bias(j) + s.noise(j) * normal(rng);
  std::vector<Channel> ch = {{"beta", "deg", y[0]}, {"p", "deg/s", y[1]},   {"r", "deg/s", y[2]},
                             {"phi", "deg", y[3]},  {"delta_a", "deg", da}, {"delta_r", "deg", dr}};
  return Trace(t, std::move(ch));
}

RecordSpec navion_record() {
  RecordSpec s;  // Dutch roll 2.6-s period, tau_R 0.12 s
  s.rate_hz = 50.0;
  s.duration_s = 16.0;
  s.rudder = {1.0, 0.7, 5.0};
  s.aileron = {8.0, 0.5, 3.0};
  return s;
}

RecordSpec b747_record() {
  RecordSpec s;  // FC5: Dutch roll 7.3-s period, tau_R 1.34 s
  s.rate_hz = 25.0;
  s.duration_s = 45.0;
  s.rudder = {1.0, 3.0, 5.0};
  s.aileron = {18.0, 3.0, 15.0};
  return s;
}

const std::vector<std::pair<V, char>>& derivative_list() {
  static const std::vector<std::pair<V, char>> l = {
      {V::beta, 'Y'}, {V::dr, 'Y'},   {V::beta, 'L'}, {V::p, 'L'}, {V::r, 'L'},  {V::da, 'L'},
      {V::dr, 'L'},   {V::beta, 'N'}, {V::p, 'N'},    {V::r, 'N'}, {V::da, 'N'}, {V::dr, 'N'}};
  return l;
}
double get(const PrimedDerivatives& d, V v, char k) {
  return k == 'Y' ? d.y(v) : k == 'L' ? d.l(v) : d.n(v);
}
std::string name_of(V v, char k) {
  return std::string(1, k) + "_" + std::string(derivative_variable_name(v));
}
struct Coverage {
  int seeds = 0, within = 0;
  std::array<int, 4> covered{}, covered_coloured{};
  double worst_zeta = 0, worst_omega = 0, worst_tau = 0;
  double time_s = 0.0;
};

Coverage run_seeds(const Truth& truth, RecordSpec spec, int seeds) {
  const TrueModes tm = true_modes(truth.A);
  Coverage c;
  for (int s = 0; s < seeds; ++s) {
    spec.seed = 1000u + static_cast<unsigned>(s);
    const Trace rec = make_record(truth, spec);
    const auto fit = fit_equivalent_system(rec, truth.cond);
    INFO(truth.name << " seed " << spec.seed << "\n" << fit.FullReport());
    REQUIRE(fit.termination == EquivalentSystemTermination::convergence);
    CHECK(fit.valid);
    c.time_s += fit.total_time_s;
    ++c.seeds;
    const auto& m = fit.modes;
    const double ez = std::abs(m.dutch_roll_damping_ratio.value - tm.zeta) / tm.zeta;
    const double ew = std::abs(m.dutch_roll_natural_frequency.value - tm.omega) / tm.omega;
    const double et = std::abs(m.roll_mode_time_constant.value - tm.tau_r) / tm.tau_r;
    c.worst_zeta = std::max(c.worst_zeta, ez);
    c.worst_omega = std::max(c.worst_omega, ew);
    c.worst_tau = std::max(c.worst_tau, et);
    if (ez <= 0.10 && ew <= 0.05 && et <= 0.05) ++c.within;
    const std::array<const ModeEstimate*, 4> e = {&m.dutch_roll_damping_ratio,
                                                  &m.dutch_roll_natural_frequency,
                                                  &m.roll_mode_time_constant, &m.spiral_root};
    const std::array<double, 4> truth_v = {tm.zeta, tm.omega, tm.tau_r, tm.spiral};
    for (std::size_t q = 0; q < 4; ++q) {
      if (std::abs(e[q]->value - truth_v[q]) <= 2.0 * e[q]->standard_error) ++c.covered[q];
      if (std::abs(e[q]->value - truth_v[q]) <= 2.0 * e[q]->standard_error_coloured)
        ++c.covered_coloured[q];
    }
  }
  return c;
}

}  // namespace

TEST_CASE(
    "equivalent system: the 4-state model equals the builder block and the hand-written truth",
    "[flighttest][equivalent]") {
  for (const auto& [file, id] : std::vector<std::pair<std::string, std::string>>{
           {"navion.toml", "fc1_dimensional"}, {"b747.toml", "fc5"}}) {
    const Truth t = truth_from_case(file, id);
    const StateSpace ss = equivalent_system_model(t.d, t.cond);
    INFO(t.name);
    CHECK((ss.A - t.A).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((ss.B - t.B).cwiseAbs().maxCoeff() < 1e-12);
  }
  // The published modes (tests/data/airplanes/README.md): Navion X-E zeta_d 0.204, omega_nd
  // 2.385, 1/T_R 8.435; 747 FC5 zeta_d 0.0693, omega_nd 0.863, 1/T_R 0.745.
  const TrueModes nav = true_modes(truth_from_case("navion.toml", "fc1_dimensional").A);
  CHECK(nav.zeta == Approx(0.204).epsilon(0.02));
  CHECK(nav.omega == Approx(2.385).epsilon(0.02));
  CHECK(1.0 / nav.tau_r == Approx(8.435).epsilon(0.02));
  const TrueModes b = true_modes(truth_from_case("b747.toml", "fc5").A);
  CHECK(b.zeta == Approx(0.0693).epsilon(0.02));
  CHECK(b.omega == Approx(0.863).epsilon(0.02));
  CHECK(1.0 / b.tau_r == Approx(0.745).epsilon(0.02));
}

TEST_CASE("equivalent system: a noise-free record gives back the derivatives",
          "[flighttest][equivalent]") {
  for (const auto& [file, id] : std::vector<std::pair<std::string, std::string>>{
           {"navion.toml", "fc1_dimensional"}, {"b747.toml", "fc5"}}) {
    const Truth truth = truth_from_case(file, id);
    RecordSpec spec = file == "navion.toml" ? navion_record() : b747_record();
    spec.bias = {0.3, -0.2, 0.15, 1.0};
    spec.x0_deg = {0.5, 0.0, -0.3, 2.0};
    const Trace rec = make_record(truth, spec);
    const auto fit = fit_equivalent_system(rec, truth.cond);
    INFO(truth.name << "\n" << fit.FullReport());
    REQUIRE(fit.termination == EquivalentSystemTermination::convergence);
    for (const auto& [v, k] : derivative_list()) {
      const double want = get(truth.d, v, k);
      const double got = get(fit.derivatives, v, k);
      INFO(name_of(v, k) << " true " << want << " fitted " << got);
      CHECK(std::abs(got - want) <= 1e-6 * std::abs(want) + 1e-9);
    }
    CHECK(fit.parameter("bias_phi")->value == Approx(1.0).margin(1e-6));
    CHECK(fit.parameter("phi_0")->value == Approx(2.0).margin(1e-6));
    CHECK(fit.parameter("bias_beta")->value == Approx(0.3).margin(1e-6));
    for (const auto& c : fit.channels) CHECK(c.r_squared > 1.0 - 1e-12);
  }
}

TEST_CASE("equivalent system: modes recovered and 2-sigma bounds cover the truth over seeds",
          "[flighttest][equivalent]") {
  const int seeds = 20;
  for (const auto& [file, id] : std::vector<std::pair<std::string, std::string>>{
           {"navion.toml", "fc1_dimensional"}, {"b747.toml", "fc5"}}) {
    const Truth truth = truth_from_case(file, id);
    RecordSpec spec = file == "navion.toml" ? navion_record() : b747_record();
    spec.noise = {0.08, 0.15, 0.15, 0.08};  // deg, deg/s, deg/s, deg
    spec.bias = {0.3, -0.2, 0.15, 1.0};
    const Coverage c = run_seeds(truth, spec, seeds);
    INFO(truth.name << ": " << c.within << "/" << c.seeds << " within tolerance; worst zeta "
                    << c.worst_zeta << " omega " << c.worst_omega << " tau_R " << c.worst_tau
                    << "; 2-sigma coverage zeta " << c.covered[0] << " omega " << c.covered[1]
                    << " tau_R " << c.covered[2] << " spiral " << c.covered[3] << "; coloured "
                    << c.covered_coloured[0] << " " << c.covered_coloured[1] << " "
                    << c.covered_coloured[2] << " " << c.covered_coloured[3]
                    << "; mean time per fit " << c.time_s / c.seeds << " s");
    CHECK(c.within == c.seeds);
    // Cramer-Rao bounds (white residuals, as generated): at least 90 % coverage at 2 sigma for
    // zeta_d, omega_nd, tau_R. The coloured-residual bounds are noisier estimates of the same
    // thing here (white residuals): held to 80 %.
    for (std::size_t q = 0; q < 3; ++q) {
      CHECK(c.covered[q] >= (9 * seeds) / 10);
      CHECK(c.covered_coloured[q] >= (8 * seeds) / 10);
    }
  }
}

TEST_CASE("equivalent system: no rudder input flags the Dutch-roll parameters unidentifiable",
          "[flighttest][equivalent]") {
  for (const auto& [file, id] : std::vector<std::pair<std::string, std::string>>{
           {"navion.toml", "fc1_dimensional"}, {"b747.toml", "fc5"}}) {
    const Truth truth = truth_from_case(file, id);
    RecordSpec spec = file == "navion.toml" ? navion_record() : b747_record();
    spec.noise = {0.08, 0.15, 0.15, 0.08};
    spec.bias = {0.3, -0.2, 0.15, 1.0};
    spec.with_rudder = false;
    const auto fit = fit_equivalent_system(make_record(truth, spec), truth.cond);
    INFO(truth.name << "\n" << fit.FullReport());
    REQUIRE(fit.termination == EquivalentSystemTermination::convergence);
    CHECK_FALSE(fit.valid);
    bool flagged = false;
    for (const auto& f : fit.flags) {
      if (f.code == "no_rudder_excitation") {
        flagged = true;
        CHECK(f.reason.find("Dutch-roll parameters unidentifiable") != std::string::npos);
      }
    }
    CHECK(flagged);
    for (const char* name : {"Y_dr", "L_dr", "N_dr"}) {
      const auto* p = fit.parameter(name);
      REQUIRE(p != nullptr);
      CHECK_FALSE(p->estimated);
      CHECK_FALSE(p->identifiable);
      CHECK(std::isnan(p->standard_error));  // no confident number: none at all
    }
    for (const char* name : {"Y_beta", "N_beta", "N_r"}) {
      const auto* p = fit.parameter(name);
      REQUIRE(p != nullptr);
      CHECK_FALSE(p->identifiable);
      CHECK(p->note.find("no rudder excitation") != std::string::npos);
    }
    CHECK_FALSE(fit.modes.dutch_roll_damping_ratio.identifiable);
    CHECK_FALSE(fit.modes.dutch_roll_natural_frequency.identifiable);
    CHECK(fit.modes.roll_mode_time_constant.identifiable);  // the aileron still drives roll
    CHECK(fit.BriefReport().find("not identifiable") != std::string::npos);
  }
}

TEST_CASE("equivalent system: a record shorter than two Dutch-roll periods is flagged",
          "[flighttest][equivalent]") {
  const Truth truth = truth_from_case("b747.toml", "fc5");  // T_d = 7.3 s
  RecordSpec spec = b747_record();
  spec.duration_s = 12.0;
  spec.rudder = {0.5, 2.0, 5.0};
  spec.aileron = {5.0, 1.5, 15.0};
  spec.noise = {0.08, 0.15, 0.15, 0.08};
  const auto fit = fit_equivalent_system(make_record(truth, spec), truth.cond);
  INFO(fit.FullReport());
  CHECK_FALSE(fit.valid);
  bool flagged = false;
  for (const auto& f : fit.flags)
    if (f.code == "record_too_short" && f.reason.find("Dutch-roll periods") != std::string::npos)
      flagged = true;
  CHECK(flagged);
  CHECK_FALSE(fit.modes.dutch_roll_damping_ratio.identifiable);
}

TEST_CASE("equivalent system: identical aileron and rudder inputs are ill-conditioned",
          "[flighttest][equivalent]") {
  // Both surfaces moved together: the response is the true model's, but only the sums
  // L_da + L_dr, N_da + N_dr, Y_dr (+ Y_da) are in the record, not the split.
  const Truth truth = truth_from_case("navion.toml", "fc1_dimensional");
  RecordSpec spec = navion_record();
  spec.noise = {0.08, 0.15, 0.15, 0.08};
  spec.aileron_equals_rudder = true;
  const auto fit = fit_equivalent_system(make_record(truth, spec), truth.cond);
  INFO(fit.FullReport());
  REQUIRE(fit.termination == EquivalentSystemTermination::convergence);
  CHECK_FALSE(fit.valid);
  bool flagged = false;
  for (const auto& f : fit.flags)
    if (f.code == "ill_conditioned" && f.reason.find("cond = ") != std::string::npos)
      flagged = true;
  CHECK(flagged);
  for (const char* name : {"L_da", "L_dr", "N_da", "N_dr"}) {
    const auto* p = fit.parameter(name);
    CHECK(std::isinf(p->standard_error));
    CHECK_FALSE(p->identifiable);
  }
  // The sums are determined (their sensitivities are those of the common input).
  CHECK(fit.derivatives.l(V::da) + fit.derivatives.l(V::dr) ==
        Approx(truth.d.l(V::da) + truth.d.l(V::dr)).epsilon(0.02));
  // The modes do not depend on the control derivatives: still bounded and recovered.
  const TrueModes tm = true_modes(truth.A);
  CHECK(fit.modes.dutch_roll_damping_ratio.value == Approx(tm.zeta).epsilon(0.1));
  CHECK(std::isfinite(fit.modes.dutch_roll_damping_ratio.standard_error));
  CHECK(fit.parameter("L_p")->identifiable);
}

TEST_CASE("equivalent system: held derivatives and radian channels", "[flighttest][equivalent]") {
  const Truth truth = truth_from_case("navion.toml", "fc1_dimensional");
  RecordSpec spec = navion_record();
  spec.bias = {0.3, -0.2, 0.15, 1.0};
  const Trace rec = make_record(truth, spec);
  // The same record in rad and rad/s.
  std::vector<Channel> ch;
  for (const auto& c : rec.channels()) {
    const bool rate = c.unit == "deg/s";
    ch.push_back({c.name, rate ? "rad/s" : "rad", rec.values_in(c.name, rate ? "rad/s" : "rad")});
  }
  const Trace rad(rec.time(), ch);
  EquivalentSystemOptions o;
  o.fixed_parameters["N_dr"] = truth.d.n(V::dr);
  const auto fit = fit_equivalent_system(rad, truth.cond, o);
  INFO(fit.FullReport());
  REQUIRE(fit.termination == EquivalentSystemTermination::convergence);
  const auto* ndr = fit.parameter("N_dr");
  CHECK_FALSE(ndr->estimated);
  CHECK(ndr->value == truth.d.n(V::dr));
  CHECK(ndr->note.find("fixed_parameters") != std::string::npos);
  CHECK(fit.derivatives.n(V::beta) == Approx(truth.d.n(V::beta)).epsilon(1e-6));
  CHECK(fit.parameter("bias_p")->value == Approx(-0.2).margin(1e-6));  // reported in deg/s
  CHECK(fit.parameter("bias_p")->unit == "deg/s");
  CHECK(std::isfinite(fit.parameter("L_p")->start_value));
}

TEST_CASE("equivalent system: bad input and options give invalid_input with the reason",
          "[flighttest][equivalent]") {
  const Truth truth = truth_from_case("navion.toml", "fc1_dimensional");
  const Trace rec = make_record(truth, navion_record());
  auto reason_of = [&](const Trace& t, const EquivalentSystemCondition& c,
                       const EquivalentSystemOptions& o) {
    const auto fit = fit_equivalent_system(t, c, o);
    CHECK(fit.termination == EquivalentSystemTermination::invalid_input);
    CHECK_FALSE(fit.valid);
    return fit.message;
  };
  // Missing response channel.
  std::vector<Channel> no_phi;
  for (const auto& c : rec.channels())
    if (c.name != "phi") no_phi.push_back(c);
  CHECK(reason_of(Trace(rec.time(), no_phi), truth.cond, {}).find("'phi' is missing") !=
        std::string::npos);
  // Non-finite sample.
  auto beta = rec.values("beta");
  beta[100] = std::numeric_limits<double>::quiet_NaN();
  CHECK(reason_of(rec.with_channel({"beta", "deg", beta}), truth.cond, {}).find("not finite") !=
        std::string::npos);
  // Non-uniform time base.
  auto t = rec.time();
  for (std::size_t k = 400; k < t.size(); ++k) t[k] += 0.01;
  CHECK(reason_of(Trace(t, rec.channels()), truth.cond, {}).find("not uniform") !=
        std::string::npos);
  // Wrong unit dimension (a rate channel in deg).
  CHECK(reason_of(rec.with_channel({"p", "deg", rec.values("p")}), truth.cond, {}).find("'p'") !=
        std::string::npos);
  // Airspeed.
  EquivalentSystemCondition bad = truth.cond;
  bad.true_airspeed_ft_s = -1.0;
  CHECK(reason_of(rec, bad, {}).find("airspeed") != std::string::npos);
  // Options.
  EquivalentSystemOptions o;
  o.fixed_parameters["N_delta"] = 1.0;
  std::string why;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("N_delta") != std::string::npos);
  CHECK(reason_of(rec, truth.cond, o).find("options: ") == 0);
  EquivalentSystemOptions o2;
  o2.max_iterations = 0;
  CHECK_FALSE(o2.IsValid(nullptr));
  CHECK(EquivalentSystemOptions{}.IsValid(nullptr));
  // Too short.
  CHECK(reason_of(rec.slice(0.0, 0.5), truth.cond, {}).find("samples") != std::string::npos);
}

TEST_CASE("equivalent system: reports name the outcome the parameters and the modes",
          "[flighttest][equivalent]") {
  const Truth truth = truth_from_case("navion.toml", "fc1_dimensional");
  RecordSpec spec = navion_record();
  spec.noise = {0.08, 0.15, 0.15, 0.08};
  const auto fit = fit_equivalent_system(make_record(truth, spec), truth.cond);
  const std::string brief = fit.BriefReport(), full = fit.FullReport();
  CHECK(brief.find("convergence") != std::string::npos);
  CHECK(brief.find("zeta_d") != std::string::npos);
  CHECK(brief.find('\n') == std::string::npos);
  for (const auto& name : equivalent_system_parameter_names())
    CHECK(full.find(name) != std::string::npos);
  CHECK(full.find("R^2") != std::string::npos);
  CHECK(full.find("Validity: valid") != std::string::npos);
  CHECK(termination_name(fit.termination) == "convergence");
  REQUIRE(fit.channels.size() == 4);
  for (const auto& c : fit.channels) {
    CHECK(c.r_squared > 0.99);
    CHECK(std::abs(c.residual_autocorrelation_lag1) < 0.2);  // white residuals
  }
  // The noise estimate is the generating sigma (0.08 deg, 0.15 deg/s) within 10 %.
  CHECK(fit.channels[0].noise_sigma == Approx(0.08).epsilon(0.1));
  CHECK(fit.channels[1].noise_sigma == Approx(0.15).epsilon(0.1));
}
