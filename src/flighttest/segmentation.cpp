#include "fqcheck/flighttest/segmentation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fqcheck/core/units.hpp"

namespace fqcheck::flighttest {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Control {
  ControlAxis axis;
  std::string name;
  std::vector<double> deg;
};

std::vector<double> in_deg(const Channel& c) {
  const double f = conversion_factor(c.unit, "deg").value_or(kNaN);
  std::vector<double> v(c.values);
  for (auto& x : v) x *= f;
  return v;
}

std::vector<Control> controls_of(const Trace& trace, std::vector<std::string>& notes) {
  std::vector<Control> out;
  if (const auto* a = trace.find(channels::aileron)) {
    out.push_back({ControlAxis::aileron, std::string(channels::aileron), in_deg(*a)});
  }
  if (const auto* rp = trace.find(channels::rudder_pilot)) {
    out.push_back({ControlAxis::rudder, std::string(channels::rudder_pilot), in_deg(*rp)});
  } else if (const auto* r = trace.find(channels::rudder)) {
    auto v = in_deg(*r);
    std::string name(channels::rudder);
    if (const auto* s = trace.find(channels::rudder_augmentation)) {
      const double fs = conversion_factor(s->unit, "deg").value_or(kNaN);
      for (std::size_t i = 0; i < v.size(); ++i) v[i] -= s->values[i] * fs;  // no second copy
      name = "delta_r - delta_r_sas";
    } else {
      notes.push_back(
          "rudder: no delta_r_pilot or delta_r_sas channel; total rudder used as the "
          "pilot's (augmentation motion looks like input)");
    }
    out.push_back({ControlAxis::rudder, name, std::move(v)});
  }
  return out;
}

double median_of(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double median_over(const std::vector<double>& u, const std::vector<double>& t, std::size_t from,
                   double length_s, std::size_t limit) {
  std::vector<double> w;
  for (std::size_t i = from; i < limit && t[i] <= t[from] + length_s; ++i) w.push_back(u[i]);
  return median_of(std::move(w));
}

// Linear interpolation of y * scale at `at`; only the two bracketing samples are scaled
// (the same arithmetic as scaling the whole channel first).
double interp_at(const std::vector<double>& t, const std::vector<double>& y, double scale,
                 double at) {
  if (t.empty()) return kNaN;
  if (at <= t.front()) return y.front() * scale;
  if (at >= t.back()) return y.back() * scale;
  const auto j = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), at) - t.begin());
  const double w = (at - t[j - 1]) / (t[j] - t[j - 1]);
  const double y0 = y[j - 1] * scale, y1 = y[j] * scale;
  return y0 + w * (y1 - y0);
}

// One activity on one axis: sample range [first, last] (inclusive) beyond the threshold.
struct Activity {
  const Control* control = nullptr;
  std::size_t first = 0;
  std::size_t last = 0;
  bool held = false;
  double baseline = 0.0;
};

std::vector<Activity> find_activities(const Control& c, const std::vector<double>& t,
                                      const SegmentationOptions& o, std::size_t lo, std::size_t hi,
                                      double initial_baseline = kNaN) {
  std::vector<Activity> out;
  const auto& u = c.deg;
  double base = std::isfinite(initial_baseline) ? initial_baseline
                                                : median_over(u, t, lo, o.baseline_window_s, hi);
  if (!std::isfinite(base)) return out;
  std::size_t i = lo;
  while (i < hi) {
    while (i < hi && !(std::abs(u[i] - base) > o.threshold_deg)) ++i;
    if (i >= hi) break;
    Activity a{&c, i, i, false, base};
    std::size_t quiet_from = hi;
    std::size_t j = i;
    for (; j < hi; ++j) {
      const bool active = std::abs(u[j] - base) > o.threshold_deg;
      if (active) {
        a.last = j;
        quiet_from = hi;
      } else if (quiet_from == hi) {
        quiet_from = j;
      }
      if (!active && t[j] - t[quiet_from] >= o.merge_gap_s) break;
    }
    a.held = j >= hi && (quiet_from == hi || t[hi - 1] - t[quiet_from] < o.merge_gap_s);
    if (a.held) a.last = hi - 1;
    out.push_back(a);
    i = a.last + 1;
    if (i < hi && !a.held) {
      const double next_base = median_over(u, t, i, o.baseline_window_s, hi);
      if (std::isfinite(next_base)) base = next_base;
    }
  }
  return out;
}

// 50 % crossing between samples k-1 and k of d towards level/2 (d[k] beyond, d[k-1] not).
template <class D>
double crossing(const std::vector<double>& t, const D& d, std::size_t k, double half) {
  if (k == 0) return t[0];
  const double a = d(k - 1), b = d(k);
  if (!(std::isfinite(a) && std::isfinite(b)) || a == b) return t[k];
  const double w = std::clamp((half - a) / (b - a), 0.0, 1.0);
  return t[k - 1] + w * (t[k] - t[k - 1]);
}

