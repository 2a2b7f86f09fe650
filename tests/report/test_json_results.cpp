#include <catch2/catch.hpp>
#include <functional>
#include <set>

#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/io/case_file.hpp"
#include "fqcheck/report/json_results.hpp"
#include "sample_check_result.hpp"
#include "support.hpp"

using nlohmann::json;
using namespace fqcheck;
using namespace fqcheck::testing;

namespace {

const json& find_by(const json& array, const std::string& key, const std::string& value) {
  for (const auto& x : array) {
    if (x.contains(key) && x[key] == value) return x;
  }
  FAIL("no element with " << key << " = " << value);
  return array;  // not reached
}

const json& aggregate_of(const json& cfg, const std::string& requirement) {
  for (const auto& v : cfg["verdicts"]) {
    if (v["requirement_id"] == requirement && v["aggregate"] == true) return v;
  }
  FAIL("no aggregate verdict for " << requirement);
  return cfg;
}

const json& sas_of(const json& doc) {
  return find_by(doc["cases"][0]["conditions"][0]["configurations"], "id", "sas");
}

json& sas_mut(json& doc) {
  return doc["cases"][0]["conditions"][0]["configurations"][0];
}

// Validates `doc` against docs/results-schema.json with python3-jsonschema (draft 2020-12).
// Returns the validator's exit code; a missing python3 / jsonschema fails the test.
int validate_with_schema(const json& doc, std::string& output) {
  const auto dir = scratch_dir();
  const auto check = run_command("/usr/bin/python3 -c 'import jsonschema'", dir);
  INFO("python3 with the jsonschema module is required (Debian package python3-jsonschema): "
       << check.output);
  REQUIRE(check.exit_code == 0);
  write_text(dir / "validate.py",
             "import json, sys, jsonschema\n"
             "schema = json.load(open(sys.argv[1]))\n"
             "jsonschema.Draft202012Validator.check_schema(schema)\n"
             "doc = json.load(open(sys.argv[2]))\n"
             "jsonschema.Draft202012Validator(schema).validate(doc)\n"
             "print('valid')\n");
  write_text(dir / "doc.json", doc.dump(2));
  const auto r = run_command("/usr/bin/python3 '" + (dir / "validate.py").string() + "' '" +
                                 source_path("docs/results-schema.json") + "' '" +
                                 (dir / "doc.json").string() + "'",
                             dir);
  output = r.output;
  std::filesystem::remove_all(dir);
  return r.exit_code;
}

}  // namespace

TEST_CASE("results JSON: header - case - condition - configuration", "[report][json]") {
  const auto doc = report::check_result_to_json(sample_check_result());
  CHECK(doc["schema"] == "fqcheck-results/2");
  CHECK(doc["tool"]["name"] == "fqcheck");
  CHECK(doc["tool"]["version"] == "0.1.0");
  CHECK(doc["criteria"]["file"] == "criteria/mil-f-8785c.toml");
  CHECK(doc["criteria"]["spec"] == "MIL-F-8785C");
  CHECK(doc["level"] == 1);
  CHECK(doc["parameter_overrides"] == json::array());  // none in the sample
  CHECK(doc["condition_scope"] == json::array());
  CHECK(doc["configuration_scope"] == json::array());
  REQUIRE(doc["cases"].size() == 1);
  const auto& c = doc["cases"][0];
  CHECK(c["file"] == "cases/mc135.toml");
  CHECK(c["aircraft"] == "MC-135");
  CHECK(c["class"] == "III");
  const auto& cond = c["conditions"][0];
  CHECK(cond["id"] == "cruise1");
  CHECK(cond["category"] == "B");
  CHECK(cond["true_airspeed_ft_s"] == 800.0);
  REQUIRE(cond["configurations"].size() == 2);
  const auto& sas = sas_of(doc);
  CHECK(sas["name"] == "Yaw damper");
  CHECK(sas["gated"] == true);
  CHECK(sas["modes"]["dutch_roll"]["damping_ratio"] == 0.3);
  CHECK(sas["modes"]["dutch_roll"]["natural_frequency_rad_s"] == 1.5);
  CHECK(sas["modes"]["roll"]["time_constant_s"] == 0.8);
  CHECK(sas["modes"]["spiral"].is_null());                    // not identified
  CHECK(sas["modes"]["roll"]["time_to_double_s"].is_null());  // absent optional: no text
  CHECK_FALSE(sas["modes"]["roll"].contains("time_to_double_s_text"));
  CHECK(sas["context"]["dutch_roll_period_s"]["value"] == 4.4);
  CHECK(sas["context"]["dutch_roll_period_s"]["source"] == "trace: rudder_doublet_5");
  CHECK(sas["context"]["roll_mode_time_constant_s"].is_null());
}

