#include "fqcheck/measure/large_input.hpp"

#include <fmt/format.h>

#include <cmath>

#include "detail.hpp"
#include "fqcheck/measure/metrics.hpp"

namespace fqcheck::measure {
namespace {

Measurement first_minimum_impl(const Trace& trace, const FirstMinimumOptions& o) {
  constexpr std::string_view id = metric::roll_rate_first_minimum_ratio;
  Provenance prov = detail::base(
      "100 u2/u1: u = (p - p(input start)) * direction; u1 = first peak after the input, u2 "
      "= the following minimum (or u at the input removal if that comes first)",
      "thesis Ch. III Roll Rate Oscillations (Large Inputs), Req. 4; MIL-F-8785C 3.3.2.2",
      o.channel);
  auto prep = prepare_signal(trace, o.channel, {Dimension::angular_rate}, 3);
  if (!prep) return Measurement::indeterminate(std::string(id), "%", prep.reason, prov);
  const Signal& s = *prep.signal;
  auto fail = [&](std::string_view c, std::string_view w) {
    return detail::fail(id, "%", c, w, prov);
  };
  auto p0 = o.pre_input_value_canonical_unit ? o.pre_input_value_canonical_unit
                                             : value_at(s, o.input_start_s);
  if (!p0 || !std::isfinite(*p0)) {
    return fail(reason::window_outside_record, "input start outside the record");
  }
  detail::param(prov, "input_start_s", o.input_start_s);
  detail::param(prov, "p_initial_deg_s", *p0);
  detail::param(prov, "direction_sign", direction_sign(o.direction));
  if (o.input_removal_s) detail::param(prov, "input_removal_s", *o.input_removal_s);
  const Signal u = detail::transformed(s, *p0, direction_sign(o.direction));
  prov.window_start_s = o.input_start_s;
  prov.window_end_s = s.end_s();
  auto ex = find_extrema(u, 0.0, o.input_start_s, s.end_s(), o.extrema);
  if (!(ex.largest_excursion > 1e-9)) return fail(reason::no_response, "p does not change");
  std::size_t i1 = 0;
  while (i1 < ex.extrema.size() &&
         !(ex.extrema[i1].kind == ExtremumKind::peak && ex.extrema[i1].deviation > 0)) {
    ++i1;
  }
  const bool removal_given = o.input_removal_s.has_value() && std::isfinite(*o.input_removal_s);
  if (i1 == ex.extrema.size() || (removal_given && ex.extrema[i1].time_s > *o.input_removal_s)) {
    return fail(reason::not_reached, "no first roll-rate peak (before the input removal)");
  }
  const auto& e1 = ex.extrema[i1];
  if (e1.clipped) return fail(reason::clipped, "the first peak is flat-topped");
  detail::point(prov, "p1 (first peak)", e1.time_s, e1.value / direction_sign(o.direction) + *p0,
                s.channel);
  double u2 = NAN;
  const bool has_min = i1 + 1 < ex.extrema.size();
  if (has_min && (!removal_given || ex.extrema[i1 + 1].time_s <= *o.input_removal_s)) {
    const auto& e2 = ex.extrema[i1 + 1];
    if (e2.clipped) return fail(reason::clipped, "the first minimum is flat-topped");
    u2 = e2.value;
    detail::point(prov, "p2 (first minimum)", e2.time_s,
                  e2.value / direction_sign(o.direction) + *p0, s.channel);
    if (!e2.confirmed) prov.notes.push_back("the first minimum is the last extremum of the record");
  } else if (removal_given) {
    auto ur = value_at(u, *o.input_removal_s);
    if (!ur) return fail(reason::window_outside_record, "input removal outside the record");
    u2 = *ur;
    detail::point(prov, "p2 (p at input removal)", *o.input_removal_s,
                  u2 / direction_sign(o.direction) + *p0, s.channel);
    prov.notes.push_back(
        "no minimum before the input removal: p at the removal taken as the first minimum "
        "(thesis Ch. IV)");
  } else {
    return fail(reason::not_reached, "no minimum after the first peak in the record");
  }
  if (u2 < 0) {
    prov.notes.push_back(
        "the first minimum has the opposite sign to the first peak (MIL-F-8785C 3.3.2.2 "
        "requires the same sign): signed value reported");
  }
  detail::param(prov, "u1_deg_s", e1.value);
  detail::param(prov, "u2_deg_s", u2);
  return Measurement::measured(std::string(id), 100.0 * u2 / e1.value, "%", prov);
}

Measurement sideslip_impl(const Trace& trace, const SideslipAtBankChangeOptions& o) {
  constexpr std::string_view id = metric::sideslip_at_90deg_bank_change;
  Provenance prov = detail::base(
      "beta(t90) - beta(input start), t90 = first time the bank change in the command "
      "direction reaches bank_change_deg; adverse when the sideslip is in the command direction",
      "thesis Ch. III Sideslip Excursions (Large Inputs), Req. 6; MIL-F-8785C 3.3.2.4",
      o.sideslip_channel);
  auto pb = prepare_signal(trace, o.sideslip_channel, {Dimension::angle}, 2);
  if (!pb) return Measurement::indeterminate(std::string(id), "deg", pb.reason, prov);
  auto pp = prepare_signal(trace, o.bank_channel, {Dimension::angle}, 2);
  if (!pp) return Measurement::indeterminate(std::string(id), "deg", pp.reason, prov);
  auto fail = [&](std::string_view c, std::string_view w) {
    return detail::fail(id, "deg", c, w, prov);
  };
  if (!(o.bank_change_deg > 0) || !std::isfinite(o.bank_change_deg)) {
    return fail(reason::invalid_option, "bank_change_deg must be positive");
  }
  const double d = direction_sign(o.direction);
  auto b0 = value_at(*pb.signal, o.input_start_s);
  auto f0 = value_at(*pp.signal, o.input_start_s);
  if (!b0 || !f0) return fail(reason::window_outside_record, "input start outside the record");
  detail::param(prov, "bank_change_deg", o.bank_change_deg);
  detail::param(prov, "beta_initial_deg", *b0);
  detail::param(prov, "phi_initial_deg", *f0);
  const Signal u = detail::transformed(*pp.signal, *f0, d);
  auto t90 = first_crossing(u, o.bank_change_deg, o.input_start_s, u.end_s());
  prov.window_start_s = o.input_start_s;
  prov.window_end_s = u.end_s();
  if (!t90) {
    return fail(reason::not_reached,
                fmt::format("the bank angle does not change by {} deg in the command direction",
                            o.bank_change_deg));
  }
  auto bt = value_at(*pb.signal, *t90);
  if (!bt) return fail(reason::window_outside_record, "sideslip not recorded at t90");
  const double db = *bt - *b0;
  const bool adverse = db * d > 0;
  detail::point(prov, "bank change reached", *t90, *f0 + d * o.bank_change_deg, o.bank_channel);
  detail::point(prov, "beta at bank change", *t90, *bt, o.sideslip_channel);
  detail::param(prov, "adverse", adverse ? 1.0 : 0.0);
  prov.notes.push_back(db == 0.0 ? "no sideslip change"
                       : adverse ? "adverse sideslip (in the command direction)"
                                 : "proverse sideslip (against the command direction)");
  return Measurement::measured(std::string(id), db, "deg", prov);
}

BankAngleAtTimeResult bank_impl(const Trace& trace, const BankAngleAtTimeOptions& o) {
  Provenance prov = detail::base(
      "(phi(start + t) - phi(start)) * direction, linear interpolation; k = that / phi_required",
      "thesis Ch. III (K = phi(2 s) / 30 deg); MIL-F-8785C 3.3.4, 6.2.6 (k)", o.channel);
  auto fail2 = [&](const std::string& why) {
    return BankAngleAtTimeResult{
        Measurement::indeterminate(std::string(metric::bank_angle_at_time), "deg", why, prov),
        Measurement::indeterminate(std::string(metric::roll_performance_ratio), "1", why, prov)};
  };
  auto prep = prepare_signal(trace, o.channel, {Dimension::angle}, 2);
  if (!prep) return fail2(prep.reason);
  if (!std::isfinite(o.time_after_input_s) || o.time_after_input_s < 0) {
    return fail2(make_reason(reason::missing_parameter, "time_after_input_s must be given, >= 0"));
  }
  const Signal& s = *prep.signal;
  const double t = o.input_start_s + o.time_after_input_s;
  auto f0 = value_at(s, o.input_start_s);
  auto ft = value_at(s, t);
  detail::param(prov, "input_start_s", o.input_start_s);
  detail::param(prov, "time_after_input_s", o.time_after_input_s);
  prov.window_start_s = o.input_start_s;
  prov.window_end_s = t;
  if (!f0 || !ft)
    return fail2(make_reason(reason::window_outside_record, "time outside the record"));
  const double change = direction_sign(o.direction) * (*ft - *f0);
  detail::point(prov, "input start", o.input_start_s, *f0, s.channel);
  detail::point(prov, "phi_t", t, *ft, s.channel);
  if (change < 0) prov.notes.push_back("bank change against the command direction");
  BankAngleAtTimeResult r;
  r.bank_angle_at_time =
      Measurement::measured(std::string(metric::bank_angle_at_time), change, "deg", prov);
  if (!std::isfinite(o.required_bank_change_deg) || !(o.required_bank_change_deg > 0)) {
    r.roll_performance_ratio =
        detail::fail(metric::roll_performance_ratio, "1", reason::missing_parameter,
                     "required_bank_change_deg must be given, > 0", prov);
  } else {
    Provenance pk = prov;
    detail::param(pk, "required_bank_change_deg", o.required_bank_change_deg);
    r.roll_performance_ratio = Measurement::measured(std::string(metric::roll_performance_ratio),
                                                     change / o.required_bank_change_deg, "1", pk);
  }
  return r;
}

}  // namespace

Measurement measure_roll_rate_first_minimum_ratio(const Trace& trace,
                                                  const FirstMinimumOptions& options) {
  return detail::guarded(metric::roll_rate_first_minimum_ratio, "%",
                         [&] { return first_minimum_impl(trace, options); });
}

Measurement measure_sideslip_at_bank_change(const Trace& trace,
                                            const SideslipAtBankChangeOptions& options) {
  return detail::guarded(metric::sideslip_at_90deg_bank_change, "deg",
                         [&] { return sideslip_impl(trace, options); });
}

BankAngleAtTimeResult measure_bank_angle_at_time(const Trace& trace,
                                                 const BankAngleAtTimeOptions& options) {
  try {
    return bank_impl(trace, options);
  } catch (const std::exception& e) {
    auto why = make_reason(reason::internal_error, e.what());
    return {Measurement::indeterminate(std::string(metric::bank_angle_at_time), "deg", why),
            Measurement::indeterminate(std::string(metric::roll_performance_ratio), "1", why)};
  }
}

}  // namespace fqcheck::measure
