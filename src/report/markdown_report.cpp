#include "fqcheck/report/markdown_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>
#include <vector>

#include "fqcheck/io/atomic_file.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/report/json_results.hpp"
#include "fqcheck/report/verdict_counts.hpp"

namespace fqcheck::report {
namespace {

namespace id = measure::metric;
using evaluation::CaseResult;
using evaluation::ConditionResult;
using evaluation::ConfigurationResult;
using evaluation::ManeuverResult;

std::string num(double v, int digits = 3) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0.0) return "0";
  return fmt::format("{:.{}g}", v, digits);
}

// A unit after a number: none for dimensionless ("" or "1") values.
std::string unit_suffix(const std::string& unit) {
  return (unit.empty() || unit == "1") ? std::string() : " " + unit;
}

const measure::Measurement* find(const ManeuverResult& m, std::string_view metric) {
  for (const auto& x : m.measurements) {
    if (x.metric == metric) return &x;
  }
  return nullptr;
}

// A measured value, or "indet.(n)" with a footnote number for the reason. Footnotes are
// numbered by first use, one per distinct reason, and name the configurations and metrics
// they belong to (the maneuver is the cell's row).
class Cells {
 public:
  std::string value(const ConfigurationResult& cfg, const ManeuverResult* m,
                    std::string_view metric, int digits = 3) {
    if (!m) return "-";
    const auto* x = find(*m, metric);
    if (!x) return "-";
    if (x->ok()) {
      if (std::isinf(x->value)) return x->value > 0 ? "inf" : "-inf";
      if (x->has_uncertainty()) return num(x->value, digits) + " ± " + num(x->uncertainty, 2);
      return num(x->value, digits);
    }
    const std::string reason = table_cell_escape(x->reason);
    std::size_t n = 0;
    while (n < notes_.size() && notes_[n].reason != reason) ++n;
    if (n == notes_.size()) notes_.push_back({reason, {}, {}});
    add_unique(notes_[n].configurations, cfg.name);
    add_unique(notes_[n].metrics, std::string(metric));
    return fmt::format("indet.<sup>{}</sup>", n + 1);
  }
  double raw(const ManeuverResult* m, std::string_view metric) const {
    if (!m) return NAN;
    const auto* x = find(*m, metric);
    return x && x->ok() ? x->value : NAN;
  }
  std::string footnotes() const {
    if (notes_.empty()) return "";
    std::string out =
        "\nIndeterminate measurements (configurations / metrics: reason; the maneuver is the "
        "row of the cell):\n\n";
    for (std::size_t i = 0; i < notes_.size(); ++i) {
      out += fmt::format("{}. {} / {}: {}\n", i + 1, join(notes_[i].configurations),
                         join(notes_[i].metrics), notes_[i].reason);
    }
    return out;
  }

 private:
  struct Note {
    std::string reason;
    std::vector<std::string> configurations, metrics;  // first-use order
  };
  static void add_unique(std::vector<std::string>& v, const std::string& x) {
    if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  }
  static std::string join(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
    return out;
  }
  std::vector<Note> notes_;
};

const PublishedValues* published_entry(const CaseFile& c, const std::string& cond,
                                       const std::string& cfg, const std::string& maneuver,
                                       std::string_view metric) {
  for (const auto& p : c.published) {
    if (p.condition != cond || p.configuration != cfg) continue;
    if (!p.maneuver.empty() && p.maneuver != maneuver) continue;
    if (p.values.count(std::string(metric))) return &p;
  }
  return nullptr;
}

bool has_published(const CaseFile& c, const std::string& cond) {
  for (const auto& p : c.published) {
    if (p.condition == cond && !p.values.empty()) return true;
  }
  return false;
}

// The published values shown in one table, and their sources (named below the table).
class Published {
 public:
  Published(const CaseFile& c, const std::string& condition) : c_(c), condition_(condition) {}

