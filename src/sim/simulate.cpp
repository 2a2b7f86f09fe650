#include "fqcheck/sim/simulate.hpp"

#include <fmt/format.h>

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "fqcheck/core/error.hpp"
#include "fqcheck/core/units.hpp"
#include "fqcheck/sim/input_schedule.hpp"

namespace fqcheck {

std::string_view integrator_name(Integrator i) {
  return i == Integrator::odeint_dopri5 ? "odeint runge_kutta_dopri5 (dense output)"
                                        : "exact piecewise-linear (matrix exponential)";
}

namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
constexpr double kEventTimeTolerance = 1e-10;

// Tolerance of a saturation corner, in the signal's unit: the regime test (Plant::regime_at)
// and the event test (EventSet::any) use the same one, so that a located corner always
// changes the regime (a signal within tol outside its limit, not moving out, stays linear and
// does not fire again).
double corner_tolerance(const SaturationChannel& sat) {
  return 1e-12 * std::max(1.0, std::abs(sat.upper - sat.lower));
}

// The linear dynamics x' = M x + c of one saturation regime with constant pilot input.
struct Dynamics {
  Mat M;
  Vec c;
  Mat Cy;  // outputs y = Cy x + cy in this regime with this input
  Vec cy;
};

class Plant {
 public:
  explicit Plant(const ClosedLoopSystem& s) : s_(s) {}

  Dynamics dynamics(const std::vector<int>& regime, const Vec& u) const {
    Dynamics d{s_.A, s_.B * u, s_.C, s_.D * u};
    for (std::size_t i = 0; i < regime.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      const auto& sat = s_.saturations[i];
      if (regime[i] == 0) {
        d.M += s_.W.col(k) * sat.input_state;
        d.c += s_.W.col(k) * sat.input_pilot.dot(u);
        d.Cy += s_.V.col(k) * sat.input_state;
        d.cy += s_.V.col(k) * sat.input_pilot.dot(u);
      } else {
        const double limit = regime[i] > 0 ? sat.upper : sat.lower;
        d.c += s_.W.col(k) * limit;
        d.cy += s_.V.col(k) * limit;
      }
    }
    return d;
  }

  double saturation_input(std::size_t i, const Vec& x, const Vec& u) const {
    const auto& sat = s_.saturations[i];
    return sat.input_state.dot(x) + sat.input_pilot.dot(u);
  }

  Vec w(const std::vector<int>& regime, const Vec& x, const Vec& u) const {
    Vec w(static_cast<Eigen::Index>(regime.size()));
    for (std::size_t i = 0; i < regime.size(); ++i) {
      const auto& sat = s_.saturations[i];
      w(static_cast<Eigen::Index>(i)) = regime[i] == 0  ? saturation_input(i, x, u)
                                        : regime[i] > 0 ? sat.upper
                                                        : sat.lower;
    }
    return w;
  }

  Vec outputs(const std::vector<int>& regime, const Vec& x, const Vec& u) const {
    return s_.C * x + s_.D * u + s_.V * w(regime, x, u);
  }

  // Regime at a state: outside the limits -> clipped; on a limit, clipped only if moving out.
  // "Moving out" is judged with the dynamics of the regime itself (iterated to a fixed point:
  // with limiters in series, whether the second is moving out depends on the first's regime).
  std::vector<int> regime_at(const Vec& x, const Vec& u) const {
    std::vector<int> regime(s_.saturations.size(), 0);
    for (int iteration = 0; iteration < 4; ++iteration) {
      const auto d = dynamics(regime, u);
      const Vec xdot = d.M * x + d.c;
      std::vector<int> next(regime.size(), 0);
      for (std::size_t i = 0; i < regime.size(); ++i) {
        const auto& sat = s_.saturations[i];
        const double v = saturation_input(i, x, u);
        const double vdot = sat.input_state.dot(xdot);
        const double tol = corner_tolerance(sat);
        if (v > sat.upper + tol || (v >= sat.upper - tol && vdot > 0.0)) next[i] = 1;
        if (v < sat.lower - tol || (v <= sat.lower + tol && vdot < 0.0)) next[i] = -1;
      }
      if (next == regime) break;
      regime = next;
    }
    return regime;
  }

