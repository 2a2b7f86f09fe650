// Benchmark: the equivalent-system fit (flighttest/equivalent_system.hpp) of a rudder doublet
// followed by an aileron doublet on the Navion (cases/navion.toml, Table X-E) and the bare 747
// FC5 (tests/data/airplanes/b747.toml). The record is the fit's own model (exact zero-order
// hold) with 0.08-deg / 0.15-deg/s Gaussian noise and constant biases, at several lengths (the
// doublets repeat every cycle). Prints the best of `repeats` fits with and without Morelli &
// Klein's coloured-residual correction, the iterations, and the brief report of the first.
//   bench_equivalent_system [repeats=5]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "fqcheck/core/trace.hpp"
#include "fqcheck/flighttest/equivalent_system.hpp"
#include "fqcheck/io/case_file.hpp"

namespace {

using namespace fqcheck;
using namespace fqcheck::flighttest;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Case {
  std::string label;
  PrimedDerivatives d;
  EquivalentSystemCondition cond;
  double rate_hz, cycle_s, rudder_half_s, aileron_start_s, aileron_half_s, aileron_deg;
};

Case load(const std::string& file, const std::string& id, double rate, double cycle, double rh,
          double a0, double ah, double adeg) {
  const CaseFile cf = load_case(std::string(FQCHECK_SOURCE_DIR) + "/" + file);
  const FlightCondition& fc = cf.condition(id).condition;
  Case c{file.substr(file.rfind('/') + 1) + " " + id,
         fc.derivatives,
         {},
         rate,
         cycle,
         rh,
         a0,
         ah,
         adeg};
  c.cond.true_airspeed_ft_s = fc.true_airspeed_ft_s;
  c.cond.gravity_ft_s2 = fc.gravity_ft_s2;
  c.cond.axes = fc.axes;
  c.cond.trim_alpha_deg = fc.axes == DerivativeAxes::body ? fc.trim_alpha_deg : 0.0;
  c.cond.theta0_deg = fc.flight_path_angle_deg + c.cond.trim_alpha_deg;
  return c;
}

Trace record(const Case& c, int cycles, unsigned seed) {
  const StateSpace ss = equivalent_system_model(c.d, c.cond);
  const double dt = 1.0 / c.rate_hz;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(6, 6);
  M.topLeftCorner(4, 4) = ss.A * dt;
  M.topRightCorner(4, 2) = ss.B * dt;
  const Eigen::MatrixXd E = M.exp();
  const auto n = static_cast<std::size_t>(std::llround(cycles * c.cycle_s * c.rate_hz)) + 1;
  std::vector<double> t(n), da(n), dr(n);
  std::vector<std::vector<double>> y(4, std::vector<double>(n));
  auto doublet = [](double x, double start, double half, double amp) {
    if (x >= start && x < start + half) return amp;
    if (x >= start + half && x < start + 2 * half) return -amp;
    return 0.0;
  };
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double sigma[4] = {0.08, 0.15, 0.15, 0.08}, bias[4] = {0.3, -0.2, 0.15, 1.0};
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = static_cast<double>(k) * dt;
    const double local = std::fmod(t[k] + 1e-9, c.cycle_s);
    dr[k] = doublet(local, 1.0, c.rudder_half_s, 5.0);
    da[k] = doublet(local, c.aileron_start_s, c.aileron_half_s, c.aileron_deg);
    for (int j = 0; j < 4; ++j)
      y[static_cast<std::size_t>(j)][k] =
          x(j) * 57.29577951308232 + bias[j] + sigma[j] * normal(rng);
    const Eigen::Vector2d u(da[k] / 57.29577951308232, dr[k] / 57.29577951308232);
    x = E.topLeftCorner(4, 4) * x + E.topRightCorner(4, 2) * u;
  }
  return Trace(t, {{"beta", "deg", y[0]},
                   {"p", "deg/s", y[1]},
                   {"r", "deg/s", y[2]},
                   {"phi", "deg", y[3]},
                   {"delta_a", "deg", da},
                   {"delta_r", "deg", dr}});
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::vector<Case> cases = {
      load("tests/data/airplanes/navion.toml", "fc1_dimensional", 50.0, 16.0, 0.7, 8.0, 0.5, 3.0),
      load("tests/data/airplanes/b747.toml", "fc5", 25.0, 45.0, 3.0, 18.0, 3.0, 15.0)};
  std::printf("%-34s %7s %9s %12s %12s %6s\n", "case", "cycles", "samples", "fit s", "no-colour s",
              "iters");
  for (const Case& c : cases) {
    for (int cycles : {1, 4, 16}) {
      const Trace tr = record(c, cycles, 7u);
      double best = 1e300, best_plain = 1e300;
      std::size_t iters = 0;
      std::string brief;
      for (int r = 0; r < repeats; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        const auto fit = fit_equivalent_system(tr, c.cond);
        best = std::min(best, seconds_since(t0));
        iters = fit.iterations.size();
        if (r == 0) brief = fit.BriefReport();
        EquivalentSystemOptions o;
        o.coloured_residual_correction = false;
        t0 = std::chrono::steady_clock::now();
        (void)fit_equivalent_system(tr, c.cond, o);
        best_plain = std::min(best_plain, seconds_since(t0));
      }
      std::printf("%-34s %7d %9zu %12.4f %12.4f %6zu\n", c.label.c_str(), cycles, tr.size(), best,
                  best_plain, iters);
      if (cycles == 1) std::printf("  %s\n", brief.c_str());
    }
  }
  return 0;
}