TEST_CASE("results JSON: maneuvers - measurements and provenance", "[report][json]") {
  const auto doc = report::check_result_to_json(sample_check_result());
  const auto& sas = sas_of(doc);
  const auto& release = find_by(sas["maneuvers"], "id", "bank_release_20");
  CHECK(release["kind"] == "bank-release");
  CHECK(release["purpose"] == "spiral");
  CHECK(release["hold_s"].is_null());
  CHECK(release["hold_s_text"] == "inf");
  CHECK(release["stop_bank_change_deg_text"] == "nan");
  CHECK(release["timing"]["input_end_s_text"] == "nan");
  const auto& t2 = release["measurements"][0];
  CHECK(t2["id"] == "bank_release_20/spiral_time_to_double");
  CHECK(t2["status"] == "measured");
  CHECK(t2["value"].is_null());
  CHECK(t2["value_text"] == "inf");
  CHECK(t2["provenance"]["notes"][0] == "convergent spiral: time to double is +inf");

  const auto& step = find_by(sas["maneuvers"], "id", "aileron_step_20");
  CHECK(step["input_removed_s"] == 3.2);
  CHECK(step["timing"]["input_end_s"] == 3.2);
  REQUIRE(step["clipped_intervals"].size() == 1);
  CHECK(step["clipped_intervals"][0]["saturation"] == "rudder_limiter");
  CHECK(step["clipped_intervals"][0]["side"] == "upper");
  CHECK(step["clipped_intervals"][0]["end_s"] == 1.25);
  REQUIRE(step["measurements"].size() == 3);
  // The same metric twice on one maneuver: unique ids.
  CHECK(step["measurements"][0]["id"] == "aileron_step_20/roll_performance_ratio");
  CHECK(step["measurements"][1]["id"] == "aileron_step_20/roll_performance_ratio#2");
  const auto& posc = step["measurements"][2];
  CHECK(posc["status"] == "indeterminate");
  CHECK(posc["value_text"] == "nan");
  CHECK(posc["reason"] == kAwkwardReason);

  const auto& doublet = find_by(sas["maneuvers"], "id", "rudder_doublet_5");
  const auto& p = doublet["measurements"][0]["provenance"];
  CHECK(p["channel"] == "beta");
  CHECK(p["window"]["start_s"] == 2.0);
  CHECK(p["window"]["end_s"] == 40.0);
  CHECK(p["points"][1]["role"] == "peak 2");
  CHECK(p["points"][1]["time_s"] == 7.5);
  CHECK(p["parameters"][1]["name"] == "log_decrement");
  CHECK(p["parameters"][1]["value"] == 1.95);
  const auto& table = p["tables"][0];
  CHECK(table["columns"][2] == "ratio");
  CHECK(table["rows"][0][2] == 5.7);
  CHECK(table["rows"][1][1].is_null());
  REQUIRE(table["non_finite_cells"].size() == 2);
  CHECK(table["non_finite_cells"][0] == json({{"row", 1}, {"column", 1}, {"text", "inf"}}));
  CHECK(table["non_finite_cells"][1] == json({{"row", 1}, {"column", 2}, {"text", "nan"}}));
}

