#include "fqcheck/io/case_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "fqcheck/core/units.hpp"
#include "fqcheck/io/atomic_file.hpp"
#include "fqcheck/io/internal/toml_reader.hpp"
#include "fqcheck/io/test_plan.hpp"
#include "fqcheck/measure/metrics.hpp"

namespace fqcheck {
// ---- Parameter expressions -------------------------------------------------------------

namespace {
struct Factor {
  bool divide = false;
  bool is_number = false;
  double value = 0.0;
  std::string name;
};

std::vector<Factor> tokenize_expression(const ParameterExpression& e) {
  std::vector<Factor> out;
  std::string_view s = e.text;
  bool divide = false;
  bool expect_operand = true;
  std::size_t i = 0;
  auto bad = [&](const std::string& why) -> void {
    throw InputError(e.where, fmt::format("invalid parameter expression '{}': {}", e.text, why));
  };
  while (i < s.size()) {
    const char c = s[i];
    if (c == ' ' || c == '\t') {
      ++i;
      continue;
    }
    if (expect_operand) {
      Factor f;
      f.divide = divide;
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        std::size_t j = i;
        while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
        f.name = std::string(s.substr(i, j - i));
        i = j;
      } else {
        double v = 0.0;
        auto [p, ec] = std::from_chars(s.data() + i, s.data() + s.size(), v);
        if (ec != std::errc() || p == s.data() + i) bad("expected a number or a parameter name");
        f.is_number = true;
        f.value = v;
        i = static_cast<std::size_t>(p - s.data());
      }
      out.push_back(f);
      expect_operand = false;
    } else {
      if (c == '*' || c == '/') {
        divide = c == '/';
        expect_operand = true;
        ++i;
      } else {
        bad(fmt::format("unexpected '{}' (only * and / are supported)", c));
      }
    }
  }
  if (out.empty() || expect_operand) bad("incomplete expression");
  return out;
}
}  // namespace

double ParameterExpression::evaluate(const ParameterSet& p) const {
  double v = 1.0;
  for (const auto& f : tokenize_expression(*this)) {
    double x = f.value;
    if (!f.is_number) {
      auto it = p.find(f.name);
      if (it == p.end()) {
        std::string known;
        for (const auto& [k, val] : p) known += (known.empty() ? "" : ", ") + k;
        throw InputError(where, fmt::format("unknown parameter '{}' in '{}' (parameters: {})",
                                            f.name, text, known.empty() ? "none" : known));
      }
      x = it->second;
    }
    if (f.divide) {
      if (x == 0.0) throw InputError(where, fmt::format("division by zero in '{}'", text));
      v /= x;
    } else {
      v *= x;
    }
  }
  if (!std::isfinite(v)) throw InputError(where, fmt::format("'{}' is not finite", text));
  return v;
}

namespace {
using io::reading::element_path;
using io::reading::expect_finite_number;
using io::reading::expect_string;
using io::reading::expect_table;
using io::reading::key_segment;
using io::reading::location_of;
using io::reading::location_of_key;
using io::reading::node_type_name;
using io::reading::TableReader;

[[noreturn]] void fail_at(const toml::node& n, const std::string& file, const std::string& key,
                          const std::string& msg) {
  throw InputError(location_of(n, file, key), msg);
}

// The key path of an element of an array of tables whose id names report files: by its id
// ("condition.cruise") once the id is a safe one, by position ("condition[0]") while the id
// itself is in question.
std::string id_path(std::string_view array_key, const toml::table& element, std::size_t index) {
  return element_path(array_key, element, index, "id", is_safe_id);
}

double positive(const TableReader& r, std::string_view key) {
  const double v = r.finite_number(key);
  if (!(v > 0.0)) r.fail(*r.find(key), key, fmt::format("must be positive, got {}", v));
  return v;
}

// A physical range check where the value entered (docs/case-format.md, "Ranges").
void check_range(const TableReader& r, std::string_view key, double v, double lo, double hi,
                 std::string_view why) {
  if (v >= lo && v <= hi) return;
  const std::string msg = fmt::format("{} is outside the range [{:g}, {:g}] ({})", v, lo, hi, why);
  if (const auto* n = r.find(key)) r.fail(*n, key, msg);
  r.fail_here(key, msg);
}

// An id that becomes a file name, a report link or a JUnit name: is_safe_id (atomic_file.hpp).
// `what` names it in the message ("condition id").
std::string read_id(const TableReader& r, std::string_view what) {
  const std::string id = r.string("id");
  const auto& n = *r.find("id");
  if (is_reserved_output_name(id)) {
    r.fail(n, "id",
           fmt::format("{} '{}' is reserved (the report set uses README.md and index)", what,
                       printable(id)));
  }
  if (!is_safe_id(id)) {
    r.fail(n, "id",
           fmt::format("invalid {} '{}': ids name report files and links, so they must be {}", what,
                       printable(id), kSafeIdRule));
  }
  return id;
}

// A number or a parameter expression (syntax checked now; names are resolved per condition).
ParameterExpression expression(const toml::node& n, const std::string& file,
                               const std::string& key) {
  ParameterExpression e;
  e.where = location_of(n, file, key);
  if (n.is_number()) {
    e.text = fmt::format("{}", expect_finite_number(n, file, key));
  } else if (const auto* s = n.as_string()) {
    e.text = s->get();
    (void)tokenize_expression(e);
  } else {
    fail_at(n, file, key,
            fmt::format("expected a number or a parameter expression, got {}", node_type_name(n)));
  }
  return e;
}

ParameterExpression required_expression(const TableReader& r, std::string_view key) {
  const auto* n = r.find(key);
  if (!n) r.missing(key);
  return expression(*n, r.file(), r.key_path(key));
}

// [condition.parameters] / [configuration.parameters]: named numbers.
ParameterSet read_parameters(const TableReader& r) {
  ParameterSet out;
  const auto* t = r.optional_subtable("parameters");
  if (!t) return out;
  for (const auto& [k, v] : *t) {
    const std::string key = r.key_path("parameters") + "." + key_segment(k.str());
    const double x = expect_finite_number(v, r.file(), key);
    if (!(std::abs(x) <= kMaxParameterMagnitude))
      fail_at(v, r.file(), key, parameter_range_message(x));
    out[std::string(k.str())] = x;
  }
  return out;
}

constexpr std::array<std::string_view, 6> kVarNames{"beta", "betadot", "p", "r", "da", "dr"};

// The derivative keys of a form, axis by axis (Y, l, n), variable by variable (kVarNames):
// C_Y_beta ... (non-dimensional) or Y_beta, L_beta, N_beta ... (dimensional).
std::vector<std::string> derivative_keys(bool non_dimensional) {
  std::vector<std::string> keys;
  for (char axis : {'Y', 'l', 'n'}) {
    for (auto v : kVarNames) {
      keys.push_back(non_dimensional ? fmt::format("C_{}_{}", axis, v)
                                     : fmt::format("{}_{}",
                                                   axis == 'Y'   ? 'Y'
                                                   : axis == 'l' ? 'L'
                                                                 : 'N',
                                                   v));
    }
  }
  return keys;
}

DerivativeTriple read_derivatives(const TableReader& d, bool non_dimensional, double unit_factor) {
  DerivativeTriple out;
  const auto keys = derivative_keys(non_dimensional);
  std::size_t idx = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t v = 0; v < kVarNames.size(); ++v, ++idx) {
      const auto& key = keys[idx];
      // betadot derivatives are often absent: zero.
      double value = kVarNames[v] == "betadot" ? d.optional_finite_number(key).value_or(0.0)
                                               : d.finite_number(key);
      // |derivative| <= 1e6 (per rad, or per deg before conversion): beyond that the state
      // matrix holds numbers no airframe has, and the eigen-solver and integrators lose
      // every digit (C_l_p = 1e308 failed deep inside as "non-finite entry in A")
      if (const auto* n = d.find(key); n && !(std::abs(value) <= 1e6)) {
        d.fail(*n, key,
               fmt::format("{} is outside the range [-1e6, 1e6] that the equations of motion "
                           "can represent",
                           value));
      }
      value *= unit_factor;
      (axis == 0 ? out.Y : axis == 1 ? out.L : out.N)[v] = value;
    }
  }
  return out;
}

