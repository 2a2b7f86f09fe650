// The check pipeline on the MC-135: gating, timing rules, context sources.
#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/evaluation/check_case.hpp"
#include "support.hpp"

using namespace fqcheck;
using fqcheck::testing::source_path;

TEST_CASE("gating: the Power Approach SAS passes MIL-F-8785A alone - not with the basic airframe",
          "[evaluation]") {
  auto c = load_case(source_path("cases/mc135.toml"));
  const auto cr = criteria::load_criteria(source_path("criteria/mil-f-8785a.toml"));
  c.conditions = {c.condition("power_approach")};
  evaluation::CheckOptions opt;
  evaluation::CheckResult all, sas;
  all.cases.push_back(evaluation::check_case(c, cr, opt));
  opt.gate = {"sas"};
  sas.cases.push_back(evaluation::check_case(c, cr, opt));
  CHECK_FALSE(all.gated_pass());  // the basic airframe fails 3.3.1.1
  CHECK(sas.gated_pass());
  for (const auto& cfg : sas.cases.front().conditions.front().configurations) {
    CHECK(cfg.gated == (cfg.id == "sas"));
  }
}

TEST_CASE("maneuver timing follows the documented rules", "[evaluation]") {
  using evaluation::maneuver_timing;
  auto doublet = parse_maneuver_spec("rudder-doublet:5:1:1.5");
  CHECK(maneuver_timing(doublet, NAN).input_end_s == Approx(2.5));
  auto pulse = parse_maneuver_spec("aileron-pulse:5:2");
  pulse.start_s = 1.0;
  CHECK(maneuver_timing(pulse, NAN).input_start_s == 1.0);
  CHECK(maneuver_timing(pulse, NAN).input_end_s == Approx(3.0));
  auto step = parse_maneuver_spec("aileron-step:20");
  CHECK(std::isnan(maneuver_timing(step, NAN).input_end_s));  // held to the end
  CHECK(maneuver_timing(step, 4.38).input_end_s == 4.38);     // stop rule fired
}

TEST_CASE("context values come from the configuration's doublet and pulse traces", "[evaluation]") {
  auto c = load_case(source_path("cases/mc135.toml"));
  const auto cr = criteria::load_criteria(source_path("criteria/mil-f-8785a.toml"));
  c.conditions = {c.condition("cruise1")};
  const auto r = evaluation::check_case(c, cr, {});
  for (const auto& cfg : r.conditions.front().configurations) {
    INFO(cfg.id);
    REQUIRE(cfg.context.dutch_roll_period_s);
    REQUIRE(cfg.context.roll_mode_time_constant_s);
    CHECK_THAT(cfg.context.dutch_roll_period_s->source,
               Catch::StartsWith("trace: rudder_doublet_5"));
    CHECK_THAT(cfg.context.roll_mode_time_constant_s->source,
               Catch::StartsWith("trace: aileron_pulse_5"));
  }
  // Basic airframe: the doublet's period is the Dutch-roll period of the eigenvalue
  // (2 pi / 0.890125 = 7.0588 s, Appendix D).
  CHECK(r.conditions.front().configurations.front().context.dutch_roll_period_s->value ==
        Approx(7.0588).epsilon(2e-3));
}
