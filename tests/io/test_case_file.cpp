// Case files: the derivative forms agree with each other, and every kind of bad input is
// rejected with one message naming file, line and key.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <fstream>
#include <sstream>

#include "fqcheck/io/case_file.hpp"
#include "support.hpp"

using namespace fqcheck;
using fqcheck::testing::data_path;
using fqcheck::testing::source_path;

namespace {
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::vector<std::complex<double>> roots(const CaseFile& c, const std::string& cond,
                                        const std::string& cfg) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(build_system(c, cond, cfg).linear().A);
  std::vector<std::complex<double>> r(es.eigenvalues().begin(), es.eigenvalues().end());
  std::sort(r.begin(), r.end(), [](auto a, auto b) {
    return std::abs(a) < std::abs(b) || (std::abs(a) == std::abs(b) && a.imag() < b.imag());
  });
  return r;
}
// Replaces the first occurrence of `from` (which must exist) by `to`.
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto i = text.find(from);
  REQUIRE(i != std::string::npos);
  return text.replace(i, from.size(), to);
}
}  // namespace

TEST_CASE("the documented dimensional example reproduces the non-dimensional Cruise 1 roots",
          "[io][case]") {
  const auto dim = load_case(data_path("cases/example_dimensional.toml"));
  const auto nondim = load_case(source_path("cases/mc135.toml"));
  const auto a = roots(dim, "cruise", "basic");
  const auto b = roots(nondim, "cruise1", "basic");
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(std::abs(a[i] - b[i]) <= 2e-4 * std::max(std::abs(b[i]), 1e-2));
  }
  // The example's yaw damper: washout, gain, servo, limiter -> 2 extra states.
  CHECK(build_system(dim, "cruise", "yd").A.rows() == 7);
}

TEST_CASE("unprimed dimensional derivatives are primed with the case's inertias", "[io][case]") {
  // Power Approach unprimed set (reference mc135-airframe.md 5.1) with the run 1PA inertias.
  const std::string text = R"(
[aircraft]
name = "PA unprimed"
class = "III"
[[condition]]
id = "pa"
category = "C"
true_airspeed_ft_s = 275.0
flight_path_angle_deg = -3.0
trim_alpha_deg = 3.0
[condition.mass]
density_slug_ft3 = 2.377e-3
wing_area_ft2 = 2433.0
span_ft = 130.8
weight_lb = 160500.0
ixx_body_slug_ft2 = 2.80e6
izz_body_slug_ft2 = 7.70e6
[condition.derivatives]
form = "dimensional"
unit = "per_rad"
primed = false
Y_beta = -35.159
Y_p = -2.2934
Y_r = 4.2763
Y_da = 0.0
Y_dr = 10.548
L_beta = -1.6310
L_p = -0.90738
L_r = 0.59430
L_da = 1.4330
L_dr = 0.12233
N_beta = 0.23453
N_betadot = 0.016226
N_p = -0.12930
N_r = -0.15034
N_da = 0.040296
N_dr = -0.33047
)";
  const auto c = parse_case(text, "pa.toml");
  const auto& d = c.condition("pa").condition.derivatives;
  using V = DerivativeVariable;
  // Primed values of the reference (section 5.1).
  CHECK(d.l(V::beta) == Approx(-1.6574).epsilon(5e-4));
  CHECK(d.n(V::beta) == Approx(0.28975).epsilon(5e-4));
  CHECK(d.n(V::dr) == Approx(-0.33557).epsilon(5e-4));
  CHECK(d.l(V::betadot) == Approx(-0.0014814).epsilon(2e-3));
  // Published roots of run 1PA: roll -1.13695, spiral -0.02402.
  const auto r = roots(c, "pa", "basic");
  bool roll = false, spiral = false;
  for (auto x : r) {
    roll = roll || std::abs(x - std::complex<double>(-1.13695, 0)) < 2e-3;
    spiral = spiral || std::abs(x - std::complex<double>(-0.02402, 0)) < 5e-5;
  }
  CHECK(roll);
  CHECK(spiral);
}