// Signs of the source's control derivatives against the project's (positive aileron rolls
// right, positive rudder is trailing edge left): -1 flips every *_da / *_dr derivative.
struct ControlSigns {
  double aileron = 1.0, rudder = 1.0;
};

void apply_control_signs(DerivativeTriple& d, const ControlSigns& s) {
  for (auto* axis : {&d.Y, &d.L, &d.N}) {
    (*axis)[static_cast<std::size_t>(DerivativeVariable::da)] *= s.aileron;
    (*axis)[static_cast<std::size_t>(DerivativeVariable::dr)] *= s.rudder;
  }
}

ConditionSpec read_condition(const toml::table& t, const std::string& file, const std::string& path,
                             const ControlSigns& signs) {
  const TableReader r(
      t, file, path,
      {"id", "name", "category", "true_airspeed_ft_s", "altitude_ft", "flight_path_angle_deg",
       "trim_alpha_deg", "gravity_ft_s2", "mach", "mass", "derivatives", "parameters", "source",
       "note", "flight_phase", "speed_range"});
  ConditionSpec c;
  c.where = r.location();
  auto& fc = c.condition;
  fc.id = read_id(r, "condition id");
  fc.name = r.optional_string("name").value_or(fc.id);
  const std::string cat = r.string("category");
  if (auto k = parse_category(cat)) {
    fc.category = *k;
  } else {
    r.fail(*r.find("category"), "category",
           fmt::format("unknown flight-phase Category '{}' (known: A, B, C)", printable(cat)));
  }
  // The envelope (8785C 1.4, 3.1.8): the flight phase selects rows (Table VI's CO/GA, the
  // roll-performance tables' PA/TO), the speed range the Class III / IV roll-performance row.
  if (auto phase = r.optional_string("flight_phase")) {
    fc.flight_phase = *phase;
    const auto& n = *r.find("flight_phase");
    const auto phase_category = flight_phase_category(fc.flight_phase);
    if (!phase_category) {
      r.fail(n, "flight_phase",
             fmt::format("unknown flight phase '{}' (8785C 1.4: CO, GA, WD, AR, RC, RR, TF, AS, "
                         "FF in Category A; CL, CR, LO, RT, D, ED, DE, AD in B; TO, CT, PA, WO, "
                         "L in C)",
                         printable(fc.flight_phase)));
    }
    if (*phase_category != fc.category) {
      r.fail(
          n, "flight_phase",
          fmt::format("flight phase {} belongs to Category {} (8785C 1.4), but the "
                      "condition's category is {}",
                      fc.flight_phase, category_name(*phase_category), category_name(fc.category)));
    }
  }
  if (auto sr = r.optional_string("speed_range")) {
    if (auto v = parse_speed_range(*sr)) {
      fc.speed_range = *v;
    } else {
      r.fail(*r.find("speed_range"), "speed_range",
             fmt::format("unknown speed range '{}' (known: VL, L, M, H; 8785C 3.3.4)",
                         printable(*sr)));
    }
  }
  fc.true_airspeed_ft_s = positive(r, "true_airspeed_ft_s");
  check_range(r, "true_airspeed_ft_s", fc.true_airspeed_ft_s, 1.0, 1.0e4,
              "ft/s; the equations divide by U0");
  fc.altitude_ft = r.optional_finite_number("altitude_ft").value_or(0.0);
  fc.flight_path_angle_deg = r.optional_finite_number("flight_path_angle_deg").value_or(0.0);
  check_range(r, "flight_path_angle_deg", fc.flight_path_angle_deg, -60.0, 60.0,
              "deg; tan(theta0) enters the kinematics and is singular at 90 deg");
  fc.trim_alpha_deg = r.optional_finite_number("trim_alpha_deg").value_or(0.0);
  check_range(r, "trim_alpha_deg", fc.trim_alpha_deg, -60.0, 60.0,
              "deg; the body-to-stability-axis rotation and body-axis kinematics");
  fc.gravity_ft_s2 = r.optional_finite_number("gravity_ft_s2").value_or(32.17);
  if (!(fc.gravity_ft_s2 > 0.0)) {
    r.fail(*r.find("gravity_ft_s2"), "gravity_ft_s2",
           fmt::format("must be positive, got {}", fc.gravity_ft_s2));
  }
  check_range(r, "gravity_ft_s2", fc.gravity_ft_s2, 1.0, 100.0, "ft/s^2");
  (void)r.optional_finite_number("mach");

  if (const auto* mt = r.optional_subtable("mass")) {
    const TableReader m(
        *mt, file, r.key_path("mass"),
        {"density_slug_ft3", "dynamic_pressure_psf", "wing_area_ft2", "span_ft", "weight_lb",
         "ixx_body_slug_ft2", "izz_body_slug_ft2", "ixz_body_slug_ft2", "ixx_stability_slug_ft2",
         "izz_stability_slug_ft2", "ixz_stability_slug_ft2", "source"});
    MassProperties mp;
    // Air: the density, or the dynamic pressure as many sources print it (rho = 2 q / U0^2).
    if (m.has("density_slug_ft3") && m.has("dynamic_pressure_psf")) {
      m.fail(*m.find("dynamic_pressure_psf"), "dynamic_pressure_psf",
             "give either density_slug_ft3 or dynamic_pressure_psf, not both");
    }
    if (m.has("density_slug_ft3")) {
      mp.density_slug_ft3 = positive(m, "density_slug_ft3");
    } else if (m.has("dynamic_pressure_psf")) {
      const double q = positive(m, "dynamic_pressure_psf");
      mp.density_slug_ft3 = 2.0 * q / (fc.true_airspeed_ft_s * fc.true_airspeed_ft_s);
    }
    if (mp.density_slug_ft3 > 0.0) {
      check_range(m, m.has("density_slug_ft3") ? "density_slug_ft3" : "dynamic_pressure_psf",
                  mp.density_slug_ft3, 1e-7, 0.01,
                  "slug/ft^3 (as density; 2 q / U0^2 for a dynamic pressure); sea level is "
                  "0.00238");
    }
    // Geometry and weight: needed by non-dimensional derivatives only (checked there).
    if (m.has("wing_area_ft2")) mp.wing_area_ft2 = positive(m, "wing_area_ft2");
    if (m.has("span_ft")) mp.span_ft = positive(m, "span_ft");
    if (m.has("weight_lb")) mp.weight_lb = positive(m, "weight_lb");
    // Inertias in body axes (rotated by alpha0 to stability axes) or in stability axes
    // (rotated back to body axes for body-axis unprimed derivatives).
    const bool body =
        m.has("ixx_body_slug_ft2") || m.has("izz_body_slug_ft2") || m.has("ixz_body_slug_ft2");
    const bool stab = m.has("ixx_stability_slug_ft2") || m.has("izz_stability_slug_ft2") ||
                      m.has("ixz_stability_slug_ft2");
    if (body && stab) {
      m.fail_here("", "give the inertias in body axes or in stability axes, not both");
    }
    (void)m.optional_string("source");
    const double alpha = fc.trim_alpha_deg / deg_per_rad;
    if (body) {
      mp.body_axes.ix_slug_ft2 = positive(m, "ixx_body_slug_ft2");
      mp.body_axes.iz_slug_ft2 = positive(m, "izz_body_slug_ft2");
      mp.body_axes.ixz_slug_ft2 = m.optional_finite_number("ixz_body_slug_ft2").value_or(0.0);
      c.stability_inertias = stability_axis_inertias(mp.body_axes, alpha);
    } else if (stab) {
      Inertias in;
      in.ix_slug_ft2 = positive(m, "ixx_stability_slug_ft2");
      in.iz_slug_ft2 = positive(m, "izz_stability_slug_ft2");
      in.ixz_slug_ft2 = m.optional_finite_number("ixz_stability_slug_ft2").value_or(0.0);
      c.stability_inertias = in;
      mp.body_axes = stability_axis_inertias(in, -alpha);
    }
    c.mass = mp;
    if (c.stability_inertias &&
        !(c.stability_inertias->ix_slug_ft2 > 0.0 && c.stability_inertias->iz_slug_ft2 > 0.0 &&
          c.stability_inertias->ix_slug_ft2 * c.stability_inertias->iz_slug_ft2 >
              c.stability_inertias->ixz_slug_ft2 * c.stability_inertias->ixz_slug_ft2)) {
      m.fail_here("", "inertias are not physically consistent (need Ix Iz > Ixz^2)");
    }
  }
  // What a [mass] table must hold for a use: the message names what is missing.
  auto need_mass = [&](bool air_and_geometry, const char* why) {
    const toml::node* mn = r.find("mass");
    if (!c.mass || !mn) r.fail_here("mass", fmt::format("{} need a [mass] table", why));
    std::vector<std::string> missing;
    if (air_and_geometry) {
      if (!(c.mass->density_slug_ft3 > 0.0))
        missing.push_back("density_slug_ft3 or dynamic_pressure_psf");
      if (!(c.mass->wing_area_ft2 > 0.0)) missing.push_back("wing_area_ft2");
      if (!(c.mass->span_ft > 0.0)) missing.push_back("span_ft");
      if (!(c.mass->weight_lb > 0.0)) missing.push_back("weight_lb");
    }
    if (!c.stability_inertias)
      missing.push_back("inertias (ixx/izz[/ixz]_body_slug_ft2 or _stability_slug_ft2)");
    if (!missing.empty()) {
      std::string list;
      for (const auto& x : missing) list += (list.empty() ? "" : ", ") + x;
      r.fail(*mn, "mass", fmt::format("{} need {}", why, list));
    }
  };

  // The derivative names depend on the form: the table accepts the form's names only (both
  // forms' while the form itself is in question; its error comes next).
  const auto& dt = r.subtable("derivatives");
  const auto* form_node = dt.get_as<std::string>("form");
  const std::string declared_form = form_node ? form_node->get() : std::string();
  std::vector<std::string> allowed{"form", "unit", "primed", "axes", "side_force", "source"};
  for (bool nd : {true, false}) {
    if (declared_form == (nd ? "dimensional" : "non_dimensional")) continue;
    for (auto& k : derivative_keys(nd)) allowed.push_back(std::move(k));
  }
  const TableReader d(dt, file, r.key_path("derivatives"), allowed);
  const std::string form = d.string("form");
  const std::string unit = d.string("unit");
  (void)d.optional_string("source");
  double factor = 1.0;
  if (unit == "per_deg") {
    factor = deg_per_rad;
  } else if (unit != "per_rad") {
    d.fail(*d.find("unit"), "unit",
           fmt::format("unknown derivative unit '{}' (known: per_deg, per_rad)", printable(unit)));
  }
  if (form == "non_dimensional") {
    need_mass(true, "non-dimensional derivatives");
    if (d.has("primed") || d.has("axes") || d.has("side_force")) {
      d.fail_here("",
                  "non-dimensional derivatives are stability-axis; 'primed'/'axes'/'side_force' "
                  "do not apply");
    }
    NonDimensionalDerivatives nd;
    static_cast<DerivativeTriple&>(nd) = read_derivatives(d, true, factor);
    apply_control_signs(nd, signs);
    const auto dim =
        dimensionalise(nd, *c.mass, *c.stability_inertias, fc.true_airspeed_ft_s, fc.gravity_ft_s2);
    fc.derivatives = prime(dim, *c.stability_inertias);
    fc.axes = DerivativeAxes::stability;
    c.derivative_form = fmt::format("non-dimensional {}, stability axes", unit);
  } else if (form == "dimensional") {
    const bool primed = d.boolean("primed", true);
    const std::string axes = d.optional_string("axes").value_or("stability");
    if (axes == "stability") {
      fc.axes = DerivativeAxes::stability;
    } else if (axes == "body") {
      fc.axes = DerivativeAxes::body;
    } else {
      d.fail(*d.find("axes"), "axes",
             fmt::format("unknown axes '{}' (known: stability, body)", printable(axes)));
    }
    DimensionalDerivatives dim;
    static_cast<DerivativeTriple&>(dim) = read_derivatives(d, false, factor);
    apply_control_signs(dim, signs);
    // Side force as printed: an acceleration (ft/s^2 per rad, the default), or divided by
    // the airspeed (1/s per rad: Y_v = Y_beta / U0, Y*_dr = Y_dr / U0, as CR-2144 and
    // CR-96008 print it), multiplied by U0 here.
    const std::string side = d.optional_string("side_force").value_or("acceleration");
    if (side == "over_airspeed") {
      for (auto& y : dim.Y) y *= fc.true_airspeed_ft_s;
    } else if (side != "acceleration") {
      d.fail(*d.find("side_force"), "side_force",
             fmt::format("unknown side-force form '{}' (known: acceleration, over_airspeed)",
                         printable(side)));
    }
    if (primed) {
      static_cast<DerivativeTriple&>(fc.derivatives) = dim;
    } else {
      need_mass(false, "unprimed derivatives (to prime them)");
      const Inertias in =
          fc.axes == DerivativeAxes::body ? c.mass->body_axes : *c.stability_inertias;
      fc.derivatives = prime(dim, in);
    }
    c.derivative_form =
        fmt::format("dimensional {}, {}, {} axes", unit, primed ? "primed" : "unprimed", axes);
  } else {
    d.fail(*d.find("form"), "form",
           fmt::format("unknown derivative form '{}' (known: non_dimensional, dimensional)",
                       printable(form)));
  }
  (void)r.optional_string("source");
  (void)r.optional_string("note");
  c.parameters = read_parameters(r);
  return c;
}

}  // namespace

