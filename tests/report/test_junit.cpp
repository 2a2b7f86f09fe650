#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/io/case_file.hpp"
#include "fqcheck/report/junit.hpp"
#include "sample_check_result.hpp"
#include "support.hpp"

using namespace fqcheck;
using namespace fqcheck::testing;

namespace {

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The opening tag of the element whose start contains `marker`.
std::string tag_containing(const std::string& xml, const std::string& marker) {
  const auto at = xml.find(marker);
  if (at == std::string::npos) return {};
  const auto open = xml.rfind('<', at);
  return xml.substr(open, xml.find('>', at) - open + 1);
}

// xmllint --noout exit code; a missing xmllint fails the test.
int xmllint(const std::string& xml, std::string& output) {
  const auto dir = scratch_dir();
  const auto check = run_command("command -v xmllint", dir);
  INFO("xmllint is required (Debian package libxml2-utils)");
  REQUIRE(check.exit_code == 0);
  write_text(dir / "junit.xml", xml);
  const auto r = run_command("xmllint --noout '" + (dir / "junit.xml").string() + "'", dir);
  output = r.output;
  std::filesystem::remove_all(dir);
  return r.exit_code;
}

}  // namespace

TEST_CASE("JUnit: suites - counts and status mapping", "[report][junit]") {
  const auto xml = report::check_result_to_junit(sample_check_result());
  CHECK(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0) == 0);
  CHECK(tag_containing(xml, "<testsuites") ==
        R"(<testsuites name="fqcheck MIL-F-8785C" tests="6" failures="1" errors="1" skipped="2">)");
  CHECK(tag_containing(xml, "name=\"mc135/cruise1/sas\"") ==
        R"(<testsuite name="mc135/cruise1/sas" tests="5" failures="1" errors="1" skipped="1">)");
  CHECK(tag_containing(xml, "name=\"mc135/cruise1/basic\"") ==
        R"(<testsuite name="mc135/cruise1/basic" tests="1" failures="0" errors="0" skipped="1">)");
  CHECK(count_of(xml, "<testsuite ") == 2);
  CHECK(count_of(xml, "<testcase ") == 6);  // aggregates only
  CHECK(count_of(xml, "<failure ") == 1);
  CHECK(count_of(xml, "<error ") == 1);
  CHECK(count_of(xml, "<skipped ") == 2);
  CHECK(xml.find(R"(<property name="gated" value="false"/>)") != std::string::npos);

  // pass: an empty testcase; classname = fqcheck.<case>.<condition>.<configuration>, name =
  // spec, paragraph and title
  CHECK(xml.find(R"(<testcase classname="fqcheck.mc135.cruise1.sas" )"
                 R"(name="MIL-F-8785C 3.3.1.3 Spiral stability"/>)") != std::string::npos);
  // fail: requirement, condition, configuration, value, comparator, limit, margin, Level,
  // maneuver of the worst verdict
  const auto failure = tag_containing(xml, "<failure ");
  CHECK(failure ==
        R"(<failure type="fail" message="MIL-F-8785C 3.3.4 at condition cruise1 (Cruise 1), )"
        R"(configuration sas (Yaw damper): roll_performance_ratio = 0.9, )"
        R"(required &gt;= 1, margin -0.1; Level 1 evaluated, no Level achieved; Class III, )"
        R"(Category B; maneuver aileron_step_20">)");
  // indeterminate: <error> with the place and the reason
  CHECK(tag_containing(xml, "<error ").find(R"(type="indeterminate")") != std::string::npos);
  CHECK(tag_containing(xml, "<error ")
            .find("indeterminate at condition cruise1 (Cruise 1), configuration sas (Yaw damper): "
                  "too_few_extrema") != std::string::npos);
  // not applicable: skipped with the place and the reason
  CHECK(xml.find(R"(<skipped message="not applicable at condition cruise1 (Cruise 1), )"
                 R"(configuration sas (Yaw damper): bank change 75 deg &gt; 60 deg)") !=
        std::string::npos);
  // not gated: skipped, the body says what it would have been
  CHECK(xml.find("<skipped message=\"not gated: status fail at condition cruise1 (Cruise 1), "
                 "configuration basic (Basic airframe)\">status if gated: fail\n") !=
        std::string::npos);
  CHECK(xml.find(R"(classname="fqcheck.mc135.cruise1.basic")") != std::string::npos);
}