TEST_CASE("results JSON: verdicts reference the measurements they used", "[report][json]") {
  const auto doc = report::check_result_to_json(sample_check_result());
  const auto& sas = sas_of(doc);
  REQUIRE(sas["verdicts"].size() == 9);  // 4 per-maneuver + 5 aggregates

  const auto& dr = aggregate_of(sas, "8785C-3.3.1.1");
  CHECK(dr["status"] == "pass");
  CHECK(dr["maneuver_id"].is_null());
  CHECK(dr["governing_maneuver_id"] == "rudder_doublet_5");
  CHECK(dr["paragraph"] == "3.3.1.1");
  CHECK(dr["comparator"] == ">=");
  CHECK(dr["limit"] == 0.08);
  CHECK(dr["level_evaluated"] == 1);
  CHECK(dr["level_achieved"] == 1);
  CHECK(dr["class"] == "III");
  CHECK(dr["category"] == "B");
  REQUIRE(dr["checks"].size() == 2);
  CHECK(dr["checks"][1]["name"] == "natural frequency");
  CHECK(dr["checks"][1]["margin"] == 1.12);
  CHECK(dr["measurement_ids"] == json({"rudder_doublet_5/dutch_roll_damping_ratio",
                                       "rudder_doublet_5/dutch_roll_natural_frequency",
                                       "configuration/dutch_roll_bank_sideslip_ratio"}));
  // |phi/beta|_d is held by no maneuver: written once, though two verdicts use it.
  REQUIRE(sas["configuration_measurements"].size() == 1);
  CHECK(sas["configuration_measurements"][0]["id"] ==
        "configuration/dutch_roll_bank_sideslip_ratio");
  CHECK(sas["configuration_measurements"][0]["value"] == 1.2);

  const auto& per = sas["verdicts"][0];
  CHECK(per["aggregate"] == false);
  CHECK(per["maneuver_id"] == "rudder_doublet_5");
  CHECK_FALSE(per.contains("governing_maneuver_id"));

  const auto& spiral = aggregate_of(sas, "8785C-3.3.1.3");
  CHECK(spiral["status"] == "pass");
  CHECK(spiral["comparator"] == ">");
  CHECK(spiral["value"].is_null());
  CHECK(spiral["value_text"] == "inf");
  CHECK(spiral["margin_text"] == "inf");
  CHECK(spiral["limit"] == 20.0);

  const auto& roll = aggregate_of(sas, "8785C-3.3.4");
  CHECK(roll["status"] == "fail");
  CHECK(roll["margin"] == -0.1);
  CHECK(roll["measurement_ids"] == json({"aileron_step_20/roll_performance_ratio#2"}));

  const auto& posc = aggregate_of(sas, "8785C-3.3.2.2");
  CHECK(posc["status"] == "indeterminate");
  CHECK(posc["reason"] == kAwkwardReason);
  CHECK(posc["value_text"] == "nan");

  const auto& na = aggregate_of(sas, "8785C-3.3.2.4");
  CHECK(na["status"] == "not_applicable");
  CHECK(na["governing_maneuver_id"].is_null());  // no per-maneuver verdicts
  CHECK(na["level_achieved"].is_null());
}