std::string parameter_range_message(double value) {
  return fmt::format(
      "{} is outside the range [-1e6, 1e6] of a named parameter (gains, limits, stations): "
      "larger values make the closed loop numerically meaningless (K_r = 1e12 stalled the "
      "simulator)",
      value);
}

namespace {

// Largest order of one block's transfer function (numerator or denominator degree; roots
// listed). Real sensors, filters and servos are a few orders; the limit keeps a typing error
// (a 300th-order or 100,000-coefficient denominator) from taking minutes or gigabytes.
constexpr std::size_t kMaxBlockOrder = 20;

std::vector<std::complex<double>> read_roots(const TableReader& r, std::string_view key) {
  std::vector<std::complex<double>> out;
  const auto& a = r.array(key);
  const std::string path = r.key_path(key);
  if (a.size() > kMaxBlockOrder) {
    r.fail(a, key,
           fmt::format("{} roots: a block's transfer function is limited to order {}", a.size(),
                       kMaxBlockOrder));
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& e = *a.get(i);
    const std::string k = fmt::format("{}[{}]", path, i);
    if (e.is_array()) {
      const auto& pair = *e.as_array();
      if (pair.size() != 2) fail_at(e, r.file(), k, "a complex root is written [real, imaginary]");
      const double re = expect_finite_number(*pair.get(0), r.file(), k + "[0]");
      const double im = expect_finite_number(*pair.get(1), r.file(), k + "[1]");
      for (const auto& z : out) {
        if (im != 0.0 && z.real() == re && std::abs(z.imag()) == std::abs(im)) {
          fail_at(e, r.file(), k,
                  "complex pair listed twice: write each pair once as [real, imaginary] (the "
                  "conjugate is added)");
        }
      }
      if (im == 0.0) {
        out.emplace_back(re, 0.0);
      } else {
        out.emplace_back(re, im);  // the conjugate is added automatically
        out.emplace_back(re, -im);
      }
    } else {
      out.emplace_back(expect_finite_number(e, r.file(), k), 0.0);
    }
  }
  return out;
}

std::vector<double> read_polynomial(const TableReader& r, std::string_view key) {
  std::vector<double> out;
  const auto& a = r.array(key);
  if (a.empty()) r.fail(a, key, "a polynomial needs at least one coefficient");
  if (a.size() > kMaxBlockOrder + 1) {
    r.fail(a, key,
           fmt::format("{} coefficients: a block's transfer function is limited to order {} "
                       "(a higher order is no sensor, filter or servo model and makes the "
                       "closed loop's modal analysis and simulation unbounded in time)",
                       a.size(), kMaxBlockOrder));
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    out.push_back(
        expect_finite_number(*a.get(i), r.file(), fmt::format("{}[{}]", r.key_path(key), i)));
  }
  return out;
}

std::vector<SignalRef> read_inputs(const TableReader& r) {
  std::vector<SignalRef> refs;
  auto one = [&](const toml::node& n, const std::string& key) {
    std::string s = expect_string(n, r.file(), key);
    SignalRef ref;
    if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
      ref.sign = s[0] == '-' ? -1.0 : 1.0;
      s.erase(0, 1);
    }
    while (!s.empty() && s.front() == ' ') s.erase(0, 1);
    if (s.empty()) fail_at(n, r.file(), key, "empty signal name");
    ref.name = s;
    refs.push_back(ref);
  };
  const toml::node* in = r.find("input");
  const toml::node* ins = r.find("inputs");
  if (in && ins) r.fail(*ins, "inputs", "give either 'input' or 'inputs', not both");
  if (in) {
    one(*in, r.key_path("input"));
  } else if (ins) {
    const auto& a = r.array("inputs");
    for (std::size_t i = 0; i < a.size(); ++i)
      one(*a.get(i), fmt::format("{}[{}]", r.key_path("inputs"), i));
  } else {
    r.fail_here("input", "missing required key 'input' (or 'inputs')");
  }
  return refs;
}

