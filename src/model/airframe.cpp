#include "fqcheck/model/airframe.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "fqcheck/core/error.hpp"
#include "fqcheck/core/units.hpp"

namespace fqcheck {

StateSpace airframe_state_space(const FlightCondition& fc, const AccelerometerOptions& acc) {
  const double U = fc.true_airspeed_ft_s;
  if (!(U > 0.0) || !std::isfinite(U)) {
    throw std::invalid_argument(
        fmt::format("flight condition '{}': true airspeed must be positive, got {}", fc.id, U));
  }
  using V = DerivativeVariable;
  const auto& d = fc.derivatives;
  const double g = fc.gravity_ft_s2;
  const double alpha = fc.trim_alpha_deg / deg_per_rad;
  const bool body = fc.axes == DerivativeAxes::body;
  const double theta0 = (fc.flight_path_angle_deg / deg_per_rad) + (body ? alpha : 0.0);

  // beta' row (before substitution), over x = [beta, p, r, phi, psi] and u = [da, dr].
  Eigen::Matrix<double, 1, 5> ab;
  Eigen::Matrix<double, 1, 2> bb;
  if (body) {
    ab << d.y(V::beta) / U, d.y(V::p) / U + std::sin(alpha), d.y(V::r) / U - std::cos(alpha),
        g * std::cos(theta0) / U, 0.0;
  } else {
    ab << d.y(V::beta) / U, d.y(V::p) / U, d.y(V::r) / U - 1.0, g * std::cos(theta0) / U,
        g * std::sin(theta0) / U;
  }
  bb << d.y(V::da) / U, d.y(V::dr) / U;
  const double lead = 1.0 - d.y(V::betadot) / U;
  if (!(std::abs(lead) >= 1e-6)) {
    // Reachable from a case file (each derivative is accepted alone): an input error, not a
    // precondition. The case loader adds the file location where it can.
    throw InputError(
        {"", 0, 0, fmt::format("condition.{}.derivatives.Y_betadot", fc.id)},
        fmt::format("1 - Y_betadot / U0 = {:.3g}: with Y_betadot this close to the airspeed ({} "
                    "ft/s) the side-force equation cannot be solved for beta-dot",
                    lead, U));
  }
  ab /= lead;
  bb /= lead;

  StateSpace ss;
  ss.A = Eigen::MatrixXd::Zero(5, 5);
  ss.B = Eigen::MatrixXd::Zero(5, 2);
  ss.A.row(0) = ab;
  ss.B.row(0) = bb;
  // p' and r' with beta' substituted.
  ss.A.row(1) << d.l(V::beta), d.l(V::p), d.l(V::r), 0.0, 0.0;
  ss.A.row(1) += d.l(V::betadot) * ab;
  ss.B.row(1) << d.l(V::da), d.l(V::dr);
  ss.B.row(1) += d.l(V::betadot) * bb;
  ss.A.row(2) << d.n(V::beta), d.n(V::p), d.n(V::r), 0.0, 0.0;
  ss.A.row(2) += d.n(V::betadot) * ab;
  ss.B.row(2) << d.n(V::da), d.n(V::dr);
  ss.B.row(2) += d.n(V::betadot) * bb;
  if (body) {
    ss.A(3, 1) = 1.0;
    ss.A(3, 2) = std::tan(theta0);
    ss.A(4, 2) = 1.0 / std::cos(theta0);
  } else {
    ss.A(3, 1) = 1.0;
    ss.A(4, 2) = 1.0;
  }

  // Outputs: the five states and the lateral acceleration.
  ss.C = Eigen::MatrixXd::Zero(6, 5);
  ss.D = Eigen::MatrixXd::Zero(6, 2);
  ss.C.topRows(5).setIdentity();
  if (acc.side_force_only) {
    ss.C(5, 0) = d.y(V::beta);
    ss.D(5, 1) = d.y(V::dr);
  } else {
    ss.C.row(5) << d.y(V::beta), d.y(V::p), d.y(V::r), 0.0, 0.0;
    ss.D.row(5) << d.y(V::da), d.y(V::dr);
    ss.C.row(5) += acc.station_ft * ss.A.row(2);
    ss.D.row(5) += acc.station_ft * ss.B.row(2);
  }

  ss.states = {{"beta", "rad"}, {"p", "rad/s"}, {"r", "rad/s"}, {"phi", "rad"}, {"psi", "rad"}};
  ss.inputs = {{"delta_a", "rad"}, {"delta_r", "rad"}};
  ss.outputs = ss.states;
  ss.outputs.push_back({"ay", "ft/s^2"});
  return ss;
}

}  // namespace fqcheck
