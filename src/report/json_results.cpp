#include "fqcheck/report/json_results.hpp"

#include <cmath>
#include <set>

#include "fqcheck/report/verdict_counts.hpp"

namespace fqcheck::report {

namespace {

using nlohmann::json;
namespace ev = fqcheck::evaluation;
namespace cr = fqcheck::criteria;
namespace mm = fqcheck::measure;

std::string non_finite_text(double x) {
  if (std::isnan(x)) return "nan";
  return x > 0 ? "inf" : "-inf";
}

// "key": x, or "key": null + "key_text": "inf" | "-inf" | "nan".
void put_number(json& j, const std::string& key, double x) {
  if (std::isfinite(x)) {
    j[key] = x;
  } else {
    j[key] = nullptr;
    j[key + "_text"] = non_finite_text(x);
  }
}

// Absent optional: null without text ("not available").
void put_optional(json& j, const std::string& key, const std::optional<double>& x) {
  if (x) {
    put_number(j, key, *x);
  } else {
    j[key] = nullptr;
  }
}

json provenance_json(const mm::Provenance& p) {
  json j;
  j["definition"] = p.definition;
  j["source"] = p.source;
  j["channel"] = p.channel;
  json w = json::object();
  put_number(w, "start_s", p.window_start_s);
  put_number(w, "end_s", p.window_end_s);
  j["window"] = w;
  json points = json::array();
  for (const auto& pt : p.points) {
    json q{{"role", pt.role}, {"channel", pt.channel}};
    put_number(q, "time_s", pt.time_s);
    put_number(q, "value", pt.value);
    points.push_back(std::move(q));
  }
  j["points"] = std::move(points);
  json params = json::array();
  for (const auto& [name, value] : p.parameters) {
    json q{{"name", name}};
    put_number(q, "value", value);
    params.push_back(std::move(q));
  }
  j["parameters"] = std::move(params);
  json tables = json::array();
  for (const auto& t : p.tables) {
    json rows = json::array();
    json bad = json::array();
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      json row = json::array();
      for (std::size_t c = 0; c < t.rows[r].size(); ++c) {
        const double x = t.rows[r][c];
        if (std::isfinite(x)) {
          row.push_back(x);
        } else {
          row.push_back(nullptr);
          bad.push_back({{"row", r}, {"column", c}, {"text", non_finite_text(x)}});
        }
      }
      rows.push_back(std::move(row));
    }
    tables.push_back(
        {{"name", t.name}, {"columns", t.columns}, {"rows", rows}, {"non_finite_cells", bad}});
  }
  j["tables"] = std::move(tables);
  j["notes"] = p.notes;
  return j;
}

json measurement_json(const mm::Measurement& m, const std::string& id) {
  json j;
  j["id"] = id;
  j["metric"] = m.metric;
  j["status"] = std::string(mm::status_name(m.status));
  put_number(j, "value", m.value);
  j["unit"] = m.unit;
  j["reason"] = m.reason;
  if (m.has_uncertainty()) j["uncertainty"] = m.uncertainty;  // expanded, only when estimated
  j["provenance"] = provenance_json(m.provenance);
  return j;
}

bool same_number(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

// Identity of a measurement for matching a verdict's copy with the maneuver's own.
bool same_measurement(const mm::Measurement& a, const mm::Measurement& b) {
  if (a.metric != b.metric || a.status != b.status || a.unit != b.unit || a.reason != b.reason ||
      !same_number(a.value, b.value)) {
    return false;
  }
  const auto &p = a.provenance, &q = b.provenance;
  if (p.definition != q.definition || p.source != q.source || p.channel != q.channel ||
      !same_number(p.window_start_s, q.window_start_s) ||
      !same_number(p.window_end_s, q.window_end_s) || p.notes != q.notes ||
      p.parameters.size() != q.parameters.size() || p.points.size() != q.points.size()) {
    return false;
  }
  for (std::size_t i = 0; i < p.parameters.size(); ++i) {
    if (p.parameters[i].first != q.parameters[i].first ||
        !same_number(p.parameters[i].second, q.parameters[i].second)) {
      return false;
    }
  }
  return true;
}

// Unique ids within a configuration: "<prefix>/<metric>", then "#2", "#3", ...
class IdAllocator {
 public:
  std::string make(const std::string& prefix, const std::string& metric) {
    const std::string base = prefix + "/" + metric;
    std::string id = base;
    for (int n = 2; used_.count(id); ++n) id = base + "#" + std::to_string(n);
    used_.insert(id);
    return id;
  }

 private:
  std::set<std::string> used_;
};

json counts_json(const VerdictCounts& n) {
  return {{"pass", n.pass},
          {"fail", n.fail},
          {"indeterminate", n.indeterminate},
          {"not_applicable", n.not_applicable},
          {"waived", n.waived},
          {"total", n.total()}};
}

// Empty scope fields of a waiver mean "every": written as null.
json waiver_json(const Waiver& w) {
  const auto every = [](const std::string& x) { return x.empty() ? json(nullptr) : json(x); };
  return {{"requirement", w.requirement},
          {"configuration", every(w.configuration)},
          {"condition", every(w.condition)},
          {"reason", w.reason},
          {"reference", w.reference}};
}

json modes_json(const modal::ModalAnalysis& a) {
  json j;
  const auto mode_at = [&](const std::optional<std::size_t>& i) -> const modal::Mode* {
    return (i && *i < a.modes.size()) ? &a.modes[*i] : nullptr;
  };
  const auto eigen = [](json& o, const modal::Mode& m) {
    put_number(o, "eigenvalue_re_per_s", m.real_part_per_s);
    put_number(o, "eigenvalue_im_rad_s", m.imaginary_part_rad_s);
  };
  if (const auto* m = mode_at(a.dutch_roll)) {
    json o;
    eigen(o, *m);
    put_optional(o, "damping_ratio", m->damping_ratio);
    put_number(o, "natural_frequency_rad_s", m->natural_frequency_rad_s);
    put_optional(o, "period_s", m->period_s);
    put_optional(o, "phi_to_beta_ratio", m->phi_to_beta_ratio);
    put_optional(o, "omega_n_squared_phi_to_beta_rad2_s2", m->omega_n_squared_phi_to_beta_rad2_s2);
    j["dutch_roll"] = o;
  } else {
    j["dutch_roll"] = nullptr;
  }
  for (const auto& [key, idx] : {std::pair{"roll", a.roll}, std::pair{"spiral", a.spiral}}) {
    if (const auto* m = mode_at(idx)) {
      json o;
      eigen(o, *m);
      put_optional(o, "time_constant_s", m->time_constant_s);
      put_optional(o, "time_to_half_s", m->time_to_half_s);
      put_optional(o, "time_to_double_s", m->time_to_double_s);
      j[key] = o;
    } else {
      j[key] = nullptr;
    }
  }
  j["notes"] = a.notes;
  return j;
}

json context_json(const ev::MeasurementContext& c) {
  json j;
  const auto put = [&](const char* key, const std::optional<ev::ContextValue>& v) {
    if (!v) {
      j[key] = nullptr;
      return;
    }
    json o{{"source", v->source}};
    put_number(o, "value", v->value);
    j[key] = o;
  };
  put("dutch_roll_period_s", c.dutch_roll_period_s);
  put("dutch_roll_damping_ratio", c.dutch_roll_damping_ratio);
  put("roll_mode_time_constant_s", c.roll_mode_time_constant_s);
  return j;
}

json maneuver_spec_json(const ManeuverSpec& s) {
  json j;
  j["id"] = s.id;
  j["kind"] = std::string(maneuver_kind_name(s.kind));
  j["purpose"] = std::string(maneuver_purpose_name(s.purpose));
  put_number(j, "magnitude_deg", s.magnitude_deg);
  put_number(j, "start_s", s.start_s);
  put_number(j, "hold_s", s.hold_s);
  put_number(j, "second_hold_s", s.second_hold_s);
  put_number(j, "initial_bank_deg", s.initial_bank_deg);
  put_number(j, "stop_bank_change_deg", s.stop_bank_change_deg);
  put_number(j, "duration_s", s.duration_s);
  j["note"] = s.note;
  return j;
}

std::string case_name(const CaseFile& c) {
  return c.path;
}

struct ConfigurationJson {
  json doc;
  VerdictCounts counts;
};

ConfigurationJson configuration_json(const ev::ConfigurationResult& cfg) {
  json j;
  j["id"] = cfg.id;
  j["name"] = cfg.name;
  j["gated"] = cfg.gated;
  j["modes"] = modes_json(cfg.modes);
  j["context"] = context_json(cfg.context);

  IdAllocator ids;
  // (maneuver index, measurement index) -> id
  std::vector<std::vector<std::string>> measurement_ids(cfg.maneuvers.size());
  json maneuvers = json::array();
  for (std::size_t i = 0; i < cfg.maneuvers.size(); ++i) {
    const auto& m = cfg.maneuvers[i];
    json mj = maneuver_spec_json(m.spec);
    json timing = json::object();
    put_number(timing, "input_start_s", m.timing.input_start_s);
    put_number(timing, "input_end_s", m.timing.input_end_s);
    mj["timing"] = timing;
    put_number(mj, "input_removed_s", m.simulation.input_removed_s);
    json clipped = json::array();
    for (const auto& c : m.simulation.clipped) {
      json o{{"saturation", c.saturation}, {"side", c.side > 0 ? "upper" : "lower"}};
      put_number(o, "start_s", c.start_s);
      put_number(o, "end_s", c.end_s);
      clipped.push_back(std::move(o));
    }
    mj["clipped_intervals"] = std::move(clipped);
    json ms = json::array();
    for (const auto& x : m.measurements) {
      measurement_ids[i].push_back(ids.make(m.spec.id, x.metric));
      ms.push_back(measurement_json(x, measurement_ids[i].back()));
    }
    mj["measurements"] = std::move(ms);
    json xs = json::array();
    for (const auto& c : m.cross_checks) {
      json o{{"metric", c.metric},
             {"unit", c.unit},
             {"reading_status", c.reading_status},
             {"tolerance", c.tolerance},
             {"outcome", std::string(ev::cross_check_outcome_name(c.outcome))},
             {"modes_seen", c.modes_seen},
             {"note", c.note}};
      put_number(o, "reading", c.reading);
      put_number(o, "model", c.model);
      put_number(o, "model_low", c.model_low);
      put_number(o, "model_high", c.model_high);
      if (c.counterpart != "linear model") {  // recorded data: the fitted equivalent system
        o["counterpart"] = c.counterpart;
        o["counterpart_validity"] = c.counterpart_validity;
        put_number(o, "counterpart_standard_error", c.counterpart_standard_error);
      }
      xs.push_back(std::move(o));
    }
    mj["cross_checks"] = std::move(xs);
    maneuvers.push_back(std::move(mj));
  }
  j["maneuvers"] = std::move(maneuvers);

  std::vector<std::pair<const mm::Measurement*, std::string>> extra;  // configuration-level
  json extra_json = json::array();
  const auto find_id = [&](const mm::Measurement& x, const std::string& maneuver_id) {
    // The verdict's own maneuver first, then every other, then configuration-level ones.
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t i = 0; i < cfg.maneuvers.size(); ++i) {
        if ((cfg.maneuvers[i].spec.id == maneuver_id) != (pass == 0)) continue;
        const auto& list = cfg.maneuvers[i].measurements;
        for (std::size_t k = 0; k < list.size(); ++k) {
          if (same_measurement(list[k], x)) return measurement_ids[i][k];
        }
      }
    }
    for (const auto& [p, id] : extra) {
      if (same_measurement(*p, x)) return id;
    }
    extra.emplace_back(&x, ids.make("configuration", x.metric));
    extra_json.push_back(measurement_json(x, extra.back().second));
    return extra.back().second;
  };