TEST_CASE("results JSON: counts and gated result", "[report][json]") {
  SECTION("a gated failure fails the run") {
    const auto doc = report::check_result_to_json(sample_check_result());
    const auto& sas = sas_of(doc);
    CHECK(sas["counts"] == json({{"pass", 2},
                                 {"fail", 1},
                                 {"indeterminate", 1},
                                 {"not_applicable", 1},
                                 {"waived", 0},
                                 {"total", 5}}));
    const auto& s = doc["summary"];
    CHECK(s["gated_pass"] == false);
    CHECK(s["result"] == "fail");
    CHECK(s["counts"] == json({{"pass", 2},
                               {"fail", 2},
                               {"indeterminate", 1},
                               {"not_applicable", 1},
                               {"waived", 0},
                               {"total", 6}}));
    CHECK(s["configurations"][0]["result"] == "fail");
    CHECK(s["gated_counts"] == sas["counts"]);
    REQUIRE(s["configurations"].size() == 2);
    CHECK(s["configurations"][1]["configuration"] == "basic");
    CHECK(s["configurations"][1]["gated"] == false);
    CHECK(s["configurations"][1]["result"] == "fail");
    CHECK(s["configurations"][1]["counts"]["fail"] == 1);
  }
  SECTION("a failure of a non-gated configuration does not") {
    auto r = sample_check_result();
    auto& verdicts = r.cases[0].conditions[0].configurations[0].verdicts;
    std::erase_if(verdicts, [](const criteria::Verdict& v) {
      return v.status == criteria::VerdictStatus::fail ||
             v.status == criteria::VerdictStatus::indeterminate;
    });
    const auto doc = report::check_result_to_json(r);
    CHECK(doc["summary"]["gated_pass"] == true);
    CHECK(doc["summary"]["result"] == "pass");
    CHECK(doc["summary"]["gated_counts"]["total"] == 3);
    CHECK(doc["summary"]["counts"]["fail"] == 1);
  }
  SECTION("indeterminate alone fails the gate") {
    auto r = sample_check_result();
    auto& verdicts = r.cases[0].conditions[0].configurations[0].verdicts;
    std::erase_if(verdicts, [](const criteria::Verdict& v) {
      return v.status == criteria::VerdictStatus::fail;
    });
    const auto doc = report::check_result_to_json(r);
    CHECK(doc["summary"]["result"] == "fail");
    CHECK(doc["summary"]["gated_counts"]["indeterminate"] == 1);
    // the configuration says why: nothing failed, something is indeterminate
    CHECK(doc["summary"]["configurations"][0]["result"] == "indeterminate");
  }
  SECTION("pass and not applicable only: the configuration passes") {
    auto r = sample_check_result();
    auto& verdicts = r.cases[0].conditions[0].configurations[0].verdicts;
    std::erase_if(verdicts, [](const criteria::Verdict& v) {
      return v.status == criteria::VerdictStatus::fail ||
             v.status == criteria::VerdictStatus::indeterminate;
    });
    const auto doc = report::check_result_to_json(r);
    CHECK(doc["summary"]["configurations"][0]["result"] == "pass");
    CHECK(doc["summary"]["configurations"][0]["counts"]["not_applicable"] == 1);
  }
}

TEST_CASE("results JSON: waived verdicts counted apart and left out of the result",
          "[report][json][schema]") {
  auto r = sample_check_result();
  auto& sas = r.cases[0].conditions[0].configurations[0];
  Waiver w;
  w.requirement = "3.3.4";
  w.reason = "roll performance waived for the SAS study";
  w.reference = "Deviation DR-0042";
  for (auto& v : sas.verdicts) {
    if (v.requirement_id == "8785C-3.3.4") v.waiver = w;  // the per-maneuver verdict too
  }
  auto doc = report::check_result_to_json(r);
  const auto& cfg = sas_of(doc);
  // the fail is counted under "waived" only: the configuration is no longer "fail"
  CHECK(cfg["counts"] == json({{"pass", 2},
                               {"fail", 0},
                               {"indeterminate", 1},
                               {"not_applicable", 1},
                               {"waived", 1},
                               {"total", 5}}));
  CHECK(doc["summary"]["configurations"][0]["result"] == "indeterminate");
  CHECK(doc["summary"]["counts"]["waived"] == 1);
  CHECK(doc["summary"]["counts"]["total"] == 6);
  const auto& v = aggregate_of(cfg, "8785C-3.3.4");
  CHECK(v["status"] == "fail");  // a waived fail is still a fail
  CHECK(v["waiver"] == json({{"requirement", "3.3.4"},
                             {"configuration", nullptr},
                             {"condition", nullptr},
                             {"reason", "roll performance waived for the SAS study"},
                             {"reference", "Deviation DR-0042"}}));
  CHECK(aggregate_of(cfg, "8785C-3.3.1.1")["waiver"].is_null());
  std::string out;
  int rc = validate_with_schema(doc, out);
  INFO(out);
  CHECK(rc == 0);

  SECTION("waiving the indeterminate one too leaves a pass") {
    for (auto& v : sas.verdicts) {
      if (v.requirement_id == "8785C-3.3.2.2") {
        v.waiver = w;
        v.waiver->configuration = "sas";
        v.waiver->condition = "cruise1";
      }
    }
    doc = report::check_result_to_json(r);
    CHECK(doc["summary"]["configurations"][0]["result"] == "pass");
    CHECK(sas_of(doc)["counts"]["waived"] == 2);
    CHECK(aggregate_of(sas_of(doc), "8785C-3.3.2.2")["waiver"]["configuration"] == "sas");
    rc = validate_with_schema(doc, out);
    INFO(out);
    CHECK(rc == 0);
  }
}

