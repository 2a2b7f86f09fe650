#include "fqcheck/evaluation/recorded.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>

#include "fqcheck/core/error.hpp"
#include "fqcheck/evaluation/model_cross_check.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/measure/preconditions.hpp"

namespace fqcheck::evaluation {

ManeuverPurpose recorded_purpose(ManeuverKind kind, double magnitude_deg, double threshold) {
  switch (kind) {
    case ManeuverKind::rudder_doublet:
    case ManeuverKind::rudder_pulse:
      return ManeuverPurpose::dutch_roll;
    case ManeuverKind::aileron_pulse:
      return ManeuverPurpose::roll_mode;
    case ManeuverKind::bank_release:
      return ManeuverPurpose::spiral;
    case ManeuverKind::aileron_step:
      return std::abs(magnitude_deg) >= threshold ? ManeuverPurpose::large_roll
                                                  : ManeuverPurpose::small_roll;
    case ManeuverKind::aileron_doublet:
      return ManeuverPurpose::excitation;
    case ManeuverKind::rudder_step:
      return ManeuverPurpose::custom;
  }
  return ManeuverPurpose::custom;
}

namespace {

// The samples of [t0, t1], time measured from `origin`.
Trace window(const Trace& t, double t0, double t1, double origin) {
  Trace w = t.slice(t0, t1);
  std::vector<double> time = w.time();
  for (auto& x : time) x -= origin;
  return Trace(std::move(time), w.channels(), w.metadata());
}

// ---- Equivalent-system fit of the recorded maneuvers (recorded.hpp header comment) ----

namespace mm = fqcheck::measure;
namespace fl = fqcheck::flighttest;

// The fit's window of one segment: beta, p, r, phi, delta_a and the pilot's rudder as
// delta_r, the inputs re-trimmed over the segment's trim window. Empty trace with *why when
// the data lack a channel.
// The window ends before the next segment's input leaves its baseline (a part of the next
// input inside the window would be an excitation the segment does not own).
Trace fit_window(const Trace& unfiltered, const fl::Segment& s, const fl::Segment* next,
                 std::string& rudder_input, std::string& why) {
  const double t0 = std::isfinite(s.trim_start_s) ? s.trim_start_s : s.time_origin_s;
  double t1 = s.window_end_s;
  if (next) {
    for (double x : {next->trim_start_s, next->activity_start_s, next->input_start_s}) {
      if (std::isfinite(x) && x > s.input_start_s) {
        t1 = std::min(t1, x);
        break;
      }
    }
  }
  const Trace w = unfiltered.slice(t0, t1);
  for (const char* n : {"beta", "p", "r", "phi"}) {
    if (!w.has(n)) {
      why = fmt::format("no {} channel (the fit needs beta, p, r and phi)", n);
      return Trace();
    }
  }
  std::vector<Channel> ch;
  for (const char* n : {"beta", "p", "r", "phi"}) ch.push_back(w.channel(n));
  const std::size_t n = w.size();
  std::vector<double> da(n, 0.0), dr(n, 0.0);
  if (w.has("delta_a")) da = w.values_in("delta_a", "deg");
  if (w.has("delta_r_pilot")) {
    dr = w.values_in("delta_r_pilot", "deg");
    rudder_input = "delta_r_pilot";
  } else if (w.has("delta_r") && w.has("delta_r_sas")) {
    const auto a = w.values_in("delta_r", "deg"), b = w.values_in("delta_r_sas", "deg");
    for (std::size_t i = 0; i < n; ++i) dr[i] = a[i] - b[i];
    rudder_input = "delta_r - delta_r_sas";
  } else if (w.has("delta_r")) {
    dr = w.values_in("delta_r", "deg");
    rudder_input = "delta_r";
  } else {
    rudder_input = "none (no rudder channel)";
  }
  // Inputs as deviations from the segment's own trim (the mean over its trim window).
  const double trim_end = std::isfinite(s.trim_end_s)         ? s.trim_end_s
                          : std::isfinite(s.activity_start_s) ? s.activity_start_s
                                                              : s.input_start_s;
  for (auto* u : {&da, &dr}) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (w.time()[i] < trim_end && std::isfinite((*u)[i])) {
        sum += (*u)[i];
        ++count;
      }
    }
    if (count >= 5) {
      const double mean = sum / static_cast<double>(count);
      for (auto& x : *u) x -= mean;
    }
  }
  ch.push_back({"delta_a", "deg", std::move(da)});
  ch.push_back({"delta_r", "deg", std::move(dr)});
  return Trace(w.time(), std::move(ch));
}