  // The published value of `metric` for this configuration and maneuver as a cell ("" when
  // none); its source is recorded for the table's legend.
  std::string cell(const ConfigurationResult& cfg, const std::string& maneuver,
                   std::string_view metric) {
    const auto* p = published_entry(c_, condition_, cfg.id, maneuver, metric);
    if (!p) return "";
    note_source(p->source, cfg.name);
    return num(p->values.at(std::string(metric)));
  }
  // A phase angle the source does not give although it gives p_osc/p_av for the input: "#".
  std::string phase_cell(const ConfigurationResult& cfg, const std::string& maneuver,
                         std::string_view metric) {
    if (const auto v = cell(cfg, maneuver, metric); !v.empty()) return v;
    const auto* po =
        published_entry(c_, condition_, cfg.id, maneuver, id::roll_rate_oscillation_ratio);
    if (!po) return "";
    note_source(po->source, cfg.name);
    has_hash_ = true;
    return "#";
  }
  // The sources of the values shown, one line each with the configurations they serve, and
  // the legend of "#"; "" when the table shows none.
  std::string legend() const {
    std::string out;
    if (!sources_.empty()) {
      out += "\nPublished values (for comparison, never graded):\n\n";
      for (const auto& [source, cfgs] : sources_) {
        std::string who;
        for (const auto& n : cfgs) who += (who.empty() ? "" : ", ") + n;
        out += fmt::format("- {}: {}\n", who, source);
      }
    }
    if (has_hash_) {
      out += "\n\"#\": the source gives p_osc/p_av for this input but no phase angle.\n";
    }
    return out;
  }

 private:
  void note_source(const std::string& source, const std::string& cfg) {
    for (auto& [s, cfgs] : sources_) {
      if (s == source) {
        if (std::find(cfgs.begin(), cfgs.end(), cfg) == cfgs.end()) cfgs.push_back(cfg);
        return;
      }
    }
    sources_.push_back({source, {cfg}});
  }

  const CaseFile& c_;
  std::string condition_;
  std::vector<std::pair<std::string, std::vector<std::string>>> sources_;  // first-use order
  bool has_hash_ = false;
};

// A Markdown table whose optional columns (published values) are left out when every row
// leaves them empty.
class Table {
 public:
  void column(std::string header, bool optional = false) {
    headers_.push_back(std::move(header));
    optional_.push_back(optional);
  }
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string render() const {
    std::vector<bool> keep(headers_.size(), true);
    for (std::size_t k = 0; k < headers_.size(); ++k) {
      if (!optional_[k]) continue;
      keep[k] = false;
      for (const auto& r : rows_) {
        if (k < r.size() && !r[k].empty()) keep[k] = true;
      }
    }
    std::string out = "|", rule = "|";
    for (std::size_t k = 0; k < headers_.size(); ++k) {
      if (!keep[k]) continue;
      out += " " + headers_[k] + " |";
      rule += "---|";
    }
    out += "\n" + rule + "\n";
    for (const auto& r : rows_) {
      out += "|";
      for (std::size_t k = 0; k < headers_.size(); ++k) {
        if (keep[k]) out += " " + (k < r.size() ? r[k] : std::string()) + " |";
      }
      out += "\n";
    }
    return out;
  }

 private:
  std::vector<std::string> headers_;
  std::vector<bool> optional_;
  std::vector<std::vector<std::string>> rows_;
};

std::string status_word(const criteria::Verdict& v) {
  switch (v.status) {
    case criteria::VerdictStatus::pass:
      return "pass";
    case criteria::VerdictStatus::fail:
      return "**FAIL**";
    case criteria::VerdictStatus::indeterminate:
      return "_indeterminate_";
    case criteria::VerdictStatus::not_applicable:
      return "n/a";
  }
  return "?";
}

// The verdict word, marked when it is waived (counted apart, never a pass), when a reading it
// rests on disagrees with the linear model (evaluation/model_cross_check.hpp) and when it is
// graded on the modes.
std::string status_cell(const criteria::Verdict& v) {
  std::string s = status_word(v);
  if (v.waiver) s += " (waived)";
  if (v.basis == "modes") s += " (modes)";
  if (v.basis == "equivalent_system") s += " (fitted modes)";
  if (v.model_disagreement) s += " (model disagrees)";
  if (v.within_uncertainty) s += " (within uncertainty)";
  return s;
}

std::string cross_check_value(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return num(v, 4);
}

std::string level_text(const criteria::Verdict& v) {
  return v.level_achieved ? fmt::format("{}", *v.level_achieved) : "-";
}

std::string value_text(const criteria::Verdict& v) {
  if (std::isnan(v.value)) return "n/a";
  // a reading with an uncertainty (recorded data) is shown as value +- U
  const std::string pm = std::isfinite(v.uncertainty) ? " ± " + num(v.uncertainty, 2) : "";
  return num(v.value) + pm + unit_suffix(v.unit);
}

std::string limit_text(const criteria::Verdict& v) {
  if (std::isnan(v.limit)) return "-";
  return fmt::format("{} {}{}", criteria::comparator_symbol(v.comparator), num(v.limit),
                     unit_suffix(v.unit));
}

std::string matrix_cell(const criteria::Verdict& v) {
  if (v.status == criteria::VerdictStatus::indeterminate ||
      v.status == criteria::VerdictStatus::not_applicable) {
    return status_cell(v);
  }
  return fmt::format("{} {} {} {} ({:+.3g})", status_cell(v), num(v.value),
                     criteria::comparator_symbol(v.comparator), num(v.limit), v.margin);
}

