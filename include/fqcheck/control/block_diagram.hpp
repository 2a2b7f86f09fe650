#pragma once
// Augmentation systems as block diagrams of small reusable blocks, declared in case files.
//
// Signals are named. Available to every block:
//   airframe outputs  beta, p, r, phi, psi (rad, rad/s) and ay (ft/s^2 at the accelerometer)
//   pilot inputs      delta_a_pilot, delta_r_pilot (rad)
//   block outputs     by block id
// Blocks:
//   transfer_function  y = G(s) u,  u = sum of its inputs (each with sign +1 or -1)
//   gain               y = k u
//   sum                y = sum of signed inputs
//   saturation         y = clamp(u, lower, upper)   (e.g. the rudder limiter; the only
//                      non-linear block; no anti-windup: it clips the signal, upstream
//                      dynamics are unaffected)
// The diagram drives the surfaces through `rudder_output` / `aileron_output` (block ids):
// the augmentation deflection adds to the pilot's at the surface (series damper):
//   delta_r = delta_r_pilot + delta_r_sas,  delta_a = delta_a_pilot + delta_a_sas.
// Signs are the thesis's: positive rudder = trailing edge left, positive aileron = right
// aileron up; a block diagram states its own feedback signs through its gains and sums.
#include <string>
#include <vector>

#include "fqcheck/control/transfer_function.hpp"

namespace fqcheck {

struct SignalRef {
  std::string name;
  double sign = 1.0;
};

enum class BlockType { transfer_function, gain, sum, saturation };

struct Block {
  std::string id;
  BlockType type = BlockType::gain;
  std::vector<SignalRef> inputs;
  TransferFunction transfer_function;  // transfer_function blocks
  double gain = 1.0;                   // gain blocks
  double lower = 0.0, upper = 0.0;     // saturation blocks, in the signal's unit
  std::string output_unit = "1";       // unit of the block output (for traces)
};

struct BlockDiagram {
  std::vector<Block> blocks;
  std::string rudder_output;   // block id or empty
  std::string aileron_output;  // block id or empty
};

}  // namespace fqcheck
