#include "fqcheck/measure/preconditions.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fqcheck::measure {

std::string make_reason(std::string_view code, std::string_view detail) {
  return fmt::format("{}: {}", code, detail);
}

std::string_view reason_code(std::string_view reason) {
  auto pos = reason.find(':');
  return pos == std::string_view::npos ? reason : reason.substr(0, pos);
}

std::string_view direction_name(RollDirection d) {
  return d == RollDirection::right ? "right" : "left";
}

PreparedSignal prepare_signal(const Trace& trace, std::string_view channel,
                              std::initializer_list<Dimension> accepted, std::size_t min_samples) {
  PreparedSignal out;
  min_samples = std::max<std::size_t>(min_samples, 1);
  if (trace.empty()) {
    out.reason = make_reason(reason::empty_trace, "the trace has no samples");
    return out;
  }
  if (trace.size() < min_samples) {
    out.reason =
        make_reason(reason::too_few_samples,
                    fmt::format("{} sample(s), at least {} needed", trace.size(), min_samples));
    return out;
  }
  const auto& t = trace.time();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) {
      out.reason = make_reason(reason::non_finite_time, fmt::format("time[{}] = {}", i, t[i]));
      return out;
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      out.reason = make_reason(
          reason::non_increasing_time,
          fmt::format("time[{}] = {} s does not exceed time[{}] = {} s", i, t[i], i - 1, t[i - 1]));
      return out;
    }
  }
  const Channel* c = trace.find(channel);
  if (c == nullptr) {
    out.reason =
        make_reason(reason::missing_channel, fmt::format("the trace has no channel '{}'", channel));
    return out;
  }
  auto info = lookup_unit(c->unit);
  bool ok_dim = info.has_value();
  if (ok_dim) {
    ok_dim = std::find(accepted.begin(), accepted.end(), info->dimension) != accepted.end();
  }
  if (!ok_dim) {
    std::string names;
    for (auto d : accepted) names += (names.empty() ? "" : " or ") + std::string(dimension_name(d));
    out.reason =
        make_reason(reason::wrong_unit_dimension,
                    fmt::format("channel '{}' is in '{}', expected {}", channel, c->unit, names));
    return out;
  }
  Signal s;
  s.channel = std::string(channel);
  s.dimension = info->dimension;
  s.unit = std::string(canonical_unit(info->dimension));
  s.time_s = t;
  s.values = trace.values_in(channel, s.unit);
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    if (!std::isfinite(s.values[i])) {
      out.reason =
          make_reason(reason::non_finite_value,
                      fmt::format("{}[{}] = {} at t = {} s", channel, i, s.values[i], t[i]));
      return out;
    }
  }
  out.signal = std::move(s);
  return out;
}

std::optional<double> value_at(const Signal& s, double t_s) {
  if (s.size() == 0 || !std::isfinite(t_s) || t_s < s.time_s.front() || t_s > s.time_s.back()) {
    return std::nullopt;
  }
  auto it = std::lower_bound(s.time_s.begin(), s.time_s.end(), t_s);
  std::size_t i = static_cast<std::size_t>(it - s.time_s.begin());
  if (s.time_s[i] == t_s) return s.values[i];
  const double t0 = s.time_s[i - 1], t1 = s.time_s[i];
  const double f = (t_s - t0) / (t1 - t0);
  return s.values[i - 1] + f * (s.values[i] - s.values[i - 1]);
}

std::optional<IndexRange> samples_in(const Signal& s, double from_s, double to_s) {
  if (s.size() == 0 || std::isnan(from_s) || std::isnan(to_s) || to_s < from_s) {
    return std::nullopt;
  }
  auto lo = std::lower_bound(s.time_s.begin(), s.time_s.end(), from_s);
  auto hi = std::upper_bound(s.time_s.begin(), s.time_s.end(), to_s);
  if (lo >= hi) return std::nullopt;
  return IndexRange{static_cast<std::size_t>(lo - s.time_s.begin()),
                    static_cast<std::size_t>(hi - s.time_s.begin()) - 1};
}

std::optional<double> first_crossing(const Signal& s, double level, double from_s, double to_s,
                                     bool count_start) {
  if (s.size() == 0 || std::isnan(level)) return std::nullopt;
  from_s = std::max(from_s, s.start_s());
  to_s = std::min(to_s, s.end_s());
  if (!(to_s >= from_s)) return std::nullopt;
  auto v0 = value_at(s, from_s);
  if (!v0) return std::nullopt;
  const double d0 = *v0 - level;
  if (d0 == 0.0) return count_start ? std::optional<double>(from_s) : std::nullopt;
  double tp = from_s, dp = d0;
  auto r = samples_in(s, from_s, to_s);
  auto check = [&](double t, double d) -> std::optional<double> {
    if (d == 0.0 || (d > 0) != (dp > 0)) {
      const double f = dp / (dp - d);
      return tp + f * (t - tp);
    }
    tp = t;
    dp = d;
    return std::nullopt;
  };
  if (r) {
    for (std::size_t i = r->first; i <= r->last; ++i) {
      if (s.time_s[i] <= from_s) continue;
      if (auto c = check(s.time_s[i], s.values[i] - level)) return c;
    }
  }
  if (tp < to_s) {
    if (auto v1 = value_at(s, to_s)) {
      if (auto c = check(to_s, *v1 - level)) return c;
    }
  }
  return std::nullopt;
}

}  // namespace fqcheck::measure
