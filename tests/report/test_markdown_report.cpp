// The Markdown reports: neutral wording for any airplane, published values named by their
// source, units, escaping of table cells, notes said once, footnotes and waivers.
#include <algorithm>
#include <catch2/catch.hpp>
#include <sstream>

#include "fqcheck/report/markdown_report.hpp"
#include "sample_check_result.hpp"

using namespace fqcheck;
using namespace fqcheck::testing;

namespace {

report::MarkdownReport pages(const evaluation::CheckResult& r) {
  return report::markdown_report(r, r.cases.front());
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Cell borders of a table row: '|' not escaped by a backslash.
std::size_t borders(const std::string& line) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '|' && (i == 0 || line[i - 1] != '\\')) ++n;
  }
  return n;
}

// Every table of the page has as many borders in each row as in its header.
void check_tables(const std::string& page) {
  std::istringstream in(page);
  std::string line;
  std::size_t header = 0, rows = 0;
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) != 0) {
      header = 0;
      continue;
    }
    if (header == 0) {
      header = borders(line);
      continue;
    }
    INFO(line);
    CHECK(borders(line) == header);
    ++rows;
  }
  CHECK(rows > 0);
}

// The lines of `page` that start with `prefix`.
std::vector<std::string> lines_starting(const std::string& page, const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(page);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0) out.push_back(line);
  }
  return out;
}

evaluation::ConfigurationResult& sas_of(evaluation::CheckResult& r) {
  return r.cases[0].conditions[0].configurations[0];
}

criteria::Verdict& aggregate_of(evaluation::ConfigurationResult& cfg, const std::string& req) {
  for (auto& v : cfg.verdicts) {
    if (v.aggregate && v.requirement_id == req) return v;
  }
  FAIL("no aggregate " << req);
  return cfg.verdicts.front();
}

}  // namespace

TEST_CASE("Markdown: an airplane without published values gets no thesis wording",
          "[report][markdown]") {
  const auto r = pages(sample_check_result());
  REQUIRE(r.files.size() == 2);  // README.md, cruise1.md
  for (const auto& [name, text] : r.files) {
    INFO(name);
    std::string lower = text;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    CHECK(lower.find("thesis") == std::string::npos);
    CHECK(lower.find("readme's main job") == std::string::npos);
    CHECK(lower.find("published") == std::string::npos);  // no empty published columns
    CHECK(text.find("\"#\"") == std::string::npos);
    check_tables(text);
  }
  const auto& page = r.files.at("cruise1.md");
  CHECK_THAT(page, Catch::StartsWith("# MC-135: Cruise 1 (cruise1)\n"));
  CHECK_THAT(page, Catch::Contains("## Compliance matrix (MIL-F-8785C, Level 1)"));
  CHECK_THAT(r.files.at("README.md"),
             Catch::StartsWith("# MC-135: flying-qualities compliance (MIL-F-8785C)\n"));
}

TEST_CASE("Markdown: published values are labelled by their source", "[report][markdown]") {
  auto r = sample_check_result();
  PublishedValues p;
  p.condition = "cruise1";
  p.configuration = "sas";
  p.maneuver = "rudder_doublet_5";
  p.source = "NASA CR-2144 Table X-G (flight test)";
  p.values = {{std::string(measure::metric::dutch_roll_damping_ratio), 0.29}};
  r.cases[0].case_file.published.push_back(p);
  const auto page = pages(r).files.at("cruise1.md");
  check_tables(page);
  const auto header = lines_starting(page, "| configuration | zeta |");
  REQUIRE(header.size() == 1);
  // the column with a value is shown, the two without any are left out
  CHECK_THAT(header[0], Catch::EndsWith("| published zeta |"));
  CHECK(header[0].find("published omega_n") == std::string::npos);
  CHECK_THAT(page, Catch::Contains("| Yaw damper | 0.31 | 1.52 |"));
  CHECK_THAT(page, Catch::Contains(" | 0.29 |\n"));
  CHECK_THAT(page, Catch::Contains("Published values (for comparison, never graded):\n\n"
                                   "- Yaw damper: NASA CR-2144 Table X-G (flight test)\n"));
  CHECK(page.find("thesis") == std::string::npos);
  // the other tables have no published values: no published columns there
  CHECK(count_of(page, "| published") == 1);
}

TEST_CASE("Markdown: dimensionless values print no unit", "[report][markdown]") {
  const auto page = pages(sample_check_result()).files.at("cruise1.md");
  // 3.3.1.1: damping ratio 0.31 (unit "1"); 3.3.1.3: time to double inf s
  CHECK_THAT(page, Catch::Contains("| MIL-F-8785C 3.3.1.1 | Yaw damper | pass | 0.31 | >= 0.08 |"));
  CHECK_THAT(page, Catch::Contains("| MIL-F-8785C 3.3.1.3 | Yaw damper | pass | inf s | > 20 s |"));
  CHECK(page.find("0.31 1") == std::string::npos);
  CHECK(page.find("0.9 1") == std::string::npos);
}

