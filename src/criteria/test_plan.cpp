#include "fqcheck/criteria/test_plan.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <set>

#include "toml_reader.hpp"

namespace fqcheck::criteria {

std::vector<ManeuverSpec> parse_test_plan(const toml::array& plan, const std::string& file,
                                          const std::string& key) {
  std::vector<ManeuverSpec> out;
  std::set<std::string> ids;
  std::size_t index = 0;
  for (const auto& node : plan) {
    const std::string path = fmt::format("{}[{}]", key, index++);
    const auto& t = detail::expect_table(node, file, path);
    detail::TableReader r(
        t, file, path,
        {"id", "kind", "purpose", "magnitude_deg", "start_s", "hold_s", "second_hold_s",
         "initial_bank_deg", "stop_bank_change_deg", "duration_s", "note"});
    ManeuverSpec m;
    m.id = r.string("id");
    if (m.id.empty()) r.fail(*r.find("id"), "id", "id must not be empty");
    if (!ids.insert(m.id).second) {
      r.fail(*r.find("id"), "id", fmt::format("duplicate maneuver id '{}'", m.id));
    }
    const auto kind = r.string("kind");
    if (!parse_maneuver_kind(kind, m.kind)) {
      r.fail(*r.find("kind"), "kind",
             fmt::format("unknown maneuver kind '{}' (known: rudder-step, rudder-pulse, "
                         "rudder-doublet, aileron-step, aileron-pulse, aileron-doublet, "
                         "bank-release)",
                         kind));
    }
    const auto purpose = r.string("purpose");
    if (!parse_maneuver_purpose(purpose, m.purpose)) {
      r.fail(*r.find("purpose"), "purpose",
             fmt::format("unknown maneuver purpose '{}' (known: dutch_roll, roll_mode, spiral, "
                         "large_roll, small_roll, excitation, custom)",
                         purpose));
    }
    auto finite = [&](std::string_view k, double v) {
      if (!std::isfinite(v)) r.fail(*r.find(k), k, "must be a finite number");
      return v;
    };
    const bool release = m.kind == ManeuverKind::bank_release;
    if (auto v = r.optional_number("magnitude_deg")) {
      if (release) {
        r.fail(*r.find("magnitude_deg"), "magnitude_deg",
               "a bank-release has no control magnitude; use initial_bank_deg");
      }
      m.magnitude_deg = finite("magnitude_deg", *v);
    } else if (!release) {
      r.missing("magnitude_deg");
    }
    if (auto v = r.optional_number("start_s")) {
      m.start_s = finite("start_s", *v);
      if (m.start_s < 0) r.fail(*r.find("start_s"), "start_s", "must be >= 0");
    }
    const bool timed =
        m.kind == ManeuverKind::rudder_pulse || m.kind == ManeuverKind::aileron_pulse ||
        m.kind == ManeuverKind::rudder_doublet || m.kind == ManeuverKind::aileron_doublet;
    const bool doublet =
        m.kind == ManeuverKind::rudder_doublet || m.kind == ManeuverKind::aileron_doublet;
    if (auto v = r.optional_number("hold_s")) {
      if (std::isnan(*v) || !(*v > 0)) r.fail(*r.find("hold_s"), "hold_s", "must be > 0");
      if (timed && std::isinf(*v)) {
        r.fail(*r.find("hold_s"), "hold_s", "a pulse or doublet needs a finite hold time");
      }
      m.hold_s = *v;
    } else if (timed) {
      r.missing("hold_s");
    }
    if (auto v = r.optional_number("second_hold_s")) {
      if (!doublet) {
        r.fail(*r.find("second_hold_s"), "second_hold_s", "only doublets have a second hold");
      }
      m.second_hold_s = finite("second_hold_s", *v);
      if (!(m.second_hold_s > 0)) r.fail(*r.find("second_hold_s"), "second_hold_s", "must be > 0");
    } else if (doublet) {
      r.missing("second_hold_s");
    }
    if (auto v = r.optional_number("initial_bank_deg")) {
      m.initial_bank_deg = finite("initial_bank_deg", *v);
    } else if (release) {
      r.missing("initial_bank_deg");
    }
    if (auto v = r.optional_number("stop_bank_change_deg")) {
      m.stop_bank_change_deg = finite("stop_bank_change_deg", *v);
      if (!(*v > 0)) r.fail(*r.find("stop_bank_change_deg"), "stop_bank_change_deg", "must be > 0");
    }
    m.duration_s = finite("duration_s", r.number("duration_s"));
    if (!(m.duration_s > m.start_s)) {
      r.fail(*r.find("duration_s"), "duration_s", "must be greater than start_s");
    }
    m.note = r.optional_string("note").value_or("");
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace fqcheck::criteria
