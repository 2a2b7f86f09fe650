#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "fqcheck/control/closed_loop.hpp"

using namespace fqcheck;

namespace {
// A minimal airframe-shaped plant: p' = -p + 2 da, r' = -0.5 r - dr, ay = 3 dr (feedthrough).
StateSpace toy_airframe() {
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(5, 5);
  s.A(1, 1) = -1.0;
  s.A(2, 2) = -0.5;
  s.A(3, 1) = 1.0;
  s.A(4, 2) = 1.0;
  s.B = Eigen::MatrixXd::Zero(5, 2);
  s.B(1, 0) = 2.0;
  s.B(2, 1) = -1.0;
  s.C = Eigen::MatrixXd::Zero(6, 5);
  s.C.topRows(5).setIdentity();
  s.D = Eigen::MatrixXd::Zero(6, 2);
  s.D(5, 1) = 3.0;
  s.states = {{"beta", "rad"}, {"p", "rad/s"}, {"r", "rad/s"}, {"phi", "rad"}, {"psi", "rad"}};
  s.inputs = {{"delta_a", "rad"}, {"delta_r", "rad"}};
  s.outputs = s.states;
  s.outputs.push_back({"ay", "ft/s^2"});
  return s;
}
Block gain(std::string id, std::string in, double k) {
  Block b;
  b.id = std::move(id);
  b.type = BlockType::gain;
  b.inputs = {{std::move(in), 1.0}};
  b.gain = k;
  return b;
}
}  // namespace

TEST_CASE("static yaw-rate feedback moves the yaw pole as r' = -0.5 r - k r", "[control]") {
  BlockDiagram d;
  d.blocks = {gain("k", "r", 2.0)};
  d.rudder_output = "k";
  const auto cl = close_loop(toy_airframe(), d).linear();
  CHECK(cl.A(2, 2) == Approx(-2.5));
  const auto sas = *cl.output_index("delta_r_sas");
  const auto surface = *cl.output_index("delta_r");
  CHECK(cl.C(sas, 2) == Approx(2.0));
  CHECK(cl.D(surface, 1) == Approx(1.0));  // the pilot's rudder adds at the surface
}

TEST_CASE("a direct-feedthrough cycle is rejected as an algebraic loop", "[control]") {
  BlockDiagram d;
  d.blocks = {gain("k", "ay", 0.1)};  // ay depends on delta_r directly (Y_dr)
  d.rudder_output = "k";
  CHECK_THROWS_WITH(close_loop(toy_airframe(), d), Catch::Contains("algebraic loop"));
}

TEST_CASE("a dynamic block breaks the loop - unknown signals are named", "[control]") {
  BlockDiagram d;
  Block lag;
  lag.id = "lag";
  lag.type = BlockType::transfer_function;
  lag.transfer_function = {{10.0}, {1.0, 10.0}};
  lag.inputs = {{"ay", 1.0}};
  d.blocks = {lag};
  d.rudder_output = "lag";
  CHECK_NOTHROW(close_loop(toy_airframe(), d));
  d.blocks[0].inputs = {{"yaw_rate", 1.0}};
  CHECK_THROWS_WITH(close_loop(toy_airframe(), d), Catch::Contains("unknown signal 'yaw_rate'"));
}

TEST_CASE("a saturation is linear inside its limits", "[control]") {
  BlockDiagram d;
  Block sat;
  sat.id = "limiter";
  sat.type = BlockType::saturation;
  sat.lower = -0.1;
  sat.upper = 0.1;
  sat.inputs = {{"r", 1.0}};
  d.blocks = {sat};
  d.rudder_output = "limiter";
  const auto cl = close_loop(toy_airframe(), d);
  REQUIRE(cl.saturations.size() == 1);
  CHECK(cl.linear().A(2, 2) == Approx(-1.5));
  sat.lower = 0.2;
  d.blocks = {sat};
  CHECK_THROWS_AS(close_loop(toy_airframe(), d), std::invalid_argument);
}