std::vector<const ManeuverResult*> by_purpose(const ConfigurationResult& cfg, ManeuverPurpose p) {
  std::vector<const ManeuverResult*> out;
  for (const auto& m : cfg.maneuvers) {
    if (m.spec.purpose == p) out.push_back(&m);
  }
  return out;
}

const ManeuverResult* maneuver(const ConfigurationResult& cfg, const std::string& id) {
  for (const auto& m : cfg.maneuvers) {
    if (m.spec.id == id) return &m;
  }
  return nullptr;
}

const criteria::Verdict* aggregate(const ConfigurationResult& cfg, const std::string& req) {
  for (const auto& v : cfg.verdicts) {
    if (v.aggregate && v.requirement_id == req) return &v;
  }
  return nullptr;
}

// The requirements of a condition's aggregate verdicts, in order of first appearance.
std::vector<const criteria::Verdict*> requirements(const ConditionResult& cond) {
  std::vector<const criteria::Verdict*> out;
  std::set<std::string> seen;
  for (const auto& cfg : cond.configurations) {
    for (const auto& v : cfg.verdicts) {
      if (v.aggregate && seen.insert(v.requirement_id).second) out.push_back(&v);
    }
  }
  return out;
}

// What the maneuvers of one table are, from their definitions: "aileron-step of 20, 15 deg from
// -45 deg bank, removed at a 90-deg bank change".
std::string inputs_description(const std::vector<const ManeuverResult*>& ms) {
  if (ms.empty()) return "none";
  std::vector<std::string> kinds, magnitudes;
  bool same_bank = true, same_stop = true;
  for (const auto* m : ms) {
    const std::string k(maneuver_kind_name(m->spec.kind));
    if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
    const std::string mag = num(m->spec.magnitude_deg);
    if (std::find(magnitudes.begin(), magnitudes.end(), mag) == magnitudes.end()) {
      magnitudes.push_back(mag);
    }
    same_bank = same_bank && m->spec.initial_bank_deg == ms.front()->spec.initial_bank_deg;
    const double a = m->spec.stop_bank_change_deg, b = ms.front()->spec.stop_bank_change_deg;
    same_stop = same_stop && (a == b || (std::isnan(a) && std::isnan(b)));
  }
  std::string out;
  for (const auto& k : kinds) out += (out.empty() ? "" : ", ") + k;
  std::string mags;
  for (const auto& x : magnitudes) mags += (mags.empty() ? "" : ", ") + x;
  out += " of " + mags + " deg";
  if (same_bank) {
    const double b = ms.front()->spec.initial_bank_deg;
    out += b == 0.0 ? std::string(" from wings level") : fmt::format(" from {} deg bank", num(b));
  }
  if (same_stop && std::isfinite(ms.front()->spec.stop_bank_change_deg)) {
    out += fmt::format(", removed at a {}-deg bank change",
                       num(ms.front()->spec.stop_bank_change_deg));
  }
  return out;
}

// Requirement (rows) x configuration (columns) table of aggregate verdicts.
template <class Cell>
std::string requirement_matrix(const ConditionResult& cond, Cell cell) {
  std::string out = "| requirement |";
  std::string rule = "|---|";
  for (const auto& cfg : cond.configurations) {
    out += fmt::format(" {}{} |", cfg.name, cfg.gated ? "" : " (not gated)");
    rule += "---|";
  }
  out += "\n" + rule + "\n";
  for (const auto* v0 : requirements(cond)) {
    out += fmt::format("| {} {} |", v0->paragraph, v0->title);
    for (const auto& cfg : cond.configurations) {
      const auto* v = aggregate(cfg, v0->requirement_id);
      out += " " + (v ? cell(*v) : std::string("-")) + " |";
    }
    out += "\n";
  }
  return out;
}

std::string join_ids(const std::vector<std::string>& ids) {
  std::string out;
  for (const auto& x : ids) out += (out.empty() ? "" : ", ") + markdown_escape(x);
  return out;
}

