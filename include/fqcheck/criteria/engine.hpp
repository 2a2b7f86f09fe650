#pragma once
// The rule engine: grades measurements against a Criteria, decoupled from simulation and
// trace analysis through MetricSource (one per maneuver, plus one for configuration-level
// metrics such as |phi/beta|_d from modal analysis).
//
// Lazy queries. The engine asks a source for a metric only when the verdict depends on it,
// and at most once per distinct query and source over one grade() call:
//  * curves (Figs 4-6, thesis Figs 22/24): the value y (p_osc/p_av, or Delta beta / k) is
//    queried first; psi_beta (and angle p/beta for the Figure 4/5 axis rule) only when y lies
//    between the curve's minimum and maximum (the thesis's '#': below the minimum it passes
//    for every psi_beta, above the maximum it fails for every psi_beta);
//  * k (roll_performance_ratio) is queried with the roll-performance requirement
//    (bank_deg in time_s) of the Class / Category / Level being evaluated (Tables IX);
//  * small_input_bank_change is queried with the requirement's window
//    (max(periods * T_d, minimum_s)) when the requirement has an applicability limit;
//  * |phi/beta|_d only when the Level has an omega^2 |phi/beta| increment; it comes from
//    condition_source. If that is null or indeterminate, the increment is not applied and
//    the verdict says "not checked" in its notes (the verdict is never silent about it).
//
// Verdicts. For each requirement (file order): one Verdict per maneuver whose purpose is
// one of the requirement's purposes (plan order), then an aggregate (maneuver_id empty,
// aggregate = true) = the worst of them (fail > indeterminate > pass > not_applicable; among
// equals, the smallest margin). A requirement that no maneuver serves, or of kind
// not_graded, has only an aggregate, indeterminate with the reason.
//
// Rules:
//  * An indeterminate measurement needed by a verdict makes it indeterminate, never a pass.
//  * Level evaluated = GradingContext::level; Level achieved = the best Level (of the
//    criteria's levels) whose limits are met, evaluated in ascending order; unknown if a
//    Level on the way is indeterminate; none when no Level with limits is met (a Level
//    without limits, e.g. Level 3 of Figure 4, is skipped: it is not "met").
//  * A Level / Class / Category with no limit row gives not_applicable with the reason.
//  * Basis (Requirement::basis): modal requirements are graded once, on model_source, as
//    maneuver "linear_model"; without a model on the time history, noted.
//  * k outside (0, kMaxPlausibleRollPerformanceRatio]: the ratio Delta beta / k is not
//    graded (indeterminate with k's value).
//  * A requirement with not_applicable_when_mode_absent whose measurement is indeterminate
//    with reason code mode_absent is not_applicable (the mode does not exist).
//  * Applicability: a measured small_input_bank_change > max (60 deg) gives not_applicable;
//    an indeterminate one is noted and the requirement graded as applicable (the thesis
//    never checked the limit).
//  * Curve uncertainty (criteria.md B.8): CurveBandPolicy::grade_nominal (default) grades
//    on the nominal curve and notes values inside the reading band;
//    indeterminate_within_band makes them indeterminate (the '#' shortcut then needs y
//    below min - u_y or above max + u_y).
//  * Uncertainty (measure/measurement.hpp): a reading with an uncertainty U (recorded data)
//    is graded on value +- U. A check whose |margin| <= U (the interval straddles the limit)
//    is "within uncertainty": the verdict is indeterminate with within_uncertainty = true and
//    the reason names the check, never a clean pass or fail; a deciding check that fails by
//    more than U still fails. U of a ratio to k scales with the value (k's own uncertainty
//    is not included); zeta_d omega_nd's U combines those of zeta_d and omega_nd
//    (sqrt((omega U_zeta)^2 + (zeta U_omega)^2)); a governing zeta_d derived from
//    zeta_d omega_nd / omega_nd adds that limit's own U from omega_nd. Level achieved: a
//    Level within uncertainty leaves it unknown (null), the notes say which Levels are met
//    and which are within uncertainty. Readings without U grade as before.
//  * Margins are signed, positive = passes by that much, in the graded value's unit
//    (for the '#' shortcut: the margin to the curve minimum / maximum, a bound).
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fqcheck/core/maneuver.hpp"
#include "fqcheck/core/waiver.hpp"
#include "fqcheck/criteria/criteria.hpp"
#include "fqcheck/measure/measurement.hpp"

