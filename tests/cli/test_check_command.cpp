// `fqcheck check` end to end on the shipped MC-135 case: exit codes, gating, the committed
// reports kept up to date, bad inputs leaving existing outputs intact.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace fqcheck::testing;
namespace fs = std::filesystem;

TEST_CASE("the committed MC-135 reports are up to date with the code", "[cli][reports]") {
  const auto dir = fresh_temp_dir("reports-current");
  const auto r = run_fqcheck("check cases/mc135.toml --criteria criteria/mil-f-8785a.toml --out '" +
                             dir.string() + "' --quiet");
  REQUIRE((r.status == 0 || r.status == 1));
  const fs::path committed = fs::path(FQCHECK_SOURCE_DIR) / "reports" / "mc135";
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir / "mc135")) {
    INFO("regenerate with ./scripts/setup.sh: " << e.path().filename());
    REQUIRE(fs::exists(committed / e.path().filename()));
    CHECK(read_file(e.path()) == read_file(committed / e.path().filename()));
    ++files;
  }
  CHECK(files == 4);  // README.md + one page per flight condition
}

TEST_CASE("the basic airframe fails the Dutch-roll requirement in all three conditions",
          "[cli][mc135]") {
  const auto dir = fresh_temp_dir("check-json");
  const auto json_path = dir / "r.json";
  const auto junit_path = dir / "r.xml";
  const auto r =
      run_fqcheck("check cases/mc135.toml --criteria criteria/mil-f-8785a.toml --json '" +
                  json_path.string() + "' --junit '" + junit_path.string() + "' --quiet");
  REQUIRE(r.status == 1);  // the basic airframe is gated by default and fails
  // The JUnit file of the real run is well-formed XML (a real parser, libxml2's xmllint).
  REQUIRE(std::system("command -v xmllint > /dev/null") == 0);
  CHECK(std::system(("xmllint --noout '" + junit_path.string() + "'").c_str()) == 0);
  CHECK(read_file(junit_path).find("<failure") != std::string::npos);
  const auto j = nlohmann::json::parse(read_file(json_path));
  std::size_t seen = 0;
  for (const auto& c : j.at("cases")) {
    for (const auto& cond : c.at("conditions")) {
      for (const auto& cfg : cond.at("configurations")) {
        if (cfg.at("id") != "basic") continue;
        for (const auto& v : cfg.at("verdicts")) {
          if (v.at("paragraph") == "3.3.1.1" && v.at("aggregate") == true) {
            CHECK(v.at("status") == "fail");
            ++seen;
          }
        }
      }
    }
  }
  CHECK(seen == 3);
}

TEST_CASE("every verdict is consistent with its value - comparator and limit", "[cli][mc135]") {
  const auto dir = fresh_temp_dir("check-consistency");
  const auto json_path = dir / "r.json";
  for (const char* crit : {"criteria/mil-f-8785a.toml", "criteria/mil-f-8785c.toml"}) {
    const auto r = run_fqcheck(std::string("check cases/mc135.toml --criteria ") + crit +
                               " --json '" + json_path.string() + "' --quiet");
    REQUIRE((r.status == 0 || r.status == 1));
    const auto j = nlohmann::json::parse(read_file(json_path));
    std::size_t graded = 0;
    for (const auto& c : j.at("cases")) {
      for (const auto& cond : c.at("conditions")) {
        for (const auto& cfg : cond.at("configurations")) {
          for (const auto& v : cfg.at("verdicts")) {
            const std::string status = v.at("status");
            if (status != "pass" && status != "fail") continue;
            if (!v.at("value").is_number() || !v.at("limit").is_number()) continue;
            const double value = v.at("value"), limit = v.at("limit");
            const std::string cmp = v.at("comparator");
            const bool ok = cmp == ">="   ? value >= limit
                            : cmp == "<=" ? value <= limit
                            : cmp == ">"  ? value > limit
                                          : value < limit;
            INFO(crit << " " << cond.at("id") << " " << cfg.at("id") << " " << v.at("paragraph")
                      << " " << value << " " << cmp << " " << limit);
            // The primary check decides unless another check of the rule failed.
            if (status == "pass") CHECK(ok);
            if (status == "fail" && ok) {
              bool another_failed = false;
              for (const auto& ch : v.at("checks")) {
                if (ch.at("decides") == true && ch.at("passed") == false) another_failed = true;
              }
              CHECK(another_failed);
            }
            ++graded;
          }
        }
      }
    }
    CHECK(graded > 50);
  }
}

TEST_CASE("MIL-F-8785C grading reports Levels", "[cli][mc135]") {
  const auto dir = fresh_temp_dir("check-8785c");
  const auto json_path = dir / "r.json";
  const auto r =
      run_fqcheck("check cases/mc135.toml --criteria criteria/mil-f-8785c.toml --json '" +
                  json_path.string() + "' --quiet");
  REQUIRE((r.status == 0 || r.status == 1));
  const auto j = nlohmann::json::parse(read_file(json_path));
  std::size_t with_level = 0;
  for (const auto& cond : j.at("cases").at(0).at("conditions")) {
    for (const auto& cfg : cond.at("configurations")) {
      for (const auto& v : cfg.at("verdicts")) {
        if (v.at("aggregate") == true && v.contains("level_achieved") &&
            v.at("level_achieved").is_number_integer()) {
          ++with_level;
        }
      }
    }
  }
  CHECK(with_level > 20);
}