std::string header(const evaluation::CheckResult& r, const CaseResult& c) {
  std::string out =
      fmt::format("Generated by fqcheck {} from `{}` with criteria `{}` ({}, {}), Level {}.\n",
                  r.fqcheck_version, c.case_file.path, r.criteria_file, r.criteria_spec,
                  r.criteria_title, r.level);
  if (!r.parameter_overrides.empty()) {
    std::string list;
    for (const auto& [name, value] : r.parameter_overrides) {
      list += fmt::format("{}{} = {}", list.empty() ? "" : ", ", markdown_escape(name), value);
    }
    out += "Parameter overrides (--set): " + list + ".\n";
  }
  if (!r.condition_scope.empty()) {
    out += "Flight conditions checked (--condition): " + join_ids(r.condition_scope) + ".\n";
  }
  if (!r.configuration_scope.empty()) {
    out += "Configurations checked (--config): " + join_ids(r.configuration_scope) + ".\n";
  }
  out += "Generated file: do not edit, run fqcheck again.\n";
  return out;
}

// Verdict details: one row per requirement and configuration (aggregate verdicts), then the
// notes of those verdicts grouped by requirement, each distinct text once with the
// configurations it belongs to. Per-maneuver verdicts and their notes: JSON results.
std::string verdict_details(const ConditionResult& cond) {
  std::string out =
      "| requirement | configuration | verdict | value | limit | margin | Level achieved | "
      "governing maneuver |\n|---|---|---|---|---|---|---|---|\n";
  const auto reqs = requirements(cond);
  for (const auto* v0 : reqs) {
    for (const auto& cfg : cond.configurations) {
      const auto* v = aggregate(cfg, v0->requirement_id);
      if (!v) continue;
      const std::string g = governing_maneuver_id(cfg, *v);
      out += fmt::format("| {} {} | {} | {} | {} | {} | {} | {} | {} |\n", v->spec, v->paragraph,
                         cfg.name, status_cell(*v), value_text(*v), limit_text(*v), num(v->margin),
                         level_text(*v), g.empty() ? "-" : table_cell_escape(g));
    }
  }
  std::string notes;
  for (const auto* v0 : reqs) {
    // distinct text -> configurations, in first-use order
    std::vector<std::pair<std::string, std::vector<std::string>>> said;
    const auto say = [&](const std::string& text, const std::string& cfg) {
      for (auto& [t, cfgs] : said) {
        if (t == text) {
          cfgs.push_back(cfg);
          return;
        }
      }
      said.push_back({text, {cfg}});
    };
    for (const auto& cfg : cond.configurations) {
      const auto* v = aggregate(cfg, v0->requirement_id);
      if (!v) continue;
      if (v->waiver) {
        say("**waived**: " + table_cell_escape(v->waiver->reason) + " (" +
                table_cell_escape(v->waiver->reference) +
                "); status kept: " + std::string(criteria::verdict_status_name(v->status)),
            cfg.name);
      }
      if (!v->reason.empty()) say("reason: " + table_cell_escape(v->reason), cfg.name);
      for (const auto& n : v->notes) say(table_cell_escape(n), cfg.name);
    }
    if (said.empty()) continue;
    notes += fmt::format("\n**{} {} {}**\n\n", v0->spec, v0->paragraph, v0->title);
    for (const auto& [text, cfgs] : said) {
      std::string who;
      for (const auto& c : cfgs) who += (who.empty() ? "" : ", ") + c;
      notes += fmt::format("- {}: {}\n", who, text);
    }
  }
  if (!notes.empty()) {
    out +=
        "\nNotes of the requirement verdicts, each said once with the configurations it "
        "belongs to (per-maneuver verdicts and their notes: JSON results, --json).\n" +
        notes;
  }
  return out;
}

