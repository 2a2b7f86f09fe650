#pragma once
// Pilot inputs of a maneuver as a piecewise-constant schedule (core/maneuver.hpp for timing).
// Values in rad, thesis signs; right-continuous: at a breakpoint the new value applies.
#include <array>
#include <vector>

#include "fqcheck/core/maneuver.hpp"

namespace fqcheck {

struct InputSegment {
  double start_s = 0.0;           // segment applies on [start_s, next segment's start_s)
  std::array<double, 2> pilot{};  // [delta_a_pilot, delta_r_pilot] in rad
};

// Breakpoints of the maneuver's inputs, first segment at t = 0. The stop rule (removal at a
// bank change) is an event found during simulation, not part of the schedule.
std::vector<InputSegment> input_schedule(const ManeuverSpec& m);

}  // namespace fqcheck
