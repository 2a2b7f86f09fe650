// The MC-135 yaw damper and SAS of cases/mc135.toml against the thesis's root-locus numbers
// (reference mc135-control.md section 4).
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <complex>

#include "fqcheck/io/case_file.hpp"
#include "support.hpp"

using namespace fqcheck;
using fqcheck::testing::source_path;

namespace {
std::vector<std::complex<double>> closed_loop_roots(const CaseFile& c, const std::string& cond,
                                                    const std::string& cfg,
                                                    const ParameterSet& overrides = {}) {
  const auto ss = build_system(c, cond, cfg, overrides).linear();
  Eigen::EigenSolver<Eigen::MatrixXd> es(ss.A);
  std::vector<std::complex<double>> out(es.eigenvalues().begin(), es.eigenvalues().end());
  return out;
}
// Distance from `target` to the nearest root, relative to |target|.
double nearest_relative(const std::vector<std::complex<double>>& roots,
                        std::complex<double> target) {
  double best = 1e300;
  for (auto r : roots) best = std::min(best, std::abs(r - target));
  return best / std::abs(target);
}
}  // namespace

TEST_CASE("YD closed loop - Cruise 1 - K_F = .219: the roots of eq 2-22 within 2 %",
          "[golden][control]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  const auto roots = closed_loop_roots(c, "cruise1", "yd");
  // Thesis eq 2-22 (l. 659). The spiral root "-.009" is printed to one digit (model -0.0074):
  // it is checked to the printed precision instead.
  const std::complex<double> thesis[] = {{-.605, .768}, {-.74, 0}, {-30.5, 0},
                                         {-49.9, 0},    {-150, 0}, {-.3, .7}};
  for (auto t : thesis) {
    INFO("thesis root " << t);
    CHECK(nearest_relative(roots, t) < 0.02);
  }
  double spiral = 0;
  for (auto r : roots) {
    if (std::abs(r.imag()) < 1e-9 && r.real() < -1e-4 && r.real() > -0.05) spiral = r.real();
  }
  CHECK(spiral == Approx(-0.009).margin(0.0025));
}

TEST_CASE("YD: maximum zeta*omega_n of the troublesome pair (.29 / .33 / .14)",
          "[golden][control]") {
  // The pair on the branch that ends at the right-half-plane yaw-rate zeros: the lightly
  // damped pair nearest those zeros (|s| ~ 0.4-0.8). Thesis l. 607-611, 722: Cruise 1 .29 at
  // K_F = .219; Cruise 2 .33 (at .219); Power Approach .14 (maximum, at K_F ~ .32).
  const auto c = load_case(source_path("cases/mc135.toml"));
  auto troublesome = [&](const std::string& cond, double kf) {
    double best = 1e9;  // the smallest zeta*omega_n among the low-frequency complex pairs
    for (auto r : closed_loop_roots(c, cond, "yd", {{"K_F", kf}})) {
      if (r.imag() > 0.2 && std::abs(r) < 1.0) best = std::min(best, -r.real());
    }
    return best;
  };
  CHECK(troublesome("cruise1", 0.219) == Approx(0.29).margin(0.01));
  CHECK(troublesome("cruise2", 0.219) == Approx(0.33).margin(0.01));
  double pa_max = 0, pa_at = 0;
  for (double kf = 0.10; kf <= 0.60; kf += 0.002) {
    const double v = troublesome("power_approach", kf);
    if (v > pa_max) {
      pa_max = v;
      pa_at = kf;
    }
  }
  CHECK(pa_max == Approx(0.14).margin(0.01));
  CHECK(pa_at == Approx(0.322).margin(0.03));
  CHECK(troublesome("power_approach", 0.219) == Approx(0.12).margin(0.01));
}

TEST_CASE("SAS with the Y_beta-only a_y reproduces the Cruise 1 design point of eq 2-23",
          "[golden][control]") {
  // mc135-control.md 4.5: K_A = 110 with the root-locus a_y form: upper pair omega_n 1.1,
  // zeta .40 (thesis text); printed eq 2-23 evaluated: 1.150 / .396.
  auto c = load_case(source_path("cases/mc135.toml"));
  for (auto& cfg : c.configurations) {
    if (cfg.id == "sas") cfg.accelerometer_side_force_only = true;
  }
  // K_S K_A / .219 with K_F = .219 in the loop = K_A: set K_S = 1 and K_A = 110 * .219 / .219.
  const auto roots = closed_loop_roots(c, "cruise1", "sas", {{"K_S", 1.0}, {"K_A", 110.0}});
  double upper_wn = 0, upper_zeta = 0;
  for (auto r : roots) {
    if (r.imag() > 0.2 && std::abs(r) < 3.0 && std::abs(r) > upper_wn) {
      upper_wn = std::abs(r);
      upper_zeta = -r.real() / std::abs(r);
    }
  }
  CHECK(upper_wn == Approx(1.15).epsilon(0.02));
  CHECK(upper_zeta == Approx(0.396).epsilon(0.02));
}

TEST_CASE("Power Approach K_A = 538: upper pair omega_n 2.1 with K_F on the blended signal",
          "[golden][control]") {
  // mc135-control.md section 5: the only number the thesis gives for this locus; reproduced
  // only with K_F after the blend (2.133 full a_y).
  const auto c = load_case(source_path("cases/mc135.toml"));
  const auto roots = closed_loop_roots(c, "power_approach", "sas", {{"K_A", 538.0}, {"K_S", 1.0}});
  double upper = 0;
  for (auto r : roots) {
    if (r.imag() > 0.2 && std::abs(r) < 5.0) upper = std::max(upper, std::abs(r));
  }
  CHECK(upper == Approx(2.1).epsilon(0.03));
}