std::string condition_page(const evaluation::CheckResult& r, const CaseResult& c,
                           const ConditionResult& cond) {
  const auto& cf = c.case_file;
  const auto& fc = cond.condition;
  Cells cells;
  std::string out;
  out += fmt::format("# {}: {} ({})\n\n", cf.aircraft_name, fc.name, fc.id);
  out += header(r, c) + "\n";
  out += fmt::format(
      "Class {}, Flight Phase Category {}; U0 = {} ft/s, altitude {} ft, gamma0 = {} deg, "
      "alpha0 = {} deg.\n\n",
      aircraft_class_name(cf.aircraft_class), category_name(fc.category),
      num(fc.true_airspeed_ft_s, 5), num(fc.altitude_ft, 5), num(fc.flight_path_angle_deg),
      num(fc.trim_alpha_deg));
  out += "Computed values are measured on the time histories as docs/measurements.md defines them";
  out += has_published(cf, fc.id)
             ? "; \"published\" columns are values the case file records from its sources, "
               "shown for comparison only (never graded).\n\n"
             : ".\n\n";

  // Eigenvalues.
  out += "## Modes of the linear model (eigenvalues)\n\n";
  out +=
      "| configuration | Dutch roll zeta_d | omega_nd (rad/s) | zeta_d omega_nd (rad/s) | "
      "roll tau_R (s) | spiral | other oscillatory modes (omega_n / zeta) |\n";
  out += "|---|---|---|---|---|---|---|\n";
  for (const auto& cfg : cond.configurations) {
    const auto* dr = modal::find_mode(cfg.modes, modal::ModeKind::dutch_roll);
    const auto* roll = modal::find_mode(cfg.modes, modal::ModeKind::roll);
    const auto* spiral = modal::find_mode(cfg.modes, modal::ModeKind::spiral);
    std::string spiral_text = "-";
    if (spiral) {
      spiral_text = spiral->time_to_double_s
                        ? fmt::format("divergent, T_2 = {} s", num(*spiral->time_to_double_s))
                        : fmt::format("convergent, T_1/2 = {} s",
                                      spiral->time_to_half_s ? num(*spiral->time_to_half_s) : "-");
    }
    std::string others;
    for (const auto& m : cfg.modes.modes) {
      if (m.kind == modal::ModeKind::coupled_oscillatory) {
        others +=
            fmt::format("{}{} / {}", others.empty() ? "" : "; ", num(m.natural_frequency_rad_s),
                        m.damping_ratio ? num(*m.damping_ratio) : "-");
      }
    }
    out += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {} |\n", cfg.name,
        dr && dr->damping_ratio ? num(*dr->damping_ratio) : "-",
        dr ? num(dr->natural_frequency_rad_s) : "-",
        dr && dr->damping_ratio ? num(*dr->damping_ratio * dr->natural_frequency_rad_s) : "-",
        roll && roll->time_constant_s ? num(*roll->time_constant_s) : "-", spiral_text,
        others.empty() ? "-" : others);
  }

  const ConfigurationResult* first =
      cond.configurations.empty() ? nullptr : &cond.configurations.front();
  const auto first_of = [&](ManeuverPurpose p) {
    return first ? by_purpose(*first, p) : std::vector<const ManeuverResult*>{};
  };

  // Dutch roll.
  {
    out += fmt::format("\n## Dutch roll ({})\n\n",
                       inputs_description(first_of(ManeuverPurpose::dutch_roll)));
    Published pub(cf, fc.id);
    Table t;
    for (const char* h :
         {"configuration", "zeta", "omega_n (rad/s)", "zeta omega_n (rad/s)", "T_d (s)",
          "time to steady state (s)", "max rudder (deg)", "max augmentation rudder (deg)"}) {
      t.column(h);
    }
    for (const char* h : {"published zeta", "published omega_n", "published zeta omega_n"}) {
      t.column(h, true);
    }
    for (const auto& cfg : cond.configurations) {
      for (const auto* m : by_purpose(cfg, ManeuverPurpose::dutch_roll)) {
        // cells in column order (a braced list is evaluated left to right; function arguments
        // are not, and the footnote numbers must not depend on the compiler)
        t.row({cfg.name, cells.value(cfg, m, id::dutch_roll_damping_ratio),
               cells.value(cfg, m, id::dutch_roll_natural_frequency),
               cells.value(cfg, m, id::dutch_roll_damping_frequency_product),
               cells.value(cfg, m, id::dutch_roll_period),
               cells.value(cfg, m, id::time_to_steady_state),
               cells.value(cfg, m, id::max_rudder_deflection),
               cells.value(cfg, m, id::max_augmentation_rudder_deflection),
               pub.cell(cfg, m->spec.id, id::dutch_roll_damping_ratio),
               pub.cell(cfg, m->spec.id, id::dutch_roll_natural_frequency),
               pub.cell(cfg, m->spec.id, id::dutch_roll_damping_frequency_product)});
      }
    }
    out += t.render() + pub.legend();
  }

  std::vector<std::string> large_ids, small_ids;
  for (const auto* m : first_of(ManeuverPurpose::large_roll)) large_ids.push_back(m->spec.id);
  for (const auto* m : first_of(ManeuverPurpose::small_roll)) small_ids.push_back(m->spec.id);

  // Large inputs.
  {
    out += fmt::format("\n## Large aileron inputs ({})\n\n",
                       inputs_description(first_of(ManeuverPurpose::large_roll)));
    Published pub(cf, fc.id);
    Table t;
    for (const char* h : {"delta_a (deg)", "configuration", "P2 % of P1", "phi(t) (deg)", "K",
                          "beta at 90 deg (deg)", "beta / K (deg)", "input removed at (s)"}) {
      t.column(h);
    }
    for (const char* h : {"published P2 %", "published phi(t)", "published K", "published beta"}) {
      t.column(h, true);
    }
    for (const auto& mid : large_ids) {
      for (const auto& cfg : cond.configurations) {
        const auto* m = maneuver(cfg, mid);
        if (!m) continue;
        const double beta = cells.raw(m, id::sideslip_at_90deg_bank_change);
        const double k = cells.raw(m, id::roll_performance_ratio);
        std::vector<std::string> row{num(m->spec.magnitude_deg), cfg.name};
        for (auto metric : {id::roll_rate_first_minimum_ratio, id::bank_angle_at_time,
                            id::roll_performance_ratio, id::sideslip_at_90deg_bank_change}) {
          row.push_back(cells.value(cfg, m, metric));
        }
        row.push_back(num(std::abs(beta) / k));
        row.push_back(std::isfinite(m->simulation.input_removed_s)
                          ? num(m->simulation.input_removed_s, 4)
                          : "-");
        for (auto metric : {id::roll_rate_first_minimum_ratio, id::bank_angle_at_time,
                            id::roll_performance_ratio, id::sideslip_at_90deg_bank_change}) {
          row.push_back(pub.cell(cfg, mid, metric));
        }
        t.row(std::move(row));
      }
    }
    out += t.render() + pub.legend();
  }

  // Small inputs.
  {
    out += fmt::format("\n## Small aileron inputs ({})\n\n",
                       inputs_description(first_of(ManeuverPurpose::small_roll)));
    Published pub(cf, fc.id);
    Table t;
    for (const char* h :
         {"delta_a (deg)", "configuration", "p_osc/p_av", "psi_beta (deg)", "angle p/beta (deg)",
          "phi(t) (deg)", "K", "Delta beta_max (deg)", "Delta beta_max / K (deg)"}) {
      t.column(h);
    }
    for (const char* h : {"published p_osc/p_av", "published psi_beta", "published angle p/beta",
                          "published Delta beta_max"}) {
      t.column(h, true);
    }
    for (const auto& mid : small_ids) {
      for (const auto& cfg : cond.configurations) {
        const auto* m = maneuver(cfg, mid);
        if (!m) continue;
        const double db = cells.raw(m, id::sideslip_max_change);
        const double k = cells.raw(m, id::roll_performance_ratio);
        std::vector<std::string> row{num(m->spec.magnitude_deg), cfg.name,
                                     cells.value(cfg, m, id::roll_rate_oscillation_ratio)};
        row.push_back(cells.value(cfg, m, id::sideslip_phase, 4));
        row.push_back(cells.value(cfg, m, id::roll_rate_sideslip_phase, 4));
        row.push_back(cells.value(cfg, m, id::bank_angle_at_time));
        row.push_back(cells.value(cfg, m, id::roll_performance_ratio));
        row.push_back(cells.value(cfg, m, id::sideslip_max_change));
        row.push_back(num(std::abs(db) / k));
        row.push_back(pub.cell(cfg, mid, id::roll_rate_oscillation_ratio));
        row.push_back(pub.phase_cell(cfg, mid, id::sideslip_phase));
        row.push_back(pub.phase_cell(cfg, mid, id::roll_rate_sideslip_phase));
        row.push_back(pub.cell(cfg, mid, id::sideslip_max_change));
        t.row(std::move(row));
      }
    }
    out += t.render() + pub.legend();
  }

  // Roll mode and spiral.
  {
    out += "\n## Roll mode and spiral\n\n";
    Published pub(cf, fc.id);
    Table t;
    for (const char* h : {"configuration", "tau_R from the trace (s)", "tau_R eigenvalue (s)",
                          "spiral time to double (s)", "spiral time to half (s)"}) {
      t.column(h);
    }
    t.column("published tau_R (s)", true);
    for (const auto& cfg : cond.configurations) {
      const auto rm = by_purpose(cfg, ManeuverPurpose::roll_mode);
      const auto sp = by_purpose(cfg, ManeuverPurpose::spiral);
      const auto* roll = modal::find_mode(cfg.modes, modal::ModeKind::roll);
      const ManeuverResult* r0 = rm.empty() ? nullptr : rm.front();
      const ManeuverResult* s0 = sp.empty() ? nullptr : sp.front();
      std::vector<std::string> row{cfg.name, cells.value(cfg, r0, id::roll_mode_time_constant)};
      row.push_back(roll && roll->time_constant_s ? num(*roll->time_constant_s) : "-");
      row.push_back(cells.value(cfg, s0, id::spiral_time_to_double));
      row.push_back(cells.value(cfg, s0, id::spiral_time_to_half));
      row.push_back(r0 ? pub.cell(cfg, r0->spec.id, id::roll_mode_time_constant) : "");
      t.row(std::move(row));
    }
    out += t.render() + pub.legend();
  }

  // Model cross-checks.
  out += "\n## Model cross-checks\n\n";
  out +=
      "Each reading beside the same quantity from the linear model (modal components fitted to "
      "the response; evaluation/model_cross_check.hpp). \"modes seen\": the oscillatory modes "
      "the response contains (amplitude relative to the largest).\n\n";
  {
    bool fitted = false;
    for (const auto& cfg : cond.configurations)
      for (const auto& m : cfg.maneuvers)
        for (const auto& x : m.cross_checks) fitted = fitted || x.counterpart != "linear model";
    if (fitted) {
      out +=
          "Recorded data: the counterpart (column \"model\") is the equivalent system fitted to "
          "the recorded maneuver (flighttest/equivalent_system.hpp; its validity and 1-sigma "
          "Cramer-Rao bound in the note); a reading agrees within the tolerance or 2 sigma of "
          "the fitted value, and a mode the fit does not support is not compared.\n\n";
    }
  }
  out +=
      "| configuration | maneuver | reading | value | model | tolerance | outcome | modes seen / "
      "note |\n";
  out += "|---|---|---|---|---|---|---|---|\n";
  std::size_t disagreements = 0;
  for (const auto& cfg : cond.configurations) {
    for (const auto& m : cfg.maneuvers) {
      for (const auto& x : m.cross_checks) {
        const bool dis = x.outcome == evaluation::CrossCheckOutcome::disagree;
        disagreements += dis ? 1 : 0;
        std::string model = cross_check_value(x.model);
        if (x.model_low != x.model_high && std::isfinite(x.model_low)) {
          model = fmt::format("{}...{}", cross_check_value(x.model_low),
                              cross_check_value(x.model_high));
        }
        std::string note = x.modes_seen;
        if (!x.note.empty()) note += (note.empty() ? "" : "; ") + x.note;
        if (x.counterpart != "linear model") {  // recorded data: the fitted system
          note = fmt::format("vs {} ({}{}){}{}", x.counterpart, x.counterpart_validity,
                             std::isfinite(x.counterpart_standard_error)
                                 ? fmt::format("; 1 sigma {}", num(x.counterpart_standard_error, 2))
                                 : std::string(),
                             note.empty() ? "" : "; ", note);
        }
        out += fmt::format(
            "| {} | {} | {} | {} | {} | {} | {} | {} |\n", markdown_escape(cfg.name), m.spec.id,
            table_cell_escape(x.metric),
            x.reading_status == "measured" ? cross_check_value(x.reading)
                                           : "_" + table_cell_escape(x.reading_status) + "_",
            model, table_cell_escape(x.tolerance),
            dis ? "**disagree**" : std::string(evaluation::cross_check_outcome_name(x.outcome)),
            markdown_escape(note));
      }
    }
  }
  out += fmt::format("\n{} disagreement(s) beyond the stated tolerances.\n", disagreements);

  // Compliance matrix.
  out += fmt::format("\n## Compliance matrix ({}, Level {})\n\n", r.criteria_spec, r.level);
  out +=
      "Cell: verdict, value, comparator, limit, (margin: positive passes by that much). "
      "A waived verdict keeps its status and is marked \"(waived)\". Details of each verdict "
      "follow.\n\n";
  out += requirement_matrix(cond, matrix_cell);
  out += "\n### Verdict details\n\n";
  out += verdict_details(cond);
  out += cells.footnotes();
  return out;
}

