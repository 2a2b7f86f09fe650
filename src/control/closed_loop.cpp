#include "fqcheck/control/closed_loop.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <map>
#include <optional>
#include <stdexcept>

namespace fqcheck {
namespace {

struct Affine {
  Eigen::RowVectorXd x, u, w;
  Affine(Eigen::Index n, Eigen::Index m)
      : x(Eigen::RowVectorXd::Zero(n)),
        u(Eigen::RowVectorXd::Zero(2)),
        w(Eigen::RowVectorXd::Zero(m)) {}
  Affine& add(const Affine& o, double k) {
    x += k * o.x;
    u += k * o.u;
    w += k * o.w;
    return *this;
  }
};

class Assembler {
 public:
  Assembler(const StateSpace& airframe, const BlockDiagram& diagram) : af_(airframe), dg_(diagram) {
    if (af_.inputs.size() != 2 || af_.inputs[0].name != "delta_a" ||
        af_.inputs[1].name != "delta_r") {
      throw std::invalid_argument("airframe inputs must be [delta_a, delta_r]");
    }
    n_ = af_.n_states();
    for (std::size_t i = 0; i < dg_.blocks.size(); ++i) {
      const auto& b = dg_.blocks[i];
      if (b.id.empty()) throw std::invalid_argument("block with an empty id");
      if (index_.count(b.id) || af_.output_index(b.id) || is_pilot(b.id)) {
        throw std::invalid_argument(fmt::format("block id '{}' is already a signal name", b.id));
      }
      index_[b.id] = i;
      if (b.type == BlockType::transfer_function) {
        try {
          real_[i] = realize(b.transfer_function);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(fmt::format("block '{}': {}", b.id, e.what()));
        }
        offset_[i] = n_;
        n_ += real_[i].A.rows();
      }
      if (b.type == BlockType::saturation) {
        if (!(b.lower < b.upper)) {
          throw std::invalid_argument(
              fmt::format("block '{}': saturation needs lower < upper", b.id));
        }
        sat_index_[i] = m_++;
      }
      if (b.type != BlockType::sum && b.inputs.size() != 1) {
        throw std::invalid_argument(
            fmt::format("block '{}': needs exactly one input (use a sum block)", b.id));
      }
      if (b.inputs.empty()) throw std::invalid_argument(fmt::format("block '{}': no input", b.id));
    }
    for (const auto* out : {&dg_.rudder_output, &dg_.aileron_output}) {
      if (!out->empty() && !index_.count(*out)) {
        throw std::invalid_argument(
            fmt::format("surface output '{}' is not a block of the diagram", *out));
      }
    }
  }

