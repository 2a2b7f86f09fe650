#pragma once
// A continuous-time linear time-invariant system  x' = A x + B u,  y = C x + D u,
// with named states, inputs and outputs and their units. An immutable value: the airframe
// (model/airframe.hpp) and the closed loop with its augmentation (control/closed_loop.hpp)
// are both StateSpace values, and modal analysis (modal/) works on any of them.
//
// Units are SI-angle internally: angles in rad, rates in rad/s, accelerations in ft/s^2,
// time in s. Conversion to the canonical trace units (deg, deg/s) happens at the Trace.
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fqcheck {

struct SignalInfo {
  std::string name;  // "beta", "p", "r", "phi", "psi", "ay", "delta_a", "delta_r", block states
  std::string unit;  // "rad", "rad/s", "ft/s^2", "1", ...
};

struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
  std::vector<SignalInfo> states, inputs, outputs;

  Eigen::Index n_states() const { return A.rows(); }
  std::optional<Eigen::Index> state_index(std::string_view name) const;
  std::optional<Eigen::Index> input_index(std::string_view name) const;
  std::optional<Eigen::Index> output_index(std::string_view name) const;
};

}  // namespace fqcheck
