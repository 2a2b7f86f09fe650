// `fqcheck analyze` on recorded data: every malformed file of tests/data/bad gives exit 2 with
// a message naming line and column; a simulated trace round-trips through the command, also
// rewritten as recorders export it; a file with nothing to measure is not a success.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "cli_support.hpp"

using namespace fqcheck::testing;
namespace fs = std::filesystem;

TEST_CASE("every malformed CSV in tests/data/bad: exit 2 - file:line:column named", "[cli][bad]") {
  std::size_t n = 0;
  const std::regex located(R"(\.csv:\d+(:\d+)?: )");
  for (const auto& e : fs::directory_iterator(fs::path(FQCHECK_TEST_DATA_DIR) / "bad")) {
    if (e.path().extension() != ".csv") continue;
    INFO(e.path().filename());
    const auto r = run_fqcheck("analyze '" + e.path().string() + "' --quiet");
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Catch::StartsWith("fqcheck: error: "));
    CHECK(std::regex_search(r.out, located));
    ++n;
  }
  CHECK(n >= 10);
}

TEST_CASE("every malformed trace description: exit 2 with file:line", "[cli][bad]") {
  std::size_t n = 0;
  const std::regex located(R"(\.toml:\d+(:\d+)?: )");
  const auto csv = fs::path(FQCHECK_TEST_DATA_DIR) / "traces" / "recorder_example.csv";
  for (const auto& e : fs::directory_iterator(fs::path(FQCHECK_TEST_DATA_DIR) / "bad")) {
    if (e.path().extension() != ".toml") continue;
    INFO(e.path().filename());
    const auto r = run_fqcheck("analyze '" + csv.string() + "' --describe '" + e.path().string() +
                               "' --quiet");
    CHECK(r.status == 2);
    CHECK(std::regex_search(r.out, located));
    ++n;
  }
  CHECK(n >= 5);
}

TEST_CASE("a simulated doublet and step round-trip through simulate and analyze", "[cli]") {
  const auto dir = fresh_temp_dir("analyze-roundtrip");
  const auto csv = dir / "doublet.csv";
  auto r = run_fqcheck(
      "simulate cases/mc135.toml --condition power_approach --config basic --maneuver "
      "rudder_doublet_5 --start 3 --csv '" +
      csv.string() + "'");
  REQUIRE(r.status == 0);
  const auto json = dir / "a.json";
  r = run_fqcheck("analyze '" + csv.string() +
                  "' --criteria criteria/mil-f-8785a.toml --class III --category C --json '" +
                  json.string() + "' --junit '" + (dir / "a.xml").string() + "' --out '" +
                  dir.string() + "'");
  // The basic airframe's Dutch roll fails 3.3.1.1: exit 1, and the report names it.
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Catch::Contains("rudder-doublet"));
  CHECK_THAT(r.out, Catch::Contains("3.3.1.1 Lateral-directional oscillations (Dutch roll): fail"));
  CHECK(fs::exists(dir / "doublet" / "README.md"));
  CHECK(fs::exists(json));
  const auto missing_class =
      run_fqcheck("analyze '" + csv.string() + "' --criteria criteria/mil-f-8785a.toml");
  CHECK(missing_class.status == 2);
  CHECK_THAT(missing_class.out, Catch::Contains("--class and --category"));
  const auto bad_level = run_fqcheck("analyze '" + csv.string() +
                                     "' --criteria criteria/mil-f-8785c.toml --class III "
                                     "--category C --level 9");
  CHECK(bad_level.status == 2);
  CHECK_THAT(bad_level.out, Catch::Contains("Level 9"));
}

TEST_CASE("a 6-row CSV whose last stamp is 1e12 s: exit 2 - the file named - nothing allocated",
          "[cli][bad]") {
  // The resampling grid would be 1e14 samples (it used to end in std::bad_alloc).
  const auto dir = fresh_temp_dir("analyze-absurd-time");
  const auto csv = dir / "absurd_time.csv";
  {
    std::ofstream out(csv);
    out << "time_s,delta_a_deg,beta_deg\n0,0,0\n0.01,0,0.1\n0.02,0,0.2\n0.03,1,0.1\n"
           "0.04,1,0\n1e12,0,0\n";
  }
  const auto r =
      run_fqcheck("analyze '" + csv.string() + "' --json '" + (dir / "a.json").string() + "'");
  INFO(r.out);
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Catch::StartsWith("fqcheck: error: " + csv.string() + ": time: "));
  CHECK_THAT(r.out, Catch::Contains("resampling 6 samples spanning 1e+12 s at the median spacing "
                                    "0.01 s would need 1e+14 samples; the limit is 5e+07 "
                                    "(ConditioningOptions::max_samples)"));
  CHECK_FALSE(fs::exists(dir / "a.json"));  // inputs first: nothing written
}