// The keys of each block type.
std::vector<std::string> block_keys(std::string_view type) {
  if (type == "transfer_function") {
    return {"id",   "type",  "input", "inputs",      "numerator", "denominator",
            "gain", "zeros", "poles", "output_unit", "note",      "source"};
  }
  if (type == "gain") return {"id", "type", "input", "gain", "output_unit", "note", "source"};
  if (type == "sum") return {"id", "type", "inputs", "input", "output_unit", "note", "source"};
  // The limit is an angle in deg (the rudder limiter); the output is in rad.
  if (type == "saturation") return {"id", "type", "input", "limit_deg", "note", "source"};
  // An unknown or missing type: every key of any type, the type's own error comes next.
  std::vector<std::string> all;
  for (const char* t : {"transfer_function", "gain", "sum", "saturation"}) {
    for (auto& k : block_keys(t)) {
      if (std::find(all.begin(), all.end(), k) == all.end()) all.push_back(std::move(k));
    }
  }
  return all;
}

BlockSpec read_block(const toml::table& b, const std::string& file, const std::string& path) {
  const auto* type_node = b.get_as<std::string>("type");
  const TableReader r(b, file, path,
                      block_keys(type_node ? std::string_view(type_node->get()) : ""));
  BlockSpec s;
  s.id = read_id(r, "block id");
  s.where = r.location();
  const std::string type = r.string("type");
  s.output_unit = r.optional_string("output_unit").value_or("1");
  if (!lookup_unit(s.output_unit)) {
    r.fail(*r.find("output_unit"), "output_unit",
           fmt::format("unknown unit '{}'", printable(s.output_unit)));
  }
  (void)r.optional_string("note");
  (void)r.optional_string("source");
  s.inputs = read_inputs(r);
  if (type == "transfer_function") {
    s.type = BlockType::transfer_function;
    const bool poly = r.has("numerator") || r.has("denominator");
    const bool zpk = r.has("zeros") || r.has("poles");
    if (poly && zpk) r.fail_here("", "give numerator/denominator or gain/zeros/poles, not both");
    if (poly) {
      if (r.has("gain")) {
        r.fail(*r.find("gain"), "gain",
               "'gain' goes with zeros/poles; scale the numerator instead");
      }
      s.transfer_function.numerator = read_polynomial(r, "numerator");
      s.transfer_function.denominator = read_polynomial(r, "denominator");
    } else {
      const double gain = r.finite_number("gain");
      std::vector<std::complex<double>> zeros, poles;
      if (r.has("zeros")) zeros = read_roots(r, "zeros");
      poles = read_roots(r, "poles");
      s.transfer_function = TransferFunction::from_gain_zeros_poles(gain, zeros, poles);
    }
    try {
      (void)realize(s.transfer_function);
    } catch (const std::invalid_argument& e) {
      r.fail_here("", e.what());
    }
  } else if (type == "gain") {
    s.type = BlockType::gain;
    s.gain = required_expression(r, "gain");
  } else if (type == "sum") {
    s.type = BlockType::sum;
  } else if (type == "saturation") {
    s.type = BlockType::saturation;
    s.limit_deg = required_expression(r, "limit_deg");
    s.output_unit = "rad";
  } else {
    r.fail(*r.find("type"), "type",
           fmt::format("unknown block type '{}' (known: transfer_function, gain, sum, saturation)",
                       printable(type)));
  }
  if (s.type != BlockType::sum && s.inputs.size() != 1) {
    r.fail_here("", "this block takes exactly one input (use a sum block to combine signals)");
  }
  return s;
}