TEST_CASE("results JSON: parameter overrides and scopes at the top level",
          "[report][json][schema]") {
  auto r = sample_check_result();
  r.parameter_overrides = {{"K_F", 0.3}, {"K_A", 125.0}};
  r.condition_scope = {"cruise1"};
  r.configuration_scope = {"sas", "basic"};
  const auto doc = report::check_result_to_json(r);
  CHECK(doc["parameter_overrides"] ==
        json({{{"name", "K_A"}, {"value", 125.0}}, {{"name", "K_F"}, {"value", 0.3}}}));
  CHECK(doc["condition_scope"] == json({"cruise1"}));
  CHECK(doc["configuration_scope"] == json({"sas", "basic"}));
  std::string out;
  const int rc = validate_with_schema(doc, out);
  INFO(out);
  CHECK(rc == 0);
}

TEST_CASE("results JSON text: no inf/NaN literals - invalid UTF-8 replaced", "[report][json]") {
  auto r = sample_check_result();
  r.cases[0].case_file.aircraft_name = "bad \xff byte";
  std::string text;
  REQUIRE_NOTHROW(text = report::check_result_to_json_text(r));
  CHECK(text.find("NaN") == std::string::npos);
  CHECK(text.find("Infinity") == std::string::npos);
  const auto back = json::parse(text);
  CHECK(back["cases"][0]["aircraft"] == "bad \xEF\xBF\xBD byte");
  CHECK(back["schema"] == "fqcheck-results/2");
}

TEST_CASE("results JSON validates against docs/results-schema.json", "[report][json][schema]") {
  std::string out;
  SECTION("the sample") {
    const int rc = validate_with_schema(report::check_result_to_json(sample_check_result()), out);
    INFO(out);
    CHECK(rc == 0);
  }
  SECTION("an empty result") {
    const int rc = validate_with_schema(report::check_result_to_json({}), out);
    INFO(out);
    CHECK(rc == 0);
  }
}

