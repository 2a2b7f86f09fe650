#include "fqcheck/measure/dutch_roll.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "detail.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/measure/noise.hpp"

namespace fqcheck::measure {

double damping_ratio_from_transient_peak_ratio(double tpr) {
  if (!(tpr > 0.0) || !std::isfinite(tpr)) return std::numeric_limits<double>::quiet_NaN();
  const double l = std::log(tpr);
  return -l / std::sqrt(pi * pi + l * l);
}

double transient_peak_ratio_from_damping_ratio(double zeta) {
  if (!(std::abs(zeta) < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  return std::exp(-pi * zeta / std::sqrt(1.0 - zeta * zeta));
}

namespace {

// The columns of the "peak pairs" provenance table (clean and noise-aware readings alike).
std::vector<std::string> peak_pair_columns(const std::string& unit) {
  return {"pair",          "extremum_1",
          "t1_s",          fmt::format("dx1_{}", unit),
          "t2_s",          fmt::format("dx2_{}", unit),
          "tpr",           "zeta",
          "period_s",      "half_period_estimate",
          "omega_n_rad_s", "zeta_omega_n_rad_s",
          "used"};
}

DutchRollResult all_fail_reason(const std::string& why, const Provenance& p) {
  auto f = [&](std::string_view id, const char* unit) {
    return Measurement::indeterminate(std::string(id), unit, why, p);
  };
  return {
      f(metric::dutch_roll_damping_ratio, "1"), f(metric::dutch_roll_natural_frequency, "rad/s"),
      f(metric::dutch_roll_damping_frequency_product, "rad/s"), f(metric::dutch_roll_period, "s")};
}
DutchRollResult all_fail(std::string_view code, std::string_view detail, const Provenance& p) {
  return all_fail_reason(make_reason(code, detail), p);
}

DutchRollResult measure_impl(const Trace& trace, const DutchRollOptions& o) {
  Provenance prov;
  prov.definition =
      "half-cycle transient peak ratio of successive extrema about the steady-state value: "
      "zeta = -ln(TPR)/sqrt(pi^2 + ln^2 TPR); T = time between successive same-sign "
      "extrema; omega_n = (2 pi/T)/sqrt(1 - zeta^2); least favourable (minimum) over all "
      "successive pairs";
  prov.source = "thesis Ch. III eqs 3-1, 3-2, Figs 16-17; MIL-F-8785C 3.3.1.1, 6.2.6";
  prov.channel = o.channel;
  detail::param(prov, "input_end_s", o.input_end_s);
  detail::param(prov, "min_peak_fraction", o.min_peak_fraction);
  if (std::isfinite(o.least_favourable_from_s))
    detail::param(prov, "least_favourable_from_s", o.least_favourable_from_s);
  detail::param(prov, "ripple_fraction", o.extrema.ripple_fraction);

  auto prep = prepare_signal(trace, o.channel, {Dimension::angle, Dimension::angular_rate}, 5);
  if (!prep) return all_fail_reason(prep.reason, prov);
  const Signal& s = *prep.signal;
  detail::param(prov, fmt::format("reference_level_{}", s.unit), o.reference_level_canonical_unit);
  if (!std::isfinite(o.input_end_s) || !std::isfinite(o.reference_level_canonical_unit) ||
      !(o.min_peak_fraction >= 0.0 && o.min_peak_fraction < 1.0) || std::isnan(o.record_end_s) ||
      std::isnan(o.least_favourable_from_s)) {
    return all_fail(reason::invalid_option,
                    "input_end_s and reference level must be finite, min_peak_fraction in [0,1)",
                    prov);
  }
  const double t_end = std::min(o.record_end_s, s.end_s());
  prov.window_start_s = o.input_end_s;
  prov.window_end_s = t_end;
  if (!(t_end > o.input_end_s)) {
    return all_fail(reason::window_outside_record,
                    fmt::format("nothing recorded after the input end {} s", o.input_end_s), prov);
  }
  auto ex = find_extrema(s, o.reference_level_canonical_unit, o.input_end_s, t_end, o.extrema);
  detail::param(prov, fmt::format("largest_excursion_{}", s.unit), ex.largest_excursion);
  detail::param(prov, fmt::format("hysteresis_{}", s.unit), ex.hysteresis);
  if (ex.extrema.empty()) {
    return all_fail(reason::no_oscillation,
                    "no peak or valley after the input end (monotonic or flat signal)", prov);
  }
  double emax = 0.0;
  for (const auto& e : ex.extrema) emax = std::max(emax, std::abs(e.deviation));
  const double threshold = o.min_peak_fraction * emax;
  detail::param(prov, fmt::format("smallest_peak_threshold_{}", s.unit), threshold);
  std::size_t first = 0;
  while (first < ex.extrema.size() && !(std::abs(ex.extrema[first].deviation) >= threshold &&
                                        ex.extrema[first].deviation != 0.0)) {
    ++first;
  }
  std::size_t last = first;  // inclusive end of the run
  while (last + 1 < ex.extrema.size()) {
    const auto& a = ex.extrema[last];
    const auto& b = ex.extrema[last + 1];
    if (std::abs(b.deviation) < threshold) {
      prov.notes.push_back(fmt::format(
          "stopped at extremum No. {} (t = {:.4g} s): |dX| below the smallest-peak threshold",
          last + 2, b.time_s));
      break;
    }
    if (!(a.deviation * b.deviation < 0.0)) {
      prov.notes.push_back(fmt::format(
          "stopped at extremum No. {} (t = {:.4g} s): on the same side of the reference as its "
          "predecessor",
          last + 2, b.time_s));
      break;
    }
    ++last;
  }
  for (std::size_t k = 0; k < ex.extrema.size(); ++k) {
    const auto& e = ex.extrema[k];
    detail::point(prov, fmt::format("{} {}", extremum_kind_name(e.kind), k + 1), e.time_s, e.value,
                  s.channel);
  }
  if (first >= ex.extrema.size() || last == first) {
    return all_fail(reason::too_few_extrema,
                    fmt::format("{} usable extremum(s) after the input end, 2 needed",
                                first >= ex.extrema.size() ? 0 : 1),
                    prov);
  }
  for (std::size_t k = first; k <= last; ++k) {
    if (ex.extrema[k].clipped) {
      return all_fail(reason::clipped,
                      fmt::format("extremum No. {} at t = {:.4g} s is flat-topped", k + 1,
                                  ex.extrema[k].time_s),
                      prov);
    }
    if (!ex.extrema[k].confirmed) {
      prov.notes.push_back(
          fmt::format("extremum No. {} (t = {:.4g} s) is the last one: no reversal of the ripple "
                      "threshold follows it",
                      k + 1, ex.extrema[k].time_s));
    }
  }
  if (first > 0) {
    prov.notes.push_back(fmt::format(
        "extrema No. 1..{} below the smallest-peak threshold skipped (growing oscillation)",
        first));
  }

  ProvenanceTable table;
  table.name = "peak pairs";
  table.columns = peak_pair_columns(s.unit);
  bool any_half = false;
  const bool swings = o.amplitude == TprAmplitude::peak_to_peak_swing;
  if (swings && last - first < 2) {
    return all_fail(reason::too_few_extrema,
                    "peak-to-peak swings need 3 usable extrema after the input end", prov);
  }
  prov.notes.push_back(swings
                           ? "TPR from successive peak-to-peak swings S_(i+1)/S_i"
                           : "TPR from deviations about the reference |dX_(i+1)|/|dX_i| (eq 3-1)");
  const std::size_t pair_end = swings ? last - 1 : last;
  bool any_late = false;
  for (std::size_t i = first; i < pair_end; ++i) {
    any_late = any_late || ex.extrema[i].time_s >= o.least_favourable_from_s;
  }
  for (std::size_t i = first; i < pair_end; ++i) {
    const auto& a = ex.extrema[i];
    const auto& b = ex.extrema[i + 1];
    const double tpr =
        swings ? std::abs(ex.extrema[i + 2].value - b.value) / std::abs(b.value - a.value)
               : std::abs(b.deviation) / std::abs(a.deviation);
    const double zeta = damping_ratio_from_transient_peak_ratio(tpr);
    const bool half = i + 2 > last;
    const double period = half ? 2.0 * (b.time_s - a.time_s) : ex.extrema[i + 2].time_s - a.time_s;
    any_half = any_half || half;
    const double omega = (2.0 * pi / period) / std::sqrt(1.0 - zeta * zeta);
    const double prod = zeta * omega;
    const bool used = !any_late || a.time_s >= o.least_favourable_from_s;
    const double pair = static_cast<double>(table.rows.size() + 1);
    table.rows.push_back({pair, static_cast<double>(i + 1), a.time_s, a.deviation, b.time_s,
                          b.deviation, tpr, zeta, period, half ? 1.0 : 0.0, omega, prod,
                          used ? 1.0 : 0.0});
  }
  std::size_t i_zeta = 0, i_omega = 0, i_prod = 0;
  double min_zeta = INFINITY, min_omega = INFINITY, min_prod = INFINITY;
  std::size_t skipped = 0;
  for (std::size_t row = 0; row < table.rows.size(); ++row) {
    const auto& r = table.rows[row];
    if (r[12] == 0.0) {
      ++skipped;
      continue;
    }
    if (r[7] < min_zeta) min_zeta = r[7], i_zeta = row;
    if (r[10] < min_omega) min_omega = r[10], i_omega = row;
    if (r[11] < min_prod) min_prod = r[11], i_prod = row;
  }
  if (skipped > 0) {
    prov.notes.push_back(fmt::format(
        "{} pair(s) starting before {:.4g} s listed but not used for the least favourable "
        "values (roll-subsidence contamination)",
        skipped, o.least_favourable_from_s));
  } else if (std::isfinite(o.least_favourable_from_s) && !any_late) {
    prov.notes.push_back(fmt::format("no pair starts at or after {:.4g} s: every pair used",
                                     o.least_favourable_from_s));
  }
  const std::size_t npairs = table.rows.size();
  prov.tables.push_back(table);
  detail::param(prov, "pairs", static_cast<double>(npairs));
  detail::param(prov, "first_pair_zeta", table.rows.front()[7]);
  detail::param(prov, "first_pair_omega_n_rad_s", table.rows.front()[10]);
  detail::param(prov, "product_of_minima_rad_s", min_zeta * min_omega);
  if (any_half) {
    prov.notes.push_back(
        "the last pair's period is a half-period estimate 2 (t2 - t1): no later same-sign "
        "extremum is usable");
  }
  if (min_zeta < 0.0) prov.notes.push_back("growing oscillation (TPR > 1): negative damping");
  prov.notes.push_back(
      fmt::format("least favourable values from pair {} (zeta), pair {} (omega_n, period), pair {} "
                  "(zeta omega_n) of {}",
                  i_zeta + 1, i_omega + 1, i_prod + 1, npairs));

  DutchRollResult r;
  r.damping_ratio =
      Measurement::measured(std::string(metric::dutch_roll_damping_ratio), min_zeta, "1", prov);
  r.natural_frequency = Measurement::measured(std::string(metric::dutch_roll_natural_frequency),
                                              min_omega, "rad/s", prov);
  r.damping_frequency_product = Measurement::measured(
      std::string(metric::dutch_roll_damping_frequency_product), min_prod, "rad/s", prov);
  r.period = Measurement::measured(std::string(metric::dutch_roll_period), table.rows[i_omega][8],
                                   "s", prov);
  return r;
}

// Student's t, two-sided 95 % (97.5 % quantile), for dof >= 1; at least 2.
double coverage_factor_for(std::size_t dof) {
  static constexpr double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
                                 2.306,  2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
                                 2.131,  2.120, 2.110, 2.101, 2.093, 2.086};
  if (dof == 0) return 2.0;
  if (dof <= 20) return std::max(2.0, t[dof - 1]);
  return 2.0;
}

struct FitExtremum {
  ExtremumKind kind = ExtremumKind::peak;
  double time_s = 0.0, value = 0.0;
  double sigma_value = 0.0, sigma_time = 0.0;
  double sign = 1.0;  // +1 peak, -1 valley
  bool refined = false, clipped = false;
  double half_swing = 0.0, snr = 0.0;
  double curvature = NAN;  // second derivative at the extremum (local fit)
};

struct FitSummary {
  double estimate = NAN, standard_uncertainty = NAN, chi2 = 0.0, birge = 1.0;
  std::size_t dof = 0;
  double coverage = 2.0;
  bool ok = false;
};

// Weighted least squares of the extremum values: X_k = P(tau_k) + s_k A exp(-lambda dt_k),
// P of degree `degree` (or the fixed `reference` for degree < 0), Levenberg-Marquardt.
FitSummary fit_decay_rate(const std::vector<FitExtremum>& e, int degree, double reference,
                          double reference_sigma, std::vector<double>& trend_out) {
  FitSummary f;
  const std::size_t n = e.size();
  const double t1 = e.front().time_s, tn = e.back().time_s;
  const double mid = 0.5 * (t1 + tn), half = std::max(0.5 * (tn - t1), 1e-9);
  trend_out.assign(n, reference);
  if (degree < 0) {  // two extrema about a known reference: eq 3-1
    const double a1 = e[0].sign * (e[0].value - reference);
    const double a2 = e[1].sign * (e[1].value - reference);
    if (!(a1 > 0.0 && a2 > 0.0)) return f;
    const double dt = e[1].time_s - e[0].time_s;
    if (!(dt > 0.0)) return f;
    f.estimate = std::log(a1 / a2) / dt;
    const double d1 = 1.0 / a1, d2 = -1.0 / a2;  // d lambda dt / d|dX|
    const double dref = -e[0].sign / a1 + e[1].sign / a2;
    f.standard_uncertainty =
        std::sqrt(std::pow(d1 * e[0].sigma_value, 2) + std::pow(d2 * e[1].sigma_value, 2) +
                  std::pow(dref * reference_sigma, 2)) /
        dt;
    f.ok = std::isfinite(f.estimate) && std::isfinite(f.standard_uncertainty);
    return f;
  }
  const int np = degree + 3;  // poly coefficients, A, lambda
  if (static_cast<int>(n) < np) return f;
  // start: offset = mean, log-linear regression of the deviations
  double mean = 0.0;
  for (const auto& x : e) mean += x.value;
  mean /= static_cast<double>(n);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t m = 0;
  for (const auto& x : e) {
    const double a = x.sign * (x.value - mean);
    if (!(a > 0.0)) continue;
    const double tt = x.time_s - t1, y = std::log(a);
    sx += tt, sy += y, sxx += tt * tt, sxy += tt * y, ++m;
  }
  double lambda = 0.0, amp = 0.0;
  if (m >= 2 && sxx * static_cast<double>(m) - sx * sx > 0.0) {
    const double slope =
        (static_cast<double>(m) * sxy - sx * sy) / (static_cast<double>(m) * sxx - sx * sx);
    lambda = -slope;
    amp = std::exp((sy - slope * sx) / static_cast<double>(m));
  } else {
    amp = std::abs(e.front().value - mean);
  }
  Eigen::VectorXd p = Eigen::VectorXd::Zero(np);
  p[0] = mean;
  p[degree + 1] = amp;
  p[degree + 2] = lambda;
  auto residuals = [&](const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd* jac) {
    r.resize(static_cast<Eigen::Index>(n));
    if (jac) jac->resize(static_cast<Eigen::Index>(n), np);
    for (std::size_t k = 0; k < n; ++k) {
      const double tau = (e[k].time_s - mid) / half, dt = e[k].time_s - t1;
      const double w = 1.0 / e[k].sigma_value;
      double model = 0.0, tp = 1.0;
      for (int j = 0; j <= degree; ++j) {
        model += q[j] * tp;
        if (jac) (*jac)(static_cast<Eigen::Index>(k), j) = tp * w;
        tp *= tau;
      }
      const double ex = std::exp(-q[degree + 2] * dt);
      model += e[k].sign * q[degree + 1] * ex;
      if (jac) {
        (*jac)(static_cast<Eigen::Index>(k), degree + 1) = e[k].sign * ex * w;
        (*jac)(static_cast<Eigen::Index>(k), degree + 2) = -e[k].sign * q[degree + 1] * dt * ex * w;
      }
      r[static_cast<Eigen::Index>(k)] = (e[k].value - model) * w;
    }
  };
  Eigen::VectorXd r;
  Eigen::MatrixXd jac;
  residuals(p, r, &jac);
  double cost = r.squaredNorm(), mu = 1e-3;
  for (int it = 0; it < 100; ++it) {
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd g = jac.transpose() * r;
    Eigen::MatrixXd a = jtj;
    for (int j = 0; j < np; ++j) a(j, j) += mu * std::max(jtj(j, j), 1e-300);
    const Eigen::VectorXd step = a.ldlt().solve(g);
    const Eigen::VectorXd trial = p + step;
    Eigen::VectorXd rt;
    residuals(trial, rt, nullptr);
    const double ct = rt.squaredNorm();
    if (std::isfinite(ct) && ct <= cost) {
      const bool small = step.norm() <= 1e-12 * (1.0 + p.norm()) || cost - ct <= 1e-14 * cost;
      p = trial;
      cost = ct;
      residuals(p, r, &jac);
      mu = std::max(mu / 3.0, 1e-12);
      if (small) break;
    } else {
      mu *= 4.0;
      if (mu > 1e12) break;
    }
  }
  const Eigen::MatrixXd jtj = jac.transpose() * jac;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(jtj);
  if (!lu.isInvertible() || !(p[degree + 1] > 0.0)) return f;
  const Eigen::MatrixXd cov = lu.inverse();
  f.estimate = p[degree + 2];
  f.chi2 = cost;
  f.dof = n - static_cast<std::size_t>(np);
  f.birge = f.dof > 0 ? std::sqrt(cost / static_cast<double>(f.dof)) : 1.0;
  const double scale = std::max(1.0, f.birge);
  f.coverage = f.birge > 1.0 ? coverage_factor_for(f.dof) : 2.0;
  f.standard_uncertainty = std::sqrt(std::max(cov(degree + 2, degree + 2), 0.0)) * scale;
  for (std::size_t k = 0; k < n; ++k) {
    const double tau = (e[k].time_s - mid) / half;
    double tp = 1.0, v = 0.0;
    for (int j = 0; j <= degree; ++j) v += p[j] * tp, tp *= tau;
    trend_out[k] = v;
  }
  f.ok = std::isfinite(f.estimate) && std::isfinite(f.standard_uncertainty);
  return f;
}

// Weighted least squares of the extremum times: t_k = tau + (k-1) T/2 + s_k delta.
FitSummary fit_period(const std::vector<FitExtremum>& e) {
  FitSummary f;
  const std::size_t n = e.size();
  if (n == 2) {
    f.estimate = 2.0 * (e[1].time_s - e[0].time_s);
    f.standard_uncertainty = 2.0 * std::hypot(e[0].sigma_time, e[1].sigma_time);
    f.ok = f.estimate > 0.0;
    return f;
  }
  Eigen::MatrixXd a(static_cast<Eigen::Index>(n), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const double w = 1.0 / e[k].sigma_time;
    const auto i = static_cast<Eigen::Index>(k);
    a(i, 0) = w;
    a(i, 1) = 0.5 * static_cast<double>(k) * w;
    a(i, 2) = e[k].sign * w;
    b[i] = e[k].time_s * w;
  }
  const Eigen::MatrixXd ata = a.transpose() * a;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(ata);
  if (!lu.isInvertible()) return f;
  const Eigen::MatrixXd cov = lu.inverse();
  const Eigen::VectorXd x = cov * (a.transpose() * b);
  const double chi2 = (a * x - b).squaredNorm();
  f.estimate = x[1];
  f.chi2 = chi2;
  f.dof = n - 3;
  f.birge = f.dof > 0 ? std::sqrt(chi2 / static_cast<double>(f.dof)) : 1.0;
  f.coverage = f.birge > 1.0 ? coverage_factor_for(f.dof) : 2.0;
  f.standard_uncertainty = std::sqrt(std::max(cov(1, 1), 0.0)) * std::max(1.0, f.birge);
  f.ok = f.estimate > 0.0 && std::isfinite(f.standard_uncertainty);
  return f;
}

DutchRollResult measure_noise_aware(const Trace& trace, const DutchRollOptions& o) {
  Provenance prov;
  prov.definition =
      "noise-aware reading of the free oscillation (recorded data): extrema located by local "
      "least-squares parabolas; decay rate lambda = zeta omega_n from a weighted least-squares "
      "fit X_k = P(t_k) +- A exp(-lambda t_k) of every extremum standing min_peak_snr sigma "
      "above the noise (P: trim and drift); T from the extremum times; omega_n = "
      "sqrt(lambda^2 + (2 pi/T)^2), zeta = lambda/omega_n; value +- expanded uncertainty";
  prov.source = "thesis Ch. III eqs 3-1, 3-2, Figs 16-17; MIL-F-8785C 3.3.1.1, 6.2.6";
  prov.channel = o.channel;
  detail::param(prov, "noise_aware", 1.0);
  detail::param(prov, "input_end_s", o.input_end_s);
  detail::param(prov, "min_peak_snr", o.min_peak_snr);
  if (std::isfinite(o.least_favourable_from_s))
    detail::param(prov, "least_favourable_from_s", o.least_favourable_from_s);

  auto prep = prepare_signal(trace, o.channel, {Dimension::angle, Dimension::angular_rate}, 5);
  if (!prep) return all_fail_reason(prep.reason, prov);
  const Signal& s = *prep.signal;
  if (!std::isfinite(o.input_end_s) || !std::isfinite(o.reference_level_canonical_unit) ||
      !(o.min_peak_snr > 0.0) || std::isnan(o.record_end_s) ||
      std::isnan(o.least_favourable_from_s)) {
    return all_fail(reason::invalid_option,
                    "input_end_s and reference level must be finite, min_peak_snr > 0", prov);
  }
  const double t_end = std::min(o.record_end_s, s.end_s());
  prov.window_start_s = o.input_end_s;
  prov.window_end_s = t_end;
  if (!(t_end > o.input_end_s)) {
    return all_fail(reason::window_outside_record,
                    fmt::format("nothing recorded after the input end {} s", o.input_end_s), prov);
  }
  const auto resp = samples_in(s, o.input_end_s, t_end);
  if (!resp || resp->count() < 8) {
    return all_fail(reason::too_few_samples, "fewer than 8 samples after the input end", prov);
  }
  double vmin = INFINITY, vmax = -INFINITY;
  for (std::size_t i = resp->first; i <= resp->last; ++i) {
    vmin = std::min(vmin, s.values[i]);
    vmax = std::max(vmax, s.values[i]);
  }
  const double half_range = 0.5 * (vmax - vmin);
  const double trim_to = std::isfinite(o.trim_end_s) ? std::min(o.trim_end_s, o.input_end_s)
                                                     : -std::numeric_limits<double>::infinity();
  const NoiseEstimate nz = estimate_noise(s, s.start_s(), trim_to, o.input_end_s, t_end);
  const double sigma = std::max(nz.sample_sigma(), 1e-6 * half_range);
  const double rho = nz.correlation(), inflation = (1.0 + rho) / (1.0 - rho);
  detail::param(prov, fmt::format("sensor_noise_sigma_{}", s.unit), nz.white_sigma);
  prov.notes.push_back("sensor noise from the " + nz.white_source);
  if (nz.has_trim()) {
    detail::param(prov, "trim_samples", static_cast<double>(nz.trim_samples));
    detail::param(prov, fmt::format("trim_sigma_{}", s.unit), nz.trim_sigma);
    detail::param(prov, "trim_lag1_correlation", nz.trim_lag1_correlation);
    detail::param(prov, fmt::format("trim_mean_{}", s.unit), nz.trim_mean);
  } else {
    prov.notes.push_back("no trim segment before the input: noise assumed white");
  }
  detail::param(prov, fmt::format("noise_sigma_{}", s.unit), sigma);
  const double reference = nz.has_trim() ? nz.trim_mean : o.reference_level_canonical_unit;

  // 2. period estimate from the large extrema
  ExtremumOptions coarse;
  coarse.hysteresis_canonical_unit = std::max(8.0 * sigma, 0.25 * half_range);
  const auto ex1 = find_extrema(s, reference, o.input_end_s, t_end, coarse);
  if (ex1.extrema.size() < 2) {
    return all_fail(reason::too_few_extrema,
                    fmt::format("{} extremum(s) with a swing of {:.3g} {} (8 sigma or a quarter "
                                "of the half range) after the input end, 2 needed",
                                ex1.extrema.size(), coarse.hysteresis_canonical_unit, s.unit),
                    prov);
  }
  // confirmed extrema only: a running extremum at the end of a drifting record is not one
  std::vector<double> spacing;
  for (std::size_t k = 1; k < ex1.extrema.size() && spacing.size() < 6; ++k) {
    if (ex1.extrema[k].confirmed && ex1.extrema[k - 1].confirmed)
      spacing.push_back(ex1.extrema[k].time_s - ex1.extrema[k - 1].time_s);
  }
  if (spacing.empty()) {
    return all_fail(reason::too_few_extrema,
                    "no two successive confirmed extrema (a reversal of 8 sigma or a quarter of "
                    "the half range follows each) after the input end",
                    prov);
  }
  std::sort(spacing.begin(), spacing.end());
  const double period_guess = 2.0 * spacing[(spacing.size() - 1) / 2];  // lower median
  detail::param(prov, "period_estimate_s", period_guess);

  // 3. detection on a moving average, location by local fits
  const double dt = (s.end_s() - s.start_s()) / static_cast<double>(s.size() - 1);
  ExtremumOptions fine;
  fine.smoothing_half_width_s = period_guess / 12.0;
  const double averaged = 2.0 * std::floor(fine.smoothing_half_width_s / dt) + 1.0;
  const double sigma_smooth = sigma * std::sqrt(std::min(1.0, inflation / averaged));
  fine.hysteresis_canonical_unit = std::max(6.0 * sigma_smooth, 0.01 * half_range);
  detail::param(prov, fmt::format("hysteresis_{}", s.unit), fine.hysteresis_canonical_unit);
  detail::param(prov, "smoothing_half_width_s", fine.smoothing_half_width_s);
  const double fit_half_width = period_guess / 8.0;
  detail::param(prov, "peak_fit_half_width_s", fit_half_width);
  const auto ex2 = find_extrema(s, reference, o.input_end_s, t_end, fine);
  std::vector<FitExtremum> all;
  for (const auto& e : ex2.extrema) {
    if (!e.confirmed) {
      prov.notes.push_back(fmt::format(
          "the last {} (t = {:.4g} s) is not followed by a reversal of the hysteresis: not used",
          extremum_kind_name(e.kind), e.time_s));
      continue;
    }
    FitExtremum x;
    x.kind = e.kind;
    x.sign = e.kind == ExtremumKind::peak ? 1.0 : -1.0;
    x.clipped = e.clipped;
    const auto fit =
        fit_extremum_locally(s, e.time_s, fit_half_width, e.kind, o.input_end_s, t_end);
    if (fit.ok) {
      x.refined = true;
      x.curvature = fit.curvature;
      x.time_s = fit.time_s;
      x.value = fit.value;
      x.sigma_value = nz.has_trim() || nz.white_sigma > 0.0
                          ? std::max(nz.coefficient_sigma(fit.value_variance_factor),
                                     sigma * std::sqrt(std::min(1.0, fit.value_variance_factor)))
                          : sigma;
      x.sigma_time =
          std::min(sigma * std::sqrt(fit.time_variance_factor * inflation), period_guess / 8.0);
    } else {
      x.time_s = e.time_s;
      x.value = e.value;
      x.sigma_value = sigma;
      x.sigma_time = std::max(dt, fine.smoothing_half_width_s);
    }
    x.sigma_value = std::max(x.sigma_value, 1e-9 * half_range);
    x.sigma_time = std::max(x.sigma_time, 1e-9 * period_guess);
    all.push_back(x);
  }
  for (std::size_t k = 0; k < all.size(); ++k) {
    const double left = k > 0 ? std::abs(all[k].value - all[k - 1].value) : NAN;
    const double right = k + 1 < all.size() ? std::abs(all[k + 1].value - all[k].value) : NAN;
    all[k].half_swing = std::isnan(left)    ? 0.5 * right
                        : std::isnan(right) ? 0.5 * left
                                            : 0.25 * (left + right);
    // against the noise of the detection signal as well: noise alone makes swings of a few
    // sigma_s on the moving average, whatever the precision of a local fit
    all[k].snr = all[k].half_swing / std::max(all[k].sigma_value, sigma_smooth);
    // no local fit (the window start, a corner): not a located extremum
    if (!all[k].refined) all[k].snr = 0.0;
    detail::point(prov, fmt::format("{} {}", extremum_kind_name(all[k].kind), k + 1), all[k].time_s,
                  all[k].value, s.channel);
  }
  // 4. usable run
  std::size_t first = 0;
  while (first < all.size() && !(all[first].snr >= o.min_peak_snr)) ++first;
  std::size_t last = first;
  // successive extrema of a damped oscillation are half a period apart: a later "extremum"
  // far off that spacing is a drift or noise bump, not the next half cycle
  auto on_spacing = [&](std::size_t k) {
    const double gap = all[k].time_s - all[k - 1].time_s;
    return gap >= 0.65 * 0.5 * period_guess && gap <= 1.35 * 0.5 * period_guess;
  };
  while (last + 1 < all.size() && all[last + 1].snr >= o.min_peak_snr && on_spacing(last + 1))
    ++last;
  if (first < all.size() && last + 1 < all.size() && all[last + 1].snr >= o.min_peak_snr) {
    prov.notes.push_back(fmt::format(
        "stopped at extremum No. {} (t = {:.4g} s): {:.3g} s after its predecessor, not about "
        "half the period estimate {:.3g} s",
        last + 2, all[last + 1].time_s, all[last + 1].time_s - all[last].time_s, period_guess));
  } else if (first < all.size() && last + 1 < all.size()) {
    prov.notes.push_back(fmt::format(
        "stopped at extremum No. {} (t = {:.4g} s): its half-swing is {:.2g} sigma (< {:.3g})",
        last + 2, all[last + 1].time_s, all[last + 1].snr, o.min_peak_snr));
  }
  if (first > 0 && first < all.size()) {
    prov.notes.push_back(
        fmt::format("extrema No. 1..{} stand less than {:.3g} sigma above the noise: skipped",
                    first, o.min_peak_snr));
  }
  std::size_t from = first;
  if (first < all.size() && std::isfinite(o.least_favourable_from_s)) {
    std::size_t k = first;
    while (k <= last && all[k].time_s < o.least_favourable_from_s) ++k;
    if (k <= last && last - k + 1 >= 3) {
      from = k;
      if (k > first) {
        prov.notes.push_back(
            fmt::format("{} extremum(s) before {:.4g} s left out of the fits (roll-subsidence "
                        "contamination)",
                        k - first, o.least_favourable_from_s));
      }
    } else {
      prov.notes.push_back(fmt::format(
          "fewer than 3 usable extrema at or after {:.4g} s: every usable extremum used",
          o.least_favourable_from_s));
    }
  }
  ProvenanceTable ext_table;
  ext_table.name = "extrema";
  ext_table.columns = {"extremum",
                       "t_s",
                       fmt::format("value_{}", s.unit),
                       fmt::format("sigma_value_{}", s.unit),
                       "sigma_time_s",
                       fmt::format("half_swing_{}", s.unit),
                       "snr",
                       "locally_fitted",
                       "used"};
  for (std::size_t k = 0; k < all.size(); ++k) {
    const bool used = first < all.size() && k >= from && k <= last;
    ext_table.rows.push_back({static_cast<double>(k + 1), all[k].time_s, all[k].value,
                              all[k].sigma_value, all[k].sigma_time, all[k].half_swing, all[k].snr,
                              all[k].refined ? 1.0 : 0.0, used ? 1.0 : 0.0});
  }
  prov.tables.push_back(ext_table);
  if (first >= all.size() || last == first || last - from + 1 < 2) {
    return all_fail(
        reason::too_few_extrema,
        fmt::format("{} extremum(s) after the input end stand {:.3g} sigma above the "
                    "noise (sigma = {:.3g} {}), 2 needed",
                    first >= all.size() ? 0 : last - from + 1, o.min_peak_snr, sigma, s.unit),
        prov);
  }
  std::vector<FitExtremum> run(all.begin() + static_cast<std::ptrdiff_t>(from),
                               all.begin() + static_cast<std::ptrdiff_t>(last) + 1);
  for (std::size_t k = 0; k < run.size(); ++k) {
    if (run[k].clipped) {
      return all_fail(reason::clipped,
                      fmt::format("extremum No. {} at t = {:.4g} s is flat-topped", from + k + 1,
                                  run[k].time_s),
                      prov);
    }
  }
  const std::size_t n = run.size();
  // 5. decay rate. With 4 or fewer extrema the trend is not fitted: the trim line's slope is
  // taken out first (its uncertainty added), and with 2 the trim line is the reference.
  const int degree = n >= 9 ? 2 : n >= 5 ? 1 : n >= 3 ? 0 : -1;
  const bool trim_trend = degree <= 0 && nz.has_trim() && std::isfinite(nz.trim_slope_sigma);
  const double reference_sigma =
      nz.has_trim() ? nz.coefficient_sigma(1.0 / static_cast<double>(nz.trim_samples)) : sigma;
  auto detrended = [&](double slope) {
    auto e = run;
    if (trim_trend) {
      for (auto& x : e) x.value -= slope * (x.time_s - nz.trim_center_s);
    }
    return e;
  };
  std::vector<double> trend;
  auto decay = fit_decay_rate(detrended(trim_trend ? nz.trim_slope : 0.0), degree, reference,
                              reference_sigma, trend);
  if (!decay.ok) {
    return all_fail(reason::no_oscillation,
                    fmt::format("the {} usable extrema do not fit a damped oscillation about a "
                                "{} trend (alternate extrema not on opposite sides of it)",
                                n, degree < 0 ? "known" : "polynomial"),
                    prov);
  }
  if (trim_trend) {
    std::vector<double> unused;
    const auto up = fit_decay_rate(detrended(nz.trim_slope + nz.trim_slope_sigma), degree,
                                   reference, reference_sigma, unused);
    const auto down = fit_decay_rate(detrended(nz.trim_slope - nz.trim_slope_sigma), degree,
                                     reference, reference_sigma, unused);
    const double spread = up.ok && down.ok ? 0.5 * std::abs(up.estimate - down.estimate) : INFINITY;
    decay.standard_uncertainty = std::hypot(decay.standard_uncertainty, spread);
    for (std::size_t k = 0; k < n; ++k)
      trend[k] += nz.trim_slope * (run[k].time_s - nz.trim_center_s);
    detail::param(prov, "trim_slope_per_s", nz.trim_slope);
    prov.notes.push_back(fmt::format(
        "{} usable extrema: the drift is the trim line's slope {:.3g} {}/s (+- {:.2g}), its "
        "uncertainty included",
        n, nz.trim_slope, s.unit, nz.trim_slope_sigma));
  }
  // 6. period (two extrema: the times corrected for the trim line's slope d, t0 = t + d/x'')
  auto timed = run;
  if (n == 2 && nz.has_trim()) {
    for (auto& x : timed) {
      if (std::isfinite(x.curvature) && x.curvature != 0.0) x.time_s += nz.trim_slope / x.curvature;
    }
  }
  const auto period = fit_period(timed);
  if (!period.ok) {
    return all_fail(reason::no_oscillation, "the extremum times give no positive period", prov);
  }
  // 7. readings
  const double lambda = decay.estimate, big_t = period.estimate;
  const double omega_d = 2.0 * pi / big_t;
  const double omega_n = std::hypot(lambda, omega_d);
  const double zeta = lambda / omega_n;
  // 8. expanded uncertainties
  const double u_lambda = decay.coverage * decay.standard_uncertainty;
  const double u_period = period.coverage * period.standard_uncertainty;
  const double u_omega_d = omega_d * u_period / big_t;
  const double on3 = omega_n * omega_n * omega_n;
  const double u_zeta =
      std::hypot(omega_d * omega_d / on3 * u_lambda, lambda * omega_d / on3 * u_omega_d);
  const double u_omega_n = std::hypot(lambda / omega_n * u_lambda, omega_d / omega_n * u_omega_d);

  detail::param(prov, "extrema_used", static_cast<double>(n));
  detail::param(prov, "trend_degree", static_cast<double>(degree));
  detail::param(prov, "decay_fit_chi2", decay.chi2);
  detail::param(prov, "decay_fit_dof", static_cast<double>(decay.dof));
  detail::param(prov, "decay_fit_birge_ratio", decay.birge);
  detail::param(prov, "period_fit_dof", static_cast<double>(period.dof));
  detail::param(prov, "period_fit_birge_ratio", period.birge);
  detail::param(prov, "coverage_factor", std::max(decay.coverage, period.coverage));
  detail::param(prov, "decay_rate_1_s", lambda);
  detail::param(prov, "decay_rate_standard_uncertainty_1_s", decay.standard_uncertainty);
  detail::param(prov, "period_standard_uncertainty_s", period.standard_uncertainty);
  if (decay.birge > 1.0 || period.birge > 1.0) {
    prov.notes.push_back(fmt::format(
        "scatter beyond the noise (Birge ratio {:.3g} decay, {:.3g} period): uncertainties "
        "scaled by it, coverage factor Student's t (turbulence, a second mode, or a response "
        "that is not one damped sinusoid)",
        decay.birge, period.birge));
  }
  if (degree < 0) {
    prov.notes.push_back(
        fmt::format("two usable extrema: deviations about the {} {:.4g} {} (eq 3-1)",
                    nz.has_trim() ? "trim line, mean" : "reference", reference, s.unit));
  } else {
    prov.notes.push_back(
        fmt::format("trend of the extrema fitted as a polynomial of degree {}", degree));
  }
  if (n == 2) {
    prov.notes.push_back("period is a half-period estimate 2 (t2 - t1): two usable extrema");
  }
  if (decay.dof == 0 && period.dof == 0) {
    prov.notes.push_back("no degrees of freedom left: uncertainty from the noise estimate only");
  }
  if (lambda < 0.0) prov.notes.push_back("growing oscillation: negative damping");

  // The thesis's pair values for comparison (deviations about the fitted trend).
  ProvenanceTable pairs;
  pairs.name = "peak pairs";
  pairs.columns = peak_pair_columns(s.unit);
  double least_zeta = INFINITY;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double d1 = run[i].value - trend[i], d2 = run[i + 1].value - trend[i + 1];
    const double tpr = std::abs(d2) / std::abs(d1);
    const double z = damping_ratio_from_transient_peak_ratio(tpr);
    const bool half = i + 2 >= n;
    const double per =
        half ? 2.0 * (run[i + 1].time_s - run[i].time_s) : run[i + 2].time_s - run[i].time_s;
    const double w = (2.0 * pi / per) / std::sqrt(1.0 - z * z);
    if (std::isfinite(z)) least_zeta = std::min(least_zeta, z);
    pairs.rows.push_back({static_cast<double>(i + 1), static_cast<double>(from + i + 1),
                          run[i].time_s, d1, run[i + 1].time_s, d2, tpr, z, per, half ? 1.0 : 0.0,
                          w, z * w, 0.0});
  }
  prov.tables.push_back(pairs);
  if (std::isfinite(least_zeta)) detail::param(prov, "least_favourable_pair_zeta", least_zeta);

  DutchRollResult r;
  r.damping_ratio =
      Measurement::measured(std::string(metric::dutch_roll_damping_ratio), zeta, "1", prov);
  r.damping_ratio.uncertainty = u_zeta;
  r.natural_frequency = Measurement::measured(std::string(metric::dutch_roll_natural_frequency),
                                              omega_n, "rad/s", prov);
  r.natural_frequency.uncertainty = u_omega_n;
  r.damping_frequency_product = Measurement::measured(
      std::string(metric::dutch_roll_damping_frequency_product), lambda, "rad/s", prov);
  r.damping_frequency_product.uncertainty = u_lambda;
  r.period = Measurement::measured(std::string(metric::dutch_roll_period), big_t, "s", prov);
  r.period.uncertainty = u_period;
  return r;
}

}  // namespace

DutchRollResult measure_dutch_roll(const Trace& trace, const DutchRollOptions& options) {
  try {
    return options.noise_aware ? measure_noise_aware(trace, options) : measure_impl(trace, options);
  } catch (const std::exception& e) {
    return all_fail(reason::internal_error, e.what(), {});
  }
}

}  // namespace fqcheck::measure