std::string index_page(const evaluation::CheckResult& r, const CaseResult& c) {
  const auto& cf = c.case_file;
  std::string out =
      fmt::format("# {}: flying-qualities compliance ({})\n\n", cf.aircraft_name, r.criteria_spec);
  out += header(r, c) + "\n";
  out += fmt::format("Class {}. {}\n\n", aircraft_class_name(cf.aircraft_class), cf.description);
  out +=
      "Requirement verdicts per configuration. A waived verdict is counted under \"waived\" only "
      "(whatever its status) and left out of the result.\n\n";
  out +=
      "| flight condition | configuration | gated | result | pass | fail | indeterminate | not "
      "applicable | waived |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& cond : c.conditions) {
    for (const auto& cfg : cond.configurations) {
      const auto n = count_verdicts(cfg);
      const auto status = configuration_status(n);
      const std::string result(configuration_status_name(status));
      out += fmt::format("| [{}]({}.md) | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                         cond.condition.name, cond.condition.id, cfg.name, cfg.gated ? "yes" : "no",
                         status == ConfigurationStatus::pass ? result : "**" + result + "**",
                         n.pass, n.fail, n.indeterminate, n.not_applicable, n.waived);
    }
  }
  out += "\n## Requirements by condition and configuration\n\n";
  for (const auto& cond : c.conditions) {
    out += fmt::format("### {}\n\n", cond.condition.name);
    out += requirement_matrix(cond, status_cell);
    out += "\n";
  }
  return out;
}

}  // namespace

