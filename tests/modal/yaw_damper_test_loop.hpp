#pragma once
// Test-local MC-135 series yaw damper (reference/mc135-control.md section 2), closed around
// the test airframe as a StateSpace, for the modal tests with augmentation. Blocks in
// controllable canonical form:
//   rate gyro    14152.1 / (s^2 + 164.6 s + 14152.1)          input r
//   rate filter  Kh s / ((s + .435)(s + 1.54)),  Kh = 7.23      input gyro output
//   servo        Ks / ((s + 30.3)(s + 50)(s + 150)), Ks = 2.463e5, input K_F x filter output
//   delta_r = servo output (signals summed with + sign, pilot rudder zero).
#include <string>
#include <vector>

#include "fqcheck/model/state_space.hpp"
#include "mc135_test_airframe.hpp"

namespace mc135_test {

struct CanonicalBlock {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
};

// Strictly proper num/den (highest power first) in controllable canonical form.
inline CanonicalBlock realize(const std::vector<double>& numerator,
                              const std::vector<double>& denominator) {
  const int n = static_cast<int>(denominator.size()) - 1;
  CanonicalBlock block{Eigen::MatrixXd::Zero(n, n), Eigen::VectorXd::Zero(n),
                       Eigen::RowVectorXd::Zero(n)};
  for (int i = 0; i + 1 < n; ++i) block.A(i, i + 1) = 1.0;
  for (int j = 0; j < n; ++j)
    block.A(n - 1, j) = -denominator[static_cast<std::size_t>(n - j)] / denominator[0];
  block.B(n - 1) = 1.0;
  std::vector<double> padded(static_cast<std::size_t>(n), 0.0);
  for (std::size_t k = 0; k < numerator.size(); ++k)
    padded[static_cast<std::size_t>(n) - numerator.size() + k] = numerator[k];
  for (int j = 0; j < n; ++j)
    block.C(j) = padded[static_cast<std::size_t>(n - 1 - j)] / denominator[0];
  return block;
}

inline fqcheck::StateSpace yaw_damper_closed_loop(const PrimedDerivatives& d,
                                                  double flap_switch_gain) {
  const fqcheck::StateSpace air = build_airframe(d);
  const CanonicalBlock gyro = realize({14152.1}, {1.0, 164.6, 14152.1});
  const CanonicalBlock filter = realize({7.23, 0.0}, {1.0, 0.435 + 1.54, 0.435 * 1.54});
  const CanonicalBlock servo = realize(
      {2.463e5},
      {1.0, 30.3 + 50.0 + 150.0, 30.3 * 50.0 + 30.3 * 150.0 + 50.0 * 150.0, 30.3 * 50.0 * 150.0});
  fqcheck::StateSpace cl;
  cl.A = Eigen::MatrixXd::Zero(12, 12);
  cl.A.block(0, 0, 5, 5) = air.A;
  cl.A.block(0, 9, 5, 3) = air.B.col(1) * servo.C;  // delta_r = servo output
  cl.A.block(5, 5, 2, 2) = gyro.A;
  cl.A.block(5, 2, 2, 1) = gyro.B;  // gyro input r
  cl.A.block(7, 7, 2, 2) = filter.A;
  cl.A.block(7, 5, 2, 2) = filter.B * gyro.C;
  cl.A.block(9, 9, 3, 3) = servo.A;
  cl.A.block(9, 7, 3, 2) = flap_switch_gain * servo.B * filter.C;
  cl.B = Eigen::MatrixXd::Zero(12, 1);
  cl.B.block(0, 0, 5, 1) = air.B.col(1);  // pilot rudder at the surface
  cl.C = Eigen::MatrixXd::Identity(12, 12);
  cl.D = Eigen::MatrixXd::Zero(12, 1);
  cl.states = air.states;
  for (const char* name :
       {"gyro_1", "gyro_2", "filter_1", "filter_2", "servo_1", "servo_2", "servo_3"}) {
    cl.states.push_back({name, "1"});
  }
  cl.inputs = {{"delta_r_pilot", "rad"}};
  cl.outputs = cl.states;
  return cl;
}

}  // namespace mc135_test
