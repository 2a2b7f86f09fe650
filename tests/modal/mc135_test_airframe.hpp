#pragma once
// Test-local MC-135 airframe for the modal tests: built directly from the reconstructed
// PRIMED dimensional derivatives of reference/mc135-airframe.md section 5.1 and the
// equations of section 2 (an independent check of the model area's airframe, which starts
// from the non-dimensional derivatives). States beta, p, r, phi, psi (rad, rad/s); inputs
// delta_a, delta_r (rad); outputs beta, p, r, phi, psi and ay (ft/s^2) at station l_x.
//
//   beta' = (Y_beta/U) beta + (Y_p/U) p + (Y_r/U - 1) r + (g/U)(cos th0 phi + sin th0 psi)
//           + (Y_da/U) da + (Y_dr/U) dr
//   p'    = L_beta' beta + L_betadot' beta' + L_p' p + L_r' r + L_da' da + L_dr' dr
//   r'    = N_beta' beta + N_betadot' beta' + N_p' p + N_r' r + N_da' da + N_dr' dr
//   phi'  = p,  psi' = r
//   a_y   = Y_beta beta + Y_p p + Y_r r + Y_dr dr + l_x r'
#include <cmath>
#include <numbers>
#include <string>

#include "fqcheck/model/state_space.hpp"

namespace mc135_test {

struct PrimedDerivatives {
  double speed_ft_s, theta0_deg;
  double y_beta, y_p, y_r, y_da, y_dr;
  double l_beta, l_betadot, l_p, l_r, l_da, l_dr;
  double n_beta, n_betadot, n_p, n_r, n_da, n_dr;
};

inline constexpr double gravity_ft_s2 = 32.17;

// mc135-airframe.md section 5.1 (per radian) and section 3 (U0, theta0).
inline PrimedDerivatives cruise1() {
  return {726.5,    0.0,        -41.686,  -1.3365,   2.6205,  0.0,     16.674,
          -2.5290,  -0.0022545, -0.46555, 0.25704,   0.72767, 0.32879, 0.72048,
          0.011222, -0.019710,  -0.11424, -0.024574, -0.52399};
}
inline PrimedDerivatives cruise2() {
  return {660.0,   0.0,       -62.413,  -1.5832,  3.2036,  0.0,     18.724,
          -3.1626, 0.0,       -0.63351, 0.33470,  0.70893, 0.36803, 0.86439,
          0.0,     -0.074098, -0.16013, 0.039882, -0.83824};
}
inline PrimedDerivatives power_approach() {
  return {275.0,    -3.0,       -35.159,  -2.2934,    4.2763,  0.0,     10.548,
          -1.6574,  -0.0014814, -0.89833, 0.60983,    1.4337,  0.15287, 0.28975,
          0.016275, -0.099367,  -0.17066, -0.0074688, -0.33557};
}

inline fqcheck::StateSpace build_airframe(const PrimedDerivatives& d,
                                          double accelerometer_station_ft = 0.0) {
  const double U = d.speed_ft_s;
  const double theta0 = d.theta0_deg * std::numbers::pi / 180.0;
  Eigen::RowVectorXd beta_row(5), beta_input(2);
  beta_row << d.y_beta / U, d.y_p / U, d.y_r / U - 1.0, gravity_ft_s2 / U * std::cos(theta0),
      gravity_ft_s2 / U * std::sin(theta0);
  beta_input << d.y_da / U, d.y_dr / U;

  fqcheck::StateSpace ss;
  ss.A = Eigen::MatrixXd::Zero(5, 5);
  ss.B = Eigen::MatrixXd::Zero(5, 2);
  ss.A.row(0) = beta_row;
  ss.B.row(0) = beta_input;
  Eigen::RowVectorXd p_row(5), r_row(5), p_input(2), r_input(2);
  p_row << d.l_beta, d.l_p, d.l_r, 0.0, 0.0;
  r_row << d.n_beta, d.n_p, d.n_r, 0.0, 0.0;
  p_input << d.l_da, d.l_dr;
  r_input << d.n_da, d.n_dr;
  ss.A.row(1) = p_row + d.l_betadot * beta_row;
  ss.A.row(2) = r_row + d.n_betadot * beta_row;
  ss.B.row(1) = p_input + d.l_betadot * beta_input;
  ss.B.row(2) = r_input + d.n_betadot * beta_input;
  ss.A(3, 1) = 1.0;
  ss.A(4, 2) = 1.0;

  ss.C = Eigen::MatrixXd::Zero(6, 5);
  ss.D = Eigen::MatrixXd::Zero(6, 2);
  ss.C.topRows(5).setIdentity();
  Eigen::RowVectorXd ay_row(5), ay_input(2);
  ay_row << d.y_beta, d.y_p, d.y_r, 0.0, 0.0;
  ay_input << d.y_da, d.y_dr;
  ss.C.row(5) = ay_row + accelerometer_station_ft * ss.A.row(2);
  ss.D.row(5) = ay_input + accelerometer_station_ft * ss.B.row(2);

  ss.states = {{"beta", "rad"}, {"p", "rad/s"}, {"r", "rad/s"}, {"phi", "rad"}, {"psi", "rad"}};
  ss.inputs = {{"delta_a", "rad"}, {"delta_r", "rad"}};
  ss.outputs = {{"beta", "rad"}, {"p", "rad/s"}, {"r", "rad/s"},
                {"phi", "rad"},  {"psi", "rad"}, {"ay", "ft/s^2"}};
  return ss;
}

}  // namespace mc135_test