ConfigurationSpec read_configuration(const toml::table& t, const std::string& file,
                                     const std::string& path) {
  const TableReader r(t, file, path,
                      {"id", "name", "description", "block", "rudder_output", "aileron_output",
                       "accelerometer_station_ft", "accelerometer_side_force_only", "parameters",
                       "note", "source"});
  ConfigurationSpec c;
  c.where = r.location();
  c.id = read_id(r, "configuration id");
  c.name = r.optional_string("name").value_or(c.id);
  c.description = r.optional_string("description").value_or("");
  c.rudder_output = r.optional_string("rudder_output").value_or("");
  c.aileron_output = r.optional_string("aileron_output").value_or("");
  (void)r.optional_string("note");
  (void)r.optional_string("source");
  if (const auto* n = r.find("accelerometer_station_ft")) {
    c.accelerometer_station_ft = expression(*n, file, r.key_path("accelerometer_station_ft"));
  } else {
    c.accelerometer_station_ft = {"0", c.where};
  }
  c.accelerometer_side_force_only = r.boolean("accelerometer_side_force_only", false);
  c.default_parameters = read_parameters(r);
  if (const auto* a = r.optional_array("block")) {
    const std::string blocks = r.key_path("block");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto& b = expect_table(*a->get(i), file, fmt::format("{}[{}]", blocks, i));
      const std::string block_path = id_path(blocks, b, i);
      c.blocks.push_back(read_block(b, file, block_path));
      if (!ids.insert(c.blocks.back().id).second)
        fail_at(b, file, block_path, "duplicate block id");
    }
  }
  for (const auto* out : {&c.rudder_output, &c.aileron_output}) {
    if (out->empty()) continue;
    bool found = false;
    for (const auto& b : c.blocks) found = found || b.id == *out;
    if (!found) {
      const char* key = out == &c.rudder_output ? "rudder_output" : "aileron_output";
      r.fail(*r.find(key), key,
             fmt::format("'{}' is not a block of this configuration", printable(*out)));
    }
  }
  if (!c.blocks.empty() && c.rudder_output.empty() && c.aileron_output.empty()) {
    r.fail_here("", "blocks are declared but neither rudder_output nor aileron_output is set");
  }
  return c;
}

