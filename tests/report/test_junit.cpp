#include <catch2/catch.hpp>

#include "fqcheck/report/junit.hpp"
#include "sample_check_result.hpp"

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

TEST_CASE("JUnit: suites, counts and status mapping", "[report][junit]") {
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

  // pass: an empty testcase
  CHECK(xml.find(R"(<testcase classname="MIL-F-8785C 3.3.1.3" name="Spiral stability"/>)") !=
        std::string::npos);
  // fail: value, comparator, limit, margin, paragraph, Level, maneuver of the worst verdict
  const auto failure = tag_containing(xml, "<failure ");
  CHECK(failure ==
        R"(<failure type="fail" message="MIL-F-8785C 3.3.4: roll_performance_ratio = 0.9, )"
        R"(required &gt;= 1, margin -0.1; Level 1 evaluated, no Level achieved; Class III, )"
        R"(Category B; maneuver aileron_step_20">)");
  // indeterminate: <error> with the reason
  CHECK(tag_containing(xml, "<error ").find(R"(type="indeterminate")") != std::string::npos);
  // not applicable: skipped with the reason
  CHECK(xml.find(R"(<skipped message="not applicable: bank change 75 deg &gt; 60 deg)") !=
        std::string::npos);
  // not gated: skipped, the body says what it would have been
  CHECK(xml.find("<skipped message=\"not gated\">status if gated: fail\n") != std::string::npos);
}

TEST_CASE("JUnit: escaping and well-formedness", "[report][junit]") {
  auto r = sample_check_result();
  const auto xml = report::check_result_to_junit(r);
  // The title and reason carry < & " > ' ; checked escaped in attributes.
  CHECK(xml.find(R"(name="Roll rate oscillations &lt;p_osc/p_av&gt;")") != std::string::npos);
  CHECK(
      xml.find(R"(message="indeterminate: too_few_extrema: fewer than 2 peaks &lt;&amp;&quot;&gt; )"
               R"(after &apos;input end&apos;")") != std::string::npos);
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
  CHECK(xml.find(R"x(name="Sideslip excursions (8785C-3.3.2.4)")x") != std::string::npos);
  CHECK(xml.find(R"x(name="Sideslip excursions (8785C-3.3.2.4-proverse)")x") != std::string::npos);
  CHECK(xml.find(R"(name="Spiral stability")") != std::string::npos);  // unique: unchanged
  CHECK(tag_containing(xml, "name=\"mc135/cruise1/sas\"").find(R"(tests="6")") !=
        std::string::npos);
}

TEST_CASE("JUnit: the well-formedness check itself rejects broken XML", "[report][junit]") {
  std::string out;
  CHECK(xmllint("<testsuites><testsuite></testsuites>\n", out) != 0);
  CHECK(xmllint("<a b=\"x < y\"/>\n", out) != 0);  // what unescaped text would produce
}
