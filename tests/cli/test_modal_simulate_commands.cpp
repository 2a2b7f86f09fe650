#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"
#include "fqcheck/io/csv.hpp"

using namespace fqcheck::testing;

TEST_CASE("modal --json gives the published Appendix D modes", "[cli]") {
  const auto r = run_fqcheck("modal cases/mc135.toml --config basic --json");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  const auto& c1 = j.at("conditions").at("cruise1").at("configurations").at("basic");
  CHECK(c1.at("modes").at("dutch_roll").at("damping_ratio").get<double>() ==
        Approx(0.010615).epsilon(1e-3));
  CHECK(c1.at("modes").at("dutch_roll").at("natural_frequency_rad_s").get<double>() ==
        Approx(0.890176).epsilon(1e-4));
  CHECK(c1.at("modes").at("roll").at("time_constant_s").get<double>() ==
        Approx(1 / 0.6201).epsilon(1e-3));
  const auto& pa = j.at("conditions").at("power_approach").at("configurations").at("basic");
  CHECK(pa.at("modes").at("spiral").at("time_constant_s").get<double>() ==
        Approx(41.6320).epsilon(1e-3));
  CHECK(pa.at("modes").at("spiral").contains("time_to_half_s"));
  CHECK(c1.at("eigenvalues").size() == 5);
}

TEST_CASE("simulate writes a CSV that the trace reader reads back", "[cli]") {
  const auto r = run_fqcheck(
      "simulate cases/mc135.toml --condition cruise1 --config basic --maneuver aileron-step:1 "
      "--duration 9");
  REQUIRE(r.status == 0);
  std::istringstream in(r.out);
  const auto trace = fqcheck::io::read_trace_csv(in);
  REQUIRE(trace.size() == 901);
  // Published Appendix D, Cruise 1 at 2.7 s: p = 0.8900 deg/s, phi = 1.649 deg.
  CHECK(trace.values("p")[270] == Approx(0.8900).margin(0.01 * 1.04));
  CHECK(trace.values("phi")[270] == Approx(1.649).margin(0.01 * 6.97));
  CHECK(trace.channel("beta").unit == "deg");
}

TEST_CASE("usage and input errors exit 2 - --help exits 0", "[cli]") {
  CHECK(run_fqcheck("--help").status == 0);
  CHECK(run_fqcheck("modal --help").status == 0);
  CHECK(run_fqcheck("").status == 2);
  CHECK(run_fqcheck("frobnicate").status == 2);
  const auto unknown_maneuver = run_fqcheck(
      "simulate cases/mc135.toml --condition cruise1 --config basic --maneuver wiggle:3");
  CHECK(unknown_maneuver.status == 2);
  CHECK_THAT(unknown_maneuver.out, Catch::Contains("unknown maneuver kind 'wiggle'"));
  const auto unknown_condition = run_fqcheck(
      "simulate cases/mc135.toml --condition cruise9 --config basic --maneuver aileron-step:1");
  CHECK(unknown_condition.status == 2);
  CHECK_THAT(unknown_condition.out, Catch::Contains("no flight condition 'cruise9'"));
  // absurd numbers are refused naming the option, before anything is simulated
  struct Opt {
    const char* args;
    const char* option;
  };
  for (const auto& [args, option] :
       {Opt{"--rate 0", "--rate"}, Opt{"--rate -5", "--rate"}, Opt{"--duration -1", "--duration"},
        Opt{"--rate 1.6e6", "--rate"}, Opt{"--duration 50000 --rate 1000", "--rate"},
        Opt{"--max-values 0", "--max-values"}}) {
    const auto r = run_fqcheck(
        std::string("simulate cases/mc135.toml --condition cruise1 --config basic --maneuver "
                    "aileron-step:1 ") +
        args);
    INFO(args << ": " << r.out);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Catch::Contains(option));
  }
  const auto bad_set = run_fqcheck("modal cases/mc135.toml --set K_A=abc");
  CHECK(bad_set.status == 2);
  const auto unknown = run_fqcheck("modal cases/mc135.toml --set K_XX=999");
  CHECK(unknown.status == 2);
  CHECK_THAT(unknown.out, Catch::Contains("'K_XX' is not a parameter of the case"));
  // A repeated --set: the last value wins.
  const auto once = run_fqcheck("modal cases/mc135.toml --config yd --set K_F=0.3 --json");
  const auto twice =
      run_fqcheck("modal cases/mc135.toml --config yd --set K_F=0.1 --set K_F=0.3 --json");
  REQUIRE(once.status == 0);
  CHECK(once.out == twice.out);
  const auto none = run_fqcheck("modal cases/mc135.toml --config yd --json");
  CHECK(none.out != once.out);
}
