#include "fqcheck/io/test_plan.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <set>

#include "fqcheck/io/atomic_file.hpp"
#include "fqcheck/io/internal/toml_reader.hpp"

namespace fqcheck::io {

std::vector<ManeuverSpec> parse_test_plan(const toml::array& plan, const std::string& file,
                                          const std::string& key) {
  std::vector<ManeuverSpec> out;
  std::set<std::string> ids;
  std::size_t index = 0;
  for (const auto& node : plan) {
    const auto& t = reading::expect_table(node, file, fmt::format("{}[{}]", key, index));
    // Keys are named by the entry's id ("test_plan.aileron_step_20.hold_s"), as case files
    // name conditions and configurations; by its index while the id itself is in question.
    const reading::TableReader r(t, file, reading::element_path(key, t, index++, "id", is_safe_id),
                                 {"id", "kind", "purpose", "magnitude_deg", "start_s", "hold_s",
                                  "second_hold_s", "initial_bank_deg", "stop_bank_change_deg",
                                  "duration_s", "note", "magnitude_fraction_of_travel",
                                  "hold_roll_time_constants", "duration_dutch_roll_periods"});
    ManeuverSpec m;
    m.id = r.string("id");
    if (!is_safe_id(m.id)) {
      r.fail(*r.find("id"), "id",
             fmt::format("invalid maneuver id '{}': ids name maneuvers in reports, JSON and "
                         "JUnit, so they must be {}",
                         printable(m.id), kSafeIdRule));
    }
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
    const bool release = m.kind == ManeuverKind::bank_release;
    const auto fraction = r.optional_finite_number("magnitude_fraction_of_travel");
    if (fraction) {
      if (release) {
        r.fail(*r.find("magnitude_fraction_of_travel"), "magnitude_fraction_of_travel",
               "a bank-release has no control magnitude; use initial_bank_deg");
      }
      if (r.has("magnitude_deg")) {
        r.fail(*r.find("magnitude_fraction_of_travel"), "magnitude_fraction_of_travel",
               "give either magnitude_deg or magnitude_fraction_of_travel, not both");
      }
      if (!(*fraction != 0.0 && std::abs(*fraction) <= 1.0)) {
        r.fail(*r.find("magnitude_fraction_of_travel"), "magnitude_fraction_of_travel",
               fmt::format("{} is not a fraction of the travel in [-1, 0) or (0, 1]", *fraction));
      }
      m.magnitude_fraction_of_travel = *fraction;
    } else if (auto v = r.optional_finite_number("magnitude_deg")) {
      if (release) {
        r.fail(*r.find("magnitude_deg"), "magnitude_deg",
               "a bank-release has no control magnitude; use initial_bank_deg");
      }
      m.magnitude_deg = *v;
      if (!(std::abs(m.magnitude_deg) <= kMaxManeuverMagnitude_deg)) {
        r.fail(*r.find("magnitude_deg"), "magnitude_deg",
               fmt::format("{} deg is outside [-{}, {}] deg", m.magnitude_deg,
                           kMaxManeuverMagnitude_deg, kMaxManeuverMagnitude_deg));
      }
    } else if (!release) {
      r.missing("magnitude_deg");
    }
    if (auto v = r.optional_finite_number("start_s")) {
      m.start_s = *v;
      if (m.start_s < 0) r.fail(*r.find("start_s"), "start_s", "must be >= 0");
    }
    const bool timed =
        m.kind == ManeuverKind::rudder_pulse || m.kind == ManeuverKind::aileron_pulse ||
        m.kind == ManeuverKind::rudder_doublet || m.kind == ManeuverKind::aileron_doublet;
    const bool doublet =
        m.kind == ManeuverKind::rudder_doublet || m.kind == ManeuverKind::aileron_doublet;
    const bool pulse =
        m.kind == ManeuverKind::rudder_pulse || m.kind == ManeuverKind::aileron_pulse;
    const auto hold_tau = r.optional_finite_number("hold_roll_time_constants");
    if (hold_tau) {
      if (!pulse) {
        r.fail(*r.find("hold_roll_time_constants"), "hold_roll_time_constants",
               "only a pulse's hold can be sized by the roll-mode time constant");
      }
      if (r.has("hold_s")) {
        r.fail(*r.find("hold_roll_time_constants"), "hold_roll_time_constants",
               "give either hold_s or hold_roll_time_constants, not both");
      }
      if (!(*hold_tau > 0.0 && *hold_tau <= 100.0)) {
        r.fail(*r.find("hold_roll_time_constants"), "hold_roll_time_constants",
               fmt::format("{} is outside (0, 100] roll-mode time constants", *hold_tau));
      }
      m.hold_roll_time_constants = *hold_tau;
    } else if (auto v = r.optional_number("hold_s")) {
      if (std::isnan(*v)) r.fail(*r.find("hold_s"), "hold_s", "expected a number or inf, got nan");
      if (!(*v > 0)) r.fail(*r.find("hold_s"), "hold_s", "must be > 0");
      if (timed && std::isinf(*v)) {
        r.fail(*r.find("hold_s"), "hold_s", "a pulse or doublet needs a finite hold time");
      }
      if (std::isfinite(*v) && *v > kMaxManeuverTime_s) {
        r.fail(*r.find("hold_s"), "hold_s",
               fmt::format("{} s is longer than {} s", *v, kMaxManeuverTime_s));
      }
      m.hold_s = *v;
    } else if (timed) {
      r.missing("hold_s");
    }
    if (auto v = r.optional_finite_number("second_hold_s")) {
      if (!doublet) {
        r.fail(*r.find("second_hold_s"), "second_hold_s", "only doublets have a second hold");
      }
      m.second_hold_s = *v;
      if (!(m.second_hold_s > 0)) r.fail(*r.find("second_hold_s"), "second_hold_s", "must be > 0");
    } else if (doublet) {
      r.missing("second_hold_s");
    }
    if (auto v = r.optional_finite_number("initial_bank_deg")) {
      m.initial_bank_deg = *v;
      if (!(std::abs(m.initial_bank_deg) <= kMaxManeuverMagnitude_deg)) {
        r.fail(*r.find("initial_bank_deg"), "initial_bank_deg",
               fmt::format("{} deg is outside [-{}, {}] deg", m.initial_bank_deg,
                           kMaxManeuverMagnitude_deg, kMaxManeuverMagnitude_deg));
      }
    } else if (release) {
      r.missing("initial_bank_deg");
    }
    if (auto v = r.optional_finite_number("stop_bank_change_deg")) {
      m.stop_bank_change_deg = *v;
      if (!(*v > 0)) r.fail(*r.find("stop_bank_change_deg"), "stop_bank_change_deg", "must be > 0");
    }
    const auto periods = r.optional_finite_number("duration_dutch_roll_periods");
    if (periods) {
      if (!(*periods > 0.0 && *periods <= 100.0)) {
        r.fail(*r.find("duration_dutch_roll_periods"), "duration_dutch_roll_periods",
               fmt::format("{} is outside (0, 100] Dutch-roll periods", *periods));
      }
      m.duration_dutch_roll_periods = *periods;
    }
    // With a record sized by the Dutch roll, duration_s is the shortest record (optional).
    const auto duration = periods ? r.optional_finite_number("duration_s")
                                  : std::optional<double>(r.finite_number("duration_s"));
    m.duration_s = duration ? *duration : m.start_s;
    if (duration && !(m.duration_s > m.start_s)) {
      r.fail(*r.find("duration_s"), "duration_s", "must be greater than start_s");
    }
    if (m.duration_s > kMaxManeuverTime_s) {
      r.fail(*r.find("duration_s"), "duration_s",
             fmt::format("{} s is longer than {} s", m.duration_s, kMaxManeuverTime_s));
    }
    m.note = r.optional_string("note").value_or("");
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace fqcheck::io
