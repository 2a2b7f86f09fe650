#pragma once
// Flying-qualities criteria as data: the typed form of a criteria file (criteria/*.toml,
// format in docs/criteria-format.md). One Criteria per specification edition:
//   criteria/mil-f-8785a.toml  MIL-F-8785A as applied in the thesis (Table III), one Level
//   criteria/mil-f-8785c.toml  MIL-F-8785C lateral-directional requirements, Levels 1-3
//
// A Requirement grades one or more metrics (ids of measure/metrics.hpp) measured on the
// maneuvers flown for its purposes (core/maneuver.hpp). Its limits are rows of a table
// selected by Level, aircraft Class, flight-phase Category (and, where the specification
// needs them, flight phase, speed range, sideslip direction). Four rule kinds:
//   threshold   value (optionally |value| / divisor, e.g. Delta beta / k) compared with a
//               scalar limit: tau_R <= 1.4 s, spiral T_2 > 20 s, p_min/p_max >= 25 %, ...
//   dutch_roll  the Table VI rule: omega_nd >= min, and zeta_d >= the governing damping
//               max(min zeta_d, min (zeta_d omega_nd) / omega_nd), capped for some Classes
//               (8785C: 0.7 for Class III), with the omega_nd^2 |phi/beta|_d > 20 increment
//   curve       value (optionally / k) at most the limit curve at psi_beta (Figures 4-6),
//               with the angle(p/beta) axis rule of Figures 4 and 5
//   not_graded  a requirement recorded with its limits but not gradeable with the metric
//               registry (reason given); always graded indeterminate, never pass
//
// Selection of rows (select_* below): a row matches when each of its non-empty sets
// contains the context's value. When several threshold / Dutch-roll rows match, the most
// demanding value of each column applies (8785C Table VI: the Class IV CO/GA row and the
// general Category A row both apply to CO/GA, criteria.md B.2). Curve and roll-performance
// rows must be unambiguous: the loader rejects overlapping rows.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "fqcheck/core/classification.hpp"
#include "fqcheck/core/maneuver.hpp"
#include "fqcheck/criteria/curve.hpp"

