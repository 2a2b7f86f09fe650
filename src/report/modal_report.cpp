#include "fqcheck/report/modal_report.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>

namespace fqcheck::report {

ConfigurationModal analyze_configuration(const CaseFile& c, std::string_view condition,
                                         std::string_view configuration,
                                         const ParameterSet& overrides) {
  ConfigurationModal r;
  r.condition = std::string(condition);
  r.configuration = std::string(configuration);
  const auto ss = build_system(c, condition, configuration, overrides).linear();
  Eigen::EigenSolver<Eigen::MatrixXd> es(ss.A, false);
  for (auto l : es.eigenvalues()) r.eigenvalues.push_back(l);
  std::sort(r.eigenvalues.begin(), r.eigenvalues.end(), [](auto a, auto b) {
    return std::abs(a) < std::abs(b) || (std::abs(a) == std::abs(b) && a.imag() > b.imag());
  });
  r.analysis = modal::analyze_modes(ss);
  modal::TransferFunctionOptions o;
  o.cancel_common_origin_roots = true;
  for (const char* in : {"delta_a_pilot", "delta_r_pilot"}) {
    for (const char* out : {"beta", "phi", "r", "ay"}) {
      r.numerators.push_back(modal::transfer_function(ss, in, out, o));
    }
  }
  return r;
}

namespace {
std::string opt(const std::optional<double>& v, const char* f = "{:.4g}") {
  return v ? fmt::format(fmt::runtime(f), *v) : std::string("-");
}
std::string complex_text(std::complex<double> z) {
  if (z.imag() == 0.0) return fmt::format("{:.6g}", z.real());
  return fmt::format("{:.6g} {} j{:.6g}", z.real(), z.imag() < 0 ? "-" : "+", std::abs(z.imag()));
}
nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

std::string format_modal_table(const std::vector<ConfigurationModal>& results) {
  std::string out;
  for (const auto& r : results) {
    out += fmt::format("== {} / {}\n", r.condition, r.configuration);
    out += fmt::format("  {:<26} {:>22} {:>9} {:>10} {:>10} {:>10} {:>10}\n", "mode",
                       "eigenvalue (1/s)", "zeta", "omega_n (rad/s)", "tau (s)", "T_1/2 (s)",
                       "T_2 (s)");
    for (const auto& m : r.analysis.modes) {
      const auto ev = m.oscillatory ? fmt::format("{:.5g} +- j{:.5g}", m.real_part_per_s,
                                                  m.imaginary_part_rad_s)
                                    : fmt::format("{:.5g}", m.real_part_per_s);
      out += fmt::format("  {:<26} {:>22} {:>9} {:>10} {:>10} {:>10} {:>10}\n",
                         modal::mode_kind_name(m.kind), ev, opt(m.damping_ratio),
                         fmt::format("{:.4g}", m.natural_frequency_rad_s), opt(m.time_constant_s),
                         opt(m.time_to_half_s), opt(m.time_to_double_s));
    }
    if (const auto* dr = modal::find_mode(r.analysis, modal::ModeKind::dutch_roll)) {
      out += fmt::format("  Dutch roll |phi/beta| = {}, omega_n^2 |phi/beta| = {} (rad/s)^2\n",
                         opt(dr->phi_to_beta_ratio), opt(dr->omega_n_squared_phi_to_beta_rad2_s2));
    }
    out += "  numerators (gain x prod(s - zero), pilot input; common root s = 0 cancelled):\n";
    for (const auto& tf : r.numerators) {
      std::string zeros;
      for (auto z : tf.zeros) {
        if (z.imag() < 0) continue;
        zeros += (zeros.empty() ? "" : ", ") + complex_text(z) + (z.imag() > 0 ? " (pair)" : "");
      }
      out += fmt::format("    {:>3}/{:<13} gain {:>12.6g}  zeros: {}\n", tf.output, tf.input,
                         tf.high_frequency_gain, tf.identically_zero ? "(no path)" : zeros);
    }
    for (const auto& n : r.analysis.notes) out += "  note: " + n + "\n";
    out += "\n";
  }
  return out;
}

nlohmann::json modal_to_json(const CaseFile& c, const std::vector<ConfigurationModal>& results) {
  nlohmann::json root;
  root["schema"] = "fqcheck-modal/1";
  root["case"] = c.path;
  root["aircraft"] = c.aircraft_name;
  nlohmann::json conditions = nlohmann::json::object();
  for (const auto& r : results) {
    nlohmann::json cfg;
    nlohmann::json eig = nlohmann::json::array();
    for (auto l : r.eigenvalues) eig.push_back({{"re", l.real()}, {"im", l.imag()}});
    cfg["eigenvalues"] = eig;
    nlohmann::json modes = nlohmann::json::object();
    nlohmann::json others = nlohmann::json::array();
    for (std::size_t i = 0; i < r.analysis.modes.size(); ++i) {
      const auto& m = r.analysis.modes[i];
      nlohmann::json j;
      j["kind"] = std::string(modal::mode_kind_name(m.kind));
      j["re"] = m.real_part_per_s;
      j["im"] = m.imaginary_part_rad_s;
      j["natural_frequency_rad_s"] = m.natural_frequency_rad_s;
      j["damping_ratio"] = optional_json(m.damping_ratio);
      j["time_constant_s"] = optional_json(m.time_constant_s);
      if (m.time_to_half_s) j["time_to_half_s"] = *m.time_to_half_s;
      if (m.time_to_double_s) j["time_to_double_s"] = *m.time_to_double_s;
      if (m.period_s) j["period_s"] = *m.period_s;
      if (m.phi_to_beta_ratio) j["phi_to_beta_ratio"] = *m.phi_to_beta_ratio;
      if (m.omega_n_squared_phi_to_beta_rad2_s2) {
        j["omega_n_squared_phi_to_beta_rad2_s2"] = *m.omega_n_squared_phi_to_beta_rad2_s2;
      }
      j["airframe_participation"] = m.airframe_participation;
      const bool named = (r.analysis.dutch_roll && *r.analysis.dutch_roll == i) ||
                         (r.analysis.roll && *r.analysis.roll == i) ||
                         (r.analysis.spiral && *r.analysis.spiral == i) ||
                         (r.analysis.heading && *r.analysis.heading == i);
      if (named) {
        modes[std::string(modal::mode_kind_name(m.kind))] = j;
      } else {
        others.push_back(j);
      }
    }
    modes["other"] = others;
    cfg["modes"] = modes;
    nlohmann::json nums = nlohmann::json::array();
    for (const auto& tf : r.numerators) {
      nlohmann::json z = nlohmann::json::array();
      for (auto x : tf.zeros) z.push_back({{"re", x.real()}, {"im", x.imag()}});
      nums.push_back({{"output", tf.output},
                      {"input", tf.input},
                      {"output_unit", tf.output_unit},
                      {"input_unit", tf.input_unit},
                      {"high_frequency_gain", tf.high_frequency_gain},
                      {"relative_degree", tf.relative_degree},
                      {"cancelled_origin_roots", tf.cancelled_origin_factors},
                      {"zeros", z}});
    }
    cfg["numerators"] = nums;
    cfg["notes"] = r.analysis.notes;
    conditions[r.condition]["configurations"][r.configuration] = cfg;
  }
  root["conditions"] = conditions;
  return root;
}

}  // namespace fqcheck::report