TEST_CASE("gate ids are checked - gated failures set exit 1", "[cli]") {
  // The cruise SAS has an indeterminate p_osc/p_av and (Cruise 2) a failing Dutch roll, so
  // gating the SAS alone still exits 1 (tests/evaluation/test_check_case.cpp shows a gate that
  // passes); an unknown gate is a usage error.
  const auto sas =
      run_fqcheck("check cases/mc135.toml --criteria criteria/mil-f-8785a.toml --gate sas --quiet");
  CHECK(sas.status == 1);
  const auto bad = run_fqcheck("check cases/mc135.toml --gate nosuch --quiet");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.out, Catch::Contains("no configuration 'nosuch'"));
}

TEST_CASE("bad inputs give exit 2 with a located message and leave existing reports intact",
          "[cli]") {
  const auto dir = fresh_temp_dir("check-bad");
  fs::create_directories(dir / "mc135");
  const std::string sentinel = "previous report\n";
  { std::ofstream(dir / "mc135" / "README.md") << sentinel; }
  const auto bad_case = dir / "bad.toml";
  {
    std::ofstream(bad_case)
        << "format = \"fqcheck-case/1\"\n[aircraft]\nname = \"x\"\nclass = \"III\"\n"
           "[[condition]]\nid = \"c\"\ncategory = \"B\"\ntrue_airspeed_ft_s = -5\n";
  }
  const auto bad_criteria = dir / "bad-criteria.toml";
  { std::ofstream(bad_criteria) << "schema = \"fqcheck-criteria/1\"\n[[requirement]\nid = 1\n"; }
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"check '" + bad_case.string() + "' --out '" + dir.string() + "'",
       "bad.toml:8:22: condition.c.true_airspeed_ft_s: must be positive"},
      {"check cases/mc135.toml --criteria '" + bad_criteria.string() + "' --out '" + dir.string() +
           "'",
       "bad-criteria.toml:2"},
      {"check cases/nosuch.toml --out '" + dir.string() + "'", "cannot open case file"},
      {"check cases/mc135.toml --level 7 --out '" + dir.string() + "'", "Level 7"},
      {"check", "case is required"},
  };
  for (const auto& c : cases) {
    INFO(c.args);
    const auto r = run_fqcheck(c.args);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Catch::Contains(c.expect));
    CHECK(read_file(dir / "mc135" / "README.md") == sentinel);
  }
}

TEST_CASE("model cross-checks reach the JSON and the summary and the gate", "[cli][mc135]") {
  const auto dir = fresh_temp_dir("check-cross");
  const auto json_path = dir / "r.json";
  const auto base =
      "check cases/mc135.toml --criteria criteria/mil-f-8785c.toml --gate basic --json '" +
      json_path.string() + "'";
  const auto r = run_fqcheck(base);
  REQUIRE(r.status == 1);
  CHECK(r.out.find("model cross-checks:") != std::string::npos);
  const auto j = nlohmann::json::parse(read_file(json_path));
  // Cruise 1 basic: 3.3.1.2 graded on the roll root (1.61 s), its pulse reading (1.01 s)
  // flagged beside it
  const auto& c1 = j["cases"][0]["conditions"][0]["configurations"][0];
  REQUIRE(c1["id"] == "basic");
  bool tau_checked = false;
  for (const auto& v : c1["verdicts"]) {
    if (v["requirement_id"] == "8785C-3.3.1.2" && v["aggregate"] == true) {
      CHECK(v["basis"] == "modes");
      CHECK(v["governing_maneuver_id"] == "linear_model");
      CHECK(v["status"] == "fail");
      CHECK(v["model_disagreement"] == true);
      CHECK(v["value"].get<double>() == Approx(1.6126).epsilon(1e-3));
      tau_checked = true;
    }
  }
  CHECK(tau_checked);
  std::size_t disagree = 0, agree = 0;
  for (const auto& m : c1["maneuvers"])
    for (const auto& x : m["cross_checks"]) {
      disagree += x["outcome"] == "disagree";
      agree += x["outcome"] == "agree";
    }
  CHECK(disagree >= 1);  // the roll-mode reading
  CHECK(agree >= 4);     // the Dutch-roll readings of the basic airframe
  // --gate-on-disagreement says so in the result line
  const auto g = run_fqcheck(base + " --gate-on-disagreement");
  CHECK(g.status == 1);
  CHECK(g.out.find("--gate-on-disagreement: exit 1") != std::string::npos);
}

TEST_CASE("a compliant airplane exits 0 under 8785C: 3.3.1.4 not applicable with real roots",
          "[cli]") {
  // The Navion (NASA CR-96008, tests/data/airplanes/navion.toml): every 8785C requirement is
  // met or not applicable; before 3.3.1.4 was graded from the modes no 8785C check could
  // exit 0.
  const auto dir = fresh_temp_dir("navion");
  const auto json_path = dir / "r.json";
  const auto r = run_fqcheck(
      "check tests/data/airplanes/navion.toml --criteria criteria/mil-f-8785c.toml --json '" +
      json_path.string() + "'");
  INFO(r.out);
  CHECK(r.status == 0);
  const auto j = nlohmann::json::parse(read_file(json_path));
  std::size_t rs = 0;
  for (const auto& cond : j["cases"][0]["conditions"])
    for (const auto& v : cond["configurations"][0]["verdicts"])
      if (v["requirement_id"] == "8785C-3.3.1.4" && v["aggregate"] == true) {
        CHECK(v["status"] == "not_applicable");
        CHECK_THAT(v["reason"].get<std::string>(), Catch::Contains("real"));
        ++rs;
      }
  CHECK(rs == 2);
}
