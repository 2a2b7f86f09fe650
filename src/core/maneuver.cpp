#include "fqcheck/core/maneuver.hpp"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>
#include <utility>

#include "fqcheck/core/error.hpp"

namespace fqcheck {
namespace {
constexpr std::array<std::pair<ManeuverKind, std::string_view>, 7> kKinds{{
    {ManeuverKind::rudder_step, "rudder-step"},
    {ManeuverKind::rudder_pulse, "rudder-pulse"},
    {ManeuverKind::rudder_doublet, "rudder-doublet"},
    {ManeuverKind::aileron_step, "aileron-step"},
    {ManeuverKind::aileron_pulse, "aileron-pulse"},
    {ManeuverKind::aileron_doublet, "aileron-doublet"},
    {ManeuverKind::bank_release, "bank-release"},
}};
constexpr std::array<std::pair<ManeuverPurpose, std::string_view>, 7> kPurposes{{
    {ManeuverPurpose::dutch_roll, "dutch_roll"},
    {ManeuverPurpose::roll_mode, "roll_mode"},
    {ManeuverPurpose::spiral, "spiral"},
    {ManeuverPurpose::large_roll, "large_roll"},
    {ManeuverPurpose::small_roll, "small_roll"},
    {ManeuverPurpose::excitation, "excitation"},
    {ManeuverPurpose::custom, "custom"},
}};

std::string normalise(std::string_view s) {
  std::string out(s);
  for (auto& c : out) {
    if (c == '_') c = '-';
  }
  return out;
}

double parse_number(std::string_view text, std::string_view field, std::string_view whole) {
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v)) {
    throw InputError({"", 0, 0, "maneuver"},
                     fmt::format("'{}': {} '{}' is not a finite number", whole, field, text));
  }
  return v;
}
}  // namespace

std::string_view maneuver_kind_name(ManeuverKind k) {
  for (const auto& [kind, name] : kKinds) {
    if (kind == k) return name;
  }
  return "unknown";
}

bool parse_maneuver_kind(std::string_view name, ManeuverKind& out) {
  const auto n = normalise(name);
  for (const auto& [kind, spelled] : kKinds) {
    if (spelled == n) {
      out = kind;
      return true;
    }
  }
  return false;
}

ControlAxis control_axis(ManeuverKind k) {
  switch (k) {
    case ManeuverKind::rudder_step:
    case ManeuverKind::rudder_pulse:
    case ManeuverKind::rudder_doublet:
      return ControlAxis::rudder;
    case ManeuverKind::aileron_step:
    case ManeuverKind::aileron_pulse:
    case ManeuverKind::aileron_doublet:
      return ControlAxis::aileron;
    case ManeuverKind::bank_release:
      return ControlAxis::none;
  }
  return ControlAxis::none;
}

std::string_view maneuver_purpose_name(ManeuverPurpose p) {
  for (const auto& [purpose, name] : kPurposes) {
    if (purpose == p) return name;
  }
  return "custom";
}

bool parse_maneuver_purpose(std::string_view name, ManeuverPurpose& out) {
  for (const auto& [purpose, spelled] : kPurposes) {
    if (spelled == name) {
      out = purpose;
      return true;
    }
  }
  return false;
}

