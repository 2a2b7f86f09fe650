// Published airplanes: the modal analysis of each case file in tests/data/airplanes/ against the
// lateral-directional modes its source prints (tests/data/airplanes/published_modes.toml,
// sources and conversions in tests/data/airplanes/README.md), and the axis-system equivalence
// of conditions that are the same flight condition written in two axis systems.
#include <toml++/toml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fqcheck/criteria/engine.hpp"
#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/evaluation/check_case.hpp"
#include "fqcheck/evaluation/model_metrics.hpp"
#include "fqcheck/io/case_file.hpp"
#include "fqcheck/measure/metrics.hpp"
#include "fqcheck/modal/modal_analysis.hpp"
#include "support.hpp"

using namespace fqcheck;
using fqcheck::testing::data_path;

namespace {

toml::table published_table() {
  return toml::parse_file(data_path("airplanes/published_modes.toml"));
}

// Half a unit of the last printed digit of `value` printed to `digits` significant digits.
double half_unit_of_last_digit(double value, int digits) {
  if (value == 0.0 || digits <= 0) return 0.0;
  const double exponent = std::floor(std::log10(std::abs(value))) - (digits - 1);
  return 0.5 * std::pow(10.0, exponent);
}

struct Expected {
  const char* key;
  const char* what;
};

// The computed value of a published quantity, or nullopt if the mode is not identified.
std::optional<double> computed(const modal::ModalAnalysis& m, const std::string& key) {
  if (key == "roll_root_per_s") {
    if (!m.roll) return std::nullopt;
    return m.modes[*m.roll].real_part_per_s;
  }
  if (key == "spiral_root_per_s") {
    if (!m.spiral) return std::nullopt;
    return m.modes[*m.spiral].real_part_per_s;
  }
  if (key == "dutch_roll_damping_ratio") {
    if (!m.dutch_roll || !m.modes[*m.dutch_roll].damping_ratio) return std::nullopt;
    return *m.modes[*m.dutch_roll].damping_ratio;
  }
  if (key == "dutch_roll_natural_frequency_rad_s") {
    if (!m.dutch_roll) return std::nullopt;
    return m.modes[*m.dutch_roll].natural_frequency_rad_s;
  }
  return std::nullopt;
}

std::vector<std::complex<double>> sorted_eigenvalues(const CaseFile& c, const std::string& cond) {
  const auto ss = build_system(c, cond, "basic").linear();
  Eigen::EigenSolver<Eigen::MatrixXd> es(ss.A);
  std::vector<std::complex<double>> ev(es.eigenvalues().begin(), es.eigenvalues().end());
  std::sort(ev.begin(), ev.end(), [](auto a, auto b) {
    if (a.real() != b.real()) return a.real() < b.real();
    return a.imag() < b.imag();
  });
  return ev;
}

}  // namespace

TEST_CASE("published airplanes: modes within 2 % of the published modes", "[golden][published]") {
  const auto doc = published_table();
  const double default_tolerance = doc["relative_tolerance"].value_or(0.02);
  const auto* modes = doc["mode"].as_array();
  REQUIRE(modes != nullptr);
  REQUIRE(modes->size() >= 1);

  const Expected keys[] = {{"roll_root_per_s", "roll root"},
                           {"spiral_root_per_s", "spiral root"},
                           {"dutch_roll_damping_ratio", "Dutch roll zeta"},
                           {"dutch_roll_natural_frequency_rad_s", "Dutch roll omega_n"}};
  std::size_t checked = 0;
  for (const auto& node : *modes) {
    const auto* row = node.as_table();
    REQUIRE(row != nullptr);
    const auto case_name = (*row)["case"].value<std::string>();
    const auto condition = (*row)["condition"].value<std::string>();
    REQUIRE(case_name);
    REQUIRE(condition);
    const int digits = (*row)["printed_significant_digits"].value_or(0);
    const double tolerance = (*row)["relative_tolerance"].value_or(default_tolerance);
    INFO(*case_name << " / " << *condition << ": "
                    << (*row)["source"].value_or(std::string("(no source)")));

    const auto c = load_case(data_path("airplanes/" + *case_name));
    const auto analysis = modal::analyze_modes(build_system(c, *condition, "basic").linear());

    for (const auto& k : keys) {
      const auto published = (*row)[k.key].value<double>();
      if (!published) continue;  // the source does not print it
      const auto value = computed(analysis, k.key);
      INFO(k.what << ": published " << *published);
      REQUIRE(value.has_value());  // the mode must be identified
      const double allowed =
          std::max(tolerance * std::abs(*published), half_unit_of_last_digit(*published, digits));
      INFO(k.what << ": computed " << *value << ", error "
                  << 100.0 * (*value - *published) / *published << " %, allowed +- "
                  << 100.0 * allowed / std::abs(*published) << " %");
      CHECK(std::abs(*value - *published) <= allowed);
      ++checked;
    }
  }
  // Every row carries the four quantities; a file that silently lost its values must fail.
  CHECK(checked == 4 * modes->size());
}

