#include "fqcheck/io/case_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "fqcheck/core/units.hpp"
#include "fqcheck/io/atomic_file.hpp"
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

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  SourceLocation at(const toml::node& n, std::string key) const {
    const auto& s = n.source();
    return {file_, static_cast<long>(s.begin.line), static_cast<long>(s.begin.column),
            std::move(key)};
  }
  [[noreturn]] void fail(const toml::node& n, const std::string& key,
                         const std::string& msg) const {
    throw InputError(at(n, key), msg);
  }

  // Rejects keys not in `allowed`.
  void check_keys(const toml::table& t, const std::string& ctx,
                  std::initializer_list<std::string_view> allowed) const {
    for (const auto& [k, v] : t) {
      bool ok = false;
      for (auto a : allowed) ok = ok || (k.str() == a);
      if (!ok) {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        const auto& s = k.source();
        throw InputError({file_, static_cast<long>(s.begin.line), static_cast<long>(s.begin.column),
                          join(ctx, std::string(k.str()))},
                         fmt::format("unknown key (expected one of: {})", list));
      }
    }
  }

  static std::string join(const std::string& ctx, const std::string& key) {
    return ctx.empty() ? key : ctx + "." + key;
  }

  const toml::node& require(const toml::table& t, std::string_view key,
                            const std::string& ctx) const {
    const toml::node* n = t.get(key);
    if (!n) fail(t, join(ctx, std::string(key)), "missing required key");
    return *n;
  }

  double number(const toml::node& n, const std::string& key) const {
    double v = 0.0;
    if (auto i = n.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (auto f = n.as_floating_point()) {
      v = f->get();
    } else {
      fail(n, key, fmt::format("expected a number, got {}", type_name(n)));
    }
    if (!std::isfinite(v)) fail(n, key, "expected a finite number (NaN and inf are not allowed)");
    return v;
  }
  double require_number(const toml::table& t, std::string_view key, const std::string& ctx) const {
    return number(require(t, key, ctx), join(ctx, std::string(key)));
  }
  double optional_number(const toml::table& t, std::string_view key, const std::string& ctx,
                         double fallback) const {
    const toml::node* n = t.get(key);
    return n ? number(*n, join(ctx, std::string(key))) : fallback;
  }
  double require_positive(const toml::table& t, std::string_view key,
                          const std::string& ctx) const {
    const double v = require_number(t, key, ctx);
    if (!(v > 0.0))
      fail(*t.get(key), join(ctx, std::string(key)), fmt::format("must be positive, got {}", v));
    return v;
  }
  // A physical range check where the value entered (docs/case-format.md, "Ranges").
  void require_range(const toml::table& t, std::string_view key, const std::string& ctx, double v,
                     double lo, double hi, std::string_view why) const {
    if (v >= lo && v <= hi) return;
    const toml::node* n = t.get(key);
    const std::string k = join(ctx, std::string(key));
    const std::string msg =
        fmt::format("{} is outside the range [{:g}, {:g}] ({})", v, lo, hi, why);
    if (n) fail(*n, k, msg);
    throw InputError({file(), 0, 0, k}, msg);
  }
  std::string string(const toml::node& n, const std::string& key) const {
    if (auto s = n.as_string()) return s->get();
    fail(n, key, fmt::format("expected a string, got {}", type_name(n)));
  }
  std::string require_string(const toml::table& t, std::string_view key,
                             const std::string& ctx) const {
    return string(require(t, key, ctx), join(ctx, std::string(key)));
  }
  // An id that becomes a file name, a report link or a JUnit name: is_safe_id (atomic_file.hpp).
  // `what` names it in the message ("condition id").
  std::string require_id(const toml::table& t, const std::string& ctx,
                         std::string_view what) const {
    const std::string key = join(ctx, "id");
    const toml::node& n = require(t, "id", ctx);
    std::string id = string(n, key);
    if (is_reserved_output_name(id)) {
      fail(n, key,
           fmt::format("{} '{}' is reserved (the report set uses README.md and index)", what,
                       printable(id)));
    }
    if (!is_safe_id(id)) {
      fail(n, key,
           fmt::format("invalid {} '{}': ids name report files and links, so they must be {}", what,
                       printable(id), kSafeIdRule));
    }
    return id;
  }
  std::string optional_string(const toml::table& t, std::string_view key, const std::string& ctx,
                              std::string fallback = {}) const {
    const toml::node* n = t.get(key);
    return n ? string(*n, join(ctx, std::string(key))) : fallback;
  }
  bool optional_bool(const toml::table& t, std::string_view key, const std::string& ctx,
                     bool fallback) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (auto b = n->as_boolean()) return b->get();
    fail(*n, join(ctx, std::string(key)),
         fmt::format("expected true or false, got {}", type_name(*n)));
  }
  const toml::table& table(const toml::node& n, const std::string& key) const {
    if (auto t = n.as_table()) return *t;
    fail(n, key, fmt::format("expected a table, got {}", type_name(n)));
  }
  const toml::array& array(const toml::node& n, const std::string& key) const {
    if (auto a = n.as_array()) return *a;
    fail(n, key, fmt::format("expected an array, got {}", type_name(n)));
  }
  ParameterExpression expression(const toml::node& n, const std::string& key) const {
    ParameterExpression e;
    e.where = at(n, key);
    if (n.is_number()) {
      e.text = fmt::format("{}", number(n, key));
    } else if (auto s = n.as_string()) {
      e.text = s->get();
      // Syntax check now (names are resolved per condition).
      (void)tokenize_expression(e);
    } else {
      fail(n, key,
           fmt::format("expected a number or a parameter expression, got {}", type_name(n)));
    }
    return e;
  }

  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string:
        return "a string";
      case toml::node_type::integer:
        return "an integer";
      case toml::node_type::floating_point:
        return "a number";
      case toml::node_type::boolean:
        return "a boolean";
      case toml::node_type::table:
        return "a table";
      case toml::node_type::array:
        return "an array";
      default:
        return "a date/time";
    }
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace

