#include "fqcheck/sim/input_schedule.hpp"

#include <cmath>

#include "fqcheck/core/units.hpp"

namespace fqcheck {

std::vector<InputSegment> input_schedule(const ManeuverSpec& m) {
  const double a = m.magnitude_deg / deg_per_rad;
  const int axis = control_axis(m.kind) == ControlAxis::aileron ? 0 : 1;
  std::vector<InputSegment> s{{0.0, {0.0, 0.0}}};
  auto at = [&](double t, double value) {
    InputSegment seg{t, {0.0, 0.0}};
    seg.pilot[static_cast<std::size_t>(axis)] = value;
    if (s.back().start_s == t) {
      s.back() = seg;
    } else {
      s.push_back(seg);
    }
  };
  switch (m.kind) {
    case ManeuverKind::bank_release:
      break;
    case ManeuverKind::rudder_step:
    case ManeuverKind::aileron_step:
    case ManeuverKind::rudder_pulse:
    case ManeuverKind::aileron_pulse:
      at(m.start_s, a);
      if (std::isfinite(m.hold_s)) at(m.start_s + m.hold_s, 0.0);
      break;
    case ManeuverKind::rudder_doublet:
    case ManeuverKind::aileron_doublet:
      at(m.start_s, a);
      at(m.start_s + m.hold_s, -a);
      at(m.start_s + m.hold_s + m.second_hold_s, 0.0);
      break;
  }
  return s;
}

}  // namespace fqcheck