double relative_error(const fl::ModeEstimate& e) {
  const double se =
      std::max(std::isnan(e.standard_error) ? 0.0 : e.standard_error,
               std::isnan(e.standard_error_coloured) ? 0.0 : e.standard_error_coloured);
  return std::abs(e.value) > 0.0 ? se / std::abs(e.value) : INFINITY;
}

}  // namespace

std::optional<fl::EquivalentSystemCondition> equivalent_system_condition_from_metadata(
    const Trace& trace, std::string* why) {
  const auto& md = trace.metadata();
  auto number = [&](const char* key, double fallback, bool required) -> std::optional<double> {
    const auto it = md.find(key);
    if (it == md.end()) {
      if (required && why) *why = fmt::format("no [metadata] {} in the trace description", key);
      if (required) return std::nullopt;
      return fallback;
    }
    try {
      std::size_t used = 0;
      const double v = std::stod(it->second, &used);
      if (used == it->second.size() && std::isfinite(v)) return v;
    } catch (const std::exception&) {
    }
    if (why) *why = fmt::format("[metadata] {} = '{}' is not a number", key, it->second);
    return std::nullopt;
  };
  fl::EquivalentSystemCondition c;
  const auto u = number("true_airspeed_ft_s", 0.0, true);
  if (!u) return std::nullopt;
  if (!(*u > 0.0)) {
    if (why) *why = "[metadata] true_airspeed_ft_s must be > 0";
    return std::nullopt;
  }
  const auto th = number("theta0_deg", 0.0, false), al = number("trim_alpha_deg", 0.0, false),
             g = number("gravity_ft_s2", 32.174, false);
  if (!th || !al || !g) return std::nullopt;
  c.true_airspeed_ft_s = *u;
  c.theta0_deg = *th;
  c.trim_alpha_deg = *al;
  c.gravity_ft_s2 = *g;
  if (const auto it = md.find("axes"); it != md.end()) {
    if (it->second == "body") {
      c.axes = DerivativeAxes::body;
    } else if (it->second != "stability") {
      if (why) *why = fmt::format("[metadata] axes = '{}' (stability or body)", it->second);
      return std::nullopt;
    }
  }
  return c;
}

FittedSystemMetricSource::FittedSystemMetricSource(const std::vector<RecordedFit>& fits)
    : fits_(fits) {}

namespace {
// The fit that supports `mode` ("dutch_roll", "roll", "spiral", "roll_spiral") with the
// smallest relative 1-sigma bound, or nullptr with *why.
const RecordedFit* best_fit_for_mode(const std::vector<RecordedFit>& fits_, std::string_view mode,
                                     std::string* why) {
  const RecordedFit* best = nullptr;
  double best_error = INFINITY;
  std::string reasons;
  for (const auto& f : fits_) {
    if (!f.attempted) continue;
    const auto sup = fit_support(f.summary);
    const auto& m = f.summary.modes;
    bool ok = false;
    double err = INFINITY;
    std::string r;
    if (mode == "dutch_roll") {
      ok = sup.dutch_roll;
      err = std::max(relative_error(m.dutch_roll_damping_ratio),
                     relative_error(m.dutch_roll_natural_frequency));
      r = sup.dutch_roll_reason;
    } else if (mode == "roll") {
      ok = sup.roll;
      err = relative_error(m.roll_mode_time_constant);
      r = sup.roll_reason;
    } else if (mode == "spiral") {
      ok = sup.spiral;
      err = relative_error(m.spiral_root);
      r = sup.spiral_reason;
    } else if (mode == "roll_spiral") {
      ok = sup.roll && sup.spiral;
      err = std::max(relative_error(m.roll_mode_time_constant), relative_error(m.spiral_root));
      r = !sup.roll ? sup.roll_reason : sup.spiral_reason;
    }
    if (ok && (!best || err < best_error)) {
      best = &f;
      best_error = err;
    }
    if (!ok) reasons += fmt::format("{}{}: {}", reasons.empty() ? "" : "; ", f.maneuver_id, r);
  }
  if (!best && why) {
    *why = reasons.empty() ? "no maneuver of the file was fitted"
                           : "no fit of the file supports it (" + reasons + ")";
  }
  return best;
}
}  // namespace