// A [[published]] entry; its condition and configuration must be the case's.
PublishedValues read_published(const toml::table& t, const std::string& file,
                               const std::string& path, const CaseFile& c) {
  const TableReader r(t, file, path,
                      {"condition", "configuration", "maneuver", "source", "values", "note"});
  PublishedValues p;
  p.condition = r.string("condition");
  p.configuration = r.string("configuration");
  p.maneuver = r.optional_string("maneuver").value_or("");
  p.source = r.optional_string("source").value_or("");
  (void)r.optional_string("note");
  try {
    (void)c.condition(p.condition);
  } catch (const InputError& e) {
    r.fail(*r.find("condition"), "condition", e.message());
  }
  try {
    (void)c.configuration(p.configuration);
  } catch (const InputError& e) {
    r.fail(*r.find("configuration"), "configuration", e.message());
  }
  const auto& v = r.subtable("values");
  for (const auto& [k, val] : v) {
    const std::string key(k.str());
    const std::string key_path = r.key_path("values") + "." + key_segment(key);
    // Sources print the roll and spiral roots as 1/T (1/s; STI's 1/T_S > 0 = convergent).
    if (key == "roll_mode_inverse_time_constant" || key == "spiral_inverse_time_constant") {
      const double x = expect_finite_number(val, file, key_path);
      if (x == 0.0 || (key == "roll_mode_inverse_time_constant" && !(x > 0.0))) {
        fail_at(val, file, key_path,
                key == "roll_mode_inverse_time_constant"
                    ? "1/T_R must be positive (a stable roll mode)"
                    : "1/T_S = 0 is a neutral spiral: give spiral_time_to_double instead");
      }
      if (key == "roll_mode_inverse_time_constant") {
        p.values[std::string(measure::metric::roll_mode_time_constant)] = 1.0 / x;
      } else if (x > 0.0) {
        p.values[std::string(measure::metric::spiral_time_to_half)] = std::log(2.0) / x;
      } else {
        p.values[std::string(measure::metric::spiral_time_to_double)] = std::log(2.0) / -x;
      }
      continue;
    }
    if (!measure::find_metric(key)) {
      throw InputError(location_of_key(k, val, file, key_path),
                       fmt::format("unknown metric '{}' (not in the metric registry, "
                                   "measure/metrics.hpp; also roll_mode_inverse_time_constant, "
                                   "spiral_inverse_time_constant)",
                                   printable(key)));
    }
    p.values[key] = expect_finite_number(val, file, key_path);
  }
  return p;
}