  ClosedLoopSystem assemble() {
    ClosedLoopSystem s;
    const Eigen::Index na = af_.n_states();
    s.A = Eigen::MatrixXd::Zero(n_, n_);
    s.B = Eigen::MatrixXd::Zero(n_, 2);
    s.W = Eigen::MatrixXd::Zero(n_, m_);
    // Airframe: x_a' = A_a x_a + B_a (u_pilot + augmentation).
    s.A.topLeftCorner(na, na) = af_.A;
    for (int j = 0; j < 2; ++j) {
      Affine surf = surface(j);
      s.A.topRows(na) += af_.B.col(j) * surf.x;
      s.B.topRows(na) += af_.B.col(j) * surf.u;
      if (m_ > 0) s.W.topRows(na) += af_.B.col(j) * surf.w;  // (no blocks of an empty matrix)
    }
    for (const auto& [i, r] : real_) {
      const Affine in = block_input(i);
      const Eigen::Index o = offset_.at(i), k = r.A.rows();
      s.A.block(o, o, k, k) += r.A;
      s.A.middleRows(o, k) += r.B * in.x;
      s.B.middleRows(o, k) += r.B * in.u;
      if (m_ > 0) s.W.middleRows(o, k) += r.B * in.w;
    }
    // Saturations.
    for (const auto& [i, k] : sat_index_) {
      (void)k;
      const auto& b = dg_.blocks[i];
      const Affine v = block_input(i);
      if (v.w.cwiseAbs().maxCoeff() > 0.0) {
        throw std::invalid_argument(fmt::format(
            "algebraic loop through saturation '{}': its input depends algebraically on a "
            "saturation output (direct feedthrough); insert a dynamic block",
            b.id));
      }
      s.saturations.push_back({b.id, b.lower, b.upper, v.x, v.u});
    }
    // States.
    s.states = af_.states;
    for (const auto& [i, r] : real_) {
      for (Eigen::Index k = 0; k < r.A.rows(); ++k) {
        s.states.push_back({fmt::format("{}.x{}", dg_.blocks[i].id, k + 1), "1"});
      }
    }
    s.inputs = {{"delta_a_pilot", "rad"}, {"delta_r_pilot", "rad"}};
    // Outputs.
    std::vector<std::pair<SignalInfo, Affine>> outs;
    for (std::size_t k = 0; k < af_.outputs.size(); ++k) {
      outs.emplace_back(af_.outputs[k], resolve(af_.outputs[k].name));
    }
    outs.emplace_back(SignalInfo{"delta_a", "rad"}, surface(0));
    outs.emplace_back(SignalInfo{"delta_r", "rad"}, surface(1));
    outs.emplace_back(SignalInfo{"delta_a_pilot", "rad"}, resolve("delta_a_pilot"));
    outs.emplace_back(SignalInfo{"delta_r_pilot", "rad"}, resolve("delta_r_pilot"));
    outs.emplace_back(SignalInfo{"delta_a_sas", "rad"}, augmentation(0));
    outs.emplace_back(SignalInfo{"delta_r_sas", "rad"}, augmentation(1));
    for (const auto& b : dg_.blocks) {
      outs.emplace_back(SignalInfo{"sas." + b.id, b.output_unit}, resolve(b.id));
    }
    const auto p = static_cast<Eigen::Index>(outs.size());
    s.C = Eigen::MatrixXd::Zero(p, n_);
    s.D = Eigen::MatrixXd::Zero(p, 2);
    s.V = Eigen::MatrixXd::Zero(p, m_);
    for (Eigen::Index k = 0; k < p; ++k) {
      s.outputs.push_back(outs[k].first);
      s.C.row(k) = outs[k].second.x;
      s.D.row(k) = outs[k].second.u;
      if (m_ > 0) s.V.row(k) = outs[k].second.w;
    }
    return s;
  }

 private:
  static bool is_pilot(const std::string& n) {
    return n == "delta_a_pilot" || n == "delta_r_pilot";
  }

  Affine zero() const { return Affine(n_, m_); }

  Affine augmentation(int j) {
    const std::string& out = j == 0 ? dg_.aileron_output : dg_.rudder_output;
    return out.empty() ? zero() : resolve(out);
  }

  Affine surface(int j) {
    Affine a = augmentation(j);
    a.u(j) += 1.0;
    return a;
  }

  Affine block_input(std::size_t i) {
    Affine in = zero();
    for (const auto& ref : dg_.blocks[i].inputs) in.add(resolve(ref.name), ref.sign);
    return in;
  }

  Affine resolve(const std::string& name) {
    if (auto it = memo_.find(name); it != memo_.end()) return it->second;
    if (std::find(stack_.begin(), stack_.end(), name) != stack_.end()) {
      std::string path;
      bool on = false;
      for (const auto& s : stack_) {
        if (s == name) on = true;
        if (on) path += s + " -> ";
      }
      throw std::invalid_argument(
          fmt::format("algebraic loop (a cycle of direct feedthrough): {}{}", path, name));
    }
    stack_.push_back(name);
    Affine out = zero();
    if (name == "delta_a_pilot") {
      out.u(0) = 1.0;
    } else if (name == "delta_r_pilot") {
      out.u(1) = 1.0;
    } else if (auto k = af_.output_index(name)) {
      out.x.head(af_.n_states()) = af_.C.row(*k);
      for (int j = 0; j < 2; ++j) {
        const double d = af_.D(*k, j);
        if (d == 0.0) continue;
        out.add(surface(j), d);
      }
    } else if (auto it = index_.find(name); it != index_.end()) {
      const std::size_t i = it->second;
      const auto& b = dg_.blocks[i];
      switch (b.type) {
        case BlockType::transfer_function: {
          const auto& r = real_.at(i);
          out.x.segment(offset_.at(i), r.A.rows()) = r.C;
          if (r.D != 0.0) out.add(block_input(i), r.D);
          break;
        }
        case BlockType::gain:
          out.add(block_input(i), b.gain);
          break;
        case BlockType::sum:
          out.add(block_input(i), 1.0);
          break;
        case BlockType::saturation:
          out.w(sat_index_.at(i)) = 1.0;
          break;
      }
    } else {
      std::string known = "beta, p, r, phi, psi, ay, delta_a_pilot, delta_r_pilot";
      for (const auto& b : dg_.blocks) known += ", " + b.id;
      stack_.pop_back();
      throw std::invalid_argument(
          fmt::format("unknown signal '{}' (known signals: {})", name, known));
    }
    stack_.pop_back();
    memo_.emplace(name, out);
    return out;
  }