TEST_CASE("published airplanes: a divergent spiral is computed as divergent",
          "[golden][published]") {
  // The sign of the spiral root is the point of the divergent cases (B-747 FC8 and FC10,
  // CR-2144 Table IX-9 prints 1/T_S < 0): a 2 % magnitude check alone would not catch a sign
  // error in the published file.
  const auto doc = published_table();
  std::size_t divergent = 0;
  for (const auto& node : *doc["mode"].as_array()) {
    const auto& row = *node.as_table();
    const auto published = row["spiral_root_per_s"].value<double>();
    if (!published) continue;
    const auto c = load_case(data_path("airplanes/" + *row["case"].value<std::string>()));
    const auto cond = *row["condition"].value<std::string>();
    const auto analysis = modal::analyze_modes(build_system(c, cond, "basic").linear());
    INFO(cond);
    REQUIRE(analysis.spiral.has_value());
    const auto& spiral = analysis.modes[*analysis.spiral];
    CHECK((spiral.real_part_per_s > 0.0) == (*published > 0.0));
    if (*published > 0.0) {
      ++divergent;
      CHECK(spiral.time_to_double_s.has_value());
    }
  }
  CHECK(divergent >= 1);
}

TEST_CASE("published airplanes: two axis forms of one condition give the same eigenvalues",
          "[golden][published]") {
  const auto doc = published_table();
  const auto* pairs = doc["equivalent"].as_array();
  REQUIRE(pairs != nullptr);
  REQUIRE(pairs->size() >= 1);
  for (const auto& node : *pairs) {
    const auto& row = *node.as_table();
    const auto case_name = *row["case"].value<std::string>();
    const auto a = *row["condition_a"].value<std::string>();
    const auto b = *row["condition_b"].value<std::string>();
    const double tolerance = row["relative_tolerance"].value_or(1e-6);
    INFO(case_name << ": " << a << " vs " << b);
    const auto c = load_case(data_path("airplanes/" + case_name));
    // Really two axis systems, not the same entry twice.
    CHECK(c.condition(a).condition.axes != c.condition(b).condition.axes);
    const auto ea = sorted_eigenvalues(c, a);
    const auto eb = sorted_eigenvalues(c, b);
    REQUIRE(ea.size() == eb.size());
    double scale = 0.0;
    for (auto l : ea) scale = std::max(scale, std::abs(l));
    for (std::size_t i = 0; i < ea.size(); ++i) {
      INFO("eigenvalue " << i << ": " << ea[i] << " vs " << eb[i]);
      // Relative to the eigenvalue itself; the heading root (0) relative to the largest one.
      const double ref = std::max(std::abs(ea[i]), 1e-9 * scale);
      CHECK(std::abs(ea[i] - eb[i]) <= tolerance * std::max(ref, 1e-12));
    }
  }
}

namespace {
// A metric source holding the published modes (what the source prints), with |phi/beta|
// from the computed Dutch-roll eigenvector (the sources do not print it).
class PublishedModes : public criteria::MetricSource {
 public:
  PublishedModes(const toml::table& row, const modal::ModalAnalysis& computed) {
    namespace id = measure::metric;
    const double zeta = row["dutch_roll_damping_ratio"].value_or(NAN);
    const double wn = row["dutch_roll_natural_frequency_rad_s"].value_or(NAN);
    const double roll = row["roll_root_per_s"].value_or(NAN);
    const double spiral = row["spiral_root_per_s"].value_or(NAN);
    values_[std::string(id::dutch_roll_damping_ratio)] = zeta;
    values_[std::string(id::dutch_roll_natural_frequency)] = wn;
    values_[std::string(id::dutch_roll_damping_frequency_product)] = zeta * wn;
    values_[std::string(id::roll_mode_time_constant)] = -1.0 / roll;
    values_[std::string(id::spiral_time_to_double)] =
        spiral > 0 ? std::log(2.0) / spiral : std::numeric_limits<double>::infinity();
    if (computed.dutch_roll && computed.modes[*computed.dutch_roll].phi_to_beta_ratio)
      values_[std::string(id::dutch_roll_bank_sideslip_ratio)] =
          *computed.modes[*computed.dutch_roll].phi_to_beta_ratio;
  }
  measure::Measurement measure(const criteria::MetricQuery& q) override {
    const auto info = measure::find_metric(q.metric);
    const std::string unit = info ? std::string(info->unit) : "1";
    if (auto it = values_.find(q.metric); it != values_.end() && !std::isnan(it->second))
      return measure::Measurement::measured(q.metric, it->second, unit, {});
    return measure::Measurement::indeterminate(q.metric, unit, "not printed by the source");
  }

 private:
  std::map<std::string, double> values_;
};
}  // namespace