Waiver read_waiver(const toml::table& t, const std::string& file, const std::string& path,
                   const CaseFile& c) {
  const TableReader r(t, file, path,
                      {"requirement", "configuration", "condition", "reason", "reference", "note"});
  Waiver w;
  w.where = r.location();
  w.requirement = r.string("requirement");
  if (w.requirement.empty()) r.fail(*r.find("requirement"), "requirement", "must not be empty");
  w.reason = r.string("reason");
  w.reference = r.string("reference");
  for (const char* key : {"reason", "reference"}) {
    const std::string& v = std::string_view(key) == "reason" ? w.reason : w.reference;
    if (v.find_first_not_of(" \t") == std::string::npos) {
      r.fail(*r.find(key), key,
             "a waiver needs its reason and the reference of the document that grants it");
    }
  }
  (void)r.optional_string("note");
  w.configuration = r.optional_string("configuration").value_or("");
  w.condition = r.optional_string("condition").value_or("");
  try {
    if (!w.configuration.empty()) (void)c.configuration(w.configuration);
  } catch (const InputError& e) {
    r.fail(*r.find("configuration"), "configuration", e.message());
  }
  try {
    if (!w.condition.empty()) (void)c.condition(w.condition);
  } catch (const InputError& e) {
    r.fail(*r.find("condition"), "condition", e.message());
  }
  return w;
}

CaseFile parse_table(const toml::table& root, const std::string& name) {
  const TableReader r(root, name, "",
                      {"format", "aircraft", "condition", "configuration", "published", "test_plan",
                       "waiver", "note", "source"});
  CaseFile c;
  c.path = name;
  if (const auto f = r.optional_string("format"); f && *f != "fqcheck-case/1") {
    r.fail(*r.find("format"), "format",
           fmt::format("unsupported case format '{}' (expected 'fqcheck-case/1')", printable(*f)));
  }
  (void)r.optional_string("note");
  (void)r.optional_string("source");
  const TableReader ac(r.subtable("aircraft"), name, "aircraft",
                       {"name", "class", "description", "source", "aileron_travel_deg",
                        "rudder_travel_deg", "aileron_positive", "rudder_positive"});
  c.aircraft_name = ac.string("name");
  const std::string cls = ac.string("class");
  if (auto k = parse_aircraft_class(cls)) {
    c.aircraft_class = *k;
  } else {
    ac.fail(*ac.find("class"), "class",
            fmt::format("unknown aircraft Class '{}' (known: I, II, II-L, II-C, III, IV)",
                        printable(cls)));
  }
  c.description = ac.optional_string("description").value_or("");
  (void)ac.optional_string("source");
  // The source's sign conventions (the project's: positive aileron rolls right, positive
  // rudder is trailing edge left, Ch. I of the thesis).
  ControlSigns signs;
  if (const auto v = ac.optional_string("aileron_positive")) {
    if (*v == "left_roll") {
      signs.aileron = -1.0;
    } else if (*v != "right_roll") {
      ac.fail(*ac.find("aileron_positive"), "aileron_positive",
              fmt::format("'{}': expected right_roll (the project's convention) or left_roll",
                          printable(*v)));
    }
  }
  if (const auto v = ac.optional_string("rudder_positive")) {
    if (*v == "trailing_edge_right") {
      signs.rudder = -1.0;
    } else if (*v != "trailing_edge_left") {
      ac.fail(*ac.find("rudder_positive"), "rudder_positive",
              fmt::format("'{}': expected trailing_edge_left (the project's convention) or "
                          "trailing_edge_right",
                          printable(*v)));
    }
  }
  for (const char* key : {"aileron_travel_deg", "rudder_travel_deg"}) {
    if (!ac.has(key)) continue;
    const double v = positive(ac, key);
    check_range(ac, key, v, 0.0, kMaxManeuverMagnitude_deg,
                "deg; the control's travel from neutral to one stop");
    (std::string_view(key) == "aileron_travel_deg" ? c.aileron_travel_deg : c.rudder_travel_deg) =
        v;
  }

  const auto& conds = r.array("condition");
  if (conds.empty()) r.fail(conds, "condition", "at least one flight condition is needed");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < conds.size(); ++i) {
    const auto& t = expect_table(*conds.get(i), name, fmt::format("condition[{}]", i));
    const std::string path = id_path("condition", t, i);
    c.conditions.push_back(read_condition(t, name, path, signs));
    // Condition ids name report pages: ids differing only in case would be one file on a
    // case-insensitive file system.
    std::string folded = c.conditions.back().condition.id;
    for (auto& ch : folded) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (!ids.insert(folded).second) {
      fail_at(t, name, path,
              "duplicate condition id (ids name report files; case is not significant)");
    }
  }
  ids.clear();
  if (const auto* cfgs = r.optional_array("configuration")) {
    for (std::size_t i = 0; i < cfgs->size(); ++i) {
      const auto& t = expect_table(*cfgs->get(i), name, fmt::format("configuration[{}]", i));
      const std::string path = id_path("configuration", t, i);
      c.configurations.push_back(read_configuration(t, name, path));
      if (!ids.insert(c.configurations.back().id).second) {
        fail_at(t, name, path, "duplicate configuration id");
      }
    }
  }
  if (c.configurations.empty()) {
    ConfigurationSpec basic;
    basic.id = "basic";
    basic.name = "basic airframe";
    basic.accelerometer_station_ft = {"0", {name, 0, 0, "configuration"}};
    c.configurations.push_back(basic);
  }
  if (const auto* a = r.optional_array("published")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto& t = expect_table(*a->get(i), name, fmt::format("published[{}]", i));
      c.published.push_back(read_published(t, name, element_path("published", t, i), c));
    }
  }
  if (const auto* plan = r.optional_array("test_plan")) {
    c.test_plan = io::parse_test_plan(*plan, name, "test_plan");
    if (c.test_plan->empty()) r.fail(*plan, "test_plan", "a test plan needs at least one maneuver");
    for (std::size_t i = 0; i < c.test_plan->size(); ++i) {
      const auto& m = (*c.test_plan)[i];
      if (std::isnan(m.magnitude_fraction_of_travel)) continue;
      const bool aileron = control_axis(m.kind) == ControlAxis::aileron;
      if (!(aileron ? c.aileron_travel_deg : c.rudder_travel_deg)) {
        const auto& t = *plan->get(i)->as_table();
        const auto* n = t.get("magnitude_fraction_of_travel");
        fail_at(n ? *n : static_cast<const toml::node&>(t), name,
                element_path("test_plan", t, i, "id", is_safe_id) + ".magnitude_fraction_of_travel",
                fmt::format("maneuver '{}' is sized by the {} travel, but [aircraft] gives no {}",
                            m.id, aileron ? "aileron" : "rudder",
                            aileron ? "aileron_travel_deg" : "rudder_travel_deg"));
      }
    }
  }
  if (const auto* a = r.optional_array("waiver")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto& t = expect_table(*a->get(i), name, fmt::format("waiver[{}]", i));
      c.waivers.push_back(read_waiver(t, name, element_path("waiver", t, i), c));
    }
  }
  // Resolve every configuration for every condition now, so that unknown parameters, bad
  // signals and algebraic loops are reported at load time.
  for (const auto& cond : c.conditions) {
    for (const auto& cfg : c.configurations) {
      (void)build_system(c, cond.condition.id, cfg.id);
    }
  }
  return c;
}

}  // namespace