TEST_CASE("bad case files: one clear message naming file - line and key", "[io][case]") {
  const std::string good = slurp(data_path("cases/example_dimensional.toml"));
  REQUIRE_NOTHROW(parse_case(good, "c.toml"));
  struct Bad {
    const char* what;
    std::string text;
    std::string expect;  // substring of the message
  };
  const Bad cases[] = {
      {"syntax error", edit(good, "id = \"cruise\"", "id = \"cruise"), "c.toml:"},
      {"missing derivative", edit(good, "N_beta = 0.72048\n", ""),
       "condition.cruise.derivatives.N_beta: missing required key 'N_beta'"},
      {"unknown key", edit(good, "category = \"B\"", "category = \"B\"\nwing_sweep = 35"),
       "c.toml:10:1: condition.cruise.wing_sweep: unknown key 'wing_sweep' (known keys: id, "
       "name, category, "},
      {"non-numeric value", edit(good, "Y_p = -1.3365", "Y_p = \"-1.3365\""),
       "c.toml:18:7: condition.cruise.derivatives.Y_p: expected a number, got a string"},
      {"non-positive speed", edit(good, "true_airspeed_ft_s = 726.5", "true_airspeed_ft_s = 0"),
       "true_airspeed_ft_s: must be positive"},
      {"non-positive inertia",
       edit(edit(good, "form = \"dimensional\"\nunit = \"per_rad\"\nprimed = true",
                 "form = \"dimensional\"\nunit = \"per_rad\"\nprimed = false"),
            "[condition.derivatives]",
            "[condition.mass]\ndensity_slug_ft3 = 1e-3\nwing_area_ft2 = 2433.0\nspan_ft = 130.8\n"
            "weight_lb = 190000.0\nixx_body_slug_ft2 = -3.5e6\nizz_body_slug_ft2 = 8.75e6\n\n"
            "[condition.derivatives]"),
       "ixx_body_slug_ft2: must be positive"},
      {"unknown unit", edit(good, "unit = \"per_rad\"", "unit = \"per_furlong\""),
       "derivatives.unit: unknown derivative unit 'per_furlong'"},
      {"a 300th-order transfer function",
       edit(
           good, "denominator = [2.0, 1.0]",
           "denominator = [" +
               [] {
                 std::string s;
                 for (int i = 0; i < 301; ++i) s += (i ? ", " : "") + std::string("1.0");
                 return s;
               }() +
               "]"),
       "denominator: 301 coefficients: a block's transfer function is limited to order 20"},
      {"speed 1e-308", edit(good, "true_airspeed_ft_s = 726.5", "true_airspeed_ft_s = 1e-308"),
       "true_airspeed_ft_s: 1e-308 is outside the range [1, 10000]"},
      {"flight path 90 deg",
       edit(good, "category = \"B\"", "category = \"B\"\nflight_path_angle_deg = 90"),
       "flight_path_angle_deg: 90 is outside the range [-60, 60]"},
      {"trim alpha 90 deg", edit(good, "trim_alpha_deg = 0.0", "trim_alpha_deg = 90"),
       "trim_alpha_deg: 90 is outside the range [-60, 60]"},
      {"L_p = 1e308", edit(good, "L_p = -0.46555", "L_p = 1e308"),
       "derivatives.L_p: 1e+308 is outside the range [-1e6, 1e6]"},
      {"unknown block type", edit(good, "type = \"gain\"", "type = \"pid\""),
       "block.gain.type: unknown block type 'pid'"},
      {"unknown signal", edit(good, "input = \"r\"", "input = \"yaw_rate\""),
       "unknown signal 'yaw_rate'"},
      {"unknown parameter", edit(good, "gain = \"K_r\"", "gain = \"K_q\""),
       "unknown parameter 'K_q'"},
      {"algebraic loop",
       edit(edit(good, "input = \"r\"", "input = \"ay\""),
            "  type = \"transfer_function\"\n  input = \"gain\"\n  gain = 20.0\n  poles = [-20.0]",
            "  type = \"gain\"\n  input = \"gain\"\n  gain = 20.0"),
       "algebraic loop"},
      {"NaN", edit(good, "Y_p = -1.3365", "Y_p = nan"),
       "c.toml:18:7: condition.cruise.derivatives.Y_p: expected a finite number, got nan"},
      {"unknown aircraft class", edit(good, "class = \"III\"", "class = \"V\""),
       "aircraft.class: unknown aircraft Class 'V'"},
      {"complex pair listed twice",
       edit(good, "poles = [-20.0]", "poles = [[-20.0, 5.0], [-20.0, -5.0]]"),
       "complex pair listed twice"},
      {"published for an unknown condition",
       good + "\n[[published]]\ncondition = \"cruse\"\nconfiguration = \"basic\"\nvalues = { "
              "dutch_roll_damping_ratio = 0.1 }\n",
       "published[0].condition: no flight condition 'cruse'"},
      {"output unit on a limiter",
       edit(good, "limit_deg = \"rudder_limit_deg\"",
            "limit_deg = \"rudder_limit_deg\"\n  output_unit = \"ft/s^2\""),
       "configuration.yd.block.limiter.output_unit: unknown key 'output_unit' (known keys: id, "
       "type, input, limit_deg, note, source)"},
  };
  for (const auto& b : cases) {
    INFO(b.what);
    try {
      (void)parse_case(b.text, "c.toml");
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK_THAT(std::string(e.what()), Catch::Contains(b.expect));
      CHECK(e.where().file == "c.toml");
      if (std::string(b.what) != "unknown signal" && std::string(b.what) != "algebraic loop" &&
          std::string(b.what) != "unknown parameter") {
        CHECK(e.where().line > 0);
      }
    }
  }
}