  VerdictCounts counts;
  json verdicts = json::array();
  for (const auto& v : cfg.verdicts) {
    json o;
    o["requirement_id"] = v.requirement_id;
    o["spec"] = v.spec;
    o["paragraph"] = v.paragraph;
    o["title"] = v.title;
    o["aggregate"] = v.aggregate;
    o["maneuver_id"] = v.aggregate || v.maneuver_id.empty() ? json(nullptr) : json(v.maneuver_id);
    if (v.aggregate) {
      const auto g = governing_maneuver_id(cfg, v);
      o["governing_maneuver_id"] = g.empty() ? json(nullptr) : json(g);
    }
    o["status"] = std::string(cr::verdict_status_name(v.status));
    o["basis"] = v.basis;
    o["model_disagreement"] = v.model_disagreement;
    o["within_uncertainty"] = v.within_uncertainty;
    if (std::isfinite(v.uncertainty)) o["uncertainty"] = v.uncertainty;
    o["metric"] = v.metric;
    put_number(o, "value", v.value);
    o["unit"] = v.unit;
    o["comparator"] = std::string(cr::comparator_symbol(v.comparator));
    put_number(o, "limit", v.limit);
    put_number(o, "margin", v.margin);
    o["limit_description"] = v.limit_description;
    o["class"] = std::string(aircraft_class_name(v.aircraft_class));
    o["category"] = std::string(category_name(v.category));
    o["level_evaluated"] = v.level_evaluated;
    o["level_achieved"] = v.level_achieved ? json(*v.level_achieved) : json(nullptr);
    json checks = json::array();
    for (const auto& c : v.checks) {
      json k{{"name", c.name},     {"metric", c.metric},
             {"unit", c.unit},     {"comparator", std::string(cr::comparator_symbol(c.comparator))},
             {"passed", c.passed}, {"decides", c.decides}};
      put_number(k, "value", c.value);
      put_number(k, "limit", c.limit);
      put_number(k, "margin", c.margin);
      if (std::isfinite(c.uncertainty)) {
        k["uncertainty"] = c.uncertainty;
        k["within_uncertainty"] = c.within_uncertainty;
      }
      checks.push_back(std::move(k));
    }
    o["checks"] = std::move(checks);
    o["notes"] = v.notes;
    o["reason"] = v.reason;
    json used = json::array();
    for (const auto& x : v.measurements) used.push_back(find_id(x, v.maneuver_id));
    o["measurement_ids"] = std::move(used);
    o["waiver"] = v.waiver ? waiver_json(*v.waiver) : json(nullptr);
    verdicts.push_back(std::move(o));
    counts.add(v);
  }
  j["configuration_measurements"] = std::move(extra_json);
  j["verdicts"] = std::move(verdicts);
  j["counts"] = counts_json(counts);
  return {std::move(j), counts};
}

}  // namespace

