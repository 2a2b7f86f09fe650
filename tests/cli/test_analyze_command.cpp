// `fqcheck analyze` on recorded data: every malformed file of tests/data/bad gives exit 2 with
// a message naming line and column; a simulated trace round-trips through the command.
#include <catch2/catch.hpp>
#include <regex>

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