const RecordedFit* FittedSystemMetricSource::best_for(std::string_view mode,
                                                      std::string* why) const {
  return best_fit_for_mode(fits_, mode, why);
}

bool FittedSystemMetricSource::supports(std::string_view metric, std::string* why) const {
  namespace id = mm::metric;
  std::string_view mode = cross_check_mode(metric);
  if (metric == id::dutch_roll_bank_sideslip_ratio) mode = "dutch_roll";
  if (metric == id::roll_spiral_damping_frequency_product) mode = "roll_spiral";
  if (metric == id::sideslip_phase || metric == id::roll_rate_sideslip_phase) mode = {};
  if (mode.empty()) {
    if (why) *why = fmt::format("'{}' is not a modal quantity of the fitted system", metric);
    return false;
  }
  return best_for(mode, why) != nullptr;
}

mm::Measurement FittedSystemMetricSource::measure(const criteria::MetricQuery& q) {
  namespace id = mm::metric;
  const auto info = mm::find_metric(q.metric);
  const std::string unit = info ? std::string(info->unit) : "1";
  const std::string& metric = q.metric;
  std::string why;
  if (!supports(metric, &why)) {
    return mm::Measurement::indeterminate(
        metric, unit, mm::make_reason(mm::reason::missing_parameter, "equivalent system: " + why));
  }
  std::string_view mode = cross_check_mode(metric);
  if (metric == id::dutch_roll_bank_sideslip_ratio) mode = "dutch_roll";
  if (metric == id::roll_spiral_damping_frequency_product) mode = "roll_spiral";
  const RecordedFit& f = *best_for(mode, nullptr);
  const auto& fm = f.summary.modes;
  mm::Provenance p;
  p.source =
      "MIL-F-8785C 3.3.1 modal definitions; MIL-STD-1797A equivalent systems; "
      "flighttest/equivalent_system.hpp";
  p.channel = "equivalent system";
  p.window_start_s = f.window_start_s;
  p.window_end_s = f.window_end_s;
  auto add_estimate = [&](const char* name, const fl::ModeEstimate& e) {
    p.parameters.emplace_back(fmt::format("{}", name), e.value);
    p.parameters.emplace_back(fmt::format("{}_standard_error", name), e.standard_error);
    p.parameters.emplace_back(fmt::format("{}_standard_error_coloured", name),
                              e.standard_error_coloured);
  };
  p.parameters.emplace_back("condition_number", f.summary.condition_number);
  p.parameters.emplace_back("record_length_s", f.summary.record_length_s);
  p.parameters.emplace_back("fit_time_s", f.fit_time_s);
  for (const auto& c : f.summary.channels) {
    p.parameters.emplace_back("r_squared_" + c.channel, c.r_squared);
  }
  p.notes.push_back(fmt::format(
      "equivalent system fitted to maneuver {} ({:.4g}...{:.4g} s of the file; fit {}{})",
      f.maneuver_id, f.window_start_s, f.window_end_s,
      f.summary.valid ? "valid" : "not valid: ", [&] {
        std::string s;
        for (const auto& fl : f.summary.flags) s += (s.empty() ? "" : ", ") + fl.code;
        return s;
      }()));
  double v = NAN;
  const double z = fm.dutch_roll_damping_ratio.value, w = fm.dutch_roll_natural_frequency.value;
  if (mode == "dutch_roll") {
    add_estimate("zeta_d", fm.dutch_roll_damping_ratio);
    add_estimate("omega_nd_rad_s", fm.dutch_roll_natural_frequency);
    if (metric == id::dutch_roll_damping_ratio) {
      v = z;
      p.definition = "zeta_d of the fitted equivalent system's Dutch-roll pair";
    } else if (metric == id::dutch_roll_natural_frequency) {
      v = w;
      p.definition = "omega_nd of the fitted equivalent system's Dutch-roll pair";
    } else if (metric == id::dutch_roll_damping_frequency_product) {
      v = z * w;
      p.definition = "zeta_d omega_nd = -Re(lambda_d) of the fitted Dutch-roll pair";
    } else if (metric == id::dutch_roll_period) {
      v = 2.0 * std::numbers::pi / (w * std::sqrt(1.0 - z * z));
      p.definition = "T_d = 2 pi / Im(lambda_d) of the fitted Dutch-roll pair";
    } else {
      const auto modes = fitted_modal_analysis(f.summary);
      if (!modes.dutch_roll || !modes.modes[*modes.dutch_roll].phi_to_beta_ratio) {
        return mm::Measurement::indeterminate(
            metric, unit,
            mm::make_reason(mm::reason::missing_parameter,
                            "no |phi/beta| from the fitted Dutch-roll eigenvector"));
      }
      v = *modes.modes[*modes.dutch_roll].phi_to_beta_ratio;
      p.definition = "|v_phi| / |v_beta| of the fitted Dutch-roll right eigenvector (both in rad)";
    }
  } else if (mode == "roll") {
    add_estimate("tau_R_s", fm.roll_mode_time_constant);
    v = fm.roll_mode_time_constant.value;
    p.definition = "tau_R = -1/lambda_R of the fitted equivalent system's roll root";
  } else if (mode == "spiral") {
    add_estimate("lambda_S_per_s", fm.spiral_root);
    const double lam = fm.spiral_root.value;
    const bool doubling = metric == id::spiral_time_to_double;
    v = INFINITY;
    if (doubling && lam > 0.0) v = std::numbers::ln2 / lam;
    if (!doubling && lam < 0.0) v = std::numbers::ln2 / -lam;
    p.definition = doubling ? "T_2 = ln 2 / lambda_S of the fitted spiral root (+inf convergent)"
                            : "T_1/2 = ln 2 / -lambda_S of the fitted spiral root (+inf divergent)";
  } else {
    return mm::Measurement::indeterminate(
        metric, unit,
        mm::make_reason(
            mm::reason::mode_absent,
            fmt::format("no coupled roll-spiral oscillation: the equivalent system "
                        "fitted to {} has real roll ({:.4g} s) and spiral ({:.4g} "
                        "1/s) roots",
                        f.maneuver_id, fm.roll_mode_time_constant.value, fm.spiral_root.value)));
  }
  return mm::Measurement::measured(metric, v, unit, std::move(p));
}