namespace {

std::vector<std::string> split_on(const std::string& s, char c) {
  std::vector<std::string> out(1);
  for (char x : s) {
    if (x == c) {
      out.emplace_back();
    } else {
      out.back() += x;
    }
  }
  return out;
}

// The per-maneuver measurement lines of an analyze summary ("segment_1 (rudder-doublet, ...").
std::vector<std::string> measurement_lines(const std::string& out) {
  std::vector<std::string> lines;
  const std::regex maneuver(R"(^\S+ \([a-z-]+, [a-z_]+\):)");
  for (const auto& line : split_on(out, '\n')) {
    if (std::regex_search(line, maneuver)) lines.push_back(line);
  }
  return lines;
}

// IRIG time of year `t` s after 212:23:59:50 (a 43-s record crosses midnight), to the ns.
std::string irig_stamp(double t) {
  const long long ns = (211LL * 86400 + 86390) * 1000000000LL + std::llround(t * 1e9);
  const long long s = ns / 1000000000LL;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%03lld:%02lld:%02lld:%02lld.%09lld", s / 86400 + 1,
                s % 86400 / 3600, s % 3600 / 60, s % 60, ns % 1000000000LL);
  return buf;
}

}  // namespace

TEST_CASE("analyze: recorder exports of a simulated doublet give its measurements", "[cli]") {
  // One simulated doublet, rewritten as recorders write it; each form must give the
  // measurements of the original file digit for digit (reading must not change the data).
  const auto dir = fresh_temp_dir("analyze-exports");
  const auto csv = dir / "doublet.csv";
  REQUIRE(run_fqcheck("simulate cases/mc135.toml --condition power_approach --config basic "
                      "--maneuver rudder_doublet_5 --start 3 --csv '" +
                      csv.string() + "'")
              .status == 0);
  const auto plain = run_fqcheck("analyze '" + csv.string() + "'");
  REQUIRE(plain.status == 0);
  const auto expected = measurement_lines(plain.out);
  REQUIRE(expected.size() == 1);
  const auto lines = split_on(read_file(csv), '\n');
  const auto header = split_on(lines.front(), ',');
  REQUIRE(header.front() == "time_s");

  // A description mapping every canonical column by its name without the unit suffix.
  std::string channels;
  for (const std::string c :
       {"beta_deg", "p_deg_s", "r_deg_s", "phi_deg", "psi_deg", "ay_ft_s2", "delta_a_deg",
        "delta_r_deg", "delta_r_pilot_deg", "delta_r_sas_deg"}) {
    if (std::find(header.begin(), header.end(), c) == header.end()) continue;
    const auto name = c.substr(0, c.find(c.ends_with("_ft_s2")   ? "_ft_s2"
                                         : c.ends_with("_deg_s") ? "_deg_s"
                                                                 : "_deg"));
    channels += "[channels." + name + "]\ncolumn = '" + name + "'\n";
  }
  REQUIRE(channels.find("[channels.delta_r_sas]") != std::string::npos);

  struct Form {
    std::string label;
    std::string time_header;  // replaces time_s
    bool irig_comma_event;    // IRIG stamps, ';' and decimal comma, an EVENT column
    std::string description;  // TOML, empty: none
    std::vector<std::string> notes;
  };
  const std::vector<Form> forms{
      {"TIME in upper case", "TIME", false, "", {}},
      {"Time with brackets", "Time [s]", false, "", {}},
      {"IRIG time - decimal comma - an event column",
       "IRIG",
       true,
       "[time]\ncolumn = 'IRIG'\n[csv]\ndecimal = ','\n" + channels,
       {"  note: text columns not read: 'EVENT' ('EVT1' at line 12, 1 text field)",
        "  note: time from IRIG time stamps (day of year:hh:mm:ss) in column 'IRIG': 0 s at "
        "'212:23:59:50.000000000' (line 2)"}},
  };
  for (const auto& form : forms) {
    INFO(form.label);
    const auto file = dir / "export.csv";
    {
      std::ofstream out(file);
      for (std::size_t i = 0; i < lines.size(); ++i) {
        if (lines[i].empty()) continue;
        auto fields = split_on(lines[i], ',');
        if (i == 0) fields[0] = form.time_header;
        if (form.irig_comma_event) {
          if (i > 0) fields[0] = irig_stamp(std::stod(fields[0]));
          for (std::size_t k = 1; k < fields.size(); ++k) {
            std::replace(fields[k].begin(), fields[k].end(), '.', ',');
          }
          fields.insert(fields.begin() + 1, i == 0 ? "EVENT" : i == 11 ? "EVT1" : "");
        }
        for (std::size_t k = 0; k < fields.size(); ++k) {
          out << (k == 0 ? "" : form.irig_comma_event ? ";" : ",") << fields[k];
        }
        out << "\n";
      }
    }
    std::string args = "analyze '" + file.string() + "'";
    if (!form.description.empty()) {
      std::ofstream(dir / "export.toml") << form.description;
      args += " --describe '" + (dir / "export.toml").string() + "'";
    }
    const auto r = run_fqcheck(args);
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK(measurement_lines(r.out) == expected);
    for (const auto& n : form.notes) CHECK_THAT(r.out, Catch::Contains(n));
  }
  fs::remove_all(dir);
}