std::vector<ManeuverSpec> default_test_plan() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<ManeuverSpec> plan;
  plan.push_back({"rudder_doublet_5", ManeuverKind::rudder_doublet, ManeuverPurpose::dutch_roll,
                  5.0, 0.0, 1.0, 1.0, 0.0, std::numeric_limits<double>::quiet_NaN(), 40.0,
                  "5-deg rudder doublet complete at 2 s (Ch. III); split 1 s + 1 s and polarity "
                  "(+ first) assumed, the thesis does not state them"});
  plan.push_back({"aileron_pulse_5", ManeuverKind::aileron_pulse, ManeuverPurpose::roll_mode, 5.0,
                  0.0, 2.0, 0.0, 0.0, std::numeric_limits<double>::quiet_NaN(), 12.0,
                  "aileron step 'of some small duration (1 or 2 sec)' (Ch. III): 2 s chosen; "
                  "magnitude irrelevant in the linear equations, 5 deg chosen"});
  plan.push_back({"bank_release_20", ManeuverKind::bank_release, ManeuverPurpose::spiral, 0.0, 0.0,
                  inf, 0.0, 20.0, std::numeric_limits<double>::quiet_NaN(), 60.0,
                  "rolled to 20 deg and released (Ch. III): initial bank 20 deg with the other "
                  "states zero; controls free (augmentation on)"});
  for (double a : {20.0, 15.0}) {
    plan.push_back({fmt::format("aileron_step_{}", a), ManeuverKind::aileron_step,
                    ManeuverPurpose::large_roll, a, 0.0, inf, 0.0, -45.0, 90.0, 20.0,
                    "from -45 deg bank; held until the bank angle has changed 90 deg (Ch. III), "
                    "then removed"});
  }
  for (double a : {6.0, 4.0, 2.0}) {
    plan.push_back({fmt::format("aileron_step_{}", a), ManeuverKind::aileron_step,
                    ManeuverPurpose::small_roll, a, 0.0, inf, 0.0, 0.0,
                    std::numeric_limits<double>::quiet_NaN(), 20.0,
                    "from wings level, held (Ch. IV); rudder pedals free"});
  }
  plan.push_back({"aileron_doublet_30", ManeuverKind::aileron_doublet, ManeuverPurpose::excitation,
                  30.0, 0.0, 1.0, 1.0, 0.0, std::numeric_limits<double>::quiet_NaN(), 30.0,
                  "30-deg aileron doublet (Ch. IV, Figs 52-54); timing not stated, 1 s + 1 s "
                  "assumed"});
  return plan;
}

ManeuverSpec parse_maneuver_spec(std::string_view text) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    auto colon = text.find(':', start);
    parts.push_back(text.substr(start, colon == std::string_view::npos ? colon : colon - start));
    if (colon == std::string_view::npos) break;
    start = colon + 1;
  }
  ManeuverSpec m;
  if (!parse_maneuver_kind(parts[0], m.kind)) {
    std::string kinds;
    for (const auto& [k, n] : kKinds) kinds += (kinds.empty() ? "" : ", ") + std::string(n);
    throw InputError(
        {"", 0, 0, "maneuver"},
        fmt::format("'{}': unknown maneuver kind '{}' (known: {})", text, parts[0], kinds));
  }
  if (parts.size() < 2 || parts.size() > 4) {
    throw InputError({"", 0, 0, "maneuver"},
                     fmt::format("'{}': expected KIND:MAGNITUDE[:HOLD[:SECOND_HOLD]]", text));
  }
  m.id = std::string(text);
  const double magnitude = parse_number(parts[1], "magnitude", text);
  // Deflections and bank angles in degrees: beyond +-180 deg no control or bank angle exists
  // (1e308 ran and overflowed the bank angle to inf at sample 287)
  if (!(std::abs(magnitude) <= kMaxManeuverMagnitude_deg)) {
    throw InputError(
        {"", 0, 0, "maneuver"},
        fmt::format("'{}': magnitude {} deg is outside [-180, 180] deg", text, magnitude));
  }
  switch (m.kind) {
    case ManeuverKind::bank_release:
      m.initial_bank_deg = magnitude;
      m.duration_s = 60.0;
      break;
    case ManeuverKind::rudder_doublet:
    case ManeuverKind::aileron_doublet:
      m.magnitude_deg = magnitude;
      m.hold_s = 1.0;
      m.second_hold_s = 1.0;
      break;
    case ManeuverKind::rudder_pulse:
    case ManeuverKind::aileron_pulse:
      m.magnitude_deg = magnitude;
      m.hold_s = 1.0;
      break;
    default:
      m.magnitude_deg = magnitude;
      break;
  }
  if (parts.size() >= 3) {
    m.hold_s = parse_number(parts[2], "hold time", text);
    if (m.hold_s <= 0.0 || m.hold_s > kMaxManeuverTime_s) {
      throw InputError({"", 0, 0, "maneuver"},
                       fmt::format("'{}': hold time must be > 0 and at most 1e4 s", text));
    }
  }
  if (parts.size() == 4) {
    m.second_hold_s = parse_number(parts[3], "second hold time", text);
    if (m.second_hold_s <= 0.0) {
      throw InputError({"", 0, 0, "maneuver"},
                       fmt::format("'{}': second hold time must be > 0", text));
    }
  }
  return m;
}

}  // namespace fqcheck