const ConditionSpec& CaseFile::condition(std::string_view id) const {
  for (const auto& c : conditions) {
    if (c.condition.id == id) return c;
  }
  std::string ids;
  for (const auto& c : conditions) ids += (ids.empty() ? "" : ", ") + c.condition.id;
  throw InputError({path, 0, 0, "condition"},
                   fmt::format("no flight condition '{}' (conditions: {})", id, ids));
}

const ConfigurationSpec& CaseFile::configuration(std::string_view id) const {
  for (const auto& c : configurations) {
    if (c.id == id) return c;
  }
  std::string ids;
  for (const auto& c : configurations) ids += (ids.empty() ? "" : ", ") + c.id;
  throw InputError({path, 0, 0, "configuration"},
                   fmt::format("no configuration '{}' (configurations: {})", id, ids));
}

CaseFile parse_case(std::string_view text, const std::string& source_name) {
  return parse_table(io::reading::parse_document(text, source_name), source_name);
}

CaseFile load_case(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path.string(), 0, 0, ""}, "cannot open case file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_case(ss.str(), path.string());
}

ParameterSet effective_parameters(const ConditionSpec& condition, const ConfigurationSpec& config,
                                  const ParameterSet& overrides) {
  ParameterSet p = config.default_parameters;
  for (const auto& [k, v] : condition.parameters) p[k] = v;
  for (const auto& [k, v] : overrides) p[k] = v;
  return p;
}

BlockDiagram resolve_diagram(const ConfigurationSpec& config, const ParameterSet& parameters) {
  BlockDiagram d;
  d.rudder_output = config.rudder_output;
  d.aileron_output = config.aileron_output;
  for (const auto& s : config.blocks) {
    Block b;
    b.id = s.id;
    b.type = s.type;
    b.inputs = s.inputs;
    b.transfer_function = s.transfer_function;
    b.output_unit = s.output_unit;
    if (s.type == BlockType::gain) b.gain = s.gain.evaluate(parameters);
    if (s.type == BlockType::saturation) {
      const double limit = s.limit_deg.evaluate(parameters);
      if (!(limit > 0.0)) {
        throw InputError(s.limit_deg.where,
                         fmt::format("saturation limit must be positive, got {} deg", limit));
      }
      b.upper = limit / deg_per_rad;
      b.lower = -b.upper;
    }
    d.blocks.push_back(std::move(b));
  }
  return d;
}

ClosedLoopSystem build_system(const CaseFile& c, std::string_view condition_id,
                              std::string_view configuration_id, const ParameterSet& overrides) {
  const auto& cond = c.condition(condition_id);
  const auto& cfg = c.configuration(configuration_id);
  const auto params = effective_parameters(cond, cfg, overrides);
  AccelerometerOptions acc;
  acc.station_ft = cfg.accelerometer_station_ft.evaluate(params);
  acc.side_force_only = cfg.accelerometer_side_force_only;
  const StateSpace airframe = airframe_state_space(cond.condition, acc);
  const BlockDiagram diagram = resolve_diagram(cfg, params);
  try {
    return close_loop(airframe, diagram);
  } catch (const std::invalid_argument& e) {
    auto where = cfg.where;
    where.key = "configuration." + cfg.id;
    throw InputError(where, fmt::format("condition '{}': {}", cond.condition.id, e.what()));
  }
}

}  // namespace fqcheck