// Bank angle (deg) and roll rate (deg/s) of the trace, converted where they are read (the same
// product as converting the channel first; no copy of the record).
struct RollSignals {
  const Channel* phi = nullptr;
  double phi_to_deg = kNaN;
  const Channel* p = nullptr;
  double p_to_deg_s = kNaN;
};

RollSignals roll_signals_of(const Trace& trace) {
  RollSignals r;
  r.phi = trace.find(channels::bank);
  r.p = trace.find(channels::roll_rate);
  if (r.phi) r.phi_to_deg = conversion_factor(r.phi->unit, "deg").value_or(kNaN);
  if (r.p) r.p_to_deg_s = conversion_factor(r.p->unit, "deg/s").value_or(kNaN);
  return r;
}

// tau of p(t) = p(t_before) + A (1 - e^{-(t - t_rise)/tau}) fitted to the roll rate over
// [t_rise, t_fall] (least squares; A linear for each tau, tau from a log-spaced grid and a
// golden-section refinement). NaN with `why` when it cannot be fitted.
struct RollFit {
  double tau_s = kNaN;
  double amplitude_deg_s = kNaN;
  std::string why;
};

RollFit fit_roll_rise(const std::vector<double>& t, const RollSignals& r, double t_before,
                      double t_rise, double t_fall) {
  RollFit out;
  if (!r.p || !std::isfinite(r.p_to_deg_s)) {
    out.why = "no roll-rate channel";
    return out;
  }
  const auto i0 =
      static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_rise) - t.begin());
  const auto i1 =
      static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t_fall) - t.begin());
  // p before the input (at the activity start): the 8785C 50 % instant is where the response
  // to a ramped input extrapolates back to its start (first order: p_ss (1 - c e^{-t/tau}),
  // c = (2 tau / T_ramp) sinh(T_ramp / 2 tau) ~ 1), not p at that instant.
  const double p0 = interp_at(t, r.p->values, r.p_to_deg_s, t_before);
  std::vector<double> x, y;
  for (std::size_t i = i0; i < i1; ++i) {
    const double v = r.p->values[i] * r.p_to_deg_s;
    if (!std::isfinite(v)) {
      out.why = "missing roll-rate samples during the hold";
      return out;
    }
    x.push_back(t[i] - t_rise);
    y.push_back(v - p0);
  }
  if (x.size() < 5 || !std::isfinite(p0)) {
    out.why = "fewer than 5 roll-rate samples during the hold";
    return out;
  }
  // Residual and amplitude for one tau.
  const auto residual = [&](double tau, double* amplitude) {
    double gg = 0.0, gy = 0.0, yy = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double g = -std::expm1(-x[i] / tau);
      gg += g * g;
      gy += g * y[i];
      yy += y[i] * y[i];
    }
    const double a = gg > 0.0 ? gy / gg : 0.0;
    if (amplitude) *amplitude = a;
    return yy - a * gy;
  };
  constexpr int kGrid = 61;
  const double lo = std::log(0.02), hi = std::log(50.0), step = (hi - lo) / (kGrid - 1);
  int best = 0;
  double best_r = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kGrid; ++k) {
    const double rr = residual(std::exp(lo + k * step), nullptr);
    if (rr < best_r) {
      best_r = rr;
      best = k;
    }
  }
  double a = lo + std::max(0, best - 1) * step, b = lo + std::min(kGrid - 1, best + 1) * step;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = residual(std::exp(c), nullptr), fd = residual(std::exp(d), nullptr);
  for (int it = 0; it < 40; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = residual(std::exp(c), nullptr);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = residual(std::exp(d), nullptr);
    }
  }
  out.tau_s = std::exp(0.5 * (a + b));
  residual(out.tau_s, &out.amplitude_deg_s);
  if (!(std::abs(out.amplitude_deg_s) >= 0.5)) {
    out.why = fmt::format("no roll response during the hold (fitted |A| {:.2g} deg/s < 0.5)",
                          std::abs(out.amplitude_deg_s));
    out.tau_s = kNaN;
  }
  return out;
}