TEST_CASE(
    "published airplanes: 8785C Levels from the computed modes equal those from the "
    "published modes",
    "[golden][published]") {
  // 3.3.1.1-3.3.1.3 are graded on the modes (basis = modes): fqcheck's modal analysis of the
  // source's derivatives must give the Level the source's own printed modes give.
  const auto doc = published_table();
  const auto cr = criteria::load_criteria(testing::source_path("criteria/mil-f-8785c.toml"));
  criteria::Criteria modal_only = cr;
  modal_only.requirements.clear();
  for (const char* id : {"8785C-3.3.1.1", "8785C-3.3.1.2", "8785C-3.3.1.3"})
    modal_only.requirements.push_back(*criteria::find_requirement(cr, id));
  std::size_t compared = 0;
  for (const auto& node : *doc["mode"].as_array()) {
    const auto& row = *node.as_table();
    const auto case_name = *row["case"].value<std::string>();
    const auto condition = *row["condition"].value<std::string>();
    const auto c = load_case(data_path("airplanes/" + case_name));
    const auto sys = build_system(c, condition, "basic").linear();
    const auto analysis = modal::analyze_modes(sys);
    const FlightCondition* fc = nullptr;
    for (const auto& k : c.conditions)
      if (k.condition.id == condition) fc = &k.condition;
    REQUIRE(fc);
    criteria::GradingContext ctx;
    ctx.aircraft_class = c.aircraft_class;
    ctx.category = fc->category;
    evaluation::ModelMetricSource model(analysis, sys);
    PublishedModes published(row, analysis);
    const auto from_model = criteria::grade(modal_only, ctx, {}, &model, &model);
    const auto from_published = criteria::grade(modal_only, ctx, {}, &published, &published);
    REQUIRE(from_model.size() == from_published.size());
    for (std::size_t i = 0; i < from_model.size(); ++i) {
      if (!from_model[i].aggregate) continue;
      INFO(case_name << " / " << condition << " " << from_model[i].requirement_id << ": model "
                     << from_model[i].value << ", published " << from_published[i].value);
      CHECK(from_model[i].status == from_published[i].status);
      CHECK(from_model[i].level_achieved == from_published[i].level_achieved);
      ++compared;
    }
  }
  CHECK(compared == 3 * doc["mode"].as_array()->size());
}

TEST_CASE(
    "example cases: every 8785C requirement graded with their own plans and Levels of the "
    "published modes",
    "[golden][published][examples]") {
  // cases/navion.toml and cases/b747.toml carry their own test plan and envelope. With them
  // no requirement is left indeterminate (by the plan, the envelope or anything else), and
  // the Levels of 3.3.1.1-3.3.1.3 equal those the source's printed modes give
  // (published_modes.toml rows for the same derivatives).
  const auto doc = published_table();
  const auto cr = criteria::load_criteria(testing::source_path("criteria/mil-f-8785c.toml"));
  struct Example {
    std::string file, data_file;
    std::map<std::string, std::string> condition_to_data;
  };
  const std::vector<Example> examples{
      {"cases/navion.toml", "navion.toml", {{"cruise", "fc1_dimensional"}}},
      {"cases/b747.toml", "b747.toml", {{"fc1", "fc1"}, {"fc5", "fc5"}, {"fc7", "fc7"}}}};
  std::size_t compared = 0;
  for (const auto& ex : examples) {
    const auto c = load_case(testing::source_path(ex.file));
    REQUIRE(c.test_plan);
    const auto result = evaluation::check_case(c, cr, {});
    REQUIRE(result.conditions.size() == ex.condition_to_data.size());
    for (const auto& cond : result.conditions) {
      const auto& cfg = cond.configurations.front();
      // The plan flown is the case's.
      REQUIRE(cfg.maneuvers.size() == c.test_plan->size());
      const toml::table* row = nullptr;
      for (const auto& node : *doc["mode"].as_array()) {
        const auto& t = *node.as_table();
        if (t["case"].value_or(std::string()) == ex.data_file &&
            t["condition"].value_or(std::string()) == ex.condition_to_data.at(cond.condition.id))
          row = &t;
      }
      REQUIRE(row);
      PublishedModes published(*row, cfg.modes);
      criteria::GradingContext ctx;
      ctx.aircraft_class = c.aircraft_class;
      ctx.category = cond.condition.category;
      const auto from_published = criteria::grade(cr, ctx, {}, &published, &published);
      for (const auto& v : cfg.verdicts) {
        if (!v.aggregate) continue;
        INFO(ex.file << " / " << cond.condition.id << " " << v.paragraph << ": " << v.reason);
        CHECK(v.status != criteria::VerdictStatus::indeterminate);
        if (v.basis != "modes" || v.paragraph == "3.3.1.4") continue;
        for (const auto& p : from_published) {
          if (!p.aggregate || p.requirement_id != v.requirement_id) continue;
          CHECK(p.status == v.status);
          CHECK(p.level_achieved == v.level_achieved);
          ++compared;
        }
      }
    }
  }
  CHECK(compared == 3 * 4);  // 3.3.1.1-3.3.1.3 at four conditions
}
