#include "fqcheck/evaluation/model_cross_check.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/measure/phase.hpp"
#include "fqcheck/measure/preconditions.hpp"

namespace fqcheck::evaluation {

namespace mm = fqcheck::measure;

std::string_view cross_check_outcome_name(CrossCheckOutcome o) {
  switch (o) {
    case CrossCheckOutcome::agree:
      return "agree";
    case CrossCheckOutcome::disagree:
      return "disagree";
    case CrossCheckOutcome::not_comparable:
      return "not_comparable";
  }
  return "not_comparable";
}

ComponentFit fit_modal_components(const Trace& trace, std::string_view channel, double from_s,
                                  double to_s, const modal::ModalAnalysis& modes) {
  ComponentFit fit;
  auto prep = mm::prepare_signal(trace, channel, {Dimension::angle, Dimension::angular_rate}, 8);
  if (!prep) {
    fit.reason = prep.reason;
    return fit;
  }
  const auto& s = *prep.signal;
  auto range = mm::samples_in(s, from_s, to_s);
  if (!range || range->count() < 8) {
    fit.reason = "fewer than 8 samples in the fit window";
    return fit;
  }
  const double dt =
      (s.time_s[range->last] - s.time_s[range->first]) / static_cast<double>(range->count() - 1);
  struct Column {
    std::size_t mode;
    bool cosine;  // pair: cos / sin columns; real: one column
    bool pair;
  };
  std::vector<Column> cols;
  for (std::size_t i = 0; i < modes.modes.size(); ++i) {
    const auto& m = modes.modes[i];
    if (m.natural_frequency_rad_s <= m.zero_threshold_rad_s) continue;  // in the constant
    if (std::abs(m.real_part_per_s) * 5.0 * dt > 1.0) continue;         // too fast to see
    if (m.oscillatory && m.imaginary_part_rad_s * dt > 1.0) continue;   // aliased
    if (m.oscillatory) {
      cols.push_back({i, true, true});
      cols.push_back({i, false, true});
    } else {
      cols.push_back({i, true, false});
    }
  }
  // at most about 1500 samples (every mode kept has >= 5 samples per e-fold or rad at the
  // record's rate; decimation keeps the fit exact for the linear response)
  const std::size_t stride = std::max<std::size_t>(1, range->count() / 1500);
  const auto n = static_cast<Eigen::Index>((range->count() - 1) / stride + 1);
  Eigen::MatrixXd X(n, static_cast<Eigen::Index>(cols.size()) + 1);
  Eigen::VectorXd y(n);
  const double t0 = from_s;
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::size_t i = range->first + static_cast<std::size_t>(k) * stride;
    const double tau = s.time_s[i] - t0;
    X(k, 0) = 1.0;
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const auto& m = modes.modes[cols[c].mode];
      const double env = std::exp(m.real_part_per_s * tau);
      X(k, static_cast<Eigen::Index>(c) + 1) = !cols[c].pair ? env
                                               : cols[c].cosine
                                                   ? env * std::cos(m.imaginary_part_rad_s * tau)
                                                   : env * std::sin(m.imaginary_part_rad_s * tau);
    }
    y(k) = s.values[i];
  }
  // column scaling for conditioning (growing and decaying exponentials)
  Eigen::VectorXd scale = X.colwise().lpNorm<Eigen::Infinity>().transpose();
  for (Eigen::Index c = 0; c < scale.size(); ++c) {
    if (!(scale(c) > 0.0) || !std::isfinite(scale(c))) scale(c) = 1.0;
  }
  const Eigen::MatrixXd Xs = X * scale.cwiseInverse().asDiagonal();
  const Eigen::VectorXd b = Xs.colPivHouseholderQr().solve(y).cwiseQuotient(scale);
  if (!b.allFinite()) {
    fit.reason = "the modal least-squares fit failed";
    return fit;
  }
  fit.ok = true;
  fit.constant = b(0);
  fit.residual_rms = std::sqrt((y - X * b).squaredNorm() / static_cast<double>(n));
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const double v = b(static_cast<Eigen::Index>(c) + 1);
    if (!cols[c].pair) {
      fit.components.push_back({cols[c].mode, std::abs(v), v < 0.0 ? std::numbers::pi : 0.0});
    } else if (cols[c].cosine) {
      const double a = v, bs = b(static_cast<Eigen::Index>(c) + 2);
      // a cos + b sin = A cos(w tau + theta), A = hypot(a, b), theta = atan2(-b, a)
      fit.components.push_back({cols[c].mode, std::hypot(a, bs), std::atan2(-bs, a)});
    }
  }
  return fit;
}