// Step or pulse for one removed lobe (header: hold, bank change, steady roll rate).
void decide_step_or_pulse(Segment& s, const std::vector<double>& t, const SegmentationOptions& o,
                          const RollSignals& roll, bool kind_given) {
  const bool aileron = s.axis == ControlAxis::aileron;
  s.hold_s = s.input_end_s - s.input_start_s;
  struct Criterion {
    std::string text;  // value and threshold, for the note
    double ratio;
  };
  std::vector<Criterion> criteria{
      {fmt::format("hold {:.2f} s (step above {:.3g} s)", s.hold_s, o.pulse_max_hold_s),
       s.hold_s / o.pulse_max_hold_s}};
  std::vector<std::string> skipped;
  if (aileron) {
    if (roll.phi && std::isfinite(roll.phi_to_deg)) {
      s.bank_change_during_hold_deg =
          std::abs(interp_at(t, roll.phi->values, roll.phi_to_deg, s.input_end_s) -
                   interp_at(t, roll.phi->values, roll.phi_to_deg, s.input_start_s));
    }
    if (std::isfinite(s.bank_change_during_hold_deg)) {
      criteria.push_back({fmt::format("bank change during the hold {:.1f} deg (step from {:.3g} "
                                      "deg)",
                                      s.bank_change_during_hold_deg, o.step_min_bank_change_deg),
                          s.bank_change_during_hold_deg / o.step_min_bank_change_deg});
    } else {
      skipped.push_back(roll.phi ? "bank angle missing during the hold" : "no bank-angle channel");
    }
    const auto fit = fit_roll_rise(t, roll, s.activity_start_s, s.input_start_s, s.input_end_s);
    s.roll_time_constant_fit_s = fit.tau_s;
    if (std::isfinite(fit.tau_s)) {
      const double n = s.hold_s / fit.tau_s;
      criteria.push_back({fmt::format("hold {:.2f} roll time constants (tau fitted {:.3g} s; "
                                      "steady roll rate from {:.3g})",
                                      n, fit.tau_s, o.steady_roll_rate_time_constants),
                          n / o.steady_roll_rate_time_constants});
    } else {
      skipped.push_back(fit.why);
    }
  }
  const auto decisive =
      std::max_element(criteria.begin(), criteria.end(),
                       [](const Criterion& x, const Criterion& y) { return x.ratio < y.ratio; });
  const bool step = decisive->ratio > 1.0;
  s.kind = step ? (aileron ? ManeuverKind::aileron_step : ManeuverKind::rudder_step)
                : (aileron ? ManeuverKind::aileron_pulse : ManeuverKind::rudder_pulse);
  s.time_origin_s = step ? s.input_start_s : 0.5 * (s.input_start_s + s.input_end_s);
  s.classification_margin = std::max(decisive->ratio, 1.0 / decisive->ratio);
  s.close_call = !kind_given && s.classification_margin < o.close_call_factor;
  if (s.close_call) {
    std::string all;
    for (const auto& c : criteria) all += (all.empty() ? "" : ", ") + c.text;
    s.notes.push_back(fmt::format(
        "close call between step and pulse: classified as {} within a factor {:.3f} of the "
        "threshold ({}); name the kind in a trace description ([[segments]]) if it is wrong",
        step ? "step" : "pulse", s.classification_margin, all));
  }
  if (!skipped.empty() && !kind_given) {
    std::string why;
    for (const auto& w : skipped) why += (why.empty() ? "" : "; ") + w;
    s.notes.push_back(fmt::format("step vs pulse: criteria skipped ({})", why));
  }
}