namespace fqcheck::criteria {

// MIL-F-8785C 1.3 (criteria.md B.1). "II" in a file means both II-L and II-C.
using AircraftClass = fqcheck::AircraftClass;  // core/classification.hpp
inline constexpr AircraftClass kAllClasses[] = {AircraftClass::I, AircraftClass::II_L,
                                                AircraftClass::II_C, AircraftClass::III,
                                                AircraftClass::IV};
using fqcheck::aircraft_class_name;  // "I", "II-L", "II-C", "III", "IV"
bool parse_aircraft_class(std::string_view name, AircraftClass& out);

// Flight Phase Categories (8785C 1.4).
using Category = fqcheck::FlightPhaseCategory;  // core/classification.hpp
inline constexpr Category kAllCategories[] = {Category::A, Category::B, Category::C};
using fqcheck::category_name;  // "A", "B", "C"
bool parse_category(std::string_view name, Category& out);

// Speed ranges and flight-phase codes: core/classification.hpp.
using fqcheck::is_flight_phase_code;
using fqcheck::kAllSpeedRanges;
using fqcheck::speed_range_name;
using fqcheck::SpeedRange;
bool parse_speed_range(std::string_view name, SpeedRange& out);

// 3.3.2.4: adverse = a right roll command causes right sideslip; proverse = left sideslip.
enum class SideslipDirection { adverse, proverse };
std::string_view sideslip_direction_name(SideslipDirection d);

enum class Comparator { at_least, at_most, greater_than, less_than };
std::string_view comparator_symbol(Comparator c);  // ">=", "<=", ">", "<"
bool parse_comparator(std::string_view symbol, Comparator& out);
bool satisfies(double value, Comparator c, double limit);  // false for NaN
// Signed margin, positive = passes by that much: value - limit for >= and >, limit - value
// for <= and <. (A strict comparator fails at margin 0.)
double signed_margin(double value, Comparator c, double limit);
// The more demanding of two limits for a comparator (max for >=, >; min for <=, <).
double more_demanding(Comparator c, double a, double b);

// Which Level / Class / Category / ... a row applies to. Empty = all.
struct Selector {
  std::vector<int> levels;
  std::vector<AircraftClass> classes;
  std::vector<Category> categories;
  std::vector<std::string> flight_phases;  // non-empty: matches only a context naming one
  std::vector<SpeedRange> speed_ranges;    // non-empty: matches only a context naming one
  std::optional<SideslipDirection> direction;
};

// The conditions a requirement is evaluated for.
struct Conditions {
  int level = 1;
  AircraftClass aircraft_class = AircraftClass::III;
  Category category = Category::B;
  std::optional<std::string> flight_phase;  // e.g. "CR", "PA", "CO"
  std::optional<SpeedRange> speed_range;
  std::optional<SideslipDirection> direction;
};

// A row matches when every non-empty set of the selector contains the condition's value.
bool matches(const Selector& s, const Conditions& c);
// Same, ignoring the speed-range set (to tell "needs a speed range" from "no row").
bool matches_ignoring_speed_range(const Selector& s, const Conditions& c);
std::string describe(const Selector& s);    // "Level 1, Category A, Class II-L/II-C/III"
std::string describe(const Conditions& c);  // "Level 1, Class III, Category B"

struct ScalarLimitRow {
  Selector when;
  double value = 0.0;
  std::string source;
};

struct DutchRollLimitRow {
  Selector when;
  double min_damping_ratio = 0.0;
  std::optional<double> min_damping_frequency_product_rad_s;  // "-" in Table VI
  double min_natural_frequency_rad_s = 0.0;
  std::string source;
};

struct CurveLimitRow {
  Selector when;
  std::string curve;  // key into Criteria::curves
  std::string source;
};

// Roll performance (3.3.4, Tables IX): bank-angle change bank_deg in time_s.
struct RollPerformanceRow {
  Selector when;
  double bank_deg = 0.0;
  double time_s = 0.0;
  std::string source;
};

struct ThresholdRule {
  std::string metric;  // numerator
  std::string unit;    // unit of the graded value (checked against registry)
  Comparator comparator = Comparator::at_least;
  std::optional<std::string> divide_by;  // e.g. roll_performance_ratio (k)
  bool absolute_value = false;           // grade |metric| (/ divisor)
  bool by_direction = false;             // rows are selected by sideslip direction
  std::vector<ScalarLimitRow> limits;
};

struct DampingRatioCap {  // 8785C Table VI footnote *
  std::vector<AircraftClass> classes;
  double max_required_damping_ratio = 0.7;
  std::string source;
};

struct FrequencyIncrement {  // 8785C 3.3.1.1: omega_nd^2 |phi/beta|_d > 20 (rad/s)^2
  double threshold_rad2_s2 = 20.0;
  std::vector<ScalarLimitRow> coefficient_rad_s;  // per Level: 0.014 / 0.009 / 0.005
  std::string source;
};

struct DutchRollRule {
  std::string damping_ratio_metric;
  std::string natural_frequency_metric;
  std::optional<std::string> bank_sideslip_ratio_metric;  // from the condition source
  bool governing_damping = true;                          // "the larger value of zeta_d"
  std::vector<DutchRollLimitRow> limits;
  std::optional<DampingRatioCap> cap;
  std::optional<FrequencyIncrement> increment;
};

struct CurveRule {
  std::string metric;
  std::string unit;
  std::optional<std::string> divide_by;
  bool absolute_value = false;
  std::string phase_metric;                      // psi_beta (x of the curve)
  std::optional<std::string> axis_phase_metric;  // angle p/beta (Figures 4, 5 axis rule)
  std::vector<CurveLimitRow> limits;
};

struct NotGradedRule {
  std::string reason;
  std::string unit;
  Comparator comparator = Comparator::at_least;
  std::vector<ScalarLimitRow> limits;  // kept as documentation
};

using Rule = std::variant<ThresholdRule, DutchRollRule, CurveRule, NotGradedRule>;
std::string_view rule_kind_name(const Rule& r);  // "threshold", "dutch_roll", ...

// Small-input applicability (3.3.2.2.1: 60-deg bank change within 1.7 T_d; 3.3.2.4.1:
// within max(T_d, 2 s)): the requirement is not applicable when metric > max_value.
struct Applicability {
  std::string metric = "small_input_bank_change";
  double max_value = 60.0;  // deg
  double window_dutch_roll_periods = 1.7;
  double window_minimum_s = 0.0;  // window = max(periods * T_d, minimum)
  std::string text;
};

// What a requirement is graded on (criteria key `basis`, docs/criteria-format.md):
//   time_history  the Chapter III readings of the maneuvers flown for its purposes (default)
//   modes         the modes of the linear model (eigenvalues: zeta_d, omega_nd, tau_R, T_2,
//                 zeta_RS omega_RS), as 8785C defines its modal requirements; where no model
//                 exists (recorded data) the time-history reading is used and the verdict says so
//   equivalent_system  simulated data: as modes (the linear model's eigenvalues); recorded data:
//                 the modes of the equivalent system fitted to the recorded maneuvers
//                 (flighttest/equivalent_system.hpp) when the fit supports every metric the
//                 requirement uses, else the time-history readings, and the verdict says so
//                 (docs/grading-basis.md)
enum class GradingBasis { time_history, modes, equivalent_system };
// "time_history", "modes", "equivalent_system"
std::string_view grading_basis_name(GradingBasis b);

struct Requirement {
  std::string id;         // unique in the file, e.g. "8785C-3.3.1.1"
  std::string paragraph;  // "3.3.1.1"
  std::string title;
  std::string text;      // requirement wording (abridged)
  std::string source;    // where every number comes from
  std::string decision;  // every choice made where the spec leaves one
  std::vector<ManeuverPurpose> purposes;
  std::optional<Applicability> applicability;
  GradingBasis basis = GradingBasis::time_history;
  // A requirement on a mode the airplane does not have is met vacuously (8785C 3.3.1.4: no
  // coupled roll-spiral oscillation when both roots are real): a measurement indeterminate
  // with reason code mode_absent then grades not_applicable instead of indeterminate.
  bool not_applicable_when_mode_absent = false;
  Rule rule;
};

struct Criteria {
  std::string schema;  // "fqcheck-criteria/1"
  std::string id;      // "mil-f-8785a-thesis"
  std::string spec;    // "MIL-F-8785A"
  std::string title;
  std::string source;
  std::vector<int> levels;  // Levels defined, ascending ({1} for 8785A as applied)
  std::vector<std::string> notes;
  std::map<std::string, Curve> curves;
  std::vector<RollPerformanceRow> roll_performance;
  std::vector<Requirement> requirements;
  std::vector<ManeuverSpec> test_plan;
  std::string source_name;  // file the criteria were read from
};

// --- Selection ---------------------------------------------------------------------------

// Most demanding value over the matching rows; nullopt if none matches.
std::optional<double> select_limit(const std::vector<ScalarLimitRow>& rows, Comparator c,
                                   const Conditions& at);

// Column-wise most demanding Dutch-roll minimums; nullopt if none matches. The product
// column is empty when no matching row has one.
std::optional<DutchRollLimitRow> select_dutch_roll_limits(
    const std::vector<DutchRollLimitRow>& rows, const Conditions& at);

// The unique matching row (the loader guarantees uniqueness), or nullptr.
const CurveLimitRow* select_curve(const std::vector<CurveLimitRow>& rows, const Conditions& at);
const RollPerformanceRow* select_roll_performance(const std::vector<RollPerformanceRow>& rows,
                                                  const Conditions& at);

const Requirement* find_requirement(const Criteria& c, std::string_view id);

}  // namespace fqcheck::criteria