namespace {

// Text inside a code span (`...`): no line breaks, no closing backtick.
std::string code_span_escape(std::string_view text) {
  std::string out(text);
  for (auto& ch : out) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7F) ch = ' ';
    if (ch == '`') ch = '\'';
  }
  return out;
}

// Every free-text field of the inputs that the pages print, visited with `f(field, code_span)`.
// Ids that name files are validated by the loaders; maneuver ids (test plans, recorded
// segments) are escaped here, consistently with the published values that refer to them.
template <class C, class F>
void for_each_text(C& c, F&& f) {
  auto& cf = c.case_file;
  f(cf.path, true);
  f(cf.aircraft_name, false);
  f(cf.description, false);
  for (auto& p : cf.published) {
    f(p.maneuver, false);
    f(p.source, false);
  }
  for (auto& cond : c.conditions) {
    f(cond.condition.name, false);
    for (auto& cfg : cond.configurations) {
      f(cfg.name, false);
      for (auto& m : cfg.maneuvers) f(m.spec.id, false);
      for (auto& v : cfg.verdicts) {
        f(v.maneuver_id, false);
        f(v.paragraph, false);
        f(v.title, false);
      }
    }
  }
}

}  // namespace

std::string markdown_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    switch (ch) {
      case '|':
        out += "&#124;";
        break;
      case '\\':
        out += "&#92;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '[':
        out += "&#91;";
        break;
      case ']':
        out += "&#93;";
        break;
      case '`':
        out += "&#96;";
        break;
      default:
        out += (u < 0x20 || u == 0x7F) ? ' ' : ch;
    }
  }
  return out;
}