// kind_given: the description names the kind (no close-call note on step vs pulse).
Segment classify(const Activity& a, const std::vector<double>& t, const SegmentationOptions& o,
                 const RollSignals& roll, bool kind_given = false) {
  Segment s;
  const auto& u = a.control->deg;
  s.axis = a.control->axis;
  s.control_channel = a.control->name;
  s.baseline_deg = a.baseline;
  s.activity_start_s = t[a.first];
  s.held_to_end = a.held;
  // d = u - baseline over the activity and one sample either side, 0 elsewhere. Only that
  // window is stored (an activity costs its own length, not the record's).
  const std::size_t n = u.size();
  const std::size_t lo = a.first > 0 ? a.first - 1 : 0;
  const std::size_t hi = std::min(n - 1, a.last + 1);
  std::vector<double> window(hi - lo + 1);
  for (std::size_t i = lo; i <= hi; ++i) window[i - lo] = u[i] - a.baseline;
  const auto d = [&](std::size_t i) { return i >= lo && i <= hi ? window[i - lo] : 0.0; };
  // Lobes: same-sign runs beyond the threshold, neighbouring runs of one sign merged.
  struct Run {
    std::size_t first, last;
    int sign;
  };
  std::vector<Run> runs;
  bool has_nan = false;
  for (std::size_t i = a.first; i <= a.last; ++i) {
    if (!std::isfinite(d(i))) {
      has_nan = true;
      continue;
    }
    if (std::abs(d(i)) <= o.threshold_deg) continue;
    const int sg = d(i) > 0 ? 1 : -1;
    if (!runs.empty() && runs.back().sign == sg) {
      runs.back().last = i;
    } else {
      runs.push_back({i, i, sg});
    }
  }
  if (has_nan) {
    s.usable = false;
    s.reason = fmt::format("missing samples in {} during the input", s.control_channel);
  }
  for (const auto& r : runs) {
    double peak = 0.0;
    for (std::size_t i = r.first; i <= r.last; ++i) {
      if (std::isfinite(d(i))) peak = std::max(peak, std::abs(d(i)));
    }
    std::vector<double> plateau;
    for (std::size_t i = r.first; i <= r.last; ++i) {
      if (std::isfinite(d(i)) && std::abs(d(i)) >= 0.5 * peak) plateau.push_back(d(i));
    }
    const double level = median_of(plateau);
    const double half = 0.5 * level;
    auto beyond = [&](std::size_t i) {
      return std::isfinite(d(i)) && d(i) * r.sign >= half * r.sign;
    };
    std::size_t k = r.first;
    while (k > 0 && beyond(k - 1)) --k;  // include sub-threshold samples above 50 % (small inputs)
    while (k <= r.last && !beyond(k)) ++k;
    InputLobe lobe;
    lobe.level_deg = level;
    lobe.rise_50_s = crossing(t, d, k, half);
    std::size_t m = r.last;
    while (m > k && !beyond(m)) --m;  // last sample beyond 50 %
    while (m + 1 < n && beyond(m + 1)) ++m;
    if (a.held && &r == &runs.back()) {
      lobe.fall_50_s = t[a.last];
    } else if (m + 1 < n) {
      lobe.fall_50_s = crossing(t, d, m + 1, half);
    } else {
      lobe.fall_50_s = t[m];
    }
    s.lobes.push_back(lobe);
  }
  if (s.lobes.empty()) {
    s.input_start_s = s.time_origin_s = s.activity_start_s;
    s.input_end_s = t[a.last];
    s.usable = false;
    s.reason = fmt::format(
        "unclassified input: no input level could be determined ({} active "
        "{:.3f}-{:.3f} s)",
        s.control_channel, t[a.first], t[a.last]);
    return s;
  }
  s.magnitude_deg = s.lobes.front().level_deg;
  s.input_start_s = s.lobes.front().rise_50_s;
  s.input_end_s = s.lobes.back().fall_50_s;
  const bool aileron = s.axis == ControlAxis::aileron;
  if (s.lobes.size() == 1) {
    if (a.held) {
      s.kind = aileron ? ManeuverKind::aileron_step : ManeuverKind::rudder_step;
      s.time_origin_s = s.input_start_s;
    } else {
      decide_step_or_pulse(s, t, o, roll, kind_given);
    }
  } else if (s.lobes.size() == 2 && s.lobes[0].level_deg * s.lobes[1].level_deg < 0) {
    s.kind = aileron ? ManeuverKind::aileron_doublet : ManeuverKind::rudder_doublet;
    s.time_origin_s = s.input_start_s;
  } else {
    s.time_origin_s = s.input_start_s;
    std::string levels;
    for (const auto& l : s.lobes)
      levels += fmt::format("{}{:+.3g}", levels.empty() ? "" : ", ", l.level_deg);
    const std::string why = fmt::format(
        "unclassified input: {} lobes ({} deg) on {} at {:.3f}-{:.3f} s; not a step, "
        "pulse or doublet",
        s.lobes.size(), levels, s.control_channel, s.input_start_s, s.input_end_s);
    s.notes.push_back(why);
    if (s.usable) {
      s.usable = false;
      s.reason = why;
    }
  }
  return s;
}

bool time_ok(const std::vector<double>& t) {
  if (t.size() < 2) return false;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) return false;
  }
  return std::isfinite(t.front()) && std::isfinite(t.back());
}

// Trim window (header "Windows"): the quiet control data before the activity, no earlier than
// earliest_s. Short: what there is, with a note; none: not usable.
void set_trim(Segment& s, const std::vector<double>& t, const SegmentationOptions& o,
              double earliest_s) {
  const double start = s.activity_start_s;
  const double ts = std::max({earliest_s, start - o.trim_margin_s - o.trim_length_s, t.front()});
  const double te = start - o.trim_margin_s;
  if (te - ts >= o.trim_min_length_s) {
    s.trim_start_s = ts;
    s.trim_end_s = te;
    return;
  }
  const auto j = std::lower_bound(t.begin(), t.end(), start) - t.begin();  // first >= start
  if (j == 0 || t[static_cast<std::size_t>(j - 1)] < ts) {
    if (s.usable) {
      s.usable = false;
      s.reason = fmt::format("no pre-input data: the input is already on at {:.3f} s", start);
    }
    return;
  }
  const double last_quiet = t[static_cast<std::size_t>(j - 1)];
  s.trim_start_s = ts;
  s.trim_end_s = last_quiet;  // the margin dropped: every quiet sample counts
  s.notes.push_back(
      fmt::format("short trim window: {:.3g} s of quiet data before the input ({:.3f}-{:.3f} s; "
                  "{:.3g} s wanted)",
                  s.trim_end_s - s.trim_start_s, s.trim_start_s, s.trim_end_s, o.trim_length_s));
}

void finish(Segment& s, const Trace& trace, const SegmentationOptions& o, double earliest_s) {
  const auto& t = trace.time();
  if (const auto* phi = trace.find(channels::bank)) {
    const double f = conversion_factor(phi->unit, "deg").value_or(kNaN);
    s.initial_bank_deg = interp_at(
        t, phi->values, f, std::isfinite(s.input_start_s) ? s.input_start_s : s.activity_start_s);
  }
  if (s.kind != ManeuverKind::bank_release) set_trim(s, t, o, earliest_s);
  const double start = s.activity_start_s;
  if (s.usable && window_has_gap(o.gaps, start, s.window_end_s)) {
    s.usable = false;
    s.reason = "the maneuver window spans a data gap";
  }
}