  const StateSpace& af_;
  const BlockDiagram& dg_;
  Eigen::Index n_ = 0, m_ = 0;
  std::map<std::string, std::size_t> index_;
  std::map<std::size_t, SisoRealization> real_;
  std::map<std::size_t, Eigen::Index> offset_;
  std::map<std::size_t, Eigen::Index> sat_index_;
  std::map<std::string, Affine> memo_;
  std::vector<std::string> stack_;
};

}  // namespace

StateSpace ClosedLoopSystem::linear() const {
  StateSpace ss;
  ss.A = A;
  ss.B = B;
  ss.C = C;
  ss.D = D;
  for (std::size_t i = 0; i < saturations.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    ss.A += W.col(k) * saturations[i].input_state;
    ss.B += W.col(k) * saturations[i].input_pilot;
    ss.C += V.col(k) * saturations[i].input_state;
    ss.D += V.col(k) * saturations[i].input_pilot;
  }
  ss.states = states;
  ss.inputs = inputs;
  ss.outputs = outputs;
  return ss;
}

namespace {

// Bounds on the closed loop, saturations in their linear range or held. Case files bound
// derivatives and named parameters at 1e6 each, but not their products (N_dr * K_r * a servo
// gain) nor literal block gains: loops with a mode near 1.6e5 rad/s (a servo gain of 1e11 in
// the example yaw damper) or 4.5e6 rad/s (N_dr = -1e6 with K_r = 1e6) stalled the simulator
// at the rudder limiter, and matrix entries beyond about 1e100 overflow the characteristic
// polynomial. A mode of 1e4 rad/s (1.6 kHz) is far above any airframe, sensor or servo model
// (MC-135: below 100 rad/s) and ten times below the first stall seen.
constexpr double kMaxDynamicsEntry = 1e9;  // 1/s; checked first (no overflow in the modes)
constexpr double kMaxModeRadS = 1e4;

void check_magnitudes(const ClosedLoopSystem& s) {
  for (const auto* m : {&s.A, &s.B, &s.W, &s.C, &s.D, &s.V}) {
    if (!m->allFinite()) {
      throw std::invalid_argument(
          "the closed loop has non-finite entries: a gain, coefficient or derivative overflows "
          "when the loop is closed");
    }
  }
  const Eigen::MatrixXd linear = s.linear().A;
  for (const auto* m : {&s.A, &linear}) {
    Eigen::Index i = 0, j = 0;
    const double largest = m->cwiseAbs().maxCoeff(&i, &j);
    if (m->size() > 0 && largest > kMaxDynamicsEntry) {
      throw std::invalid_argument(fmt::format(
          "the closed loop's dynamics matrix has an entry of {:.3g} per second (d {}/dt from "
          "{}), beyond {:g}: a loop gain this large makes the system too stiff to simulate or "
          "analyse; reduce the gains or coefficients",
          largest, s.states[static_cast<std::size_t>(i)].name,
          s.states[static_cast<std::size_t>(j)].name, kMaxDynamicsEntry));
    }
  }
  for (const auto* m : {&s.A, &linear}) {
    if (m->size() == 0) continue;
    const Eigen::EigenSolver<Eigen::MatrixXd> solver(*m, /*computeEigenvectors=*/false);
    if (solver.info() != Eigen::Success) continue;  // the modal analysis reports it
    const double fastest = solver.eigenvalues().cwiseAbs().maxCoeff();
    if (fastest > kMaxModeRadS) {
      throw std::invalid_argument(fmt::format(
          "the closed loop has a mode at {:.3g} rad/s{}, beyond {:g} rad/s: a loop gain this "
          "large makes the system too stiff to simulate (the limiter would chatter); reduce the "
          "gains or coefficients",
          fastest, m == &s.A && s.has_saturation() ? " with its saturations held" : "",
          kMaxModeRadS));
    }
  }
}

}  // namespace

ClosedLoopSystem close_loop(const StateSpace& airframe, const BlockDiagram& diagram) {
  Assembler a(airframe, diagram);
  ClosedLoopSystem s = a.assemble();
  check_magnitudes(s);
  return s;
}

}  // namespace fqcheck