TEST_CASE("JUnit: escaping and well-formedness", "[report][junit]") {
  auto r = sample_check_result();
  const auto xml = report::check_result_to_junit(r);
  // The title and reason carry < & " > ' ; checked escaped in attributes.
  CHECK(xml.find(R"(name="MIL-F-8785C 3.3.2.2 Roll rate oscillations &lt;p_osc/p_av&gt;")") !=
        std::string::npos);
  CHECK(xml.find(R"(configuration sas (Yaw damper): too_few_extrema: fewer than 2 peaks )"
                 R"(&lt;&amp;&quot;&gt; after &apos;input end&apos;")") != std::string::npos);
  std::string out;
  int rc = xmllint(xml, out);
  INFO(out);
  CHECK(rc == 0);

  SECTION("control characters, invalid UTF-8, newlines in names") {
    auto& cfg = r.cases[0].conditions[0].configurations[0];
    for (auto& v : cfg.verdicts) {
      if (v.requirement_id == "8785C-3.3.4") {
        v.title = std::string("bell\x07 nul") + '\0' +
                  " cr\r lf\n tab\t bad\xff FFFE\xEF\xBF\xBE ]]> end";
        v.notes.push_back("note with ]]> and \x1b[0m escape");
      }
    }
    cfg.id = "sas<&>";
    const auto bad = report::check_result_to_junit(r);
    CHECK(bad.find(R"(name="mc135/cruise1/sas&lt;&amp;&gt;")") != std::string::npos);
    // the classname keeps four dot-separated parts: the id's other characters become '_'
    CHECK(bad.find(R"(classname="fqcheck.mc135.cruise1.sas___")") != std::string::npos);
    CHECK(bad.find("bell\\u0007 nul\\u0000 cr&#13; lf&#10; tab&#9; bad\xEF\xBF\xBD FFFE\\uFFFE "
                   "]]&gt; end") != std::string::npos);
    rc = xmllint(bad, out);
    INFO(out);
    CHECK(rc == 0);
  }
}

TEST_CASE("xml_escape", "[report][junit]") {
  struct Row {
    std::string in;
    bool attribute;
    std::string out;
  };
  const std::vector<Row> rows = {
      {"plain", true, "plain"},
      {"a & b < c > d \" e ' f", true, "a &amp; b &lt; c &gt; d &quot; e &apos; f"},
      {"a & b < c > d \" e ' f", false, "a &amp; b &lt; c &gt; d &quot; e &apos; f"},
      {"tab\tlf\ncr\r", true, "tab&#9;lf&#10;cr&#13;"},
      {"tab\tlf\ncr\r", false, "tab\tlf\ncr&#13;"},
      {std::string("nul") + '\0', false, "nul\\u0000"},
      {"\x01\x1f\x7f", false, "\\u0001\\u001F\x7f"},  // DEL is an XML 1.0 Char
      {"\xC3\xA9t\xC3\xA9 \xE2\x80\x94 \xF0\x9F\x9B\xA9", true,
       "\xC3\xA9t\xC3\xA9 \xE2\x80\x94 \xF0\x9F\x9B\xA9"},              // valid UTF-8 kept
      {"\xff", false, "\xEF\xBF\xBD"},                                  // invalid byte
      {"\xC0\xAF", false, "\xEF\xBF\xBD\xEF\xBF\xBD"},                  // overlong '/'
      {"\xED\xA0\x80", false, "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD"},  // surrogate
      {"\xE2\x80", false, "\xEF\xBF\xBD\xEF\xBF\xBD"},                  // truncated
      {"\xEF\xBF\xBF", false, "\\uFFFF"},                               // not a Char
  };
  for (const auto& row : rows) {
    INFO("input: " << row.in);
    CHECK(report::xml_escape(row.in, row.attribute) == row.out);
  }
}

TEST_CASE("JUnit: an empty result is a well-formed empty report", "[report][junit]") {
  const auto xml = report::check_result_to_junit({});
  CHECK(tag_containing(xml, "<testsuites") ==
        R"(<testsuites name="fqcheck" tests="0" failures="0" errors="0" skipped="0">)");
  std::string out;
  const int rc = xmllint(xml, out);
  INFO(out);
  CHECK(rc == 0);
}

TEST_CASE("JUnit: requirements sharing paragraph and title get distinct testcase names",
          "[report][junit]") {
  auto r = sample_check_result();
  auto& cfg = r.cases[0].conditions[0].configurations[0];
  auto twin = cfg.verdicts.back();  // 3.3.2.4, aggregate, not applicable
  twin.requirement_id = "8785C-3.3.2.4-proverse";
  cfg.verdicts.push_back(twin);
  const auto xml = report::check_result_to_junit(r);
  CHECK(xml.find(R"x(name="MIL-F-8785C 3.3.2.4 Sideslip excursions (8785C-3.3.2.4)")x") !=
        std::string::npos);
  CHECK(xml.find(R"x(name="MIL-F-8785C 3.3.2.4 Sideslip excursions (8785C-3.3.2.4-proverse)")x") !=
        std::string::npos);
  CHECK(xml.find(R"(name="MIL-F-8785C 3.3.1.3 Spiral stability")") !=
        std::string::npos);  // unique: unchanged
  CHECK(tag_containing(xml, "name=\"mc135/cruise1/sas\"").find(R"(tests="6")") !=
        std::string::npos);
}

TEST_CASE("JUnit: the well-formedness check itself rejects broken XML", "[report][junit]") {
  std::string out;
  CHECK(xmllint("<testsuites><testsuite></testsuites>\n", out) != 0);
  CHECK(xmllint("<a b=\"x < y\"/>\n", out) != 0);  // what unescaped text would produce
}

namespace {

// Every <testcase> of a document, read by a real XML parser (python3's xml.etree): suite
// name, classname, name, and the element inside (failure / error / skipped) with its message
// and text.
struct ParsedCase {
  std::string suite, classname, name, kind, message, body;
};

std::vector<ParsedCase> parse_testcases(const std::string& xml) {
  const auto dir = scratch_dir();
  const auto check = run_command("/usr/bin/python3 -c 'import xml.etree.ElementTree'", dir);
  INFO("python3 is required: " << check.output);
  REQUIRE(check.exit_code == 0);
  write_text(dir / "junit.xml", xml);
  write_text(dir / "cases.py",
             "import json, sys, xml.etree.ElementTree as ET\n"
             "out = []\n"
             "for s in ET.parse(sys.argv[1]).getroot().iter('testsuite'):\n"
             "  for c in s.iter('testcase'):\n"
             "    kids = list(c)\n"
             "    k = kids[0] if kids else None\n"
             "    out.append({'suite': s.get('name'), 'classname': c.get('classname'),\n"
             "                'name': c.get('name'), 'kind': k.tag if k is not None else '',\n"
             "                'message': (k.get('message') or '') if k is not None else '',\n"
             "                'body': (k.text or '') if k is not None else ''})\n"
             "json.dump(out, open(sys.argv[2], 'w'))\n");
  const auto r =
      run_command("/usr/bin/python3 '" + (dir / "cases.py").string() + "' '" +
                      (dir / "junit.xml").string() + "' '" + (dir / "cases.json").string() + "'",
                  dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(dir / "cases.json");
  const auto j = nlohmann::json::parse(in);
  std::vector<ParsedCase> out;
  for (const auto& c : j) {
    out.push_back({c["suite"], c["classname"], c["name"], c["kind"], c["message"], c["body"]});
  }
  std::filesystem::remove_all(dir);
  return out;
}

std::vector<std::string> split_dots(const std::string& s) {
  std::vector<std::string> parts(1);
  for (char c : s) {
    if (c == '.') {
      parts.emplace_back();
    } else {
      parts.back() += c;
    }
  }
  return parts;
}

}  // namespace

TEST_CASE("JUnit: one stable classname per case condition and configuration", "[report][junit]") {
  auto r = sample_check_result();
  // A second case whose stem has dots, and the first one given twice.
  auto dotted = r.cases[0];
  dotted.case_file.path = "studies/mc135.v2.toml";
  r.cases.push_back(dotted);
  r.cases.push_back(r.cases[0]);
  const auto cases = parse_testcases(report::check_result_to_junit(r));
  REQUIRE(cases.size() == 18);  // 3 cases x 6 aggregates
  std::set<std::string> classnames;
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& c : cases) {
    INFO(c.classname);
    const auto parts = split_dots(c.classname);
    REQUIRE(parts.size() == 4);  // Jenkins splits at the last dot: no dot inside a part
    CHECK(parts[0] == "fqcheck");
    for (const auto& p : parts) CHECK_FALSE(p.empty());
    classnames.insert(c.classname);
    CHECK(pairs.insert({c.classname, c.name}).second);
  }
  CHECK(classnames ==
        std::set<std::string>{"fqcheck.mc135.cruise1.sas", "fqcheck.mc135.cruise1.basic",
                              "fqcheck.mc135_v2.cruise1.sas", "fqcheck.mc135_v2.cruise1.basic",
                              "fqcheck.mc135.cruise1.sas-2", "fqcheck.mc135.cruise1.basic-2"});
  CHECK(report::junit_classname("a.b", "c d", "") == "fqcheck.a_b.c_d._");
}

TEST_CASE("JUnit: a waived verdict is skipped with its waiver and its status - never a pass",
          "[report][junit]") {
  auto r = sample_check_result();
  auto& cfg = r.cases[0].conditions[0].configurations[0];
  Waiver w;
  w.requirement = "3.3.4";
  w.configuration = "sas";
  w.reason = "roll performance waived for the SAS study";
  w.reference = "Deviation DR-0042";
  for (auto& v : cfg.verdicts) {
    if (v.aggregate && (v.requirement_id == "8785C-3.3.4" || v.requirement_id == "8785C-3.3.1.3")) {
      v.waiver = w;
    }
  }
  const auto xml = report::check_result_to_junit(r);
  std::string out;
  const int rc = xmllint(xml, out);
  INFO(out);
  CHECK(rc == 0);
  // sas: 5 tests; the fail is waived (skipped, not a failure), the waived pass is skipped too
  CHECK(tag_containing(xml, "name=\"mc135/cruise1/sas\"") ==
        R"(<testsuite name="mc135/cruise1/sas" tests="5" failures="0" errors="1" skipped="3">)");
  const auto cases = parse_testcases(xml);
  std::size_t waived = 0;
  for (const auto& c : cases) {
    if (c.classname != "fqcheck.mc135.cruise1.sas") continue;
    if (c.name == "MIL-F-8785C 3.3.4 Roll control effectiveness" ||
        c.name == "MIL-F-8785C 3.3.1.3 Spiral stability") {
      INFO(c.name);
      CHECK(c.kind == "skipped");
      CHECK(c.message == "waived: roll performance waived for the SAS study (Deviation DR-0042)");
      CHECK_THAT(c.body, Catch::Contains("waiver reference: Deviation DR-0042"));
      ++waived;
    }
    if (c.name == "MIL-F-8785C 3.3.4 Roll control effectiveness") {
      CHECK_THAT(c.body, Catch::StartsWith("status: fail (waived)\n"));
    }
    if (c.name == "MIL-F-8785C 3.3.1.3 Spiral stability") {
      CHECK_THAT(c.body, Catch::StartsWith("status: pass (waived)\n"));
    }
  }
  CHECK(waived == 2);
}

TEST_CASE("JUnit: failure details print no unit for dimensionless values", "[report][junit]") {
  auto r = sample_check_result();
  auto& cfg = r.cases[0].conditions[0].configurations[0];
  for (auto& v : cfg.verdicts) {
    if (v.aggregate && v.requirement_id == "8785C-3.3.4") {
      v.checks = {{"k", v.metric, 0.9, "1", criteria::Comparator::at_least, 1.0, -0.1, false, true},
                  {"time", "time_to_bank", 2.3, "s", criteria::Comparator::at_most, 2.0, -0.3,
                   false, true}};
    }
  }
  const auto xml = report::check_result_to_junit(r);
  CHECK(xml.find("check k: roll_performance_ratio 0.9 &gt;= 1 (margin -0.1) failed\n") !=
        std::string::npos);
  CHECK(xml.find("check time: time_to_bank 2.3 s &lt;= 2 (margin -0.3) failed\n") !=
        std::string::npos);
}

TEST_CASE("JUnit: parameter overrides and scopes are suite properties", "[report][junit]") {
  auto r = sample_check_result();
  r.parameter_overrides = {{"K_A", 125.0}, {"K_F", 0.3}};
  r.condition_scope = {"cruise1"};
  r.configuration_scope = {"sas", "basic"};
  const auto xml = report::check_result_to_junit(r);
  CHECK(count_of(xml, R"(<property name="parameter_override.K_A" value="125"/>)") == 2);
  CHECK(count_of(xml, R"(<property name="parameter_override.K_F" value="0.3"/>)") == 2);
  CHECK(count_of(xml, R"(<property name="condition_scope" value="cruise1"/>)") == 2);
  CHECK(count_of(xml, R"(<property name="configuration_scope" value="sas,basic"/>)") == 2);
  // a run without them has none
  const auto plain = report::check_result_to_junit(sample_check_result());
  CHECK(plain.find("parameter_override") == std::string::npos);
  CHECK(plain.find("_scope") == std::string::npos);
}

TEST_CASE(
    "JUnit of the real MC-135 check: every (classname name) pair unique and every failure "
    "names its condition and configuration",
    "[report][junit][mc135]") {
  const auto c = load_case(source_path("cases/mc135.toml"));
  for (const char* file : {"criteria/mil-f-8785a.toml", "criteria/mil-f-8785c.toml"}) {
    INFO(file);
    const auto crit = criteria::load_criteria(source_path(file));
    evaluation::CheckResult r;
    r.criteria_file = file;
    r.criteria_spec = crit.spec;
    r.criteria_title = crit.title;
    r.fqcheck_version = "test";
    r.cases.push_back(evaluation::check_case(c, crit, evaluation::CheckOptions{}));
    // What the writer must produce, from the CheckResult itself.
    std::size_t aggregates = 0;
    std::set<std::string> expected_classnames;
    for (const auto& cond : r.cases[0].conditions) {
      for (const auto& cfg : cond.configurations) {
        expected_classnames.insert("fqcheck.mc135." + cond.condition.id + "." + cfg.id);
        for (const auto& v : cfg.verdicts) aggregates += v.aggregate ? 1 : 0;
      }
    }
    REQUIRE(expected_classnames.size() == 9);  // 3 conditions x 3 configurations

    const auto cases = parse_testcases(report::check_result_to_junit(r));
    CHECK(cases.size() == aggregates);
    std::set<std::pair<std::string, std::string>> pairs;
    std::set<std::string> classnames;
    std::size_t failures = 0;
    for (const auto& x : cases) {
      INFO(x.classname << " / " << x.name);
      CHECK(pairs.insert({x.classname, x.name}).second);
      classnames.insert(x.classname);
      const auto parts = split_dots(x.classname);
      REQUIRE(parts.size() == 4);
      if (x.kind == "failure" || x.kind == "error") {
        CHECK_THAT(x.message, Catch::Contains("condition " + parts[2] + " ("));
        CHECK_THAT(x.message, Catch::Contains("configuration " + parts[3] + " ("));
        ++failures;
      }
      if (x.kind == "failure") {
        CHECK_THAT(x.message, Catch::Contains(" = "));        // value
        CHECK_THAT(x.message, Catch::Contains("required "));  // limit
        CHECK_THAT(x.message, Catch::Contains("margin "));
      }
    }
    CHECK(pairs.size() == aggregates);
    CHECK(classnames == expected_classnames);
    CHECK(failures > 0);  // the basic airframe fails its Dutch roll in every condition
  }
}