std::string describe_input(const Segment& s) {
  return fmt::format("{} {} {:+.3g} deg at {:.3f}-{:.3f} s",
                     s.kind ? std::string(maneuver_kind_name(*s.kind)) : "unclassified input",
                     s.control_channel, s.magnitude_deg, s.input_start_s, s.input_end_s);
}

// Baseline of a described window (header "Described windows"): from the quiet data before the
// input's onset inside the window, or from just before the window when it starts inside the
// input; `refusal` when there is no pre-input data at all.
struct WindowBaseline {
  double baseline = kNaN;
  std::size_t search_from = 0;  // first sample of the input search
  double earliest_s = kNaN;     // earliest quiet sample for the trim window
  std::string note;
  std::string refusal;
};

// record_activities: the control's activities over the whole record (segment_maneuvers'
// rules), used only to see whether the window starts inside an input that is removed later.
WindowBaseline window_baseline(const Control& c, const std::vector<double>& t,
                               const SegmentationOptions& o, std::size_t lo, std::size_t hi,
                               const std::vector<Activity>& record_activities) {
  const auto& u = c.deg;
  WindowBaseline w;
  w.search_from = lo;
  const auto quiet_around = [&](std::size_t from, std::size_t to, double level) {
    for (std::size_t i = from; i < to; ++i) {
      if (std::isfinite(u[i]) && std::abs(u[i] - level) > o.threshold_deg) return false;
    }
    return std::isfinite(level);
  };
  std::size_t probe_end = lo;
  while (probe_end < hi && (t[probe_end] <= t[lo] + o.described_probe_s || probe_end < lo + 3)) {
    ++probe_end;
  }
  const double b0 =
      median_of(std::vector<double>(u.begin() + static_cast<std::ptrdiff_t>(lo),
                                    u.begin() + static_cast<std::ptrdiff_t>(probe_end)));
  const bool probe_quiet = quiet_around(lo, probe_end, b0);
  for (std::size_t k = 0; k < record_activities.size(); ++k) {
    const auto& a = record_activities[k];
    // Started before the window, or at its first sample with the window's start flat at a
    // level off the record's trim (at the record's start the trim is that first second's).
    const bool inside = a.first < lo || (a.first == lo && probe_quiet);
    if (a.held || !inside || lo > a.last) continue;
    w.baseline = a.baseline;
    w.search_from = a.first;
    w.earliest_s = k > 0 ? t[std::min(record_activities[k - 1].last + 1, t.size() - 1)] : t.front();
    w.note = fmt::format(
        "the described window starts inside the input on {} that began at {:.3f} s: the input "
        "and its trim baseline ({:.3g} deg) are taken from before the window",
        c.name, t[a.first], a.baseline);
    return w;
  }
  // The data just before the window (trim_min_length_s of it, at least one sample).
  std::size_t pre_start = lo;
  while (pre_start > 0 && (pre_start == lo || t[pre_start - 1] >= t[lo] - o.trim_min_length_s)) {
    --pre_start;
  }
  const double pre =
      pre_start < lo
          ? median_of(std::vector<double>(u.begin() + static_cast<std::ptrdiff_t>(pre_start),
                                          u.begin() + static_cast<std::ptrdiff_t>(lo)))
          : kNaN;
  const bool pre_quiet = pre_start < lo && quiet_around(pre_start, lo, pre);
  const bool differs = pre_quiet && probe_quiet && std::abs(b0 - pre) > o.threshold_deg;
  if (!probe_quiet || differs) {
    if (pre_quiet) {
      w.baseline = pre;
      w.earliest_s = t[pre_start];
      w.note = fmt::format(
          "the described window's first samples are not quiet ({} moves from {:.3f} s): "
          "baseline {:.3g} deg from the quiet data before the window ({:.3f}-{:.3f} s)",
          c.name, t[lo], pre, t[pre_start], t[lo - 1]);
      return w;
    }
    // The quiet samples at the window's start before the control first leaves u[lo]: at the
    // record's start the first sample is taken as trim (as segment_maneuvers does), inside the
    // record at least two are needed.
    std::size_t k = lo;
    while (k < hi && !(std::isfinite(u[k]) && std::isfinite(u[lo]) &&
                       std::abs(u[k] - u[lo]) > o.threshold_deg)) {
      ++k;
    }
    if (k >= lo + (lo == 0 ? 1 : 2) && k < hi) {
      w.baseline = median_of(std::vector<double>(u.begin() + static_cast<std::ptrdiff_t>(lo),
                                                 u.begin() + static_cast<std::ptrdiff_t>(k)));
      w.earliest_s = t[lo];
      w.note = fmt::format(
          "only {} sample(s) ({:.3g} s) of quiet {} before the input at the start of the "
          "described window: baseline {:.3g} deg from them",
          k - lo, t[k - 1] - t[lo], c.name, w.baseline);
      return w;
    }
    w.refusal = fmt::format(
        "no pre-input data: {} is not quiet from the start of the described window ({:.3f} s) "
        "and there are no quiet data before it",
        c.name, t[lo]);
    return w;
  }
  std::size_t onset = lo;
  while (onset < hi && !(std::abs(u[onset] - b0) > o.threshold_deg)) ++onset;
  std::size_t quiet_end = onset;
  if (onset < hi) {
    std::size_t m = onset;
    while (m > lo && t[m - 1] > t[onset] - o.trim_margin_s) --m;
    if (m >= probe_end) quiet_end = m;  // without the sub-threshold start of the ramp
  }
  w.baseline = median_of(std::vector<double>(u.begin() + static_cast<std::ptrdiff_t>(lo),
                                             u.begin() + static_cast<std::ptrdiff_t>(quiet_end)));
  w.earliest_s = t[lo];
  return w;
}

}  // namespace