  const ClosedLoopSystem& system() const { return s_; }

 private:
  const ClosedLoopSystem& s_;
};

// Event functions: each crosses from <= 0 to > 0 when its event happens.
struct EventSet {
  const Plant* plant = nullptr;
  std::vector<int> regime;
  Vec u;
  bool stop_rule = false;
  Eigen::Index phi_index = 3;
  double phi0 = 0.0, stop_change = 0.0;

  bool any(const Vec& x) const {
    for (std::size_t i = 0; i < regime.size(); ++i) {
      const auto& sat = plant->system().saturations[i];
      const double v = plant->saturation_input(i, x, u);
      const double tol = corner_tolerance(sat);
      if (regime[i] == 0  ? (v > sat.upper + tol || v < sat.lower - tol)
          : regime[i] > 0 ? v < sat.upper - tol
                          : v > sat.lower + tol) {
        return true;
      }
    }
    return stop_rule && std::abs(x(phi_index) - phi0) - stop_change > 0.0;
  }
};

// Finds the earliest time in (ta, tb] at which an event fires, given a state interpolant.
template <class StateAt>
double locate_event(const EventSet& ev, double ta, double tb, StateAt&& state_at) {
  double lo = ta, hi = tb;
  while (hi - lo > kEventTimeTolerance) {
    const double mid = 0.5 * (lo + hi);
    if (ev.any(state_at(mid))) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

struct Recorder {
  double rate = 100.0;
  std::size_t n_samples = 0;
  std::size_t next = 0;
  std::vector<double> time;
  Mat y;  // outputs x samples
  double sample_time(std::size_t k) const { return static_cast<double>(k) / rate; }
};

// Propagates one interval with fixed regime and input. Records samples with time in
// [t0, t_stop) (and t_stop itself when it is the end of the record). Returns the stop time;
// `fired` tells whether an event cut the interval short.
struct IntervalResult {
  double t = 0.0;
  Vec x;
  bool fired = false;
};

class Propagator {
 public:
  virtual ~Propagator() = default;
  virtual IntervalResult run(const Dynamics& d, const EventSet& ev, double t0, const Vec& x0,
                             double t_end, bool final_interval, Recorder& rec) = 0;
  std::size_t steps = 0;

 protected:
  static void record(Recorder& rec, const Dynamics& d, double t_from, double t_to, bool inclusive,
                     const std::function<Vec(double)>& state_at) {
    while (rec.next < rec.n_samples) {
      const double ts = rec.sample_time(rec.next);
      if (ts < t_from - 1e-9) {
        ++rec.next;  // cannot happen in order; guard
        continue;
      }
      const bool inside = inclusive ? ts <= t_to + 1e-9 : ts < t_to - 1e-9;
      if (!inside) break;
      rec.time.push_back(ts);
      rec.y.col(static_cast<Eigen::Index>(rec.time.size() - 1)).noalias() =
          d.Cy * state_at(std::min(std::max(ts, t_from), t_to)) + d.cy;
      ++rec.next;
    }
  }
};

class OdeintPropagator : public Propagator {
 public:
  OdeintPropagator(const Plant& plant, const SimulationOptions& o) : plant_(plant), opt_(o) {}

  IntervalResult run(const Dynamics& d, const EventSet& ev, double t0, const Vec& x0, double t_end,
                     bool final_interval, Recorder& rec) override {
    namespace ode = boost::numeric::odeint;
    using State = std::vector<double>;
    const auto n = x0.size();
    auto rhs = [&](const State& x, State& dxdt, double) {
      Eigen::Map<const Vec> xm(x.data(), n);
      Eigen::Map<Vec> dm(dxdt.data(), n);
      dm.noalias() = d.M * xm + d.c;
    };
    auto stepper = ode::make_dense_output(opt_.absolute_tolerance, opt_.relative_tolerance,
                                          ode::runge_kutta_dopri5<State>());
    State xs(x0.data(), x0.data() + n);
    stepper.initialize(xs, t0, std::min(0.01, std::max(t_end - t0, 1e-6)));
    State tmp(static_cast<std::size_t>(n));
    auto state_at = [&](double t) -> Vec {
      stepper.calc_state(t, tmp);
      return Eigen::Map<const Vec>(tmp.data(), n);
    };
    IntervalResult res;
    double ta = t0;
    while (true) {
      auto [t_old, t_new] = stepper.do_step(rhs);
      ++steps;
      (void)t_old;
      const double tb = std::min(t_new, t_end);
      const Vec xb = state_at(tb);
      if (ev.any(xb)) {
        const double te = locate_event(ev, ta, tb, state_at);
        record(rec, d, ta, te, false, state_at);
        res = {te, state_at(te), true};
        return res;
      }
      const bool done = t_new >= t_end - 1e-12;
      record(rec, d, ta, tb, done && final_interval, state_at);
      if (done) {
        res = {t_end, state_at(t_end), false};
        return res;
      }
      ta = tb;
    }
  }

 private:
  const Plant& plant_;
  const SimulationOptions& opt_;
};

class ExactPropagator : public Propagator {
 public:
  ExactPropagator(const Plant& plant, const SimulationOptions& o) : plant_(plant), opt_(o) {}

  IntervalResult run(const Dynamics& d, const EventSet& ev, double t0, const Vec& x0, double t_end,
                     bool final_interval, Recorder& rec) override {
    const auto n = x0.size();
    // Augmented matrix [[M, c], [0, 0]]: its exponential gives x(h) = E11 x0 + E12.
    Mat Aug = Mat::Zero(n + 1, n + 1);
    Aug.topLeftCorner(n, n) = d.M;
    Aug.topRightCorner(n, 1) = d.c;
    const double h_nominal = 1.0 / opt_.sample_rate_hz;
    const Mat E_nominal = (Aug * h_nominal).exp();
    auto advance = [&](const Vec& x, double h) -> Vec {
      const Mat E = std::abs(h - h_nominal) < 1e-15 ? E_nominal : Mat((Aug * h).exp());
      return E.topLeftCorner(n, n) * x + E.topRightCorner(n, 1);
    };
    IntervalResult res;
    double ta = t0;
    Vec xa = x0;
    while (true) {
      // Step to the next sample time (or the interval end).
      double tb = t_end;
      const double k_next = std::floor(ta * opt_.sample_rate_hz + 1e-9) + 1.0;
      const double t_grid = k_next / opt_.sample_rate_hz;
      if (t_grid < t_end - 1e-12) tb = t_grid;
      const double h = tb - ta;
      const Vec xb = std::abs(h - h_nominal) < 1e-12 ? advance(xa, h_nominal) : advance(xa, h);
      ++steps;
      const Vec xa_copy = xa;
      const double ta_copy = ta;
      auto state_at = [&](double t) -> Vec {
        if (t <= ta_copy) return xa_copy;
        if (t >= tb) return xb;
        return advance(xa_copy, t - ta_copy);
      };
      if (ev.any(xb)) {
        const double te = locate_event(ev, ta, tb, state_at);
        record(rec, d, ta, te, false, state_at);
        res = {te, state_at(te), true};
        return res;
      }
      const bool done = tb >= t_end - 1e-12;
      record(rec, d, ta, tb, done && final_interval, state_at);
      if (done) {
        res = {t_end, xb, false};
        return res;
      }
      ta = tb;
      xa = xb;
    }
  }

 private:
  const Plant& plant_;
  const SimulationOptions& opt_;
};

double to_trace_factor(const std::string& unit, std::string& trace_unit) {
  if (unit == "rad") {
    trace_unit = "deg";
    return deg_per_rad;
  }
  if (unit == "rad/s") {
    trace_unit = "deg/s";
    return deg_per_rad;
  }
  trace_unit = lookup_unit(unit) ? unit : "1";
  return 1.0;
}

}  // namespace

SimulationResult simulate(const ClosedLoopSystem& system, const ManeuverSpec& m,
                          const SimulationOptions& options) {
  if (!(options.sample_rate_hz > 0.0) || !std::isfinite(options.sample_rate_hz)) {
    throw std::invalid_argument("sample rate must be a positive number of Hz");
  }
  if (!(m.duration_s > 0.0) || !std::isfinite(m.duration_s)) {
    throw std::invalid_argument(
        fmt::format("maneuver '{}': duration must be positive, got {}", m.id, m.duration_s));
  }
  // A record beyond the budget of recorded values (e.g. a mistyped --rate or duration) is
  // refused before anything is allocated rather than exhausting memory.
  if (!(options.max_recorded_values > 0.0)) {
    throw std::invalid_argument("max_recorded_values must be positive");
  }
  {
    const double samples = m.duration_s * options.sample_rate_hz + 1.0;
    const double values = samples * static_cast<double>(system.C.rows());
    if (!(values <= options.max_recorded_values)) {
      throw std::invalid_argument(fmt::format(
          "maneuver '{}': {} s at {} Hz is {:.3g} samples x {} channels = {:.3g} values, more "
          "than the budget of {:.3g} (about {:.0f} MB); shorten the record, lower the rate, or "
          "raise the budget (simulate --max-values)",
          m.id, m.duration_s, options.sample_rate_hz, samples, system.C.rows(), values,
          options.max_recorded_values, options.max_recorded_values * 8.0 / 1e6));
    }
  }
  const Plant plant(system);
  const auto n = system.A.rows();
  const auto phi_index = system.states.size() > 3 && system.states[3].name == "phi"
                             ? Eigen::Index{3}
                             : Eigen::Index{-1};
  Vec x = Vec::Zero(n);
  double phi_offset_rad = m.initial_bank_deg / deg_per_rad;
  if (m.kind == ManeuverKind::bank_release) {
    if (phi_index < 0) throw std::invalid_argument("system has no bank-angle state 'phi'");
    x(phi_index) = phi_offset_rad;
    phi_offset_rad = 0.0;
  }
  const double phi0_state = phi_index >= 0 ? x(phi_index) : 0.0;

  const auto schedule = input_schedule(m);
  Recorder rec;
  rec.rate = options.sample_rate_hz;
  rec.n_samples =
      static_cast<std::size_t>(std::floor(m.duration_s * options.sample_rate_hz + 1e-9)) + 1;
  rec.time.reserve(rec.n_samples);
  rec.y.resize(system.C.rows(), static_cast<Eigen::Index>(rec.n_samples));
  std::unique_ptr<Propagator> prop;
  if (options.integrator == Integrator::odeint_dopri5) {
    prop = std::make_unique<OdeintPropagator>(plant, options);
  } else {
    prop = std::make_unique<ExactPropagator>(plant, options);
  }

  SimulationResult result;
  const bool has_stop = std::isfinite(m.stop_bank_change_deg) && phi_index >= 0;
  bool input_removed = false;
  std::size_t seg = 0;
  double t = 0.0;
  const double T = m.duration_s;
  std::map<std::size_t, ClippedInterval> open_clips;

  // Bank and release with a lead-in: the disturbed bank is held (states frozen) until the
  // release at start_s, as in recorded data where the pilot holds the bank, then let go.
  if (m.kind == ManeuverKind::bank_release && m.start_s > 0.0) {
    const Vec u0 = Vec::Zero(2);
    const auto d0 = plant.dynamics(plant.regime_at(x, u0), u0);
    while (rec.next < rec.n_samples && rec.sample_time(rec.next) < std::min(m.start_s, T) - 1e-9) {
      rec.time.push_back(rec.sample_time(rec.next));
      rec.y.col(static_cast<Eigen::Index>(rec.time.size() - 1)).noalias() = d0.Cy * x + d0.cy;
      ++rec.next;
    }
    t = std::min(m.start_s, T);
  }

  // Every pass either reaches a breakpoint, the end, or a located event that changes the
  // regime or removes the input; the guard turns an impossible stall into an error.
  std::size_t passes = 0;
  const std::size_t max_passes = 1000 * (1 + static_cast<std::size_t>(T));  // 1000 events/s
  while (true) {
    if (++passes > max_passes) {
      throw NumericalError(fmt::format(
          "simulation of '{}' made no progress at t = {:.9g} s (saturation corner)", m.id, t));
    }
    while (seg + 1 < schedule.size() && schedule[seg + 1].start_s <= t + 1e-12) ++seg;
    Vec u(2);
    u << schedule[seg].pilot[0], schedule[seg].pilot[1];
    if (input_removed) u.setZero();
    const auto regime = plant.regime_at(x, u);
    // Open/close clipped intervals at regime changes.
    for (std::size_t i = 0; i < regime.size(); ++i) {
      auto it = open_clips.find(i);
      if (regime[i] != 0 && it == open_clips.end()) {
        open_clips[i] = {system.saturations[i].id, t, t, regime[i]};
      } else if (it != open_clips.end() && regime[i] != it->second.side) {
        it->second.end_s = t;
        result.clipped.push_back(it->second);
        open_clips.erase(it);
        if (regime[i] != 0) open_clips[i] = {system.saturations[i].id, t, t, regime[i]};
      }
    }
    if (t >= T - 1e-12) {
      // Final sample exactly at the end, if not yet recorded.
      while (rec.next < rec.n_samples) {
        rec.time.push_back(rec.sample_time(rec.next));
        const auto d = plant.dynamics(regime, u);
        rec.y.col(static_cast<Eigen::Index>(rec.time.size() - 1)).noalias() = d.Cy * x + d.cy;
        ++rec.next;
      }
      break;
    }
    const double t_break = seg + 1 < schedule.size() ? schedule[seg + 1].start_s : T;
    const double t_end = std::min(t_break, T);
    EventSet ev{&plant, regime, u, false, phi_index, phi0_state, 0.0};
    const bool input_active = u.cwiseAbs().maxCoeff() > 0.0;
    if (has_stop && !input_removed && input_active) {
      ev.stop_rule = true;
      ev.stop_change = m.stop_bank_change_deg / deg_per_rad;
    }
    const auto dyn = plant.dynamics(regime, u);
    const bool final_interval = t_end >= T - 1e-12;
    auto r = prop->run(dyn, ev, t, x, t_end, final_interval, rec);
    x = r.x;
    t = r.t;
    if (r.fired && ev.stop_rule && std::abs(x(phi_index) - phi0_state) >= ev.stop_change - 1e-9) {
      input_removed = true;
      result.input_removed_s = t;
    }
    if (final_interval && !r.fired) {
      // Record was inclusive of T.
      for (auto& [i, c] : open_clips) {
        c.end_s = T;
        result.clipped.push_back(c);
      }
      open_clips.clear();
      break;
    }
  }
  for (auto& [i, c] : open_clips) {
    c.end_s = T;
    result.clipped.push_back(c);
  }
  result.integrator_steps = prop->steps;

  // Build the trace.
  std::vector<Channel> channels;
  for (std::size_t k = 0; k < system.outputs.size(); ++k) {
    std::string unit;
    const double f = to_trace_factor(system.outputs[k].unit, unit);
    Channel c{system.outputs[k].name, unit, {}};
    c.values.resize(rec.time.size());
    for (std::size_t j = 0; j < rec.time.size(); ++j) {
      c.values[j] = f * rec.y(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j));
    }
    if (c.name == "phi") {
      for (auto& v : c.values) v += phi_offset_rad * deg_per_rad;
    }
    channels.push_back(std::move(c));
  }
  std::map<std::string, std::string> meta{
      {"maneuver", m.id},
      {"maneuver_kind", std::string(maneuver_kind_name(m.kind))},
      {"integrator", std::string(integrator_name(options.integrator))},
      {"sample_rate_hz", fmt::format("{}", options.sample_rate_hz)},
  };
  if (std::isfinite(result.input_removed_s)) {
    meta["input_removed_s"] = fmt::format("{:.6f}", result.input_removed_s);
  }
  result.trace = Trace(std::move(rec.time), std::move(channels), std::move(meta));
  return result;
}

}  // namespace fqcheck