namespace {

// The metrics a requirement grades (the rule's own; |phi/beta|_d of the Dutch-roll increment
// is answered by the same source when graded on the fit).
std::vector<std::string> requirement_metrics(const criteria::Requirement& q) {
  std::vector<std::string> out;
  if (const auto* t = std::get_if<criteria::ThresholdRule>(&q.rule)) {
    out.push_back(t->metric);
    if (t->divide_by) out.push_back(*t->divide_by);
  } else if (const auto* d = std::get_if<criteria::DutchRollRule>(&q.rule)) {
    out.push_back(d->damping_ratio_metric);
    out.push_back(d->natural_frequency_metric);
  } else if (const auto* c = std::get_if<criteria::CurveRule>(&q.rule)) {
    out.push_back(c->metric);
    out.push_back(c->phase_metric);
    if (c->divide_by) out.push_back(*c->divide_by);
    if (c->axis_phase_metric) out.push_back(*c->axis_phase_metric);
  }
  return out;
}

// Fits every usable maneuver with a control input (recorded.hpp header comment).
std::vector<RecordedFit> fit_maneuvers(const Trace& raw, const RecordedOptions& opt,
                                       const std::vector<fl::Segment>& segments,
                                       const ConfigurationResult& cfg) {
  std::vector<RecordedFit> fits(segments.size());
  std::string condition_why;
  auto condition = opt.equivalent_system_condition
                       ? opt.equivalent_system_condition
                       : equivalent_system_condition_from_metadata(raw, &condition_why);
  bool any = false;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    auto& f = fits[i];
    f.maneuver_id = cfg.maneuvers[i].spec.id;
    if (!opt.fit_equivalent_system) {
      f.reason = "the equivalent-system fit is switched off";
    } else if (!s.usable || !s.kind) {
      f.reason = "segment not usable: " + (s.reason.empty() ? "unclassified input" : s.reason);
    } else if (*s.kind == ManeuverKind::bank_release) {
      f.reason = "a bank-and-release has no control input to fit the response to";
    } else if (!condition) {
      f.reason = "no trim for the equivalent system: " + condition_why;
    } else {
      f.attempted = true;
      any = true;
    }
  }
  if (!any) return fits;
  // The conditioned data without the low-pass (same grid, despiking and trim).
  auto copt = opt.conditioning;
  copt.lowpass = false;
  const Trace unfiltered = fl::condition_trace(raw, copt).trace;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    auto& f = fits[i];
    if (!f.attempted) continue;
    const auto start = std::chrono::steady_clock::now();
    std::string why;
    // The next segment with an input of its own: a bank-and-release that follows (its
    // release is this input's end, not a new excitation) does not end the window.
    const fl::Segment* next = nullptr;
    for (std::size_t j = i + 1; j < segments.size() && !next; ++j) {
      if (segments[j].kind != ManeuverKind::bank_release) next = &segments[j];
    }
    const Trace w = fit_window(unfiltered, segments[i], next, f.rudder_input, why);
    if (w.size() == 0) {
      f.attempted = false;
      f.reason = why;
      continue;
    }
    f.window_start_s = w.time().front();
    f.window_end_s = w.time().back();
    f.summary = fl::fit_equivalent_system(w, *condition, opt.equivalent_system);
    f.fit_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (f.summary.termination == fl::EquivalentSystemTermination::invalid_input) {
      f.attempted = false;
      f.reason = "the fit refused the window: " + f.summary.message;
    }
  }
  return fits;
}