SegmentationResult segment_maneuvers(const Trace& trace, const SegmentationOptions& o) {
  SegmentationResult result;
  const auto& t = trace.time();
  if (!time_ok(t)) {
    result.notes.push_back("no segmentation: fewer than 2 samples or time not increasing");
    return result;
  }
  const auto controls = controls_of(trace, result.notes);
  if (controls.empty()) {
    result.notes.push_back("no segmentation: no control channel (delta_a, delta_r)");
  }
  const RollSignals roll = roll_signals_of(trace);
  std::vector<Activity> acts;
  for (const auto& c : controls) {
    auto a = find_activities(c, t, o, 0, t.size());
    acts.insert(acts.end(), a.begin(), a.end());
  }
  std::sort(acts.begin(), acts.end(),
            [](const Activity& a, const Activity& b) { return a.first < b.first; });
  // Merge overlapping activities into the earlier one.
  std::vector<Segment> inputs;
  std::vector<std::size_t> ends;  // last sample of each input (including attached ones)
  for (const auto& a : acts) {
    if (!inputs.empty() && a.first <= ends.back()) {
      const auto other = classify(a, t, o, roll);
      inputs.back().notes.push_back(
          fmt::format("concurrent input not treated as a maneuver: {}", describe_input(other)));
      ends.back() = std::max(ends.back(), a.last);
      continue;
    }
    inputs.push_back(classify(a, t, o, roll));
    ends.push_back(a.last);
  }
  // Quiet stretches and bank-and-release.
  const auto* phi = roll.phi;
  const auto* p = roll.p;
  std::vector<bool> roll_in(inputs.size(), false);
  std::vector<std::pair<std::size_t, Segment>> releases;  // (index of the next input, segment)
  for (std::size_t k = 0; k <= inputs.size(); ++k) {
    const std::size_t q0 = k == 0 ? 0 : ends[k - 1] + 1;
    const std::size_t q1 =
        k < inputs.size()
            ? static_cast<std::size_t>(
                  std::lower_bound(t.begin(), t.end(), inputs[k].activity_start_s) - t.begin())
            : t.size();
    if (!phi || q0 >= t.size() || q1 <= q0) continue;
    const double quiet_s = t[q1 - 1] - t[q0];
    // Only the first sample and the settled instant are looked at: converted there.
    const double bank = phi->values[q0] * roll.phi_to_deg;
    const double settled_at = std::min(t[q0] + o.bank_release_settle_s, t[q1 - 1]);
    const double bank_settled = interp_at(t, phi->values, roll.phi_to_deg, settled_at);
    const double rate = p ? p->values[q0] * roll.p_to_deg_s : 0.0;
    const bool established = std::abs(bank) >= o.bank_release_min_bank_deg ||
                             std::abs(bank_settled) >= o.bank_release_min_bank_deg;
    if (!established) continue;
    if (quiet_s < o.bank_release_min_quiet_s) {
      if (quiet_s >= 0.5 * o.bank_release_min_quiet_s) {
        result.notes.push_back(fmt::format(
            "controls quiet at {:.3f}-{:.3f} s with bank {:.1f} deg, but only for {:.2f} s (a "
            "bank-and-release needs {:.3g} s): no spiral reading from it",
            t[q0], t[q1 - 1], bank, quiet_s, o.bank_release_min_quiet_s));
      }
      continue;
    }
    Segment s;
    s.kind = ManeuverKind::bank_release;
    s.axis = ControlAxis::none;
    s.activity_start_s = t[q0];
    s.input_start_s = t[q0];
    s.input_end_s = t[q0];
    s.time_origin_s = t[q0];
    s.notes.push_back(
        fmt::format("controls quiet from {:.3f} s with bank {:.2f} deg ({:.2f} deg {:.3g} s "
                    "later) and p {:.2f} deg/s",
                    t[q0], bank, bank_settled, settled_at - t[q0], rate));
    if (!p) {
      s.notes.push_back("no roll-rate channel: roll rate at release not checked");
    } else if (!(std::abs(rate) <= o.bank_release_max_roll_rate_deg_s)) {
      s.notes.push_back(fmt::format(
          "released with residual roll rate {:.2f} deg/s (above {:.3g}): the bank still "
          "changes while the roll mode subsides; the spiral fit carries the roll subsidence",
          rate, o.bank_release_max_roll_rate_deg_s));
    }
    if (k > 0) {
      auto& in = inputs[k - 1];
      // A classified input is a maneuver in its own right, whatever follows it: a rudder
      // doublet that leaves the bank to the spiral is still the Dutch-roll maneuver, a step
      // or pulse still the roll maneuver. An aileron doublet before a quiet banked stretch is
      // the usual roll-in (roll, then stop the roll at the bank) and stays the roll-in alone,
      // as does an input that could not be classified (a roll-in with corrections).
      const bool classified = in.kind.has_value() && *in.kind != ManeuverKind::aileron_doublet;
      roll_in[k - 1] = !classified;
      s.notes.push_back(fmt::format("roll-in input ({}): {}",
                                    classified ? "also analysed as a maneuver" : "not analysed",
                                    describe_input(in)));
      if (classified) {
        in.notes.push_back(
            fmt::format("also the roll-in of the bank-and-release from {:.3f} s", t[q0]));
      }
      result.roll_in_inputs.push_back(in);
    }
    releases.emplace_back(k, std::move(s));
  }
  // Assemble in time order with windows.
  std::vector<std::pair<double, Segment>> ordered;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (!roll_in[k]) ordered.emplace_back(inputs[k].activity_start_s, inputs[k]);
  }
  for (auto& [k, s] : releases) ordered.emplace_back(s.activity_start_s, std::move(s));
  std::sort(ordered.begin(), ordered.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  // Window ends: the next activity (any input, including roll-ins) or the end of data.
  std::vector<double> starts;
  for (const auto& s : inputs) starts.push_back(s.activity_start_s);
  // starts are in time order (inputs follow the activities sorted by first sample): the next
  // start and the latest end of the inputs started before are binary searches and a running
  // maximum, not a pass over all inputs per segment.
  std::vector<double> prev_end_before(inputs.size() + 1, t.front());  // over inputs [0, k)
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    // the first quiet sample after input k (its last active sample is not trim)
    prev_end_before[k + 1] = std::max(prev_end_before[k], t[std::min(ends[k] + 1, t.size() - 1)]);
  }
  for (auto& [start, s] : ordered) {
    s.window_end_s = t.back();
    const auto next = std::upper_bound(starts.begin(), starts.end(), start);
    if (next != starts.end()) s.window_end_s = std::min(s.window_end_s, *next);
    const auto before = std::lower_bound(starts.begin(), starts.end(), start) - starts.begin();
    const double prev_end = prev_end_before[static_cast<std::size_t>(before)];
    finish(s, trace, o, prev_end);  // no trim for a release: the bank is the input
    result.segments.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < result.segments.size(); ++i) {
    result.segments[i].id = std::to_string(i + 1);
  }
  return result;
}