namespace {

constexpr std::array<std::string_view, 6> kVarNames{"beta", "betadot", "p", "r", "da", "dr"};

DerivativeTriple read_derivatives(const Reader& rd, const toml::table& t, const std::string& ctx,
                                  bool non_dimensional, double unit_factor) {
  DerivativeTriple d;
  std::vector<std::string_view> allowed{"form", "unit", "primed", "axes", "side_force", "source"};
  std::vector<std::string> keys;
  for (char axis : {'Y', 'l', 'n'}) {
    for (auto v : kVarNames) {
      std::string key = non_dimensional ? fmt::format("C_{}_{}", axis, v)
                                        : fmt::format("{}_{}",
                                                      axis == 'Y'   ? 'Y'
                                                      : axis == 'l' ? 'L'
                                                                    : 'N',
                                                      v);
      keys.push_back(key);
    }
  }
  // Unknown-key check with the generated names.
  for (const auto& [k, val] : t) {
    bool ok = std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end() ||
              std::find(keys.begin(), keys.end(), k.str()) != keys.end();
    if (!ok) {
      const auto& src = k.source();
      throw InputError(
          {rd.file(), static_cast<long>(src.begin.line), static_cast<long>(src.begin.column),
           Reader::join(ctx, std::string(k.str()))},
          fmt::format("unknown derivative or key (expected {} names such as {}, or form, unit, "
                      "primed, axes, side_force, source)",
                      non_dimensional ? "non-dimensional" : "dimensional", keys.front()));
    }
  }
  std::size_t idx = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t v = 0; v < kVarNames.size(); ++v, ++idx) {
      const auto& key = keys[idx];
      double value = 0.0;
      if (kVarNames[v] == "betadot") {
        value = rd.optional_number(t, key, ctx, 0.0);  // often absent: zero
      } else {
        value = rd.require_number(t, key, ctx);
      }
      // |derivative| <= 1e6 (per rad, or per deg before conversion): beyond that the state
      // matrix holds numbers no airframe has, and the eigen-solver and integrators lose
      // every digit (C_l_p = 1e308 failed deep inside as "non-finite entry in A")
      if (const auto* n = t.get(key); n && !(std::abs(value) <= 1e6)) {
        rd.fail(*n, Reader::join(ctx, key),
                fmt::format("{} is outside the range [-1e6, 1e6] that the equations of motion "
                            "can represent",
                            value));
      }
      value *= unit_factor;
      (axis == 0 ? d.Y : axis == 1 ? d.L : d.N)[v] = value;
    }
  }
  return d;
}

struct ControlSigns;
void apply_control_signs(DerivativeTriple& d, const ControlSigns& s);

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