TEST_CASE("Markdown: free text in table cells is escaped", "[report][markdown]") {
  CHECK(report::table_cell_escape("omega^2 |phi/beta|_d <= 20") ==
        "omega^2 \\|phi/beta\\|_d <= 20");
  CHECK(report::table_cell_escape("a\\b <b>x</b> <!-- c") == "a\\\\b &lt;b>x&lt;/b> &lt;!-- c");
  CHECK(report::table_cell_escape(std::string("two\nlines\ttab\r bell\x07 del\x7f nul") + '\0' +
                                  "!") == "two lines tab  bell del nul!");
  CHECK(report::table_cell_escape("plain text") == "plain text");

  auto r = sample_check_result();
  auto& v = aggregate_of(sas_of(r), "8785C-3.3.1.1");
  v.notes.push_back("omega_nd^2 |phi/beta|_d = 1.2 (rad/s)^2 <= 20\nsecond line");
  auto& cross = sas_of(r).maneuvers[0].cross_checks;
  cross.push_back({});
  cross.back().metric = "dutch_roll_damping_ratio";
  cross.back().reading_status = "measured";
  cross.back().tolerance = "10 % | 0.01";
  const auto page = pages(r).files.at("cruise1.md");
  check_tables(page);
  CHECK_THAT(page,
             Catch::Contains("omega_nd^2 \\|phi/beta\\|_d = 1.2 (rad/s)^2 <= 20 second line"));
  CHECK(page.find("|phi/beta|") == std::string::npos);
  CHECK_THAT(page, Catch::Contains("| 10 % \\| 0.01 |"));
}

TEST_CASE("Markdown: a verdict note is said once per requirement", "[report][markdown]") {
  auto r = sample_check_result();
  auto& cond = r.cases[0].conditions[0];
  const std::string note = "omega_nd^2 |phi/beta|_d not checked: no modal analysis";
  for (auto& cfg : cond.configurations) {
    for (auto& v : cfg.verdicts) {
      if (v.requirement_id == "8785C-3.3.1.1") v.notes.push_back(note);  // maneuver + aggregate
    }
  }
  const auto page = pages(r).files.at("cruise1.md");
  CHECK(count_of(page, "not checked: no modal analysis") == 1);
  CHECK_THAT(page, Catch::Contains("- Yaw damper, Basic airframe: omega_nd^2 \\|phi/beta\\|_d not "
                                   "checked: no modal analysis\n"));
  // the details table has one row per requirement and configuration (aggregates only)
  CHECK(lines_starting(page, "| MIL-F-8785C 3.3.1.1 |").size() == 2);
  CHECK(lines_starting(page, "| MIL-F-8785C ").size() == 6);  // 5 sas + 1 basic
  CHECK(page.find("**all**") == std::string::npos);
}

TEST_CASE("Markdown: footnotes name their configuration", "[report][markdown]") {
  auto r = sample_check_result();
  auto& doublet = sas_of(r).maneuvers[0];
  doublet.measurements.push_back(measure::Measurement::indeterminate(
      std::string(measure::metric::time_to_steady_state), "s", "not_settled: still | moving"));
  const auto page = pages(r).files.at("cruise1.md");
  CHECK_THAT(page, Catch::Contains("| Yaw damper | 0.31 | 1.52 | - | - | indet.<sup>1</sup> |"));
  CHECK_THAT(page, Catch::Contains(
                       "\n1. Yaw damper / time_to_steady_state: not_settled: still \\| moving\n"));
}

TEST_CASE("Markdown: waived verdicts are shown with their waiver and counted apart",
          "[report][markdown]") {
  auto r = sample_check_result();
  Waiver w;
  w.requirement = "3.3.4";
  w.reason = "roll performance waived for the SAS study";
  w.reference = "Deviation DR-0042";
  aggregate_of(sas_of(r), "8785C-3.3.4").waiver = w;
  const auto files = pages(r).files;
  const auto& index = files.at("README.md");
  check_tables(index);
  CHECK_THAT(index, Catch::Contains("| result | pass | fail | indeterminate | not applicable | "
                                    "waived |"));
  // sas: 2 pass, the waived fail apart, 1 indeterminate, 1 n/a: result indeterminate
  CHECK_THAT(index, Catch::Contains("| [Cruise 1](cruise1.md) | Yaw damper | yes | "
                                    "**indeterminate** | 2 | 0 | 1 | 1 | 1 |"));
  CHECK_THAT(index, Catch::Contains("| [Cruise 1](cruise1.md) | Basic airframe | no | **fail** | "
                                    "0 | 1 | 0 | 0 | 0 |"));
  const auto& page = files.at("cruise1.md");
  CHECK_THAT(page, Catch::Contains("**FAIL** (waived) 0.9 >= 1 (-0.1)"));
  CHECK_THAT(page, Catch::Contains("- Yaw damper: **waived**: roll performance waived for the SAS "
                                   "study (Deviation DR-0042); status kept: fail\n"));
}

TEST_CASE("Markdown: the header names parameter overrides and scopes", "[report][markdown]") {
  auto r = sample_check_result();
  r.parameter_overrides = {{"K_A", 125.0}, {"K_F", 0.3}};
  r.configuration_scope = {"sas"};
  for (const auto& [name, text] : pages(r).files) {
    INFO(name);
    CHECK_THAT(text, Catch::Contains("\nParameter overrides (--set): K_A = 125, K_F = 0.3.\n"));
    CHECK_THAT(text, Catch::Contains("\nConfigurations checked (--config): sas.\n"));
    CHECK(text.find("Flight conditions checked") == std::string::npos);
  }
  const auto plain = pages(sample_check_result()).files.at("README.md");
  CHECK(plain.find("Parameter overrides") == std::string::npos);
}
