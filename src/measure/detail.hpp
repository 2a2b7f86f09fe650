#pragma once
// Private helpers of the measure area (not installed, not part of the API).
#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <string>
#include <string_view>
#include <utility>

#include "fqcheck/measure/measurement.hpp"
#include "fqcheck/measure/preconditions.hpp"

namespace fqcheck::measure::detail {

inline Measurement fail(std::string_view metric, std::string_view unit, std::string_view code,
                        std::string_view detail, Provenance p = {}) {
  return Measurement::indeterminate(std::string(metric), std::string(unit),
                                    make_reason(code, detail), std::move(p));
}

// Totality safety net: a measurement body that throws (a bug) becomes an indeterminate
// result named internal_error instead of escaping; tests assert it never happens.
template <class F>
Measurement guarded(std::string_view metric, std::string_view unit, F&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    return fail(metric, unit, reason::internal_error, e.what());
  } catch (...) {
    return fail(metric, unit, reason::internal_error, "unknown exception");
  }
}

inline void param(Provenance& p, std::string name, double v) {
  p.parameters.emplace_back(std::move(name), v);
}
inline void point(Provenance& p, std::string role, double t, double v, const std::string& ch) {
  p.points.push_back(TracePoint{std::move(role), t, v, ch});
}

inline bool finite(double x) {
  return std::isfinite(x);
}

// u = scale * (x - offset), same time base.
inline Signal transformed(const Signal& s, double offset, double scale) {
  Signal u = s;
  for (auto& v : u.values) v = scale * (v - offset);
  return u;
}

inline Provenance base(std::string definition, std::string source, std::string channel) {
  Provenance p;
  p.definition = std::move(definition);
  p.source = std::move(source);
  p.channel = std::move(channel);
  return p;
}

}  // namespace fqcheck::measure::detail