ConditionSpec read_condition(const Reader& rd, const toml::table& t, std::size_t index,
                             const ControlSigns& signs) {
  const std::string ctx = fmt::format("condition[{}]", index);
  rd.check_keys(t, ctx,
                {"id", "name", "category", "true_airspeed_ft_s", "altitude_ft",
                 "flight_path_angle_deg", "trim_alpha_deg", "gravity_ft_s2", "mach", "mass",
                 "derivatives", "parameters", "source", "note", "flight_phase", "speed_range"});
  ConditionSpec c;
  c.where = rd.at(t, ctx);
  auto& fc = c.condition;
  fc.id = rd.require_id(t, ctx, "condition id");
  const std::string cctx = "condition." + fc.id;
  fc.name = rd.optional_string(t, "name", cctx, fc.id);
  const std::string cat = rd.require_string(t, "category", cctx);
  if (auto k = parse_category(cat)) {
    fc.category = *k;
  } else {
    rd.fail(*t.get("category"), cctx + ".category",
            fmt::format("unknown Flight Phase Category '{}' (expected A, B or C)", cat));
  }
  // The envelope (8785C 1.4, 3.1.8): the flight phase selects rows (Table VI's CO/GA, the
  // roll-performance tables' PA/TO), the speed range the Class III / IV roll-performance row.
  if (const auto* n = t.get("flight_phase")) {
    fc.flight_phase = rd.string(*n, cctx + ".flight_phase");
    const auto phase_category = flight_phase_category(fc.flight_phase);
    if (!phase_category) {
      rd.fail(*n, cctx + ".flight_phase",
              fmt::format("unknown flight phase '{}' (8785C 1.4: CO, GA, WD, AR, RC, RR, TF, AS, "
                          "FF in Category A; CL, CR, LO, RT, D, ED, DE, AD in B; TO, CT, PA, WO, "
                          "L in C)",
                          printable(fc.flight_phase)));
    }
    if (*phase_category != fc.category) {
      rd.fail(
          *n, cctx + ".flight_phase",
          fmt::format("flight phase {} belongs to Category {} (8785C 1.4), but the "
                      "condition's category is {}",
                      fc.flight_phase, category_name(*phase_category), category_name(fc.category)));
    }
  }
  if (const auto* n = t.get("speed_range")) {
    const std::string sr = rd.string(*n, cctx + ".speed_range");
    if (auto v = parse_speed_range(sr)) {
      fc.speed_range = *v;
    } else {
      rd.fail(*n, cctx + ".speed_range",
              fmt::format("unknown speed range '{}' (8785C 3.3.4: VL, L, M or H)", printable(sr)));
    }
  }
  fc.true_airspeed_ft_s = rd.require_positive(t, "true_airspeed_ft_s", cctx);
  rd.require_range(t, "true_airspeed_ft_s", cctx, fc.true_airspeed_ft_s, 1.0, 1.0e4,
                   "ft/s; the equations divide by U0");
  fc.altitude_ft = rd.optional_number(t, "altitude_ft", cctx, 0.0);
  fc.flight_path_angle_deg = rd.optional_number(t, "flight_path_angle_deg", cctx, 0.0);
  rd.require_range(t, "flight_path_angle_deg", cctx, fc.flight_path_angle_deg, -60.0, 60.0,
                   "deg; tan(theta0) enters the kinematics and is singular at 90 deg");
  fc.trim_alpha_deg = rd.optional_number(t, "trim_alpha_deg", cctx, 0.0);
  rd.require_range(t, "trim_alpha_deg", cctx, fc.trim_alpha_deg, -60.0, 60.0,
                   "deg; the body-to-stability-axis rotation and body-axis kinematics");
  fc.gravity_ft_s2 = rd.optional_number(t, "gravity_ft_s2", cctx, 32.17);
  if (!(fc.gravity_ft_s2 > 0.0))
    rd.fail(*t.get("gravity_ft_s2"), cctx + ".gravity_ft_s2", "must be positive");
  rd.require_range(t, "gravity_ft_s2", cctx, fc.gravity_ft_s2, 1.0, 100.0, "ft/s^2");

  if (const auto* mn = t.get("mass")) {
    const std::string mctx = cctx + ".mass";
    const auto& m = rd.table(*mn, mctx);
    rd.check_keys(
        m, mctx,
        {"density_slug_ft3", "dynamic_pressure_psf", "wing_area_ft2", "span_ft", "weight_lb",
         "ixx_body_slug_ft2", "izz_body_slug_ft2", "ixz_body_slug_ft2", "ixx_stability_slug_ft2",
         "izz_stability_slug_ft2", "ixz_stability_slug_ft2", "source"});
    MassProperties mp;
    // Air: the density, or the dynamic pressure as many sources print it (rho = 2 q / U0^2).
    if (m.get("density_slug_ft3") && m.get("dynamic_pressure_psf")) {
      rd.fail(*m.get("dynamic_pressure_psf"), mctx + ".dynamic_pressure_psf",
              "give either density_slug_ft3 or dynamic_pressure_psf, not both");
    }
    if (m.get("density_slug_ft3")) {
      mp.density_slug_ft3 = rd.require_positive(m, "density_slug_ft3", mctx);
    } else if (m.get("dynamic_pressure_psf")) {
      const double q = rd.require_positive(m, "dynamic_pressure_psf", mctx);
      mp.density_slug_ft3 = 2.0 * q / (fc.true_airspeed_ft_s * fc.true_airspeed_ft_s);
    }
    if (mp.density_slug_ft3 > 0.0) {
      rd.require_range(m, m.get("density_slug_ft3") ? "density_slug_ft3" : "dynamic_pressure_psf",
                       mctx, mp.density_slug_ft3, 1e-7, 0.01,
                       "slug/ft^3 (as density; 2 q / U0^2 for a dynamic pressure); sea level is "
                       "0.00238");
    }
    // Geometry and weight: needed by non-dimensional derivatives only (checked there).
    if (m.get("wing_area_ft2")) mp.wing_area_ft2 = rd.require_positive(m, "wing_area_ft2", mctx);
    if (m.get("span_ft")) mp.span_ft = rd.require_positive(m, "span_ft", mctx);
    if (m.get("weight_lb")) mp.weight_lb = rd.require_positive(m, "weight_lb", mctx);
    // Inertias in body axes (rotated by alpha0 to stability axes) or in stability axes
    // (rotated back to body axes for body-axis unprimed derivatives).
    const bool body =
        m.get("ixx_body_slug_ft2") || m.get("izz_body_slug_ft2") || m.get("ixz_body_slug_ft2");
    const bool stab = m.get("ixx_stability_slug_ft2") || m.get("izz_stability_slug_ft2") ||
                      m.get("ixz_stability_slug_ft2");
    if (body && stab) {
      rd.fail(m, mctx, "give the inertias in body axes or in stability axes, not both");
    }
    const double alpha = fc.trim_alpha_deg / deg_per_rad;
    if (body) {
      mp.body_axes.ix_slug_ft2 = rd.require_positive(m, "ixx_body_slug_ft2", mctx);
      mp.body_axes.iz_slug_ft2 = rd.require_positive(m, "izz_body_slug_ft2", mctx);
      mp.body_axes.ixz_slug_ft2 = rd.optional_number(m, "ixz_body_slug_ft2", mctx, 0.0);
      c.stability_inertias = stability_axis_inertias(mp.body_axes, alpha);
    } else if (stab) {
      Inertias in;
      in.ix_slug_ft2 = rd.require_positive(m, "ixx_stability_slug_ft2", mctx);
      in.iz_slug_ft2 = rd.require_positive(m, "izz_stability_slug_ft2", mctx);
      in.ixz_slug_ft2 = rd.optional_number(m, "ixz_stability_slug_ft2", mctx, 0.0);
      c.stability_inertias = in;
      mp.body_axes = stability_axis_inertias(in, -alpha);
    }
    c.mass = mp;
    if (c.stability_inertias &&
        !(c.stability_inertias->ix_slug_ft2 > 0.0 && c.stability_inertias->iz_slug_ft2 > 0.0 &&
          c.stability_inertias->ix_slug_ft2 * c.stability_inertias->iz_slug_ft2 >
              c.stability_inertias->ixz_slug_ft2 * c.stability_inertias->ixz_slug_ft2)) {
      rd.fail(m, mctx, "inertias are not physically consistent (need Ix Iz > Ixz^2)");
    }
  }
  // What a [mass] table must hold for a use: `keys` names what is missing.
  auto need_mass = [&](bool air_and_geometry, const char* why) {
    const toml::node* mn = t.get("mass");
    if (!c.mass || !mn) rd.fail(t, cctx + ".mass", fmt::format("{} need a [mass] table", why));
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
      rd.fail(*mn, cctx + ".mass", fmt::format("{} need {}", why, list));
    }
  };

  const std::string dctx = cctx + ".derivatives";
  const auto& d = rd.table(rd.require(t, "derivatives", cctx), dctx);
  const std::string form = rd.require_string(d, "form", dctx);
  const std::string unit = rd.require_string(d, "unit", dctx);
  double factor = 1.0;
  if (unit == "per_deg") {
    factor = deg_per_rad;
  } else if (unit != "per_rad") {
    rd.fail(*d.get("unit"), dctx + ".unit",
            fmt::format("unknown derivative unit '{}' (expected per_deg or per_rad)", unit));
  }
  if (form == "non_dimensional") {
    need_mass(true, "non-dimensional derivatives");
    if (d.get("primed") || d.get("axes") || d.get("side_force")) {
      rd.fail(d, dctx,
              "non-dimensional derivatives are stability-axis; 'primed'/'axes'/'side_force' do "
              "not apply");
    }
    NonDimensionalDerivatives nd;
    static_cast<DerivativeTriple&>(nd) = read_derivatives(rd, d, dctx, true, factor);
    apply_control_signs(nd, signs);
    const auto dim =
        dimensionalise(nd, *c.mass, *c.stability_inertias, fc.true_airspeed_ft_s, fc.gravity_ft_s2);
    fc.derivatives = prime(dim, *c.stability_inertias);
    fc.axes = DerivativeAxes::stability;
    c.derivative_form = fmt::format("non-dimensional {}, stability axes", unit);
  } else if (form == "dimensional") {
    const bool primed = rd.optional_bool(d, "primed", dctx, true);
    const std::string axes = rd.optional_string(d, "axes", dctx, "stability");
    if (axes == "stability") {
      fc.axes = DerivativeAxes::stability;
    } else if (axes == "body") {
      fc.axes = DerivativeAxes::body;
    } else {
      rd.fail(*d.get("axes"), dctx + ".axes",
              fmt::format("unknown axes '{}' (expected stability or body)", axes));
    }
    DimensionalDerivatives dim;
    static_cast<DerivativeTriple&>(dim) = read_derivatives(rd, d, dctx, false, factor);
    apply_control_signs(dim, signs);
    // Side force as printed: an acceleration (ft/s^2 per rad, the default), or divided by
    // the airspeed (1/s per rad: Y_v = Y_beta / U0, Y*_dr = Y_dr / U0, as CR-2144 and
    // CR-96008 print it), multiplied by U0 here.
    const std::string side = rd.optional_string(d, "side_force", dctx, "acceleration");
    if (side == "over_airspeed") {
      for (auto& y : dim.Y) y *= fc.true_airspeed_ft_s;
    } else if (side != "acceleration") {
      rd.fail(*d.get("side_force"), dctx + ".side_force",
              fmt::format("unknown side-force form '{}' (expected acceleration or over_airspeed)",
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
    rd.fail(*d.get("form"), dctx + ".form",
            fmt::format("unknown derivative form '{}' (expected non_dimensional or dimensional)",
                        form));
  }

  if (const auto* pn = t.get("parameters")) {
    const std::string pctx = cctx + ".parameters";
    for (const auto& [k, v] : rd.table(*pn, pctx)) {
      const std::string key = pctx + "." + std::string(k.str());
      const double x = rd.number(v, key);
      if (!(std::abs(x) <= kMaxParameterMagnitude)) {
        rd.fail(v, key, parameter_range_message(x));
      }
      c.parameters[std::string(k.str())] = x;
    }
  }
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

std::vector<std::complex<double>> read_roots(const Reader& rd, const toml::node& n,
                                             const std::string& key) {
  std::vector<std::complex<double>> out;
  const auto& a = rd.array(n, key);
  if (a.size() > kMaxBlockOrder) {
    rd.fail(n, key,
            fmt::format("{} roots: a block's transfer function is limited to order {}", a.size(),
                        kMaxBlockOrder));
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& e = *a.get(i);
    const std::string k = fmt::format("{}[{}]", key, i);
    if (e.is_array()) {
      const auto& pair = *e.as_array();
      if (pair.size() != 2) rd.fail(e, k, "a complex root is written [real, imaginary]");
      const double re = rd.number(*pair.get(0), k), im = rd.number(*pair.get(1), k);
      for (const auto& z : out) {
        if (im != 0.0 && z.real() == re && std::abs(z.imag()) == std::abs(im)) {
          rd.fail(e, k,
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
      out.emplace_back(rd.number(e, k), 0.0);
    }
  }
  return out;
}

std::vector<double> read_polynomial(const Reader& rd, const toml::node& n, const std::string& key) {
  std::vector<double> out;
  const auto& a = rd.array(n, key);
  if (a.empty()) rd.fail(n, key, "a polynomial needs at least one coefficient");
  if (a.size() > kMaxBlockOrder + 1) {
    rd.fail(n, key,
            fmt::format("{} coefficients: a block's transfer function is limited to order {} "
                        "(a higher order is no sensor, filter or servo model and makes the "
                        "closed loop's modal analysis and simulation unbounded in time)",
                        a.size(), kMaxBlockOrder));
  }
  for (std::size_t i = 0; i < a.size(); ++i)
    out.push_back(rd.number(*a.get(i), fmt::format("{}[{}]", key, i)));
  return out;
}

std::vector<SignalRef> read_inputs(const Reader& rd, const toml::table& b, const std::string& ctx) {
  std::vector<SignalRef> refs;
  auto one = [&](const toml::node& n, const std::string& key) {
    std::string s = rd.string(n, key);
    SignalRef r;
    if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
      r.sign = s[0] == '-' ? -1.0 : 1.0;
      s.erase(0, 1);
    }
    while (!s.empty() && s.front() == ' ') s.erase(0, 1);
    if (s.empty()) rd.fail(n, key, "empty signal name");
    r.name = s;
    refs.push_back(r);
  };
  const toml::node* in = b.get("input");
  const toml::node* ins = b.get("inputs");
  if (in && ins) rd.fail(*ins, ctx + ".inputs", "give either 'input' or 'inputs', not both");
  if (in) {
    one(*in, ctx + ".input");
  } else if (ins) {
    const auto& a = rd.array(*ins, ctx + ".inputs");
    for (std::size_t i = 0; i < a.size(); ++i) one(*a.get(i), fmt::format("{}.inputs[{}]", ctx, i));
  } else {
    rd.fail(b, ctx + ".input", "missing required key 'input' (or 'inputs')");
  }
  return refs;
}

BlockSpec read_block(const Reader& rd, const toml::table& b, const std::string& cfg_ctx,
                     std::size_t index) {
  BlockSpec s;
  const std::string ictx = fmt::format("{}.block[{}]", cfg_ctx, index);
  s.id = rd.require_id(b, ictx, "block id");
  const std::string ctx = cfg_ctx + ".block." + s.id;
  s.where = rd.at(b, ctx);
  const std::string type = rd.require_string(b, "type", ctx);
  s.output_unit = rd.optional_string(b, "output_unit", ctx, "1");
  if (!lookup_unit(s.output_unit)) {
    rd.fail(*b.get("output_unit"), ctx + ".output_unit",
            fmt::format("unknown unit '{}'", s.output_unit));
  }
  s.inputs = read_inputs(rd, b, ctx);
  if (type == "transfer_function") {
    s.type = BlockType::transfer_function;
    rd.check_keys(b, ctx,
                  {"id", "type", "input", "inputs", "numerator", "denominator", "gain", "zeros",
                   "poles", "output_unit", "note", "source"});
    const bool poly = b.get("numerator") || b.get("denominator");
    const bool zpk = b.get("zeros") || b.get("poles");
    if (poly && zpk) rd.fail(b, ctx, "give numerator/denominator or gain/zeros/poles, not both");
    if (poly) {
      if (b.get("gain"))
        rd.fail(*b.get("gain"), ctx + ".gain",
                "'gain' goes with zeros/poles; scale the numerator instead");
      s.transfer_function.numerator =
          read_polynomial(rd, rd.require(b, "numerator", ctx), ctx + ".numerator");
      s.transfer_function.denominator =
          read_polynomial(rd, rd.require(b, "denominator", ctx), ctx + ".denominator");
    } else {
      const double gain = rd.require_number(b, "gain", ctx);
      std::vector<std::complex<double>> zeros, poles;
      if (const auto* z = b.get("zeros")) zeros = read_roots(rd, *z, ctx + ".zeros");
      poles = read_roots(rd, rd.require(b, "poles", ctx), ctx + ".poles");
      s.transfer_function = TransferFunction::from_gain_zeros_poles(gain, zeros, poles);
    }
    try {
      (void)realize(s.transfer_function);
    } catch (const std::invalid_argument& e) {
      rd.fail(b, ctx, e.what());
    }
  } else if (type == "gain") {
    s.type = BlockType::gain;
    rd.check_keys(b, ctx, {"id", "type", "input", "gain", "output_unit", "note", "source"});
    s.gain = rd.expression(rd.require(b, "gain", ctx), ctx + ".gain");
  } else if (type == "sum") {
    s.type = BlockType::sum;
    rd.check_keys(b, ctx, {"id", "type", "inputs", "input", "output_unit", "note", "source"});
  } else if (type == "saturation") {
    s.type = BlockType::saturation;
    // The limit is an angle in deg (the rudder limiter); the signal is in rad inside.
    rd.check_keys(b, ctx, {"id", "type", "input", "limit_deg", "note", "source"});
    s.limit_deg = rd.expression(rd.require(b, "limit_deg", ctx), ctx + ".limit_deg");
    s.output_unit = "rad";
  } else {
    rd.fail(*b.get("type"), ctx + ".type",
            fmt::format("unknown block type '{}' (expected transfer_function, gain, sum or "
                        "saturation)",
                        type));
  }
  if (s.type != BlockType::sum && s.inputs.size() != 1) {
    rd.fail(b, ctx, "this block takes exactly one input (use a sum block to combine signals)");
  }
  return s;
}

ConfigurationSpec read_configuration(const Reader& rd, const toml::table& t, std::size_t index) {
  const std::string ictx = fmt::format("configuration[{}]", index);
  rd.check_keys(t, ictx,
                {"id", "name", "description", "block", "rudder_output", "aileron_output",
                 "accelerometer_station_ft", "accelerometer_side_force_only", "parameters", "note",
                 "source"});
  ConfigurationSpec c;
  c.where = rd.at(t, ictx);
  c.id = rd.require_id(t, ictx, "configuration id");
  const std::string ctx = "configuration." + c.id;
  c.name = rd.optional_string(t, "name", ctx, c.id);
  c.description = rd.optional_string(t, "description", ctx);
  c.rudder_output = rd.optional_string(t, "rudder_output", ctx);
  c.aileron_output = rd.optional_string(t, "aileron_output", ctx);
  if (const auto* n = t.get("accelerometer_station_ft")) {
    c.accelerometer_station_ft = rd.expression(*n, ctx + ".accelerometer_station_ft");
  } else {
    c.accelerometer_station_ft = {"0", c.where};
  }
  c.accelerometer_side_force_only =
      rd.optional_bool(t, "accelerometer_side_force_only", ctx, false);
  if (const auto* pn = t.get("parameters")) {
    for (const auto& [k, v] : rd.table(*pn, ctx + ".parameters")) {
      const std::string key = ctx + ".parameters." + std::string(k.str());
      const double x = rd.number(v, key);
      if (!(std::abs(x) <= kMaxParameterMagnitude)) {
        rd.fail(v, key, parameter_range_message(x));
      }
      c.default_parameters[std::string(k.str())] = x;
    }
  }
  if (const auto* bn = t.get("block")) {
    const auto& a = rd.array(*bn, ctx + ".block");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const auto& b = rd.table(*a.get(i), fmt::format("{}.block[{}]", ctx, i));
      c.blocks.push_back(read_block(rd, b, ctx, i));
      if (!ids.insert(c.blocks.back().id).second) {
        rd.fail(b, ctx + ".block." + c.blocks.back().id, "duplicate block id");
      }
    }
  }
  for (const auto* out : {&c.rudder_output, &c.aileron_output}) {
    if (out->empty()) continue;
    bool found = false;
    for (const auto& b : c.blocks) found = found || b.id == *out;
    if (!found) {
      const char* key = out == &c.rudder_output ? "rudder_output" : "aileron_output";
      rd.fail(*t.get(key), ctx + "." + key,
              fmt::format("'{}' is not a block of this configuration", *out));
    }
  }
  if (!c.blocks.empty() && c.rudder_output.empty() && c.aileron_output.empty()) {
    rd.fail(t, ctx, "blocks are declared but neither rudder_output nor aileron_output is set");
  }
  return c;
}

PublishedValues read_published(const Reader& rd, const toml::table& t, std::size_t index) {
  const std::string ctx = fmt::format("published[{}]", index);
  rd.check_keys(t, ctx, {"condition", "configuration", "maneuver", "source", "values", "note"});
  PublishedValues p;
  p.condition = rd.require_string(t, "condition", ctx);
  p.configuration = rd.require_string(t, "configuration", ctx);
  p.maneuver = rd.optional_string(t, "maneuver", ctx);
  p.source = rd.optional_string(t, "source", ctx);
  const auto& v = rd.table(rd.require(t, "values", ctx), ctx + ".values");
  for (const auto& [k, val] : v) {
    const std::string key(k.str());
    // Sources print the roll and spiral roots as 1/T (1/s; STI's 1/T_S > 0 = convergent).
    if (key == "roll_mode_inverse_time_constant" || key == "spiral_inverse_time_constant") {
      const double x = rd.number(val, ctx + ".values." + key);
      if (x == 0.0 || (key == "roll_mode_inverse_time_constant" && !(x > 0.0))) {
        rd.fail(val, ctx + ".values." + key,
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
      const auto& src = k.source();
      throw InputError({rd.file(), static_cast<long>(src.begin.line),
                        static_cast<long>(src.begin.column), ctx + ".values." + key},
                       "unknown metric id (see measure/metrics.hpp; also "
                       "roll_mode_inverse_time_constant, spiral_inverse_time_constant)");
    }
    p.values[key] = rd.number(val, ctx + ".values." + key);
  }
  return p;
}

CaseFile parse_table(const toml::table& root, const std::string& name) {
  Reader rd(name);
  rd.check_keys(root, "",
                {"format", "aircraft", "condition", "configuration", "published", "test_plan",
                 "waiver", "note", "source"});
  CaseFile c;
  c.path = name;
  if (const auto* f = root.get("format")) {
    const std::string fmt_ = rd.string(*f, "format");
    if (fmt_ != "fqcheck-case/1") {
      rd.fail(*f, "format",
              fmt::format("unsupported case format '{}' (expected fqcheck-case/1)", fmt_));
    }
  }
  const auto& ac = rd.table(rd.require(root, "aircraft", ""), "aircraft");
  rd.check_keys(ac, "aircraft",
                {"name", "class", "description", "source", "aileron_travel_deg",
                 "rudder_travel_deg", "aileron_positive", "rudder_positive"});
  c.aircraft_name = rd.require_string(ac, "name", "aircraft");
  const std::string cls = rd.require_string(ac, "class", "aircraft");
  if (auto k = parse_aircraft_class(cls)) {
    c.aircraft_class = *k;
  } else {
    rd.fail(*ac.get("class"), "aircraft.class",
            fmt::format("unknown aircraft Class '{}' (expected I, II-L, II-C, III or IV)", cls));
  }
  c.description = rd.optional_string(ac, "description", "aircraft");
  // The source's sign conventions (the project's: positive aileron rolls right, positive
  // rudder is trailing edge left, Ch. I of the thesis).
  ControlSigns signs;
  if (const auto* n = ac.get("aileron_positive")) {
    const std::string v = rd.string(*n, "aircraft.aileron_positive");
    if (v == "left_roll") {
      signs.aileron = -1.0;
    } else if (v != "right_roll") {
      rd.fail(*n, "aircraft.aileron_positive",
              fmt::format("'{}': expected right_roll (the project's convention) or left_roll",
                          printable(v)));
    }
  }
  if (const auto* n = ac.get("rudder_positive")) {
    const std::string v = rd.string(*n, "aircraft.rudder_positive");
    if (v == "trailing_edge_right") {
      signs.rudder = -1.0;
    } else if (v != "trailing_edge_left") {
      rd.fail(*n, "aircraft.rudder_positive",
              fmt::format("'{}': expected trailing_edge_left (the project's convention) or "
                          "trailing_edge_right",
                          printable(v)));
    }
  }
  for (const char* key : {"aileron_travel_deg", "rudder_travel_deg"}) {
    if (!ac.get(key)) continue;
    const double v = rd.require_positive(ac, key, "aircraft");
    rd.require_range(ac, key, "aircraft", v, 0.0, kMaxManeuverMagnitude_deg,
                     "deg; the control's travel from neutral to one stop");
    (std::string_view(key) == "aileron_travel_deg" ? c.aileron_travel_deg : c.rudder_travel_deg) =
        v;
  }

  const auto& conds = rd.array(rd.require(root, "condition", ""), "condition");
  if (conds.empty()) rd.fail(conds, "condition", "at least one flight condition is needed");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < conds.size(); ++i) {
    const auto& t = rd.table(*conds.get(i), fmt::format("condition[{}]", i));
    c.conditions.push_back(read_condition(rd, t, i, signs));
    // Condition ids name report pages: ids differing only in case would be one file on a
    // case-insensitive file system.
    std::string folded = c.conditions.back().condition.id;
    for (auto& ch : folded) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (!ids.insert(folded).second) {
      rd.fail(t, "condition." + c.conditions.back().condition.id,
              "duplicate condition id (ids name report files; case is not significant)");
    }
  }
  ids.clear();
  if (const auto* cn = root.get("configuration")) {
    const auto& cfgs = rd.array(*cn, "configuration");
    for (std::size_t i = 0; i < cfgs.size(); ++i) {
      const auto& t = rd.table(*cfgs.get(i), fmt::format("configuration[{}]", i));
      c.configurations.push_back(read_configuration(rd, t, i));
      if (!ids.insert(c.configurations.back().id).second) {
        rd.fail(t, "configuration." + c.configurations.back().id, "duplicate configuration id");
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
  if (const auto* pn = root.get("published")) {
    const auto& a = rd.array(*pn, "published");
    for (std::size_t i = 0; i < a.size(); ++i) {
      c.published.push_back(
          read_published(rd, rd.table(*a.get(i), fmt::format("published[{}]", i)), i));
      const auto& p = c.published.back();
      const auto& t = *a.get(i)->as_table();
      const std::string ctx = fmt::format("published[{}]", i);
      try {
        (void)c.condition(p.condition);
      } catch (const InputError& e) {
        rd.fail(*t.get("condition"), ctx + ".condition", e.message());
      }
      try {
        (void)c.configuration(p.configuration);
      } catch (const InputError& e) {
        rd.fail(*t.get("configuration"), ctx + ".configuration", e.message());
      }
    }
  }
  if (const auto* pn = root.get("test_plan")) {
    c.test_plan = io::parse_test_plan(rd.array(*pn, "test_plan"), name, "test_plan");
    if (c.test_plan->empty()) rd.fail(*pn, "test_plan", "a test plan needs at least one maneuver");
    for (std::size_t i = 0; i < c.test_plan->size(); ++i) {
      const auto& m = (*c.test_plan)[i];
      if (std::isnan(m.magnitude_fraction_of_travel)) continue;
      const bool aileron = control_axis(m.kind) == ControlAxis::aileron;
      if (!(aileron ? c.aileron_travel_deg : c.rudder_travel_deg)) {
        const auto& t = *rd.array(*pn, "test_plan").get(i);
        rd.fail(t, fmt::format("test_plan.{}.magnitude_fraction_of_travel", m.id),
                fmt::format("maneuver '{}' is sized by the {} travel, but [aircraft] gives no {}",
                            m.id, aileron ? "aileron" : "rudder",
                            aileron ? "aileron_travel_deg" : "rudder_travel_deg"));
      }
    }
  }
  if (const auto* wn = root.get("waiver")) {
    const auto& a = rd.array(*wn, "waiver");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string ctx = fmt::format("waiver[{}]", i);
      const auto& t = rd.table(*a.get(i), ctx);
      rd.check_keys(t, ctx,
                    {"requirement", "configuration", "condition", "reason", "reference", "note"});
      Waiver w;
      w.where = rd.at(t, ctx);
      w.requirement = rd.require_string(t, "requirement", ctx);
      if (w.requirement.empty()) rd.fail(*t.get("requirement"), ctx + ".requirement", "is empty");
      w.reason = rd.require_string(t, "reason", ctx);
      w.reference = rd.require_string(t, "reference", ctx);
      for (const char* key : {"reason", "reference"}) {
        const std::string& v = std::string_view(key) == "reason" ? w.reason : w.reference;
        if (v.find_first_not_of(" \t") == std::string::npos) {
          rd.fail(*t.get(key), ctx + "." + key,
                  "a waiver needs its reason and the reference of the document that grants it");
        }
      }
      w.configuration = rd.optional_string(t, "configuration", ctx);
      w.condition = rd.optional_string(t, "condition", ctx);
      try {
        if (!w.configuration.empty()) (void)c.configuration(w.configuration);
      } catch (const InputError& e) {
        rd.fail(*t.get("configuration"), ctx + ".configuration", e.message());
      }
      try {
        if (!w.condition.empty()) (void)c.condition(w.condition);
      } catch (const InputError& e) {
        rd.fail(*t.get("condition"), ctx + ".condition", e.message());
      }
      c.waivers.push_back(std::move(w));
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
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& s = e.source();
    throw InputError(
        {source_name, static_cast<long>(s.begin.line), static_cast<long>(s.begin.column), ""},
        fmt::format("TOML syntax error: {}", e.description()));
  }
  return parse_table(root, source_name);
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