std::vector<Segment> segments_from_description(const Trace& trace,
                                               const std::vector<io::DescribedSegment>& described,
                                               const SegmentationOptions& o) {
  std::vector<Segment> out;
  const auto& t = trace.time();
  std::vector<std::string> notes;
  const auto controls = time_ok(t) ? controls_of(trace, notes) : std::vector<Control>();
  const RollSignals roll = roll_signals_of(trace);
  std::vector<std::optional<std::vector<Activity>>> record_activities(controls.size());
  for (const auto& d : described) {
    Segment s;
    s.id = d.id;
    s.kind = d.kind;
    s.axis = control_axis(d.kind);
    s.notes = notes;
    if (!time_ok(t)) {
      s.usable = false;
      s.reason = "time base not increasing or too short";
      out.push_back(std::move(s));
      continue;
    }
    const auto lo =
        static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), d.start_s) - t.begin());
    const auto hi =
        static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), d.end_s) - t.begin());
    s.window_end_s = std::min(d.end_s, t.back());
    if (hi <= lo + 1) {
      s.usable = false;
      s.reason = "described window holds fewer than 2 samples";
      out.push_back(std::move(s));
      continue;
    }
    if (d.kind == ManeuverKind::bank_release) {
      s.activity_start_s = s.input_start_s = s.input_end_s = s.time_origin_s = t[lo];
      for (const auto& c : controls) {
        if (!find_activities(c, t, o, lo, hi).empty()) {
          s.usable = false;
          s.reason = fmt::format("controls not quiet: {} moves in the window", c.name);
        }
      }
      finish(s, trace, o, t.front());  // no trim for a release
      out.push_back(std::move(s));
      continue;
    }
    const Control* c = nullptr;
    for (const auto& x : controls) {
      if (x.axis == s.axis) c = &x;
    }
    if (!c) {
      s.usable = false;
      s.reason = "no control channel for this maneuver's axis";
      out.push_back(std::move(s));
      continue;
    }
    const auto c_index = static_cast<std::size_t>(c - controls.data());
    if (!record_activities[c_index]) {
      record_activities[c_index] = find_activities(*c, t, o, 0, t.size());
    }
    const auto base = window_baseline(*c, t, o, lo, hi, *record_activities[c_index]);
    if (!base.refusal.empty()) {
      s.usable = false;
      s.reason = base.refusal;
      s.activity_start_s = s.input_start_s = s.time_origin_s = t[lo];
      out.push_back(std::move(s));
      continue;
    }
    const auto acts = find_activities(*c, t, o, base.search_from, hi, base.baseline);
    if (acts.empty()) {
      s.usable = false;
      s.reason = fmt::format("no input on {} inside {:.3f}-{:.3f} s", c->name, d.start_s, d.end_s);
      out.push_back(std::move(s));
      continue;
    }
    Segment found = classify(acts.front(), t, o, roll, /*kind_given=*/true);
    if (!base.note.empty()) found.notes.push_back(base.note);
    if (acts.size() > 1) {
      found.notes.push_back(
          fmt::format("{} more input(s) in the described window ignored", acts.size() - 1));
    }
    if (found.kind && *found.kind != d.kind) {
      found.notes.push_back(fmt::format("the data look like a {}; the description's {} is used",
                                        maneuver_kind_name(*found.kind),
                                        maneuver_kind_name(d.kind)));
    } else if (!found.kind && found.reason.rfind("unclassified input", 0) == 0) {
      found.notes.push_back(fmt::format("the data look unclassified; the description's {} is used",
                                        maneuver_kind_name(d.kind)));
      found.usable = true;
      found.reason.clear();
    }
    if (!std::isnan(d.magnitude_deg) && std::abs(found.magnitude_deg - d.magnitude_deg) >
                                            0.1 * std::abs(d.magnitude_deg) + o.threshold_deg) {
      found.notes.push_back(
          fmt::format("measured magnitude {:.3g} deg differs from the "
                      "described {:.3g} deg",
                      found.magnitude_deg, d.magnitude_deg));
    }
    found.id = d.id;
    found.kind = d.kind;
    const bool pulse =
        d.kind == ManeuverKind::aileron_pulse || d.kind == ManeuverKind::rudder_pulse;
    found.time_origin_s =
        pulse ? 0.5 * (found.input_start_s + found.input_end_s) : found.input_start_s;
    found.window_end_s = s.window_end_s;
    found.notes.insert(found.notes.begin(), notes.begin(), notes.end());
    finish(found, trace, o, base.earliest_s);
    out.push_back(std::move(found));
  }
  return out;
}