namespace fqcheck::criteria {

struct RollPerformanceRequirement {
  double bank_deg = 0.0;
  double time_s = 0.0;
  bool operator==(const RollPerformanceRequirement&) const = default;
};

// Window of the small-input applicability check: max(dutch_roll_periods * T_d, minimum_s).
// 3.3.2.2.1: {1.7, 0}; 3.3.2.4.1: {1, 2}.
struct BankChangeWindow {
  double dutch_roll_periods = 0.0;
  double minimum_s = 0.0;
  bool operator==(const BankChangeWindow&) const = default;
};

struct MetricQuery {
  std::string metric;                                          // id of measure/metrics.hpp
  std::optional<RollPerformanceRequirement> roll_performance;  // for roll_performance_ratio
  std::optional<BankChangeWindow> bank_change_window;          // for small_input_bank_change
  bool operator==(const MetricQuery&) const = default;
};

class MetricSource {
 public:
  virtual ~MetricSource() = default;
  // Total: an unavailable metric is returned as an indeterminate Measurement with a reason.
  virtual measure::Measurement measure(const MetricQuery& query) = 0;
};

enum class CurveBandPolicy { grade_nominal, indeterminate_within_band };

struct GradingContext {
  AircraftClass aircraft_class = AircraftClass::III;
  Category category = Category::B;
  std::optional<std::string> flight_phase;  // e.g. "CO" selects Table VI's CO/GA row
  std::optional<SpeedRange> speed_range;    // Class III / IV roll-performance tables
  int level = 1;                            // Level evaluated
  CurveBandPolicy band_policy = CurveBandPolicy::grade_nominal;
};

struct ManeuverInput {
  ManeuverSpec spec;
  MetricSource* source = nullptr;  // null: every metric indeterminate
};

enum class VerdictStatus { pass, fail, indeterminate, not_applicable };
std::string_view verdict_status_name(VerdictStatus s);  // "pass", "fail", ...

// One comparison inside a verdict (the Dutch-roll rule has several).
struct Check {
  std::string name;    // "damping ratio (governing)", "natural frequency", ...
  std::string metric;  // metric id, or a derived quantity ("zeta_d * omega_nd")
  double value = 0.0;
  std::string unit;
  Comparator comparator = Comparator::at_least;
  double limit = 0.0;
  double margin = 0.0;
  bool passed = false;
  bool decides = true;  // false: reported for information, not part of the verdict
  // Expanded uncertainty of value - limit (the reading's, plus the limit's when it is
  // derived from another reading); NaN = none. within_uncertainty: |margin| <= uncertainty.
  double uncertainty = std::numeric_limits<double>::quiet_NaN();
  bool within_uncertainty = false;
};

struct Verdict {
  std::string requirement_id;
  std::string spec;       // "MIL-F-8785C"
  std::string paragraph;  // "3.3.1.1"
  std::string title;
  std::string maneuver_id;  // empty for the aggregate
  bool aggregate = false;
  VerdictStatus status = VerdictStatus::indeterminate;
  std::string metric;  // graded quantity (primary check)
  std::string unit;
  double value = std::numeric_limits<double>::quiet_NaN();
  double limit = std::numeric_limits<double>::quiet_NaN();
  Comparator comparator = Comparator::at_least;
  double margin = std::numeric_limits<double>::quiet_NaN();
  std::string limit_description;  // "curve fig4_middle at x = -252 deg", row source
  int level_evaluated = 1;
  std::optional<int> level_achieved;
  AircraftClass aircraft_class = AircraftClass::III;
  Category category = Category::B;
  std::vector<Check> checks;
  std::vector<measure::Measurement> measurements;  // every measurement used (provenance)
  std::vector<std::string> notes;
  std::string reason;  // why indeterminate / not_applicable
  // Expanded uncertainty of the graded value (primary check), NaN = none; within_uncertainty:
  // status indeterminate because a deciding check's interval straddles its limit.
  double uncertainty = std::numeric_limits<double>::quiet_NaN();
  bool within_uncertainty = false;
  // What the verdict rests on: "time_history" (the maneuver readings) or "modes" (the linear
  // model's eigenvalues); "time_history (modes unavailable)" when a modal requirement had
  // no model (recorded data).
  std::string basis = "time_history";
  // The maneuver a verdict was graded on; for an aggregate, the maneuver that governs it
  // (the worst one); "linear model" for a modal verdict.
  std::string governing_maneuver_id;
  // Set after grading by the caller when a reading this verdict used disagrees with its
  // model cross-check beyond the stated tolerance (evaluation/model_cross_check.hpp).
  bool model_disagreement = false;
  // Set after grading by the caller when the case waives this requirement for the
  // configuration and condition (core/waiver.hpp): the status is kept, the verdict is
  // counted apart and left out of the gate.
  std::optional<Waiver> waiver;
};

// model_source answers the modal metrics of requirements with basis = modes (one verdict
// on maneuver "linear model"); null (recorded data): such requirements are graded on the
// time history, and their verdicts say so.
std::vector<Verdict> grade(const Criteria& criteria, const GradingContext& context,
                           std::span<const ManeuverInput> maneuvers, MetricSource* condition_source,
                           MetricSource* model_source = nullptr);

// The id modal verdicts carry as maneuver_id / governing_maneuver_id.
inline constexpr std::string_view kLinearModelManeuverId = "linear_model";

// Largest roll-performance ratio k a step may have for Delta beta / k to be graded: a step
// that reaches more than ten times the required bank change in the required time is not a
// roll-performance input of 8785C (it diverges or is wrongly scaled), and dividing by its k
// would make any sideslip pass (k = 2.2e24 made 41.5 deg read as 1.9e-23 deg).
inline constexpr double kMaxPlausibleRollPerformanceRatio = 10.0;

}  // namespace fqcheck::criteria