std::string table_cell_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    switch (ch) {
      case '|':
        out += "\\|";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\t':
      case '\n':
      case '\r':
        out += ' ';
        break;
      default:
        if (u >= 0x20 && u != 0x7F) out += ch;  // other control characters are removed
    }
  }
  // '<' only where it could open HTML or an autolink (a letter, '/', '!' or '?' follows):
  // "<= 60 deg" stays readable.
  std::string safe;
  safe.reserve(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const char next = i + 1 < out.size() ? out[i + 1] : ' ';
    const bool opens = (next >= 'A' && next <= 'Z') || (next >= 'a' && next <= 'z') ||
                       next == '/' || next == '!' || next == '?';
    safe += out[i] == '<' && opens ? std::string("&lt;") : std::string(1, out[i]);
  }
  return safe;
}

MarkdownReport markdown_report(const evaluation::CheckResult& result, const CaseResult& c) {
  for (const auto& cond : c.conditions) {
    if (!is_safe_id(cond.condition.id)) {
      throw std::logic_error(
          fmt::format("internal error: condition id '{}' cannot name a report file",
                      printable(cond.condition.id)));
    }
  }
  // The pages print the inputs' free text as is; escape a copy only when something needs it
  // (the results hold the simulated traces, so the usual case is not copied).
  auto escape = [](const std::string& s, bool code) {
    return code ? code_span_escape(s) : markdown_escape(s);
  };
  bool needed = false;
  for_each_text(c,
                [&](const std::string& s, bool code) { needed = needed || escape(s, code) != s; });
  std::optional<evaluation::CheckResult> escaped_result;
  if (code_span_escape(result.criteria_file) != result.criteria_file ||
      markdown_escape(result.criteria_spec) != result.criteria_spec ||
      markdown_escape(result.criteria_title) != result.criteria_title) {
    escaped_result = result;
    escaped_result->criteria_file = code_span_escape(result.criteria_file);
    escaped_result->criteria_spec = markdown_escape(result.criteria_spec);
    escaped_result->criteria_title = markdown_escape(result.criteria_title);
  }
  const evaluation::CheckResult& meta = escaped_result ? *escaped_result : result;
  std::optional<CaseResult> escaped;
  if (needed) {
    escaped = c;
    for_each_text(*escaped, [&](std::string& s, bool code) { s = escape(s, code); });
  }
  const CaseResult& cc = escaped ? *escaped : c;

  MarkdownReport r;
  r.files["README.md"] = index_page(meta, cc);
  for (const auto& cond : cc.conditions) {
    r.files[cond.condition.id + ".md"] = condition_page(meta, cc, cond);
  }
  return r;
}

}  // namespace fqcheck::report