// The readings of maneuver i against the fits (recorded.hpp header comment).
std::vector<CrossCheck> cross_check_against_fits(const ManeuverResult& mr, std::size_t i,
                                                 const std::vector<RecordedFit>& fits) {
  std::vector<CrossCheck> own;
  if (fits[i].attempted) {
    own = cross_check_readings_against_fit(mr.simulation.trace, mr.spec, mr.timing, mr.measurements,
                                           fits[i].summary, fits[i].maneuver_id);
  }
  // The file's best fit per mode, for the readings the own fit cannot support (the fit
  // FittedSystemMetricSource grades on).
  auto best_fit = [&](std::string_view mode) { return best_fit_for_mode(fits, mode, nullptr); };
  std::vector<CrossCheck> out;
  std::map<const RecordedFit*, std::vector<CrossCheck>> other;
  auto from_fit = [&](const RecordedFit& f,
                      const std::string& metric) -> std::optional<CrossCheck> {
    auto it = other.find(&f);
    if (it == other.end()) {
      it = other
               .emplace(&f,
                        cross_check_readings_against_fit(mr.simulation.trace, mr.spec, mr.timing,
                                                         mr.measurements, f.summary, f.maneuver_id))
               .first;
    }
    for (const auto& c : it->second)
      if (c.metric == metric) return c;
    return std::nullopt;
  };
  if (fits[i].attempted) {
    for (auto& c : own) {
      const std::string_view mode = cross_check_mode(c.metric);
      const auto sup = fit_support(fits[i].summary);
      const bool own_ok = mode == "dutch_roll" ? sup.dutch_roll
                          : mode == "roll"     ? sup.roll
                                               : sup.spiral;
      if (!own_ok) {
        if (const auto* f = best_fit(mode); f && f != &fits[i]) {
          if (auto c2 = from_fit(*f, c.metric)) {
            c2->note += (c2->note.empty() ? "" : "; ") +
                        fmt::format("the fit of {} itself does not support it", mr.spec.id);
            out.push_back(std::move(*c2));
            continue;
          }
        }
      }
      out.push_back(std::move(c));
    }
    return out;
  }
  // No fit of this maneuver: every reading with a modal counterpart against the file's best
  // fit of its mode, else not comparable with the reason.
  for (const auto& r : mr.measurements) {
    const std::string_view mode = cross_check_mode(r.metric);
    if (mode.empty()) continue;
    if (const auto* f = best_fit(mode)) {
      if (auto c2 = from_fit(*f, r.metric)) {
        c2->note += (c2->note.empty() ? "" : "; ") +
                    fmt::format("{} itself is not fitted ({})", mr.spec.id, fits[i].reason);
        out.push_back(std::move(*c2));
        continue;
      }
    }
    CrossCheck c;
    c.maneuver_id = mr.spec.id;
    c.metric = r.metric;
    c.unit = r.unit;
    c.reading_status = r.ok() ? "measured" : std::string(mm::reason_code(r.reason));
    c.reading = r.value;
    c.outcome = CrossCheckOutcome::not_comparable;
    c.counterpart = "equivalent system";
    std::string why;
    (void)best_fit_for_mode(fits, mode, &why);
    c.counterpart_validity = "no fit";
    c.note = fmt::format("{} is not fitted ({}); {}", mr.spec.id, fits[i].reason, why);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

RecordedAnalysis analyze_recorded(const Trace& trace, const std::string& source_name,
                                  const criteria::Criteria* cr, const RecordedOptions& opt) {
  RecordedAnalysis out;
  // Absurd time stamps (a resampling grid beyond the budget, a subnormal spacing) are bad
  // input: the error names the file, also when the trace carries no "source" metadata.
  auto conditioned = [&] {
    try {
      return flighttest::condition_trace(trace, opt.conditioning);
    } catch (const InputError& e) {
      if (!e.where().file.empty() || source_name.empty()) throw;
      auto where = e.where();
      where.file = source_name;
      throw InputError(std::move(where), e.message());
    }
  }();
  out.conditioning = conditioned.report;
  auto seg_opt = opt.segmentation;
  seg_opt.gaps = conditioned.report.sampling.gaps;
  if (!opt.described_segments.empty()) {
    out.segmentation.segments =
        flighttest::segments_from_description(conditioned.trace, opt.described_segments, seg_opt);
  } else {
    out.segmentation = flighttest::segment_maneuvers(conditioned.trace, seg_opt);
  }
  auto& segments = out.segmentation.segments;
  if (opt.whole_trace_kind) {
    if (segments.empty()) {
      flighttest::Segment s;
      s.id = "1";
      s.kind = *opt.whole_trace_kind;
      const auto& t = conditioned.trace.time();
      s.time_origin_s = s.input_start_s = s.input_end_s = t.empty() ? 0.0 : t.front();
      s.window_end_s = t.empty() ? 0.0 : t.back();
      s.trim_start_s = s.time_origin_s;
      s.initial_bank_deg = conditioned.trace.has("phi") && !t.empty()
                               ? conditioned.trace.values("phi").front()
                               : 0.0;
      s.usable = !t.empty();
      if (!s.usable) s.reason = "empty trace";
      segments.push_back(s);
    }
    segments.resize(1);
    segments.front().kind = *opt.whole_trace_kind;
    segments.front().window_end_s = conditioned.trace.time().empty()
                                        ? segments.front().window_end_s
                                        : conditioned.trace.time().back();
    out.segmentation.notes.push_back(fmt::format("--maneuver: the trace is one {} maneuver",
                                                 maneuver_kind_name(*opt.whole_trace_kind)));
  }

  CaseFile cf;
  cf.path = source_name;
  cf.aircraft_name =
      trace.metadata().count("aircraft") ? trace.metadata().at("aircraft") : "recorded trace";
  cf.aircraft_class = opt.aircraft_class;
  cf.description = fmt::format("Recorded trace {}", source_name);
  ConditionResult cond;
  cond.condition.id = "recorded";
  cond.condition.name = source_name;
  cond.condition.category = opt.category;
  ConfigurationResult cfg;
  cfg.id = "recorded";
  cfg.name = "recorded";

  std::vector<bool> usable;
  for (const auto& s : segments) {
    ManeuverResult mr;
    mr.spec = flighttest::to_maneuver_spec(s);
    // Segmentation notes (close calls, short trim, residual roll rate, ...) reach the JSON.
    for (const auto& n : s.notes) mr.spec.note += "; segmentation: " + n;
    mr.spec.purpose =
        recorded_purpose(mr.spec.kind, mr.spec.magnitude_deg, opt.large_step_threshold_deg);
    const double t0 = std::isfinite(s.trim_start_s) ? s.trim_start_s : s.time_origin_s;
    mr.simulation.trace = window(conditioned.trace, t0, s.window_end_s, s.time_origin_s)
                              .with_metadata("segment", s.id);
    ManeuverTiming timing;
    timing.input_start_s = mr.spec.start_s;
    timing.input_end_s = s.held_to_end || !std::isfinite(s.input_end_s)
                             ? std::numeric_limits<double>::quiet_NaN()
                             : s.input_end_s - s.time_origin_s;
    if (mr.spec.kind == ManeuverKind::bank_release) timing.input_end_s = 0.0;
    mr.timing = timing;
    usable.push_back(s.usable && s.kind.has_value());
    cfg.maneuvers.push_back(std::move(mr));
  }
  // Equivalent-system fits (timed), before grading: basis = equivalent_system grades on them.
  out.fits = fit_maneuvers(trace, opt, segments, cfg);
  FittedSystemMetricSource fitted(out.fits);
  // basis = equivalent_system: the requirements a fit supports are graded apart on the fitted
  // modes (as basis = modes on a model); the others on the readings.
  std::optional<criteria::Criteria> on_readings, on_fit;
  std::map<std::string, std::string> not_supported;  // requirement id -> why
  if (cr) {
    on_readings = *cr;
    on_fit = *cr;
    on_readings->requirements.clear();
    on_fit->requirements.clear();
    for (auto q : cr->requirements) {
      if (q.basis != criteria::GradingBasis::equivalent_system) {
        on_readings->requirements.push_back(std::move(q));
        continue;
      }
      std::string why;
      bool ok = true;
      for (const auto& m : requirement_metrics(q)) {
        std::string w;
        if (!fitted.supports(m, &w)) {
          ok = false;
          why += (why.empty() ? "" : "; ") + m + ": " + w;
        }
      }
      if (requirement_metrics(q).empty()) {
        ok = false;
        why = "no modal metric to grade on the fit";
      }
      if (ok) {
        q.basis = criteria::GradingBasis::modes;
        on_fit->requirements.push_back(std::move(q));
      } else {
        not_supported[q.id] = why;
        q.basis = criteria::GradingBasis::time_history;
        on_readings->requirements.push_back(std::move(q));
      }
    }
  }
  // Context (T_d, zeta_d, tau_R) from the file's own doublet and pulse, as in a check; no
  // model to fall back on.
  std::optional<criteria::RollPerformanceRequirement> rp;
  if (cr) rp = roll_performance_for(*cr, opt.aircraft_class, opt.category, opt.level);
  if (!rp) rp = criteria::RollPerformanceRequirement{30.0, 2.0};  // the thesis's K
  criteria::GradingContext g;
  g.aircraft_class = opt.aircraft_class;
  g.category = opt.category;
  g.level = opt.level;
  measure_and_grade(
      cfg, {},
      [&](MeasurementContext& ctx) {
        // Noisy data: peak times from a least-squares parabola over +- T_d/6
        // (docs/measurements.md).
        ctx.peak_fit_half_width_s = ctx.dutch_roll_period_s ? ctx.dutch_roll_period_s->value / 6.0
                                                            : opt.peak_fit_half_width_s;
      },
      [&](std::size_t i, const MeasurementContext& ctx) -> std::unique_ptr<ManeuverMetricSource> {
        const auto& mr = cfg.maneuvers[i];
        if (!usable[i]) {
          return std::make_unique<UnavailableMetricSource>(
              segments[i].reason.empty() ? "unclassified input" : segments[i].reason);
        }
        return std::make_unique<TraceMetricSource>(mr.simulation.trace, mr.spec, mr.timing, ctx);
      },
      rp, cr ? &*on_readings : nullptr, g, nullptr);
  if (cr) {
    // The fit-graded requirements (maneuver "equivalent_system"), merged in file order.
    std::vector<criteria::Verdict> fit_verdicts;
    if (!on_fit->requirements.empty()) {
      fit_verdicts = criteria::grade(*on_fit, g, {}, &fitted, &fitted);
    }
    std::vector<criteria::Verdict> merged;
    for (const auto& q : cr->requirements) {
      auto& from = not_supported.count(q.id) || q.basis != criteria::GradingBasis::equivalent_system
                       ? cfg.verdicts
                       : fit_verdicts;
      for (auto& v : from) {
        if (v.requirement_id != q.id) continue;
        if (q.basis == criteria::GradingBasis::equivalent_system) {
          if (const auto it = not_supported.find(q.id); it != not_supported.end()) {
            v.basis = "time_history (equivalent system not valid)";
            v.notes.insert(v.notes.begin(),
                           "basis = equivalent_system, but no valid equivalent-system fit "
                           "supports this requirement (" +
                               it->second + "): graded on the time-history readings instead");
          } else {
            v.basis = std::string(grading_basis_name(criteria::GradingBasis::equivalent_system));
            if (v.maneuver_id == criteria::kLinearModelManeuverId) {
              v.maneuver_id = std::string(kEquivalentSystemManeuverId);
            }
            v.governing_maneuver_id = std::string(kEquivalentSystemManeuverId);
            std::string fitted_to;
            for (const auto& m : v.measurements) {
              for (const auto& n : m.provenance.notes) {
                if (n.rfind("equivalent system fitted to", 0) == 0 &&
                    fitted_to.find(n) == std::string::npos) {
                  fitted_to += (fitted_to.empty() ? "" : "; ") + n;
                }
              }
            }
            if (!v.notes.empty() &&
                v.notes.front().rfind("graded on the modes of the linear", 0) == 0)
              v.notes.erase(v.notes.begin());  // the engine's words for basis = modes
            v.notes.insert(v.notes.begin(),
                           "graded on the modes of the fitted equivalent system (basis = "
                           "equivalent_system): " +
                               fitted_to +
                               "; the maneuver readings are shown beside as cross-checks");
          }
        }
        merged.push_back(std::move(v));
      }
    }
    cfg.verdicts = std::move(merged);
  }
  // Each reading beside a fitted system; verdicts using a disagreeing reading are flagged.
  for (std::size_t i = 0; i < cfg.maneuvers.size(); ++i) {
    cfg.maneuvers[i].cross_checks = cross_check_against_fits(cfg.maneuvers[i], i, out.fits);
  }
  mark_model_disagreements(cfg);
  cond.configurations.push_back(std::move(cfg));
  cf.conditions.push_back({});
  cf.conditions.back().condition = cond.condition;
  out.result.case_file = cf;
  out.result.conditions.push_back(std::move(cond));
  return out;
}

}  // namespace fqcheck::evaluation