TEST_CASE("ids that name report files are validated where they enter - with a located message",
          "[io][case][paths]") {
  const std::string good = slurp(data_path("cases/example_dimensional.toml"));
  // TOML spellings of hostile ids.
  const std::string hostile[] = {R"("../../escaped_report")",
                                 R"("/abs/path")",
                                 R"("README")",
                                 R"("index")",
                                 R"("")",
                                 R"("a|b")",
                                 R"("a\u0001b")",
                                 R"("a.b")",
                                 R"("a b")",
                                 "\"" + std::string(65, 'x') + "\""};
  struct Site {
    const char* what;
    std::string from;  // the id as written in the good file
    std::string key;
    long line;
  };
  const Site sites[] = {
      {"condition id", "id = \"cruise\"", "condition[0].id", 8},
      {"configuration id", "id = \"basic\"", "configuration[0].id", 40},
      {"block id", "id = \"washout\"", "configuration.yd.block[0].id", 48},
  };
  for (const auto& s : sites) {
    for (const auto& id : hostile) {
      INFO(s.what << " = " << id);
      std::string text = edit(good, s.from, "id = " + id);
      // Keep references to the renamed block consistent, so that the id is what fails.
      if (std::string(s.what) == "block id")
        text = edit(text, "input = \"washout\"", "input = " + id);
      try {
        (void)parse_case(text, "c.toml");
        FAIL("accepted");
      } catch (const InputError& e) {
        CHECK(e.where().file == "c.toml");
        CHECK(e.where().line == s.line);
        CHECK(e.where().column > 0);
        CHECK(e.where().key == s.key);
        CHECK_THAT(std::string(e.what()),
                   Catch::Contains("c.toml:" + std::to_string(s.line) + ":"));
        CHECK_THAT(std::string(e.what()), Catch::Contains(s.what));
        // The message shows the id readably (no raw control characters).
        CHECK(std::string(e.what()).find('\x01') == std::string::npos);
      }
    }
  }
  // Good ids pass; condition ids that differ only in case would be one report file.
  REQUIRE_NOTHROW(parse_case(edit(good, "id = \"cruise\"", "id = \"Cruise-2_b\""), "c.toml"));
  const auto i = good.find("[[configuration]]");
  std::string second = good.substr(good.find("[[condition]]"), i - good.find("[[condition]]"));
  second = edit(second, "id = \"cruise\"", "id = \"CRUISE\"");
  const std::string twice = good.substr(0, i) + second + good.substr(i);
  try {
    (void)parse_case(twice, "c.toml");
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("duplicate condition id"));
    CHECK(e.where().line > 0);
  }
}