TEST_CASE("analyze: outcomes of files with nothing to measure", "[cli][bad]") {
  // 30 s of quiet flight: no input on any control.
  std::string quiet = "time_s,beta_deg,p_deg_s,r_deg_s,delta_a_deg,delta_r_deg\n";
  for (int i = 0; i <= 3000; ++i) quiet += std::to_string(i * 0.01) + ",0,0,0,0,0\n";
  // A rudder doublet (5 deg at 10-11 s, -5 deg at 11-12 s) whose rudder record drops out
  // for 0.1 s during the input: found, but not usable.
  std::string dropout = "time_s,beta_deg,r_deg_s,delta_r_deg\n";
  for (int i = 0; i <= 3000; ++i) {
    const double t = i * 0.01;
    const double dr = i >= 1000 && i < 1100 ? 5.0 : i >= 1100 && i < 1200 ? -5.0 : 0.0;
    const double b = t > 10 ? 2 * std::exp(-0.2 * (t - 10)) * std::sin(1.3 * (t - 10)) : 0.0;
    dropout += std::to_string(t) + "," + std::to_string(b) + "," + std::to_string(-b) + "," +
               (i >= 1050 && i < 1060 ? std::string("NaN") : std::to_string(dr)) + "\n";
  }
  struct Row {
    std::string label;
    std::string csv;
    int status;
    std::string message;  // regex
  };
  const std::vector<Row> rows{
      {"no known channel", "time_s,ALT_ft,CAS_kt\n0,1000,250\n0.1,1001,250\n", 2,
       R"(^fqcheck: error: \S+\.csv:1:1: no column maps to a known channel)"},
      {"only text and unknown columns", "time_s,IRIG,ALT_ft\n0,212:13:31:52.350,1\n", 2,
       R"(\.csv:1:1: no column maps to a known channel)"},
      {"a mapped text column", "time_s,beta_deg\n0,EVT1\n0.1,EVT1\n", 2,
       R"(\.csv:2:3: beta_deg: column 'beta_deg' holds text, not numbers: 'EVT1' is not a number \(channel beta needs numbers\))"},
      {"no maneuver", quiet, 1,
       R"(fqcheck: no maneuver found in \S+\.csv: no control input beyond 0\.5 deg)"},
      {"no usable maneuver", dropout, 1,
       R"(fqcheck: no usable maneuver in \S+\.csv: 1 found, none usable \(segment 1: missing )"
       R"(samples in delta_r during the input\))"},
  };
  const auto dir = fresh_temp_dir("analyze-nothing");
  for (const auto& row : rows) {
    INFO(row.label);
    const auto csv = dir / "f.csv";
    std::ofstream(csv) << row.csv;
    const auto r = run_fqcheck("analyze '" + csv.string() + "' --json '" +
                               (dir / "a.json").string() + "' --quiet");
    INFO(r.out);
    CHECK(r.status == row.status);
    CHECK(std::regex_search(r.out, std::regex(row.message)));
    CHECK_FALSE(r.out.find("internal error") != std::string::npos);
    // Bad input writes nothing; an empty analysis still writes the outputs asked for.
    CHECK(fs::exists(dir / "a.json") == (row.status == 1));
    fs::remove(dir / "a.json");
  }
  fs::remove_all(dir);
}