TEST_CASE("broken results documents fail the schema", "[report][json][schema]") {
  struct Breakage {
    const char* name;
    std::function<void(json&)> apply;
  };
  const std::vector<Breakage> breakages = {
      {"old schema id", [](json& d) { d["schema"] = "fqcheck-results/1"; }},
      {"missing summary", [](json& d) { d.erase("summary"); }},
      {"number as text", [](json& d) { sas_mut(d)["verdicts"][0]["value"] = "0.31"; }},
      {"non-finite null without its text",
       [](json& d) {
         auto& cfg = d["cases"][0]["conditions"][0]["configurations"][0];
         cfg["maneuvers"][1]["measurements"][0].erase("value_text");
       }},
      {"text beside a finite number",
       [](json& d) {
         auto& cfg = d["cases"][0]["conditions"][0]["configurations"][0];
         cfg["verdicts"][0]["value_text"] = "inf";
       }},
      {"unknown verdict status", [](json& d) { sas_mut(d)["verdicts"][1]["status"] = "maybe"; }},
      {"unknown field", [](json& d) { d["cases"][0]["colour"] = "red"; }},
      {"aggregate with a maneuver id",
       [](json& d) {
         auto& cfg = d["cases"][0]["conditions"][0]["configurations"][0];
         cfg["verdicts"][1]["maneuver_id"] = "rudder_doublet_5";
       }},
      {"negative count", [](json& d) { d["summary"]["counts"]["pass"] = -1; }},
      {"counts without waived", [](json& d) { d["summary"]["counts"].erase("waived"); }},
      {"unknown configuration result",
       [](json& d) { d["summary"]["configurations"][0]["result"] = "waived"; }},
      {"verdict without its waiver field",
       [](json& d) { sas_mut(d)["verdicts"][0].erase("waiver"); }},
      {"waiver without reference",
       [](json& d) {
         sas_mut(d)["verdicts"][0]["waiver"] = {{"requirement", "3.3.1.1"},
                                                {"configuration", nullptr},
                                                {"condition", nullptr},
                                                {"reason", "r"}};
       }},
      {"override value as text",
       [](json& d) {
         d["parameter_overrides"] = {{{"name", "K_A"}, {"value", "125"}}};
       }},
      {"missing scope", [](json& d) { d.erase("condition_scope"); }},
  };
  const auto good = report::check_result_to_json(sample_check_result());
  for (const auto& b : breakages) {
    DYNAMIC_SECTION(b.name) {
      auto doc = good;
      b.apply(doc);
      std::string out;
      const int rc = validate_with_schema(doc, out);
      INFO(out);
      CHECK(rc != 0);
      CHECK(out.find("ValidationError") != std::string::npos);
    }
  }
}

TEST_CASE("results JSON of a real check (MC-135 - 8785C) validates - counts agree",
          "[report][json][schema]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  const auto crit = criteria::load_criteria(source_path("criteria/mil-f-8785c.toml"));
  evaluation::CheckOptions options;
  options.gate = {"sas"};
  evaluation::CheckResult r;
  r.criteria_file = "criteria/mil-f-8785c.toml";
  r.criteria_spec = crit.spec;
  r.criteria_title = crit.title;
  r.fqcheck_version = "test";
  r.cases.push_back(evaluation::check_case(c, crit, options));
  const auto doc = report::check_result_to_json(r);
  std::string out;
  const int rc = validate_with_schema(doc, out);
  INFO(out);
  CHECK(rc == 0);

  // Counts recomputed here from the CheckResult, independently of the writer.
  int aggregates = 0, failing_gated = 0, configurations = 0;
  for (const auto& cond : r.cases[0].conditions) {
    for (const auto& cfg : cond.configurations) {
      ++configurations;
      for (const auto& v : cfg.verdicts) {
        if (!v.aggregate) continue;
        ++aggregates;
        if (cfg.gated && (v.status == criteria::VerdictStatus::fail ||
                          v.status == criteria::VerdictStatus::indeterminate)) {
          ++failing_gated;
        }
      }
    }
  }
  REQUIRE(aggregates > 0);
  CHECK(doc["summary"]["counts"]["total"] == aggregates);
  CHECK(doc["summary"]["configurations"].size() == static_cast<std::size_t>(configurations));
  CHECK(doc["summary"]["gated_pass"] == (failing_gated == 0));
  const auto& g = doc["summary"]["gated_counts"];
  CHECK(g["fail"].get<int>() + g["indeterminate"].get<int>() == failing_gated);
  // Every id a verdict names exists in its configuration.
  for (const auto& cond : doc["cases"][0]["conditions"]) {
    for (const auto& cfg : cond["configurations"]) {
      std::set<std::string> ids;
      for (const auto& m : cfg["maneuvers"]) {
        for (const auto& x : m["measurements"])
          CHECK(ids.insert(x["id"].get<std::string>()).second);
      }
      for (const auto& x : cfg["configuration_measurements"]) {
        CHECK(ids.insert(x["id"].get<std::string>()).second);
      }
      for (const auto& v : cfg["verdicts"]) {
        for (const auto& id : v["measurement_ids"]) CHECK(ids.count(id.get<std::string>()) == 1);
      }
    }
  }
}