std::string governing_maneuver_id(const ev::ConfigurationResult& cfg, const cr::Verdict& v) {
  if (!v.aggregate) return {};
  if (!v.governing_maneuver_id.empty()) return v.governing_maneuver_id;  // set by the engine
  for (const auto& p : cfg.verdicts) {
    if (!p.aggregate && p.requirement_id == v.requirement_id && p.status == v.status &&
        same_number(p.value, v.value) && same_number(p.margin, v.margin)) {
      return p.maneuver_id;
    }
  }
  return {};
}

json check_result_to_json(const ev::CheckResult& r) {
  json root;
  root["schema"] = kResultsSchemaId;
  root["tool"] = {{"name", "fqcheck"}, {"version", r.fqcheck_version}};
  root["criteria"] = {
      {"file", r.criteria_file}, {"spec", r.criteria_spec}, {"title", r.criteria_title}};
  root["level"] = r.level;
  json overrides = json::array();
  for (const auto& [name, value] : r.parameter_overrides) {
    json o{{"name", name}};
    put_number(o, "value", value);
    overrides.push_back(std::move(o));
  }
  root["parameter_overrides"] = std::move(overrides);
  root["condition_scope"] = r.condition_scope;
  root["configuration_scope"] = r.configuration_scope;

  VerdictCounts all, gated;
  json per_configuration = json::array();
  json cases = json::array();
  for (const auto& c : r.cases) {
    json cj;
    cj["file"] = case_name(c.case_file);
    cj["aircraft"] = c.case_file.aircraft_name;
    cj["class"] = std::string(aircraft_class_name(c.case_file.aircraft_class));
    json conditions = json::array();
    for (const auto& cond : c.conditions) {
      const auto& fc = cond.condition;
      json k;
      k["id"] = fc.id;
      k["name"] = fc.name;
      k["category"] = std::string(category_name(fc.category));
      put_number(k, "true_airspeed_ft_s", fc.true_airspeed_ft_s);
      put_number(k, "altitude_ft", fc.altitude_ft);
      put_number(k, "flight_path_angle_deg", fc.flight_path_angle_deg);
      put_number(k, "trim_alpha_deg", fc.trim_alpha_deg);
      json configurations = json::array();
      for (const auto& cfg : cond.configurations) {
        auto [doc, counts] = configuration_json(cfg);
        all.add(counts);
        if (cfg.gated) gated.add(counts);
        per_configuration.push_back(
            {{"case", case_name(c.case_file)},
             {"condition", fc.id},
             {"configuration", cfg.id},
             {"gated", cfg.gated},
             {"result", std::string(configuration_status_name(configuration_status(counts)))},
             {"counts", counts_json(counts)}});
        configurations.push_back(std::move(doc));
      }
      k["configurations"] = std::move(configurations);
      conditions.push_back(std::move(k));
    }
    cj["conditions"] = std::move(conditions);
    cases.push_back(std::move(cj));
  }
  root["cases"] = std::move(cases);
  const bool pass = r.gated_pass();
  root["summary"] = {{"gated_pass", pass},
                     {"result", pass ? "pass" : "fail"},
                     {"counts", counts_json(all)},
                     {"gated_counts", counts_json(gated)},
                     {"configurations", per_configuration}};
  return root;
}

std::string check_result_to_json_text(const ev::CheckResult& result, int indent) {
  return check_result_to_json(result).dump(indent, ' ', false, json::error_handler_t::replace);
}

}  // namespace fqcheck::report
