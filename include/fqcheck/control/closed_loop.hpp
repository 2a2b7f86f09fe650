#pragma once
// The airframe closed with its augmentation: a piecewise-linear system
//   x' = A x + B u + W w,     y = C x + D u + V w
// with x = [airframe states, block states], u = pilot inputs [delta_a_pilot, delta_r_pilot]
// (rad), and w the outputs of the saturation blocks, each w_i = clamp(v_i, lower_i, upper_i)
// of its input v_i = Cv_i x + Dv_i u. In each saturation regime (every w_i either following
// v_i or held at a limit) the system is linear; the simulator switches regimes at located
// crossing times, so the clipping is exact and cannot chatter.
//
// Assembly resolves every signal as an affine function of (x, u, w) in dependency order.
// Rejected with std::invalid_argument naming the blocks: an unknown signal or block, a
// direct-feedthrough cycle (algebraic loop), a saturation input that depends algebraically on
// a saturation output, an improper transfer function.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "fqcheck/control/block_diagram.hpp"
#include "fqcheck/model/state_space.hpp"

namespace fqcheck {

struct SaturationChannel {
  std::string id;
  double lower = 0.0, upper = 0.0;
  Eigen::RowVectorXd input_state;  // Cv_i
  Eigen::RowVectorXd input_pilot;  // Dv_i
};

struct ClosedLoopSystem {
  Eigen::MatrixXd A, B, W;
  Eigen::MatrixXd C, D, V;
  std::vector<SignalInfo> states;   // airframe states first, then "<block>.x<k>"
  std::vector<SignalInfo> inputs;   // delta_a_pilot, delta_r_pilot (rad)
  std::vector<SignalInfo> outputs;  // airframe outputs, surfaces, augmentation, block outputs
  std::vector<SaturationChannel> saturations;

  // The system with every saturation in its linear range (w = v), for modal analysis and
  // the exact linear solution.
  StateSpace linear() const;
  bool has_saturation() const { return !saturations.empty(); }
};

// Output names: beta, p, r, phi, psi, ay (airframe), delta_a, delta_r (surfaces),
// delta_a_pilot, delta_r_pilot, delta_a_sas, delta_r_sas (augmentation part), and "sas.<id>"
// for every block.
ClosedLoopSystem close_loop(const StateSpace& airframe, const BlockDiagram& diagram);

}  // namespace fqcheck