namespace {
std::string navion_text() {
  std::ifstream in(fqcheck::testing::data_path("airplanes/navion.toml"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}
std::vector<std::complex<double>> roots_of(const CaseFile& c, const std::string& cond) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(build_system(c, cond, "basic").linear().A);
  std::vector<std::complex<double>> ev(es.eigenvalues().begin(), es.eigenvalues().end());
  std::sort(ev.begin(), ev.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return ev;
}
void same_roots(const CaseFile& a, const CaseFile& b, const std::string& cond, double rel) {
  const auto ea = roots_of(a, cond), eb = roots_of(b, cond);
  REQUIRE(ea.size() == eb.size());
  for (std::size_t i = 0; i < ea.size(); ++i) {
    CAPTURE(i, ea[i], eb[i]);
    CHECK(std::abs(ea[i] - eb[i]) <= rel * std::max(std::abs(ea[i]), 1e-6));
  }
}
}  // namespace

TEST_CASE(
    "published data as printed: side force over airspeed - dynamic pressure - stability "
    "inertias - sign conventions",
    "[io][case]") {
  const std::string text = navion_text();
  const auto base = parse_case(text, "navion.toml");
  // Teper Table X-E prints Y_v = -0.2543 1/s and Y*_dr = 0.0708 1/s; the file holds them
  // multiplied by VT0 = 176 ft/s.
  auto over = replaced(text, "Y_beta = -44.7568", "Y_beta = -0.2543");
  over = replaced(over, "Y_dr = 12.4608", "Y_dr = 0.0708");
  over = replaced(over, "axes = \"stability\"\nprimed = true",
                  "axes = \"stability\"\nside_force = \"over_airspeed\"\nprimed = true");
  same_roots(base, parse_case(over, "navion.toml"), "fc1_dimensional", 1e-12);
  // Table X-A's qbar = 36.8 psf instead of rho = 2 qbar / VT0^2 (the file's 0.002376033).
  const auto q = replaced(text, "density_slug_ft3 = 0.002376033", "dynamic_pressure_psf = 36.8");
  same_roots(base, parse_case(q, "navion.toml"), "fc1_nondim", 1e-6);
  // The report's inertias are stability-axis values (header of the file): given as such, the
  // true alpha0 = 0.6 deg no longer rotates them.
  auto stab = replaced(text,
                       "ixx_body_slug_ft2 = 1048.0\nizz_body_slug_ft2 = 3530.0\n"
                       "ixz_body_slug_ft2 = 0.0",
                       "ixx_stability_slug_ft2 = 1048.0\nizz_stability_slug_ft2 = 3530.0\n"
                       "ixz_stability_slug_ft2 = 0.0");
  stab = replaced(stab, "trim_alpha_deg = 0.0              # see below",
                  "trim_alpha_deg = 0.6              # see below");
  const auto sc = parse_case(stab, "navion.toml");
  same_roots(base, sc, "fc1_nondim", 1e-12);
  // Body-axis values derived back from them: Ix_b = Ix_s cos^2 a + Iz_s sin^2 a (Ixz_s = 0).
  const double a = 0.6 * M_PI / 180.0;
  CHECK(sc.condition("fc1_nondim").mass->body_axes.ix_slug_ft2 ==
        Approx(1048.0 * std::cos(a) * std::cos(a) + 3530.0 * std::sin(a) * std::sin(a)));
  // A source whose positive aileron rolls left and whose positive rudder is trailing edge
  // right: its control derivatives are the negatives, and the model is the same.
  std::string flipped = replaced(text, "class = \"I\"\n",
                                 "class = \"I\"\naileron_positive = \"left_roll\"\n"
                                 "rudder_positive = \"trailing_edge_right\"\n");
  for (const auto& [from, to] :
       std::vector<std::pair<std::string, std::string>>{{"Y_dr = 12.4608", "Y_dr = -12.4608"},
                                                        {"L_da = 28.984", "L_da = -28.984"},
                                                        {"L_dr = 2.548", "L_dr = -2.548"},
                                                        {"N_da = -0.2218", "N_da = 0.2218"},
                                                        {"N_dr = -4.597", "N_dr = 4.597"}})
    flipped = replaced(flipped, from, to);
  const auto fl = parse_case(flipped, "navion.toml");
  const auto b0 = build_system(base, "fc1_dimensional", "basic").linear().B;
  const auto b1 = build_system(fl, "fc1_dimensional", "basic").linear().B;
  REQUIRE(b0.rows() == b1.rows());
  REQUIRE(b0.cols() == b1.cols());
  CHECK((b0 - b1).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("published values as 1/T", "[io][case]") {
  const std::string text = navion_text() + R"(
[[published]]
condition = "fc1_dimensional"
configuration = "basic"
source = "Teper Tables X-G/X-H"
values = { roll_mode_inverse_time_constant = 8.435, spiral_inverse_time_constant = 0.00876 }
)";
  const auto c = parse_case(text, "navion.toml");
  const auto& v = c.published.back().values;
  CHECK(v.at("roll_mode_time_constant") == Approx(1.0 / 8.435));
  CHECK(v.at("spiral_time_to_half") == Approx(std::log(2.0) / 0.00876));
  const auto divergent = replaced(text, "spiral_inverse_time_constant = 0.00876",
                                  "spiral_inverse_time_constant = -0.0112");
  CHECK(parse_case(divergent, "navion.toml").published.back().values.at("spiral_time_to_double") ==
        Approx(std::log(2.0) / 0.0112));
}

TEST_CASE("incomplete or contradictory published-data keys are refused where written",
          "[io][case]") {
  const std::string text = navion_text();
  struct Row {
    std::string from, to, key, message;
  };
  const std::vector<Row> rows{
      {"density_slug_ft3 = 0.002376033",
       "density_slug_ft3 = 0.002376033\ndynamic_pressure_psf = 36.8",
       "condition.fc1_nondim.mass.dynamic_pressure_psf", "not both"},
      {"weight_lb = 2750.0\n", "", "condition.fc1_nondim.mass", "weight_lb"},
      {"axes = \"stability\"\nprimed = true",
       "axes = \"stability\"\nside_force = \"per_v\"\nprimed = true",
       "condition.fc1_dimensional.derivatives.side_force", "unknown side-force form"},
      {"class = \"I\"\n", "class = \"I\"\naileron_positive = \"up\"\n", "aircraft.aileron_positive",
       "right_roll"},
      {"ixz_body_slug_ft2 = 0.0", "ixz_body_slug_ft2 = 0.0\nizz_stability_slug_ft2 = 3530.0",
       "condition.fc1_nondim.mass", "not both"},
  };
  for (const auto& r : rows) {
    CAPTURE(r.to);
    try {
      (void)parse_case(replaced(text, r.from, r.to), "navion.toml");
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(e.where().line > 0);
      CHECK(e.where().key == r.key);
      CHECK_THAT(e.what(), Catch::Contains(r.message));
    }
  }
}

TEST_CASE("every array of tables names its elements by id in key paths", "[io][case][paths]") {
  // The same mistakes at every level of a case file: the key path names the element by its
  // id (condition.cruise, configuration.yd.block.washout, test_plan.x), by position where the
  // element has no id ([[published]], [[waiver]], array entries); the line is the mistake's.
  const std::string good = slurp(data_path("cases/example_dimensional.toml"));
  const std::string plan =
      "\n[[test_plan]]\nid = \"x\"\nkind = \"aileron-step\"\npurpose = \"custom\"\n"
      "magnitude_deg = 1\nduration_s = 5\n";
  const std::string published =
      "\n[[published]]\ncondition = \"cruise\"\nconfiguration = \"yd\"\n"
      "values = { dutch_roll_damping_ratio = 0.1 }\n";
  const std::string waiver =
      "\n[[waiver]]\nrequirement = \"3.3.2.4\"\nreason = \"r\"\nreference = \"DR-1\"\n";
  struct Row {
    const char* what;
    std::string text;
    std::string key, message;
    std::string line_text;  // the line the error must point at (its first occurrence)
  };
  const Row rows[] = {
      {"top level", "colour = 1\n" + good, "colour", "unknown key 'colour' (known keys: format, ",
       "colour = 1"},
      {"aircraft", edit(good, "class = \"III\"", "class = \"III\"\ncolour = 1"), "aircraft.colour",
       "unknown key 'colour' (known keys: name, class, ", "colour = 1"},
      {"condition", edit(good, "category = \"B\"", "category = 2"), "condition.cruise.category",
       "expected a string, got an integer", "category = 2"},
      {"condition parameters", edit(good, "K_r = 0.5", "K_r = \"0.5\""),
       "condition.cruise.parameters.K_r", "expected a number, got a string", "K_r = \"0.5\""},
      {"quoted parameter name", edit(good, "K_r = 0.5", "K_r = 0.5\n\"K.q\" = true"),
       "condition.cruise.parameters.\"K.q\"", "expected a number, got a boolean", "\"K.q\" = true"},
      {"derivative of the other form", edit(good, "N_beta = 0.72048", "C_n_beta = 0.1"),
       "condition.cruise.derivatives.C_n_beta",
       "unknown key 'C_n_beta' (known keys: form, unit, primed, axes, side_force, source, Y_beta, ",
       "C_n_beta = 0.1"},
      {"mass", edit(good, "trim_alpha_deg = 0.0", "trim_alpha_deg = 0.0\nmass = { colour = 1 }"),
       "condition.cruise.mass.colour", "unknown key 'colour' (known keys: density_slug_ft3, ",
       "mass = { colour = 1 }"},
      {"configuration", edit(good, "rudder_output = \"limiter\"", "rudder_output = 4"),
       "configuration.yd.rudder_output", "expected a string, got an integer", "rudder_output = 4"},
      {"configuration boolean",
       edit(good, "rudder_output = \"limiter\"",
            "rudder_output = \"limiter\"\naccelerometer_side_force_only = 1"),
       "configuration.yd.accelerometer_side_force_only", "expected a boolean, got an integer",
       "accelerometer_side_force_only = 1"},
      {"block", edit(good, "  type = \"transfer_function\"\n  input = \"r\"", "  input = \"r\""),
       "configuration.yd.block.washout.type", "missing required key 'type'",
       "[[configuration.block]]"},
      {"block array entry", edit(good, "poles = [-20.0]", "poles = [\"-20\"]"),
       "configuration.yd.block.servo.poles[0]", "expected a number, got a string",
       "poles = [\"-20\"]"},
      {"complex root part", edit(good, "poles = [-20.0]", "poles = [[-20.0, \"5\"]]"),
       "configuration.yd.block.servo.poles[0][1]", "expected a number, got a string",
       "poles = [[-20.0, \"5\"]]"},
      {"test plan", good + plan + "colour = 1\n", "test_plan.x.colour",
       "unknown key 'colour' (known keys: id, kind, ", "colour = 1"},
      {"published values", edit(good + published, "{ dutch_roll_damping_ratio", "{ colour"),
       "published[0].values.colour", "unknown metric 'colour'", "values = { colour"},
      {"published", good + published + "colour = 1\n", "published[0].colour",
       "unknown key 'colour' (known keys: condition, ", "colour = 1"},
      {"waiver", good + waiver + "colour = 1\n", "waiver[0].colour",
       "unknown key 'colour' (known keys: requirement, ", "colour = 1"},
  };
  for (const auto& r : rows) {
    CAPTURE(r.what);
    const auto at = r.text.find(r.line_text);
    REQUIRE(at != std::string::npos);
    const long line = 1 + static_cast<long>(std::count(r.text.begin(), r.text.begin() + at, '\n'));
    try {
      (void)parse_case(r.text, "c.toml");
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(e.where().key == r.key);
      CHECK_THAT(e.message(), Catch::StartsWith(r.message));
      CHECK(e.where().line == line);
      CHECK(e.where().column >= 1);
    }
  }
}