namespace {

constexpr double kSeenFraction = 0.10;  // "modes seen": amplitude >= 10 % of the largest

double deg(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

using measure::wrap_phase_0_360_deg;
using measure::wrap_phase_nonpositive_deg;

double circular_difference(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return std::min(d, 360.0 - d);
}

const mm::Measurement* find_reading(const std::vector<mm::Measurement>& rs, std::string_view id) {
  for (const auto& m : rs)
    if (m.metric == id) return &m;
  return nullptr;
}

bool is_lower_bound(const mm::Measurement& m) {
  for (const auto& [k, v] : m.provenance.parameters)
    if (k == "lower_bound" && v != 0.0) return true;
  return false;
}

std::string limiter_note(const std::vector<ClippedInterval>& clipped, double from_s) {
  for (const auto& c : clipped) {
    if (c.end_s > from_s) {
      return fmt::format(
          "the limiter '{}' clips after {:.4g} s (until {:.4g} s): the linear modal components "
          "are approximate",
          c.saturation, from_s, c.end_s);
    }
  }
  return {};
}

CrossCheck base_check(const ManeuverSpec& spec, const mm::Measurement& r) {
  CrossCheck c;
  c.maneuver_id = spec.id;
  c.metric = r.metric;
  c.unit = r.unit;
  c.reading_status = r.ok() ? "measured" : std::string(mm::reason_code(r.reason));
  c.reading = r.value;
  return c;
}

// Inside [low - tol(low), high + tol(high)], tol(x) = max(rel |x|, abs).
bool inside(double v, double low, double high, double rel, double abs_tol) {
  const double lo = low - std::max(rel * std::abs(low), abs_tol);
  const double hi = high + std::max(rel * std::abs(high), abs_tol);
  return v >= lo && v <= hi;
}

void dutch_roll_checks(std::vector<CrossCheck>& out, const Trace& trace, const ManeuverSpec& spec,
                       const ManeuverTiming& timing, const std::vector<ClippedInterval>& clipped,
                       const std::vector<mm::Measurement>& readings,
                       const modal::ModalAnalysis& modes) {
  const double from = std::isfinite(timing.input_end_s) ? timing.input_end_s : timing.input_start_s;
  const auto fit = fit_modal_components(trace, fqcheck::channels::sideslip, from,
                                        std::numeric_limits<double>::infinity(), modes);
  double largest = 0.0;
  for (const auto& c : fit.components)
    if (modes.modes[c.mode].oscillatory) largest = std::max(largest, c.amplitude);
  std::vector<const modal::Mode*> seen;
  std::string seen_text;
  for (const auto& c : fit.components) {
    const auto& m = modes.modes[c.mode];
    if (!m.oscillatory || !(c.amplitude >= kSeenFraction * largest) || !(largest > 0.0)) continue;
    seen.push_back(&m);
    seen_text += fmt::format("{}{} zeta {:.3g} omega_n {:.3g} rad/s ({:.0f} %)",
                             seen_text.empty() ? "" : ", ", modal::mode_kind_name(m.kind),
                             m.damping_ratio.value_or(NAN), m.natural_frequency_rad_s,
                             100.0 * c.amplitude / largest);
  }
  struct Spec {
    std::string_view id;
    double rel, abs;
    const char* tol;
    double (*value)(const modal::Mode&);
  };
  const Spec specs[] = {
      {mm::metric::dutch_roll_damping_ratio, 0.10, 0.01, "10 % or 0.01",
       [](const modal::Mode& m) { return m.damping_ratio.value_or(NAN); }},
      {mm::metric::dutch_roll_natural_frequency, 0.05, 0.02, "5 % or 0.02 rad/s",
       [](const modal::Mode& m) { return m.natural_frequency_rad_s; }},
      {mm::metric::dutch_roll_damping_frequency_product, 0.10, 0.005, "10 % or 0.005 rad/s",
       [](const modal::Mode& m) { return -m.real_part_per_s; }},
      {mm::metric::dutch_roll_period, 0.05, 0.05, "5 % or 0.05 s",
       [](const modal::Mode& m) { return m.period_s.value_or(NAN); }},
  };
  const std::string lim = limiter_note(clipped, from);
  for (const auto& sp : specs) {
    const auto* r = find_reading(readings, sp.id);
    if (!r) continue;
    auto c = base_check(spec, *r);
    c.tolerance = sp.tol;
    c.modes_seen = seen_text;
    c.note = lim;
    if (!fit.ok) {
      c.note = "no modal fit of the sideslip response: " + fit.reason;
      c.outcome = CrossCheckOutcome::not_comparable;
      out.push_back(std::move(c));
      continue;
    }
    if (seen.empty()) {
      // the model says the response has no oscillation: a measured damping is suspect
      c.note = "the model shows no oscillatory component in the sideslip response";
      c.outcome = r->ok() ? CrossCheckOutcome::disagree : CrossCheckOutcome::agree;
      if (!r->ok()) c.note += "; the reading is indeterminate too";
      out.push_back(std::move(c));
      continue;
    }
    double lo = INFINITY, hi = -INFINITY;
    for (const auto* m : seen) {
      lo = std::min(lo, sp.value(*m));
      hi = std::max(hi, sp.value(*m));
    }
    c.model_low = lo;
    c.model_high = hi;
    c.model = seen.size() == 1 ? lo : 0.5 * (lo + hi);
    if (!r->ok()) {
      c.outcome = CrossCheckOutcome::not_comparable;
      c.note = "reading indeterminate: " + r->reason + (lim.empty() ? "" : "; " + lim);
    } else {
      c.outcome = inside(r->value, lo, hi, sp.rel, sp.abs) ? CrossCheckOutcome::agree
                                                           : CrossCheckOutcome::disagree;
      if (seen.size() > 1) {
        c.note = fmt::format(
            "{} oscillatory modes in the response: the reading should lie "
            "within their range{}",
            seen.size(), lim.empty() ? "" : "; " + lim);
      }
    }
    out.push_back(std::move(c));
  }
}

void scalar_check(std::vector<CrossCheck>& out, const ManeuverSpec& spec, const mm::Measurement& r,
                  double model, double rel, const char* tol, std::string modes_seen,
                  std::string note) {
  auto c = base_check(spec, r);
  c.model = c.model_low = c.model_high = model;
  c.tolerance = tol;
  c.modes_seen = std::move(modes_seen);
  c.note = std::move(note);
  if (!r.ok()) {
    c.outcome = CrossCheckOutcome::not_comparable;
    c.note = "reading indeterminate: " + r.reason;
  } else if (std::isinf(model) || std::isinf(r.value)) {
    const bool lower = is_lower_bound(r);
    c.outcome = (std::isinf(model) && std::isinf(r.value)) || (lower && std::isinf(model))
                    ? CrossCheckOutcome::agree
                    : CrossCheckOutcome::disagree;
  } else if (is_lower_bound(r)) {
    c.outcome =
        r.value <= model * (1.0 + rel) ? CrossCheckOutcome::agree : CrossCheckOutcome::disagree;
    c.note = "the reading is a lower bound";
  } else {
    c.outcome = std::abs(r.value - model) <= rel * std::abs(model) ? CrossCheckOutcome::agree
                                                                   : CrossCheckOutcome::disagree;
  }
  out.push_back(std::move(c));
}

void phase_checks(std::vector<CrossCheck>& out, const Trace& trace, const ManeuverSpec& spec,
                  const ManeuverTiming& timing, const std::vector<ClippedInterval>& clipped,
                  const std::vector<mm::Measurement>& readings, const modal::ModalAnalysis& modes);

}  // namespace

std::optional<ModelPhase> model_dutch_roll_phase(const Trace& trace, const ManeuverSpec& spec,
                                                 const ManeuverTiming& timing,
                                                 const modal::ModalAnalysis& modes,
                                                 std::string_view metric) {
  if (!modes.dutch_roll) return std::nullopt;
  const double from = timing.input_start_s;
  const double inf = std::numeric_limits<double>::infinity();
  const auto fb = fit_modal_components(trace, fqcheck::channels::sideslip, from, inf, modes);
  const ModalComponent* cb = nullptr;
  for (const auto& c : fb.components)
    if (c.mode == *modes.dutch_roll) cb = &c;
  if (!cb || !(cb->amplitude > 0.0)) return std::nullopt;
  const auto& dr = modes.modes[*modes.dutch_roll];
  ModelPhase out;
  out.sideslip_component_amplitude_deg = cb->amplitude;
  if (metric == mm::metric::sideslip_phase) {
    out.value_deg = wrap_phase_nonpositive_deg(
        deg(cb->phase_rad - std::atan2(dr.real_part_per_s, dr.imaginary_part_rad_s)) +
        (spec.magnitude_deg < 0.0 ? 180.0 : 0.0));
    return out;
  }
  if (metric == mm::metric::roll_rate_sideslip_phase) {
    const auto fp = fit_modal_components(trace, fqcheck::channels::roll_rate, from, inf, modes);
    for (const auto& c : fp.components) {
      if (c.mode == *modes.dutch_roll) {
        out.value_deg = wrap_phase_0_360_deg(deg(c.phase_rad - cb->phase_rad));
        return out;
      }
    }
  }
  return std::nullopt;
}

std::vector<CrossCheck> cross_check_readings(const Trace& trace, const ManeuverSpec& spec,
                                             const ManeuverTiming& timing,
                                             const std::vector<ClippedInterval>& clipped,
                                             const std::vector<mm::Measurement>& readings,
                                             const modal::ModalAnalysis& modes) {
  std::vector<CrossCheck> out;
  dutch_roll_checks(out, trace, spec, timing, clipped, readings, modes);
  if (const auto* r = find_reading(readings, mm::metric::roll_mode_time_constant)) {
    if (modes.roll) {
      const auto& m = modes.modes[*modes.roll];
      scalar_check(out, spec, *r, m.real_part_per_s < 0 ? -1.0 / m.real_part_per_s : INFINITY, 0.10,
                   "10 %", fmt::format("roll mode lambda = {:.4g} 1/s", m.real_part_per_s), {});
    } else {
      auto c = base_check(spec, *r);
      c.outcome = CrossCheckOutcome::not_comparable;
      c.note = "no real roll mode in the model";
      out.push_back(std::move(c));
    }
  }
  for (auto id : {mm::metric::spiral_time_to_double, mm::metric::spiral_time_to_half}) {
    const auto* r = find_reading(readings, id);
    if (!r) continue;
    if (!modes.spiral) {
      auto c = base_check(spec, *r);
      c.outcome = CrossCheckOutcome::not_comparable;
      c.note = "no spiral mode in the model";
      out.push_back(std::move(c));
      continue;
    }
    const double lam = modes.modes[*modes.spiral].real_part_per_s;
    const bool doubling = id == mm::metric::spiral_time_to_double;
    const double model = doubling ? (lam > 0 ? std::numbers::ln2 / lam : INFINITY)
                                  : (lam < 0 ? std::numbers::ln2 / -lam : INFINITY);
    scalar_check(out, spec, *r, model, 0.10, "10 %", fmt::format("spiral lambda = {:.4g} 1/s", lam),
                 {});
  }
  phase_checks(out, trace, spec, timing, clipped, readings, modes);
  return out;
}

namespace {
void phase_checks(std::vector<CrossCheck>& out, const Trace& trace, const ManeuverSpec& spec,
                  const ManeuverTiming& timing, const std::vector<ClippedInterval>& clipped,
                  const std::vector<mm::Measurement>& readings, const modal::ModalAnalysis& modes) {
  const std::string lim = limiter_note(clipped, timing.input_start_s);
  for (auto id : {mm::metric::sideslip_phase, mm::metric::roll_rate_sideslip_phase}) {
    const auto* r = find_reading(readings, id);
    if (!r) continue;
    auto c = base_check(spec, *r);
    c.tolerance = "15 deg";
    c.note = lim;
    const auto mp = model_dutch_roll_phase(trace, spec, timing, modes, id);
    if (!mp) {
      c.outcome = CrossCheckOutcome::not_comparable;
      c.note = "no Dutch-roll component in the model's fit of the response";
      out.push_back(std::move(c));
      continue;
    }
    c.model = c.model_low = c.model_high = mp->value_deg;
    c.modes_seen = fmt::format("dutch_roll component of sideslip {:.3g} deg at the input",
                               mp->sideslip_component_amplitude_deg);
    const bool reading_unobservable =
        !r->ok() && mm::reason_code(r->reason) == mm::reason::not_observable;
    if (reading_unobservable) {
      // The reading's "not observable" is about the trace (no reversal to read a peak from);
      // the model's component may be large and heavily damped. Shown, not judged.
      c.outcome = CrossCheckOutcome::not_comparable;
      c.note =
          "the reading finds no visible Dutch-roll oscillation; the model's Dutch-roll "
          "component has this phase";
    } else if (!r->ok()) {
      c.outcome = CrossCheckOutcome::not_comparable;
      c.note = "reading indeterminate: " + r->reason;
    } else {
      c.outcome = circular_difference(r->value, c.model) <= 15.0 ? CrossCheckOutcome::agree
                                                                 : CrossCheckOutcome::disagree;
    }
    out.push_back(std::move(c));
  }
}
}  // namespace

// ---- Recorded data: the fitted equivalent system as the counterpart ----

namespace {

namespace fl = fqcheck::flighttest;

double larger_error(const fl::ModeEstimate& e) {
  const double a = e.standard_error, b = e.standard_error_coloured;
  if (std::isnan(a)) return b;
  if (std::isnan(b)) return a;
  return std::max(a, b);
}

std::string flag_codes(const fl::EquivalentSystemSummary& fit) {
  std::string s;
  for (const auto& f : fit.flags) s += (s.empty() ? "" : ", ") + f.code;
  return s;
}

// Why a mode estimate is not supported ("" when it is).
std::string mode_unsupported(const fl::ModeEstimate& e, const char* what) {
  if (!e.present) return fmt::format("the fitted system has no {}", what);
  if (e.identifiable) return {};
  return fmt::format("{} not identifiable{}", what, e.note.empty() ? "" : ": " + e.note);
}

}  // namespace

FitSupport fit_support(const fl::EquivalentSystemSummary& fit) {
  FitSupport s;
  std::string global;
  if (fit.termination != fl::EquivalentSystemTermination::convergence) {
    global = fmt::format("the fit did not converge ({}: {})", fl::termination_name(fit.termination),
                         fit.message);
  }
  for (const auto& f : fit.flags) {
    if (f.code == "poor_fit" || f.code == "ill_conditioned" || f.code == "not_converged") {
      global += (global.empty() ? "" : "; ") + f.code + ": " + f.reason;
    }
  }
  const auto& m = fit.modes;
  if (!global.empty()) {
    s.dutch_roll_reason = s.roll_reason = s.spiral_reason = global;
    return s;
  }
  s.dutch_roll_reason = mode_unsupported(m.dutch_roll_damping_ratio, "Dutch-roll damping ratio");
  if (s.dutch_roll_reason.empty()) {
    s.dutch_roll_reason =
        mode_unsupported(m.dutch_roll_natural_frequency, "Dutch-roll natural frequency");
  }
  s.roll_reason = mode_unsupported(m.roll_mode_time_constant, "roll-mode time constant");
  s.spiral_reason = mode_unsupported(m.spiral_root, "spiral root");
  s.dutch_roll = s.dutch_roll_reason.empty();
  s.roll = s.roll_reason.empty();
  s.spiral = s.spiral_reason.empty();
  return s;
}

modal::ModalAnalysis fitted_modal_analysis(const fl::EquivalentSystemSummary& fit) {
  modal::ModalAnalysis out;
  if (fit.model.A.size() == 0 || !fit.model.A.allFinite()) return out;
  try {
    out = modal::analyze_modes(fit.model);
  } catch (const std::invalid_argument&) {
    return {};
  }
  // The fit's own labels (equivalent_system.hpp "Modes"): the eigenvalue nearest each of its
  // mode values.
  out.dutch_roll.reset();
  out.roll.reset();
  out.spiral.reset();
  out.heading.reset();
  const auto& fm = fit.modes;
  auto nearest = [&](bool oscillatory, std::complex<double> target) -> std::optional<std::size_t> {
    std::optional<std::size_t> best;
    double dist = INFINITY;
    for (std::size_t i = 0; i < out.modes.size(); ++i) {
      if (out.modes[i].oscillatory != oscillatory) continue;
      const double d = std::abs(out.modes[i].eigenvalue() - target);
      if (d < dist) {
        dist = d;
        best = i;
      }
    }
    return best;
  };
  if (fm.dutch_roll_damping_ratio.present && fm.dutch_roll_natural_frequency.present) {
    const double z = fm.dutch_roll_damping_ratio.value, w = fm.dutch_roll_natural_frequency.value;
    out.dutch_roll = nearest(true, {-z * w, w * std::sqrt(std::max(0.0, 1.0 - z * z))});
  }
  if (fm.roll_mode_time_constant.present && fm.roll_mode_time_constant.value != 0.0) {
    out.roll = nearest(false, {-1.0 / fm.roll_mode_time_constant.value, 0.0});
  }
  if (fm.spiral_root.present) out.spiral = nearest(false, {fm.spiral_root.value, 0.0});
  if (out.spiral && out.roll && *out.spiral == *out.roll) out.spiral.reset();
  for (std::size_t i = 0; i < out.modes.size(); ++i) {
    auto& k = out.modes[i].kind;
    if (out.dutch_roll && i == *out.dutch_roll) {
      k = modal::ModeKind::dutch_roll;
    } else if (out.roll && i == *out.roll) {
      k = modal::ModeKind::roll;
    } else if (out.spiral && i == *out.spiral) {
      k = modal::ModeKind::spiral;
    } else if (k == modal::ModeKind::dutch_roll || k == modal::ModeKind::roll ||
               k == modal::ModeKind::spiral) {
      k = out.modes[i].oscillatory ? modal::ModeKind::coupled_oscillatory
                                   : modal::ModeKind::unidentified;
    }
  }
  return out;
}

std::string_view cross_check_mode(std::string_view metric) {
  namespace id = mm::metric;
  if (metric == id::dutch_roll_damping_ratio || metric == id::dutch_roll_natural_frequency ||
      metric == id::dutch_roll_damping_frequency_product || metric == id::dutch_roll_period ||
      metric == id::sideslip_phase || metric == id::roll_rate_sideslip_phase) {
    return "dutch_roll";
  }
  if (metric == id::roll_mode_time_constant) return "roll";
  if (metric == id::spiral_time_to_double || metric == id::spiral_time_to_half) return "spiral";
  return {};
}

std::vector<CrossCheck> cross_check_readings_against_fit(
    const Trace& trace, const ManeuverSpec& spec, const ManeuverTiming& timing,
    const std::vector<mm::Measurement>& readings, const fl::EquivalentSystemSummary& fit,
    std::string_view fitted_maneuver_id) {
  namespace id = mm::metric;
  const auto modes = fitted_modal_analysis(fit);
  std::vector<CrossCheck> out = cross_check_readings(trace, spec, timing, {}, readings, modes);
  const FitSupport support = fit_support(fit);
  const std::string counterpart = fmt::format("equivalent system fitted to {}", fitted_maneuver_id);
  const std::string validity = "valid";
  const auto& fm = fit.modes;
  const double z = fm.dutch_roll_damping_ratio.value, w = fm.dutch_roll_natural_frequency.value;
  const double sz = larger_error(fm.dutch_roll_damping_ratio);
  const double sw = larger_error(fm.dutch_roll_natural_frequency);
  const double lam = fm.spiral_root.value, slam = larger_error(fm.spiral_root);
  auto sigma_of = [&](std::string_view metric, double value) {
    if (metric == id::dutch_roll_damping_ratio) return sz;
    if (metric == id::dutch_roll_natural_frequency) return sw;
    if (metric == id::dutch_roll_damping_frequency_product) return std::hypot(w * sz, z * sw);
    if (metric == id::dutch_roll_period) {
      const double rel_z = z != 0.0 ? z * z / (1.0 - z * z) * sz / std::abs(z) : 0.0;
      return std::abs(value) * std::hypot(sw / w, rel_z);
    }
    if (metric == id::roll_mode_time_constant) return larger_error(fm.roll_mode_time_constant);
    if (metric == id::spiral_time_to_double || metric == id::spiral_time_to_half) {
      return std::isfinite(value) ? std::abs(value) * slam / std::abs(lam)
                                  : std::numeric_limits<double>::quiet_NaN();
    }
    return std::numeric_limits<double>::quiet_NaN();  // phases: the stated tolerance alone
  };
  for (auto& c : out) {
    c.counterpart = counterpart;
    c.counterpart_validity = validity;
    // the checks above speak of "the model": here it is the fitted system
    for (std::size_t at = c.note.find("the model"); at != std::string::npos;
         at = c.note.find("the model", at)) {
      c.note.replace(at, 9, "the fitted system");
      at += 17;
    }
    const std::string_view mode = cross_check_mode(c.metric);
    const bool supported = mode == "dutch_roll" ? support.dutch_roll
                           : mode == "roll"     ? support.roll
                           : mode == "spiral"   ? support.spiral
                                                : false;
    const std::string& why = mode == "dutch_roll" ? support.dutch_roll_reason
                             : mode == "roll"     ? support.roll_reason
                                                  : support.spiral_reason;
    c.counterpart_standard_error = sigma_of(c.metric, c.model);
    const std::string mode_words = mode == "dutch_roll" ? "Dutch roll"
                                   : mode == "roll"     ? "roll mode"
                                                        : "spiral";
    if (!fit.valid) {
      c.counterpart_validity = supported
                                   ? fmt::format("supports the {} (flags of the whole fit: {})",
                                                 mode_words, flag_codes(fit))
                                   : fmt::format("not valid for the {}: {}", mode_words, why);
    }
    if (!supported) {
      c.outcome = CrossCheckOutcome::not_comparable;
      c.note = "the fit does not support this comparison: " + why +
               (c.note.empty() ? std::string() : "; " + c.note);
      continue;
    }
    const double s2 = 2.0 * c.counterpart_standard_error;
    if (std::isfinite(s2) && s2 > 0.0) {
      c.tolerance += fmt::format(", or 2 sigma of the fit ({:.3g})", s2);
      if (c.outcome == CrossCheckOutcome::disagree && std::isfinite(c.reading) &&
          std::isfinite(c.model_low) && std::isfinite(c.model_high) &&
          c.reading >= c.model_low - s2 && c.reading <= c.model_high + s2) {
        c.outcome = CrossCheckOutcome::agree;
        c.note += (c.note.empty() ? "" : "; ") + std::string("within 2 sigma of the fitted value");
      }
    }
  }
  return out;
}

}  // namespace fqcheck::evaluation