std::string segmentation_summary(const SegmentationResult& r) {
  std::string out = fmt::format("{} maneuver(s) found\n", r.segments.size());
  out += fmt::format("{:<4} {:<16} {:>9} {:>10} {:>10} {:>17} {:>8}  {}\n", "id", "kind", "mag_deg",
                     "t0_s", "end_s", "window_s", "bank_deg", "status");
  for (const auto& s : r.segments) {
    out += fmt::format(
        "{:<4} {:<16} {:>9.3f} {:>10.3f} {:>10.3f} {:>8.2f}-{:<8.2f} {:>8.2f}  {}\n", s.id,
        s.kind ? std::string(maneuver_kind_name(*s.kind)) : "unclassified", s.magnitude_deg,
        s.time_origin_s, s.input_end_s, s.activity_start_s, s.window_end_s, s.initial_bank_deg,
        s.usable ? (s.held_to_end ? "usable (held to end)" : "usable") : "not usable: " + s.reason);
    for (const auto& n : s.notes) out += "     note: " + n + "\n";
  }
  for (const auto& s : r.roll_in_inputs) out += "roll-in: " + describe_input(s) + "\n";
  for (const auto& n : r.notes) out += "note: " + n + "\n";
  return out;
}

ManeuverSpec to_maneuver_spec(const Segment& s) {
  ManeuverSpec m;
  m.id = "segment_" + s.id;
  m.kind = s.kind.value_or(ManeuverKind::aileron_step);
  m.start_s = 0.0;
  m.duration_s = s.window_end_s - s.time_origin_s;
  m.initial_bank_deg = std::isfinite(s.initial_bank_deg) ? s.initial_bank_deg : 0.0;
  m.note = "from recorded data, time zero at the 8785C origin";
  if (!s.kind) m.note += "; unclassified input (treated as a step)";
  if (s.kind == ManeuverKind::bank_release) return m;
  m.magnitude_deg = s.magnitude_deg;
  if (!s.lobes.empty()) {
    m.start_s = s.lobes.front().rise_50_s - s.time_origin_s;
    m.hold_s = s.held_to_end ? std::numeric_limits<double>::infinity()
                             : s.lobes.front().fall_50_s - s.lobes.front().rise_50_s;
  }
  if (s.lobes.size() == 2) {
    // First hold to the zero crossing between the lobes (midpoint of fall and rise).
    const double mid = 0.5 * (s.lobes[0].fall_50_s + s.lobes[1].rise_50_s);
    m.hold_s = mid - s.lobes[0].rise_50_s;
    m.second_hold_s = s.lobes[1].fall_50_s - mid;
  }
  return m;
}

}  // namespace fqcheck::flighttest
