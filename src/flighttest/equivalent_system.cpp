#include "fqcheck/flighttest/equivalent_system.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/FFT>
#include <unsupported/Eigen/MatrixFunctions>

#include "fqcheck/core/units.hpp"
#include "fqcheck/flighttest/conditioning.hpp"
#include "fqcheck/model/airframe.hpp"

namespace fqcheck::flighttest {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Full parameter vector (internal units: per rad, rad, rad/s):
//   [0, 13)  derivatives in equivalent_system_parameter_names() order
//   [13, 17) output biases beta, p, r, phi
//   [17, 21) initial state beta, p, r, phi
constexpr int kDerivatives = 13;
constexpr int kOutputs = 4;
constexpr int kFull = kDerivatives + 2 * kOutputs;
constexpr int kBias = kDerivatives;
constexpr int kInitial = kDerivatives + kOutputs;
enum D : int { Y_beta, Y_da, Y_dr, L_beta, L_p, L_r, L_da, L_dr, N_beta, N_p, N_r, N_da, N_dr };

const std::array<const char*, kOutputs> kStateNames = {"beta", "p", "r", "phi"};
const std::array<const char*, kOutputs> kStateUnitsCanonical = {"deg", "deg/s", "deg/s", "deg"};
const std::array<const char*, kOutputs> kStateUnitsInternal = {"rad", "rad/s", "rad/s", "rad"};

const char* derivative_unit(int i) {
  switch (i) {
    case Y_beta:
    case Y_da:
    case Y_dr:
      return "ft/s^2";
    case L_p:
    case L_r:
    case N_p:
    case N_r:
      return "1/s";
    default:
      return "1/s^2";
  }
}

// Typical magnitude of a parameter (finite-difference steps, step tolerance): internal units.
double typical(int i) {
  if (i < kDerivatives) return (i <= Y_dr) ? 1.0 : 1e-2;
  return 1e-3;  // rad, rad/s
}

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using Mat4 = Eigen::Matrix4d;
using Mat42 = Eigen::Matrix<double, 4, 2>;

PrimedDerivatives primed_from(const double* d) {
  using V = DerivativeVariable;
  PrimedDerivatives p;
  p.y(V::beta) = d[Y_beta];
  p.y(V::da) = d[Y_da];
  p.y(V::dr) = d[Y_dr];
  p.l(V::beta) = d[L_beta];
  p.l(V::p) = d[L_p];
  p.l(V::r) = d[L_r];
  p.l(V::da) = d[L_da];
  p.l(V::dr) = d[L_dr];
  p.n(V::beta) = d[N_beta];
  p.n(V::p) = d[N_p];
  p.n(V::r) = d[N_r];
  p.n(V::da) = d[N_da];
  p.n(V::dr) = d[N_dr];
  return p;
}

FlightCondition flight_condition(const PrimedDerivatives& d, const EquivalentSystemCondition& c) {
  FlightCondition fc;
  fc.id = "equivalent_system";
  fc.true_airspeed_ft_s = c.true_airspeed_ft_s;
  fc.gravity_ft_s2 = c.gravity_ft_s2;
  fc.axes = c.axes;
  fc.trim_alpha_deg = c.axes == DerivativeAxes::body ? c.trim_alpha_deg : 0.0;
  // The builder's theta0 is gamma0 (stability) or gamma0 + alpha0 (body).
  fc.flight_path_angle_deg = c.theta0_deg - fc.trim_alpha_deg;
  fc.derivatives = d;
  return fc;
}

// A, B of the 4-state model (top-left block of the airframe builder's 5-state model).
void continuous_model(const double* d, const EquivalentSystemCondition& c, Mat4& A, Mat42& B) {
  const StateSpace ss = airframe_state_space(flight_condition(primed_from(d), c));
  A = ss.A.topLeftCorner<4, 4>();
  B = ss.B.topRows<4>();
}

// Uniformly sampled record in internal units.
struct Record {
  std::size_t n = 0;
  double dt = 0.0;
  Mat z;  // 4 x n measured outputs (rad, rad/s)
  Mat u;  // 2 x n inputs (rad)
  std::array<bool, 2> input_present{};
  std::array<std::string, kOutputs> channel;
  std::array<double, 2> input_peak_to_peak_deg{};
};

bool all_finite(const std::vector<double>& v, std::size_t* bad) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      *bad = i;
      return false;
    }
  }
  return true;
}

// Reads and checks the trace; returns an empty string or what is wrong.
std::string read_record(const Trace& trace, const EquivalentSystemOptions& o, Record& rec) {
  const auto& t = trace.time();
  if (t.size() < std::max<std::size_t>(o.min_samples, 3)) {
    return fmt::format("the trace has {} samples; the fit needs at least {}", t.size(),
                       std::max<std::size_t>(o.min_samples, 3));
  }
  if (t.size() > o.max_samples) {
    return fmt::format("the trace has {} samples; more than max_samples = {}", t.size(),
                       o.max_samples);
  }
  std::size_t bad = 0;
  if (!all_finite(t, &bad)) return fmt::format("time sample {} is not finite", bad);
  const std::size_t n = t.size();
  const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  if (!(dt > 0.0) || !std::isfinite(dt)) return "the time base is not increasing";
  for (std::size_t i = 1; i < n; ++i) {
    const double d = t[i] - t[i - 1];
    if (!(std::abs(d - dt) <= o.max_relative_jitter * dt)) {
      return fmt::format(
          "the time base is not uniform: interval {:.6g} s at t = {:.6g} s against the mean "
          "{:.6g} s (allowed {:.3g} relative); resample first (flighttest::resample_uniform)",
          d, t[i - 1], dt, o.max_relative_jitter);
    }
  }
  rec.n = n;
  rec.dt = dt;
  rec.z.resize(kOutputs, static_cast<Eigen::Index>(n));
  rec.u = Mat::Zero(2, static_cast<Eigen::Index>(n));
  const std::array<const std::string*, kOutputs> names = {&o.beta_channel, &o.p_channel,
                                                          &o.r_channel, &o.phi_channel};
  for (int j = 0; j < kOutputs; ++j) {
    const std::string& name = *names[static_cast<std::size_t>(j)];
    rec.channel[static_cast<std::size_t>(j)] = name;
    if (!trace.has(name)) {
      return fmt::format("response channel '{}' is missing (the fit needs beta, p, r and phi)",
                         name);
    }
    std::vector<double> v;
    try {
      v = trace.values_in(name, kStateUnitsInternal[static_cast<std::size_t>(j)]);
    } catch (const std::exception& e) {
      return fmt::format("channel '{}': {}", name, e.what());
    }
    if (!all_finite(v, &bad)) {
      return fmt::format("channel '{}' is not finite at t = {:.6g} s", name, t[bad]);
    }
    rec.z.row(j) = Eigen::Map<const Eigen::RowVectorXd>(v.data(), static_cast<Eigen::Index>(n));
  }
  const std::array<const std::string*, 2> inputs = {&o.aileron_channel, &o.rudder_channel};
  for (int j = 0; j < 2; ++j) {
    const std::string& name = *inputs[static_cast<std::size_t>(j)];
    rec.input_present[static_cast<std::size_t>(j)] = trace.has(name);
    rec.input_peak_to_peak_deg[static_cast<std::size_t>(j)] = 0.0;
    if (!trace.has(name)) continue;
    std::vector<double> v;
    try {
      v = trace.values_in(name, "rad");
    } catch (const std::exception& e) {
      return fmt::format("channel '{}': {}", name, e.what());
    }
    if (!all_finite(v, &bad)) {
      return fmt::format("channel '{}' is not finite at t = {:.6g} s", name, t[bad]);
    }
    rec.u.row(j) = Eigen::Map<const Eigen::RowVectorXd>(v.data(), static_cast<Eigen::Index>(n));
    rec.input_peak_to_peak_deg[static_cast<std::size_t>(j)] =
        (rec.u.row(j).maxCoeff() - rec.u.row(j).minCoeff()) * deg_per_rad;
  }
  return {};
}

// Output-error problem: the simulation, the residuals and the sensitivities.
class Problem {
 public:
  Problem(const Record& rec, const EquivalentSystemCondition& cond, Vec full, std::vector<int> free)
      : rec_(rec), cond_(cond), full_(std::move(full)), free_(std::move(free)) {}

  int n_free() const { return static_cast<int>(free_.size()); }
  const std::vector<int>& free() const { return free_; }
  Vec full_with(const Vec& theta) const {
    Vec f = full_;
    for (int i = 0; i < n_free(); ++i) f(free_[static_cast<std::size_t>(i)]) = theta(i);
    return f;
  }
  Vec theta_of(const Vec& full) const {
    Vec th(n_free());
    for (int i = 0; i < n_free(); ++i) th(i) = full(free_[static_cast<std::size_t>(i)]);
    return th;
  }

  // Simulated outputs (4 x n); false when the simulation is not finite.
  bool simulate(const Vec& full, Mat& y) const {
    Mat4 A;
    Mat42 B;
    try {
      continuous_model(full.data(), cond_, A, B);
    } catch (const std::exception&) {
      return false;
    }
    if (!A.allFinite() || !B.allFinite()) return false;
    Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
    M.topLeftCorner<4, 4>() = A * rec_.dt;
    M.topRightCorner<4, 2>() = B * rec_.dt;
    const Eigen::Matrix<double, 6, 6> E = M.exp();
    const Mat4 Phi = E.topLeftCorner<4, 4>();
    const Mat42 Gam = E.topRightCorner<4, 2>();
    if (!Phi.allFinite() || !Gam.allFinite()) return false;
    const auto n = static_cast<Eigen::Index>(rec_.n);
    y.resize(kOutputs, n);
    Eigen::Vector4d x = full.segment<4>(kInitial);
    const Eigen::Vector4d b = full.segment<4>(kBias);
    for (Eigen::Index k = 0; k < n; ++k) {
      y.col(k) = x + b;
      x = Phi * x + Gam * rec_.u.col(k);
    }
    return y.allFinite() && x.allFinite();
  }

  // Weighted cost 1/2 sum w_j v_j^2 with v = z - y; +inf when the simulation fails.
  double cost(const Vec& full, const Eigen::Vector4d& w, Mat* v_out = nullptr) const {
    Mat y;
    if (!simulate(full, y)) return kInf;
    Mat v = rec_.z - y;
    double J = 0.0;
    for (int j = 0; j < kOutputs; ++j) J += 0.5 * w(j) * v.row(j).squaredNorm();
    if (v_out) *v_out = std::move(v);
    return std::isfinite(J) ? J : kInf;
  }

  // Sensitivities dy/dtheta, (4 n) x n_free, rows channel-major (channel j: rows j n ... ).
  bool sensitivities(const Vec& theta, double rel_step, Mat& S) const {
    const auto n = static_cast<Eigen::Index>(rec_.n);
    S.resize(kOutputs * n, n_free());
    Mat yp, ym;
    for (int i = 0; i < n_free(); ++i) {
      const int id = free_[static_cast<std::size_t>(i)];
      const double h = rel_step * std::max(std::abs(theta(i)), typical(id));
      Vec tp = theta, tm = theta;
      tp(i) += h;
      tm(i) -= h;
      if (!simulate(full_with(tp), yp) || !simulate(full_with(tm), ym)) return false;
      const double inv = 1.0 / (tp(i) - tm(i));
      for (int j = 0; j < kOutputs; ++j)
        S.col(i).segment(j * n, n) = (yp.row(j) - ym.row(j)).transpose() * inv;
    }
    return S.allFinite();
  }

 private:
  const Record& rec_;
  const EquivalentSystemCondition& cond_;
  Vec full_;
  std::vector<int> free_;
};

// Mode values [zeta_d, omega_nd, tau_R, lambda_S] of a derivative set (NaN when absent) and
// the eigenvalues; notes on the labelling when asked.
struct ModeValues {
  std::array<double, 4> v{kNaN, kNaN, kNaN, kNaN};
  std::vector<std::complex<double>> eigenvalues;
  std::vector<std::string> notes;
};

ModeValues mode_values(const double* d, const EquivalentSystemCondition& cond) {
  ModeValues out;
  Mat4 A;
  Mat42 B;
  try {
    continuous_model(d, cond, A, B);
  } catch (const std::exception&) {
    return out;
  }
  if (!A.allFinite()) return out;
  Eigen::EigenSolver<Mat4> es(A, true);
  if (es.info() != Eigen::Success) return out;
  const Eigen::Vector4cd lam = es.eigenvalues();
  const Eigen::Matrix4cd V = es.eigenvectors();
  for (int i = 0; i < 4; ++i) out.eigenvalues.push_back(lam(i));
  std::vector<int> pairs, reals;
  for (int i = 0; i < 4; ++i) {
    const double im = lam(i).imag();
    if (std::abs(im) > 1e-12 * std::max(1.0, std::abs(lam(i)))) {
      if (im > 0.0) pairs.push_back(i);
    } else {
      reals.push_back(i);
    }
  }
  int dr = -1;
  if (pairs.size() == 1) {
    dr = pairs[0];
  } else if (pairs.size() == 2) {
    // Roll and spiral coupled into a pair: the Dutch roll is the pair with the larger sideslip
    // relative to bank in its eigenvector (the coupled roll-spiral pair is bank-dominated).
    auto ratio = [&](int i) { return std::abs(V(0, i)) / std::max(std::abs(V(3, i)), 1e-300); };
    dr = ratio(pairs[0]) >= ratio(pairs[1]) ? pairs[0] : pairs[1];
    out.notes.push_back(
        "two oscillatory pairs: roll and spiral coupled (8785C 3.3.1.4); tau_R and the spiral "
        "root are not defined");
  }
  if (dr >= 0) {
    const double wn = std::abs(lam(dr));
    out.v[0] = -lam(dr).real() / wn;
    out.v[1] = wn;
  }
  if (reals.size() == 2) {
    const int a = reals[0], b = reals[1];
    const bool a_faster = std::abs(lam(a).real()) > std::abs(lam(b).real());
    const double roll = lam(a_faster ? a : b).real();
    const double spiral = lam(a_faster ? b : a).real();
    if (roll < 0.0) out.v[2] = -1.0 / roll;
    out.v[3] = spiral;
  } else if (reals.size() == 4) {
    out.notes.push_back("four real roots: no oscillatory Dutch roll");
    double fast = 0.0, slow = kInf;
    for (int i : reals) {
      const double s = lam(i).real();
      if (std::abs(s) > std::abs(fast)) fast = s;
      if (std::abs(s) < std::abs(slow)) slow = s;
    }
    if (fast < 0.0) out.v[2] = -1.0 / fast;
    out.v[3] = slow;
  }
  return out;
}

// Equation-error start (regression on low-passed signals and their derivatives).
struct StartResult {
  bool ok = false;
  std::string message;
  Vec full;
  double cutoff_hz = kNaN;
  bool filtered = false;
};

StartResult equation_error_start(const Record& rec, const EquivalentSystemCondition& cond,
                                 const EquivalentSystemOptions& o, const Vec& fixed_full,
                                 const std::array<bool, kDerivatives>& free_derivative) {
  StartResult out;
  out.full = fixed_full;
  const auto n = static_cast<Eigen::Index>(rec.n);
  const double nyquist = 0.5 / rec.dt;
  const double fc =
      o.start_filter_cutoff_hz > 0.0 ? o.start_filter_cutoff_hz : std::min(2.0, 0.35 * nyquist);
  out.cutoff_hz = fc;
  Mat zf = rec.z, uf = rec.u;
  bool filtered = true;
  auto filter_row = [&](Mat& mat, Eigen::Index j) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (Eigen::Index k = 0; k < n; ++k) v[static_cast<std::size_t>(k)] = mat(j, k);
    if (!lowpass_zero_phase(v, rec.dt, fc)) filtered = false;
    for (Eigen::Index k = 0; k < n; ++k) mat(j, k) = v[static_cast<std::size_t>(k)];
  };
  for (Eigen::Index j = 0; j < kOutputs; ++j) filter_row(zf, j);
  for (Eigen::Index j = 0; j < 2; ++j) filter_row(uf, j);
  out.filtered = filtered;
  // Central differences; rows away from the ends (filter edge effects).
  const Eigen::Index margin =
      std::max<Eigen::Index>(2, static_cast<Eigen::Index>(std::ceil(0.25 / rec.dt)));
  const Eigen::Index k0 = std::min(margin, n / 4), k1 = n - k0;
  const Eigen::Index m = k1 - k0;
  if (m < 10) {
    out.message = "too few samples for the equation-error start";
    return out;
  }
  Mat zd(kOutputs, m);
  for (Eigen::Index k = k0; k < k1; ++k)
    zd.col(k - k0) = (zf.col(k + 1) - zf.col(k - 1)) / (2.0 * rec.dt);
  const double U = cond.true_airspeed_ft_s;
  const double th = cond.theta0_deg / deg_per_rad;
  const double al = cond.axes == DerivativeAxes::body ? cond.trim_alpha_deg / deg_per_rad : 0.0;
  const double gU = cond.gravity_ft_s2 * std::cos(th) / U;

  // One regression: lhs = sum_c theta_c reg_c + intercept over the free columns; the held
  // columns are moved to the left-hand side.
  auto regress = [&](const Eigen::RowVectorXd& lhs_in, const std::vector<int>& ids,
                     const std::vector<Eigen::RowVectorXd>& regs, double scale) -> bool {
    Eigen::RowVectorXd lhs = lhs_in;
    std::vector<int> cols;
    for (std::size_t c = 0; c < ids.size(); ++c) {
      if (free_derivative[static_cast<std::size_t>(ids[c])]) {
        cols.push_back(static_cast<int>(c));
      } else {
        lhs -= fixed_full(ids[c]) / scale * regs[c];
      }
    }
    Mat X(m, static_cast<Eigen::Index>(cols.size()) + 1);
    for (std::size_t c = 0; c < cols.size(); ++c)
      X.col(static_cast<Eigen::Index>(c)) = regs[static_cast<std::size_t>(cols[c])].transpose();
    X.col(X.cols() - 1).setOnes();
    // Column scaling for the rank decision.
    Vec sc = X.colwise().norm().transpose();
    for (Eigen::Index c = 0; c < sc.size(); ++c) sc(c) = sc(c) > 0.0 ? sc(c) : 1.0;
    const Mat Xs = X * sc.cwiseInverse().asDiagonal();
    Eigen::CompleteOrthogonalDecomposition<Mat> cod(Xs);
    cod.setThreshold(1e-10);
    const Vec beta = sc.cwiseInverse().asDiagonal() * cod.solve(lhs.transpose());
    if (!beta.allFinite()) return false;
    for (std::size_t c = 0; c < cols.size(); ++c)
      out.full(ids[static_cast<std::size_t>(cols[c])]) = beta(static_cast<Eigen::Index>(c)) * scale;
    return true;
  };
  const auto seg = [&](const Mat& M, Eigen::Index j) -> Eigen::RowVectorXd {
    return M.row(j).segment(k0, m);
  };
  const Eigen::RowVectorXd beta = seg(zf, 0), p = seg(zf, 1), r = seg(zf, 2), phi = seg(zf, 3);
  const Eigen::RowVectorXd da = seg(uf, 0), dr = seg(uf, 1);
  const std::vector<Eigen::RowVectorXd> regs = {beta, p, r, da, dr};
  bool ok = regress(zd.row(1), {L_beta, L_p, L_r, L_da, L_dr}, regs, 1.0);
  ok = ok && regress(zd.row(2), {N_beta, N_p, N_r, N_da, N_dr}, regs, 1.0);
  Eigen::RowVectorXd kin = gU * phi;
  if (cond.axes == DerivativeAxes::body) {
    kin += std::sin(al) * p - std::cos(al) * r;
  } else {
    kin -= r;
  }
  ok = ok && regress(zd.row(0) - kin, {Y_beta, Y_da, Y_dr}, {beta, da, dr}, U);
  if (!ok) {
    out.message = "the equation-error regression has no finite solution";
    return out;
  }
  // Biases start at 0 (or held); the initial state at the first low-passed sample.
  for (int j = 0; j < kOutputs; ++j) {
    if (!std::isfinite(out.full(kInitial + j))) out.full(kInitial + j) = zf(j, 0);
    if (!std::isfinite(out.full(kBias + j))) out.full(kBias + j) = 0.0;
  }
  out.ok = true;
  return out;
}

std::string fmt_g(double v, int digits = 4) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:.{}g}", v, digits);
}

// Morelli & Klein's middle matrix sum_i sum_k G(i)^T Rvv(i - k) G(k), G(i) = R^-1 S(i) (4 x p),
// with the biased all-lag estimate Rvv_ab(l) = 1/n sum_m v_a(m) v_b(m + l). That Toeplitz
// matrix is (1/n) C_a^T C_b with C_a the (2n - 1) x n convolution matrix of v_a, so the sum is
// (1/n) Q^T Q with Q = sum_a v_a * G_a (full convolutions, column by column): positive
// semi-definite by construction, computed by FFT in O(p n log n).
Mat coloured_middle(const Mat& S, const Mat& v, const Eigen::Vector4d& w, Eigen::Index n) {
  const Eigen::Index p = S.cols();
  Eigen::Index L = 1;
  while (L < 2 * n - 1) L *= 2;
  const Eigen::Index nb = L / 2 + 1;
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<double> buf(static_cast<std::size_t>(L));
  std::vector<std::complex<double>> tmp(static_cast<std::size_t>(nb));
  Eigen::MatrixXcd Vf(nb, kOutputs), Qf = Eigen::MatrixXcd::Zero(nb, p);
  auto load = [&](auto&& column) {
    std::fill(buf.begin(), buf.end(), 0.0);
    for (Eigen::Index k = 0; k < n; ++k) buf[static_cast<std::size_t>(k)] = column(k);
    fft.fwd(tmp.data(), buf.data(), L);
  };
  for (int a = 0; a < kOutputs; ++a) {
    load([&](Eigen::Index k) { return v(a, k); });
    for (Eigen::Index f = 0; f < nb; ++f) Vf(f, a) = tmp[static_cast<std::size_t>(f)];
  }
  for (int a = 0; a < kOutputs; ++a) {
    for (Eigen::Index c = 0; c < p; ++c) {
      load([&](Eigen::Index k) { return S(a * n + k, c) * w(a); });
      for (Eigen::Index f = 0; f < nb; ++f) Qf(f, c) += Vf(f, a) * tmp[static_cast<std::size_t>(f)];
    }
  }
  Mat Q(2 * n - 1, p);
  for (Eigen::Index c = 0; c < p; ++c) {
    for (Eigen::Index f = 0; f < nb; ++f) tmp[static_cast<std::size_t>(f)] = Qf(f, c);
    fft.inv(buf.data(), tmp.data(), L);
    for (Eigen::Index q = 0; q < 2 * n - 1; ++q) Q(q, c) = buf[static_cast<std::size_t>(q)];
  }
  const Mat middle = Q.transpose() * Q / static_cast<double>(n);
  return 0.5 * (middle + middle.transpose());
}

}  // namespace

std::string_view termination_name(EquivalentSystemTermination t) {
  switch (t) {
    case EquivalentSystemTermination::convergence:
      return "convergence";
    case EquivalentSystemTermination::no_convergence:
      return "no_convergence";
    case EquivalentSystemTermination::failure:
      return "failure";
    case EquivalentSystemTermination::invalid_input:
      return "invalid_input";
  }
  return "unknown";
}

const std::vector<std::string>& equivalent_system_parameter_names() {
  static const std::vector<std::string> names = {"Y_beta", "Y_da", "Y_dr", "L_beta", "L_p",
                                                 "L_r",    "L_da", "L_dr", "N_beta", "N_p",
                                                 "N_r",    "N_da", "N_dr"};
  return names;
}

bool EquivalentSystemOptions::IsValid(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (max_noise_updates < 1) return fail("max_noise_updates must be >= 1");
  if (!positive(function_tolerance)) return fail("function_tolerance must be > 0 and finite");
  if (!positive(parameter_tolerance)) return fail("parameter_tolerance must be > 0 and finite");
  if (!positive(noise_tolerance)) return fail("noise_tolerance must be > 0 and finite");
  if (!positive(initial_lambda)) return fail("initial_lambda must be > 0 and finite");
  if (!(finite_difference_step > 0.0 && finite_difference_step < 0.1))
    return fail("finite_difference_step must be in (0, 0.1)");
  if (!(start_filter_cutoff_hz >= 0.0) || !std::isfinite(start_filter_cutoff_hz))
    return fail("start_filter_cutoff_hz must be >= 0 (0 = automatic)");
  if (!(min_input_excitation_deg >= 0.0) || !std::isfinite(min_input_excitation_deg))
    return fail("min_input_excitation_deg must be >= 0");
  if (!(max_relative_jitter >= 0.0 && max_relative_jitter < 0.5))
    return fail("max_relative_jitter must be in [0, 0.5)");
  if (min_samples > max_samples) return fail("min_samples must not exceed max_samples");
  if (!positive(max_condition_number)) return fail("max_condition_number must be > 0");
  if (!(min_r_squared <= 1.0) || std::isnan(min_r_squared))
    return fail("min_r_squared must be <= 1");
  if (!(min_dutch_roll_periods >= 0.0) || !(min_roll_mode_time_constants >= 0.0) ||
      !(max_dt_to_roll_mode_time_constant > 0.0) || !positive(max_mode_relative_standard_error))
    return fail("the record-length and mode-uncertainty limits must be positive");
  if (!(high_correlation > 0.0 && high_correlation <= 1.0))
    return fail("high_correlation must be in (0, 1]");
  const auto& names = equivalent_system_parameter_names();
  for (const auto& [name, value] : fixed_parameters) {
    if (std::find(names.begin(), names.end(), name) == names.end())
      return fail(fmt::format("fixed_parameters: unknown derivative '{}' (known: {})", name,
                              fmt::join(names, ", ")));
    if (!std::isfinite(value)) return fail(fmt::format("fixed_parameters: {} is not finite", name));
  }
  for (const std::string* c :
       {&beta_channel, &p_channel, &r_channel, &phi_channel, &aileron_channel, &rudder_channel}) {
    if (c->empty()) return fail("channel names must not be empty");
  }
  return true;
}

const EquivalentParameter* EquivalentSystemSummary::parameter(std::string_view name) const {
  for (const auto& p : parameters)
    if (p.name == name) return &p;
  return nullptr;
}

StateSpace equivalent_system_model(const PrimedDerivatives& derivatives,
                                   const EquivalentSystemCondition& condition) {
  PrimedDerivatives d = derivatives;
  using V = DerivativeVariable;
  for (V v : {V::p, V::r, V::betadot}) d.y(v) = 0.0;
  d.l(V::betadot) = 0.0;
  d.n(V::betadot) = 0.0;
  const StateSpace full = airframe_state_space(flight_condition(d, condition));
  StateSpace ss;
  ss.A = full.A.topLeftCorner(4, 4);
  ss.B = full.B.topRows(4);
  ss.C = Mat::Identity(4, 4);
  ss.D = Mat::Zero(4, 2);
  ss.states = {full.states.begin(), full.states.begin() + 4};
  ss.inputs = full.inputs;
  ss.outputs = ss.states;
  return ss;
}

EquivalentSystemSummary fit_equivalent_system(const Trace& trace,
                                              const EquivalentSystemCondition& condition,
                                              const EquivalentSystemOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  EquivalentSystemSummary sum;
  sum.condition = condition;
  auto finish = [&](EquivalentSystemTermination t, std::string message) {
    sum.termination = t;
    sum.message = std::move(message);
    sum.valid = t == EquivalentSystemTermination::convergence && sum.flags.empty();
    sum.total_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return sum;
  };

  std::string why;
  if (!o.IsValid(&why))
    return finish(EquivalentSystemTermination::invalid_input, "options: " + why);
  const double U = condition.true_airspeed_ft_s;
  if (!(U > 0.0) || !std::isfinite(U))
    return finish(EquivalentSystemTermination::invalid_input,
                  fmt::format("true airspeed must be positive and finite, got {}", U));
  if (!std::isfinite(condition.theta0_deg) || !(std::abs(condition.theta0_deg) < 89.0) ||
      !(condition.gravity_ft_s2 > 0.0) || !std::isfinite(condition.gravity_ft_s2) ||
      !std::isfinite(condition.trim_alpha_deg) || !(std::abs(condition.trim_alpha_deg) < 89.0))
    return finish(EquivalentSystemTermination::invalid_input,
                  "theta0 and alpha0 must be finite and within +-89 deg, g positive and finite");

  Record rec;
  why = read_record(trace, o, rec);
  if (!why.empty()) return finish(EquivalentSystemTermination::invalid_input, why);
  sum.samples = rec.n;
  sum.sample_interval_s = rec.dt;
  sum.record_length_s = rec.dt * static_cast<double>(rec.n - 1);
  const auto n = static_cast<Eigen::Index>(rec.n);

  // Which derivatives are estimated.
  const auto& names = equivalent_system_parameter_names();
  std::array<bool, kDerivatives> free_d{};
  std::array<std::string, kFull> held_note;
  Vec full = Vec::Constant(kFull, kNaN);
  for (int i = 0; i < kDerivatives; ++i) free_d[static_cast<std::size_t>(i)] = true;
  free_d[Y_da] = o.estimate_Y_da;
  if (!o.estimate_Y_da) held_note[Y_da] = "held (estimate_Y_da = false)";
  const bool aileron_excited = rec.input_peak_to_peak_deg[0] >= o.min_input_excitation_deg;
  const bool rudder_excited = rec.input_peak_to_peak_deg[1] >= o.min_input_excitation_deg;
  auto input_text = [&](int j) {
    const std::string& name = j == 0 ? o.aileron_channel : o.rudder_channel;
    if (!rec.input_present[static_cast<std::size_t>(j)])
      return fmt::format("no '{}' channel", name);
    return fmt::format("'{}' peak-to-peak {:.3g} deg < {:.3g} deg", name,
                       rec.input_peak_to_peak_deg[static_cast<std::size_t>(j)],
                       o.min_input_excitation_deg);
  };
  if (!aileron_excited) {
    for (int i : {Y_da, L_da, N_da}) {
      free_d[static_cast<std::size_t>(i)] = false;
      held_note[static_cast<std::size_t>(i)] = "not identifiable: no aileron excitation";
    }
    sum.flags.push_back(
        {"no_aileron_excitation",
         fmt::format("no aileron excitation ({}): roll-mode parameters unidentifiable; Y_da, "
                     "L_da, N_da held, L_beta, L_p, L_r rest on the rudder's coupling into roll",
                     input_text(0))});
  }
  if (!rudder_excited) {
    for (int i : {Y_dr, L_dr, N_dr}) {
      free_d[static_cast<std::size_t>(i)] = false;
      held_note[static_cast<std::size_t>(i)] = "not identifiable: no rudder excitation";
    }
    sum.flags.push_back(
        {"no_rudder_excitation",
         fmt::format("no rudder excitation ({}): Dutch-roll parameters unidentifiable; Y_dr, "
                     "L_dr, N_dr held, Y_beta, N_beta, N_r rest on the aileron's coupling into "
                     "the Dutch roll",
                     input_text(1))});
  }
  for (const auto& [name, value] : o.fixed_parameters) {
    const auto it = std::find(names.begin(), names.end(), name);
    const auto i = static_cast<std::size_t>(it - names.begin());
    free_d[i] = false;
    full(static_cast<Eigen::Index>(i)) = value;
    held_note[i] = fmt::format("held at {} (fixed_parameters)", fmt_g(value, 6));
  }
  for (int i = 0; i < kDerivatives; ++i)
    if (!free_d[static_cast<std::size_t>(i)] && std::isnan(full(i))) full(i) = 0.0;
  std::vector<int> free;
  for (int i = 0; i < kDerivatives; ++i)
    if (free_d[static_cast<std::size_t>(i)]) free.push_back(i);
  for (int j = 0; j < kOutputs; ++j) {
    if (o.estimate_output_biases) {
      free.push_back(kBias + j);
    } else {
      full(kBias + j) = 0.0;
      held_note[static_cast<std::size_t>(kBias + j)] = "held at 0 (estimate_output_biases = false)";
    }
  }
  for (int j = 0; j < kOutputs; ++j) {
    if (o.estimate_initial_state) {
      free.push_back(kInitial + j);
    } else {
      held_note[static_cast<std::size_t>(kInitial + j)] =
          "held at the first low-passed sample (estimate_initial_state = false)";
    }
  }

  // Start.
  const StartResult start = equation_error_start(rec, condition, o, full, free_d);
  if (!start.ok) return finish(EquivalentSystemTermination::failure, start.message);
  if (!start.filtered)
    sum.notes.push_back(fmt::format(
        "equation-error start: signals not low-passed (cutoff {:.3g} Hz >= 0.4 x Nyquist)",
        start.cutoff_hz));
  const Vec full_start = start.full;
  Problem prob(rec, condition, full_start, free);
  Vec theta = prob.theta_of(full_start);
  const int nf = prob.n_free();

  // Noise covariance estimate (diagonal), floored so that a noise-free record keeps finite
  // weights: sigma_j >= 1e-9 x the channel's RMS about its mean (and 1e-15).
  Eigen::Vector4d floor2;
  for (int j = 0; j < kOutputs; ++j) {
    const double mean = rec.z.row(j).mean();
    const double rms = std::sqrt((rec.z.row(j).array() - mean).square().mean());
    floor2(j) = std::pow(std::max(1e-9 * rms, 1e-15), 2);
  }
  auto noise_of = [&](const Mat& v) {
    Eigen::Vector4d s2;
    for (int j = 0; j < kOutputs; ++j)
      s2(j) = std::max(v.row(j).squaredNorm() / static_cast<double>(n), floor2(j));
    return s2;
  };
  Mat v;
  Eigen::Vector4d ones = Eigen::Vector4d::Ones();
  if (!std::isfinite(prob.cost(full_start, ones, &v)))
    return finish(EquivalentSystemTermination::failure,
                  "the equation-error start gives a non-finite simulation");
  Eigen::Vector4d sigma2 = noise_of(v);
  Eigen::Vector4d w = sigma2.cwiseInverse();
  double J = prob.cost(full_start, w, &v);
  sum.initial_cost = J;

  double lambda = o.initial_lambda;
  int iteration = 0;
  bool converged = false;
  bool hit_limit = false;
  std::string end_message;
  Mat S;
  for (int update = 0; update < o.max_noise_updates && !hit_limit; ++update) {
    sum.noise_updates = update + 1;
    double last_rel_step = kInf;
    for (;;) {
      if (iteration >= o.max_iterations) {
        hit_limit = true;
        end_message = fmt::format("max_iterations = {} reached", o.max_iterations);
        break;
      }
      if (!prob.sensitivities(theta, o.finite_difference_step, S))
        return finish(EquivalentSystemTermination::failure,
                      "non-finite output sensitivities (the model diverges near the estimate)");
      Mat SW = S;
      Vec vv(kOutputs * n);
      for (int j = 0; j < kOutputs; ++j) {
        SW.middleRows(j * n, n) *= w(j);
        vv.segment(j * n, n) = v.row(j).transpose();
      }
      const Mat M = S.transpose() * SW;
      const Vec g = SW.transpose() * vv;
      Vec Dg = M.diagonal();
      const double dmax = Dg.maxCoeff();
      for (Eigen::Index i = 0; i < nf; ++i) Dg(i) = std::max(Dg(i), 1e-12 * dmax);
      bool accepted = false;
      double J_new = J;
      Vec step;
      Mat v_new;
      while (lambda <= 1e16) {
        Mat Ml = M;
        Ml.diagonal() += lambda * Dg;
        step = Ml.ldlt().solve(g);
        ++iteration;
        EquivalentSystemIteration it;
        it.iteration = iteration;
        it.noise_update = update + 1;
        it.lambda = lambda;
        double rel = 0.0;
        for (Eigen::Index i = 0; i < nf; ++i)
          rel = std::max(rel, std::abs(step(i)) / (std::abs(theta(i)) +
                                                   typical(free[static_cast<std::size_t>(i)])));
        it.max_relative_step = rel;
        last_rel_step = rel;
        if (step.allFinite())
          J_new = prob.cost(prob.full_with(theta + step), w, &v_new);
        else
          J_new = kInf;
        it.cost = std::isfinite(J_new) ? J_new : J;
        if (std::isfinite(J_new) && J_new <= J) {
          it.step_accepted = true;
          sum.iterations.push_back(it);
          accepted = true;
          lambda = std::max(lambda / 10.0, 1e-15);
          break;
        }
        sum.iterations.push_back(it);
        lambda *= 10.0;
        if (iteration >= o.max_iterations) break;
        if (rel < o.parameter_tolerance) break;  // the step is negligible: at the minimum
      }
      if (!accepted) {
        // No descent along any damped step: the current point is a minimum to working
        // precision (or the step was negligible).
        lambda = o.initial_lambda;
        break;
      }
      const double decrease = (J - J_new) / std::max(J, 1e-300);
      theta += step;
      J = J_new;
      v = std::move(v_new);
      if (decrease < o.function_tolerance || last_rel_step < o.parameter_tolerance) break;
    }
    if (hit_limit) break;
    // Relaxation: re-estimate R from the residuals.
    const Eigen::Vector4d s2 = noise_of(v);
    double change = 0.0;
    for (int j = 0; j < kOutputs; ++j)
      change = std::max(change, std::abs(s2(j) - sigma2(j)) / sigma2(j));
    sigma2 = s2;
    w = sigma2.cwiseInverse();
    J = prob.cost(prob.full_with(theta), w, &v);
    if (change < o.noise_tolerance) {
      converged = true;
      end_message = fmt::format(
          "converged: noise estimate changed {:.2g} (< {:.2g}) after {} noise updates, last "
          "relative step {:.2g}",
          change, o.noise_tolerance, update + 1, last_rel_step);
      break;
    }
  }
  if (!converged && !hit_limit)
    end_message = fmt::format("max_noise_updates = {} reached", o.max_noise_updates);
  sum.final_cost = J;

  // Estimates and the information matrix at the solution (final R).
  const Vec full_hat = prob.full_with(theta);
  if (!prob.sensitivities(theta, o.finite_difference_step, S))
    return finish(EquivalentSystemTermination::failure,
                  "non-finite output sensitivities at the solution");
  Mat SW = S;
  for (int j = 0; j < kOutputs; ++j) SW.middleRows(j * n, n) *= w(j);
  const Mat M = S.transpose() * SW;
  // Correlation-normalised information matrix: its condition number and inverse.
  Vec dsc = M.diagonal().cwiseSqrt();
  for (Eigen::Index i = 0; i < nf; ++i) dsc(i) = dsc(i) > 0.0 ? dsc(i) : 1.0;
  const Mat Mn = dsc.cwiseInverse().asDiagonal() * M * dsc.cwiseInverse().asDiagonal();
  Eigen::SelfAdjointEigenSolver<Mat> es(Mn);
  const Vec ev = es.eigenvalues();
  sum.condition_number = ev.maxCoeff() / std::max(ev.minCoeff(), 0.0);
  // Pseudo-inverse: directions with an eigenvalue below 1e-9 of the largest carry no
  // information the record can give (the finite-difference sensitivities are good to about
  // 1e-10 relative, so a truly singular direction shows up there). A parameter with a share
  // above 1e-4 in such a direction has no bound (+inf); the others are bounded in the
  // identifiable subspace.
  Mat Minv_n = Mat::Zero(nf, nf);
  const double null_floor = ev.maxCoeff() * 1e-9;
  Vec null_share = Vec::Zero(nf);
  std::vector<Vec> null_dirs;  // in parameter units (D^-1 q)
  for (Eigen::Index i = 0; i < nf; ++i) {
    const Vec q = es.eigenvectors().col(i);
    if (ev(i) > null_floor) {
      Minv_n += (q * q.transpose()) / ev(i);
    } else {
      null_share += q.cwiseAbs2();
      null_dirs.push_back(dsc.cwiseInverse().asDiagonal() * q);
    }
  }
  std::vector<bool> singular(static_cast<std::size_t>(nf), false);
  for (Eigen::Index i = 0; i < nf; ++i)
    singular[static_cast<std::size_t>(i)] = null_share(i) > 1e-4;
  const Mat cov_pinv = dsc.cwiseInverse().asDiagonal() * Minv_n * dsc.cwiseInverse().asDiagonal();
  auto with_singular = [&](Mat c) {
    for (Eigen::Index i = 0; i < nf; ++i) {
      if (!singular[static_cast<std::size_t>(i)]) continue;
      c.row(i).setConstant(kNaN);
      c.col(i).setConstant(kNaN);
      c(i, i) = kInf;
    }
    return c;
  };
  Mat cov = with_singular(cov_pinv);
  sum.covariance = cov;
  Mat cov_c, cov_c_pinv;
  if (o.coloured_residual_correction) {
    const Mat mid = coloured_middle(S, v, w, n);
    cov_c_pinv = cov_pinv * mid * cov_pinv;
    cov_c = with_singular(cov_c_pinv);
    sum.covariance_coloured = cov_c;
  }
  if (!null_dirs.empty())
    sum.notes.push_back(fmt::format(
        "the information matrix is singular in {} direction(s): the parameters in them have no "
        "bound",
        null_dirs.size()));

  // Parameters.
  std::vector<int> free_pos(kFull, -1);
  for (int i = 0; i < nf; ++i)
    free_pos[static_cast<std::size_t>(free[static_cast<std::size_t>(i)])] = i;
  for (int id = 0; id < kFull; ++id) {
    EquivalentParameter p;
    double scale = 1.0;
    if (id < kDerivatives) {
      p.kind = EquivalentParameterKind::derivative;
      p.name = names[static_cast<std::size_t>(id)];
      p.unit = derivative_unit(id);
    } else {
      const int j = id < kInitial ? id - kBias : id - kInitial;
      p.kind = id < kInitial ? EquivalentParameterKind::output_bias
                             : EquivalentParameterKind::initial_state;
      p.name = id < kInitial ? fmt::format("bias_{}", kStateNames[static_cast<std::size_t>(j)])
                             : fmt::format("{}_0", kStateNames[static_cast<std::size_t>(j)]);
      p.unit = kStateUnitsCanonical[static_cast<std::size_t>(j)];
      scale = deg_per_rad;
    }
    p.value = full_hat(id) * scale;
    p.start_value = full_start(id) * scale;
    const int k = free_pos[static_cast<std::size_t>(id)];
    p.estimated = k >= 0;
    p.note = held_note[static_cast<std::size_t>(id)];
    if (p.estimated) {
      const double var = cov(k, k);
      p.standard_error = var >= 0.0 && std::isfinite(var) ? std::sqrt(var) * scale : kInf;
      if (cov_c.size() > 0) {
        const double vc = cov_c(k, k);
        p.standard_error_coloured = vc >= 0.0 && std::isfinite(vc) ? std::sqrt(vc) * scale : kInf;
      }
      p.identifiable = std::isfinite(p.standard_error);
      if (!p.identifiable) p.note = "no information in the record (singular direction)";
      const bool dr_param = id == Y_beta || id == N_beta || id == N_r;
      const bool roll_param = id == L_beta || id == L_p || id == L_r;
      if (!rudder_excited && dr_param) {
        p.identifiable = false;
        p.note = "not identifiable: no rudder excitation (rests on the aileron's coupling)";
      }
      if (!aileron_excited && roll_param) {
        p.identifiable = false;
        p.note = "not identifiable: no aileron excitation (rests on the rudder's coupling)";
      }
      if (p.identifiable && std::abs(p.value) < 2.0 * p.standard_error)
        p.note = "not significantly different from 0 (|value| < 2 sigma)";
    }
    sum.parameters.push_back(std::move(p));
  }
  sum.derivatives = primed_from(full_hat.data());
  sum.model = equivalent_system_model(sum.derivatives, condition);

  // Correlations.
  for (int a = 0; a < nf; ++a) {
    for (int b = a + 1; b < nf; ++b) {
      const double rho = cov(a, b) / std::sqrt(cov(a, a) * cov(b, b));
      if (std::isfinite(rho) && std::abs(rho) >= o.high_correlation) {
        sum.notes.push_back(fmt::format(
            "estimates {} and {} are correlated: {:.4f}",
            sum.parameters[static_cast<std::size_t>(free[static_cast<std::size_t>(a)])].name,
            sum.parameters[static_cast<std::size_t>(free[static_cast<std::size_t>(b)])].name, rho));
      }
    }
  }
  for (int i = 0; i < kDerivatives; ++i)
    if (!free_d[static_cast<std::size_t>(i)] && !held_note[static_cast<std::size_t>(i)].empty())
      sum.notes.push_back(fmt::format("{} {}", names[static_cast<std::size_t>(i)],
                                      held_note[static_cast<std::size_t>(i)]));

  // Channels.
  for (int j = 0; j < kOutputs; ++j) {
    EquivalentChannelFit c;
    c.channel = rec.channel[static_cast<std::size_t>(j)];
    c.unit = kStateUnitsCanonical[static_cast<std::size_t>(j)];
    const double ss_res = v.row(j).squaredNorm();
    const double mean = rec.z.row(j).mean();
    const double ss_tot = (rec.z.row(j).array() - mean).square().sum();
    c.residual_rms = std::sqrt(ss_res / static_cast<double>(n)) * deg_per_rad;
    c.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : kNaN;
    c.noise_sigma = std::sqrt(sigma2(j)) * deg_per_rad;
    const double vm = v.row(j).mean();
    const Eigen::RowVectorXd vc = v.row(j).array() - vm;
    const double den = vc.squaredNorm();
    c.residual_autocorrelation_lag1 = den > 0.0 ? vc.head(n - 1).dot(vc.tail(n - 1)) / den : kNaN;
    if (!(c.r_squared >= o.min_r_squared))
      sum.flags.push_back({"poor_fit", fmt::format("{}: R^2 = {:.3f} < {:.3f}", c.channel,
                                                   c.r_squared, o.min_r_squared)});
    sum.channels.push_back(c);
  }

  // Modes and their uncertainties.
  const ModeValues mv = mode_values(full_hat.data(), condition);
  sum.modes.eigenvalues = mv.eigenvalues;
  for (const auto& note : mv.notes) sum.notes.push_back(note);
  std::vector<int> dpos;  // free derivative positions in theta
  for (int i = 0; i < nf; ++i)
    if (free[static_cast<std::size_t>(i)] < kDerivatives) dpos.push_back(i);
  const auto nd = static_cast<Eigen::Index>(dpos.size());
  Mat Jm = Mat::Constant(4, nd, kNaN);
  for (Eigen::Index c = 0; c < nd; ++c) {
    const int k = dpos[static_cast<std::size_t>(c)];
    const int id = free[static_cast<std::size_t>(k)];
    const double h = o.finite_difference_step * std::max(std::abs(full_hat(id)), typical(id));
    Vec fp = full_hat, fm = full_hat;
    fp(id) += h;
    fm(id) -= h;
    const ModeValues mp = mode_values(fp.data(), condition), mm = mode_values(fm.data(), condition);
    for (int q = 0; q < 4; ++q)
      Jm(q, c) = (mp.v[static_cast<std::size_t>(q)] - mm.v[static_cast<std::size_t>(q)]) /
                 (fp(id) - fm(id));
  }
  auto sub = [&](const Mat& C) {
    Mat out(nd, nd);
    for (Eigen::Index a = 0; a < nd; ++a)
      for (Eigen::Index b = 0; b < nd; ++b)
        out(a, b) = C(dpos[static_cast<std::size_t>(a)], dpos[static_cast<std::size_t>(b)]);
    return out;
  };
  const Mat cov_m = Jm * sub(cov_pinv) * Jm.transpose();
  Mat cov_mc;
  if (cov_c_pinv.size() > 0) cov_mc = Jm * sub(cov_c_pinv) * Jm.transpose();
  // A mode that moves along a singular direction has no bound.
  std::array<bool, 4> mode_singular{};
  for (const Vec& dir : null_dirs) {
    Vec dd(nd);
    for (Eigen::Index c = 0; c < nd; ++c) dd(c) = dir(dpos[static_cast<std::size_t>(c)]);
    for (int q = 0; q < 4; ++q) {
      const double along = std::abs(Jm.row(q).dot(dd));
      const double scale = Jm.row(q).norm() * dd.norm();
      if (!(along <= 1e-6 * scale)) mode_singular[static_cast<std::size_t>(q)] = true;
    }
  }
  std::array<ModeEstimate*, 4> me = {&sum.modes.dutch_roll_damping_ratio,
                                     &sum.modes.dutch_roll_natural_frequency,
                                     &sum.modes.roll_mode_time_constant, &sum.modes.spiral_root};
  for (int q = 0; q < 4; ++q) {
    ModeEstimate& e = *me[static_cast<std::size_t>(q)];
    e.value = mv.v[static_cast<std::size_t>(q)];
    e.present = std::isfinite(e.value);
    if (!e.present) continue;
    e.standard_error = cov_m(q, q) >= 0.0 ? std::sqrt(cov_m(q, q)) : kNaN;
    if (cov_mc.size() > 0)
      e.standard_error_coloured = cov_mc(q, q) >= 0.0 ? std::sqrt(cov_mc(q, q)) : kNaN;
    if (mode_singular[static_cast<std::size_t>(q)]) {
      e.standard_error = kInf;
      if (cov_mc.size() > 0) e.standard_error_coloured = kInf;
      e.note = "depends on a direction the record gives no information on";
    }
    e.identifiable = std::isfinite(e.standard_error);
  }
  auto worst_se = [](const ModeEstimate& e) {
    return std::isfinite(e.standard_error_coloured)
               ? std::max(e.standard_error, e.standard_error_coloured)
               : e.standard_error;
  };
  const double T = sum.record_length_s;
  // Dutch roll.
  {
    ModeEstimate& z = sum.modes.dutch_roll_damping_ratio;
    ModeEstimate& wn = sum.modes.dutch_roll_natural_frequency;
    auto both = [&](const std::string& note) {
      for (ModeEstimate* e : {&z, &wn}) {
        e->identifiable = false;
        if (e->note.empty()) e->note = note;
      }
    };
    if (!z.present) {
      sum.flags.push_back({"no_dutch_roll", "the fitted model has no oscillatory Dutch roll"});
    } else {
      if (!rudder_excited) both("no rudder excitation: Dutch-roll parameters unidentifiable");
      const double zc = std::clamp(z.value, -0.999999, 0.999999);
      const double period = 2.0 * pi / (wn.value * std::sqrt(1.0 - zc * zc));
      if (T < o.min_dutch_roll_periods * period) {
        const std::string r = fmt::format(
            "record ({:.3g} s) shorter than {:.3g} Dutch-roll periods "
            "({:.3g} s each)",
            T, o.min_dutch_roll_periods, period);
        sum.flags.push_back({"record_too_short", r});
        both(r);
      }
      for (ModeEstimate* e : {&z, &wn}) {
        const double rel = worst_se(*e) / std::abs(e->value);
        if (!(rel <= o.max_mode_relative_standard_error)) {
          const std::string r =
              fmt::format("{} poorly determined: standard error {} % of the value (> {:.3g} %)",
                          e == &z ? "zeta_d" : "omega_nd", fmt_g(100.0 * rel, 2),
                          100.0 * o.max_mode_relative_standard_error);
          sum.flags.push_back({"mode_poorly_determined", r});
          e->identifiable = false;
          if (e->note.empty()) e->note = r;
        }
      }
    }
  }
  // Roll mode.
  {
    ModeEstimate& tr = sum.modes.roll_mode_time_constant;
    if (!tr.present) {
      sum.flags.push_back({"no_real_roots", "the fitted model has no stable real roll root"});
    } else {
      auto mark = [&](const std::string& code, const std::string& r) {
        sum.flags.push_back({code, r});
        tr.identifiable = false;
        if (tr.note.empty()) tr.note = r;
      };
      if (!aileron_excited) {
        tr.identifiable = false;
        tr.note = "no aileron excitation: roll-mode parameters unidentifiable";
      }
      if (T < o.min_roll_mode_time_constants * tr.value)
        mark(
            "record_too_short",
            fmt::format("record ({:.3g} s) shorter than {:.3g} roll-mode time constants ({:.3g} s)",
                        T, o.min_roll_mode_time_constants, tr.value));
      if (rec.dt > o.max_dt_to_roll_mode_time_constant * tr.value)
        mark("coarse_sampling",
             fmt::format("sampling interval {:.3g} s coarser than {:.3g} x tau_R ({:.3g} s)",
                         rec.dt, o.max_dt_to_roll_mode_time_constant, tr.value));
      const double rel = worst_se(tr) / std::abs(tr.value);
      if (!(rel <= o.max_mode_relative_standard_error))
        mark("mode_poorly_determined",
             fmt::format("tau_R poorly determined: standard error {} % of the value (> {:.3g} %)",
                         fmt_g(100.0 * rel, 2), 100.0 * o.max_mode_relative_standard_error));
    }
  }
  // Spiral: informative only (a maneuver window rarely spans its time constant).
  {
    ModeEstimate& s = sum.modes.spiral_root;
    if (s.present) {
      const double se = worst_se(s);
      if (!(std::abs(s.value) > 2.0 * se)) {
        s.identifiable = false;
        s.note = fmt::format(
            "spiral root not determined by this record: {:.3g} +- {:.2g} 1/s (2 sigma includes 0; "
            "record {:.3g} s against a time constant of {:.3g} s)",
            s.value, 2.0 * se, T, 1.0 / std::abs(s.value));
      }
      if (!s.note.empty()) sum.notes.push_back(s.note);
    }
  }
  if (!(sum.condition_number <= o.max_condition_number))
    sum.flags.push_back({"ill_conditioned",
                         fmt::format("information matrix ill-conditioned: cond = {:.3g} (> {:.3g})",
                                     sum.condition_number, o.max_condition_number)});
  if (!converged) sum.flags.push_back({"not_converged", end_message});
  if (!converged && iteration == 0)
    return finish(EquivalentSystemTermination::failure, end_message);
  return finish(converged ? EquivalentSystemTermination::convergence
                          : EquivalentSystemTermination::no_convergence,
                end_message);
}

namespace {
std::string mode_line(const char* label, const ModeEstimate& e, const char* unit) {
  if (!e.present) return fmt::format("{} absent", label);
  std::string s = fmt::format("{} {} +- {}", label, fmt_g(e.value), fmt_g(e.standard_error, 2));
  if (std::isfinite(e.standard_error_coloured))
    s += fmt::format(" (coloured {})", fmt_g(e.standard_error_coloured, 2));
  if (*unit) s += fmt::format(" {}", unit);
  if (!e.identifiable) s += " [not identifiable]";
  return s;
}
}  // namespace

std::string EquivalentSystemSummary::BriefReport() const {
  std::string s =
      fmt::format("Equivalent-system fit: {}, {} iterations, {} noise updates, cost {} -> {}",
                  termination_name(termination), iterations.size(), noise_updates,
                  fmt_g(initial_cost, 6), fmt_g(final_cost, 6));
  if (termination == EquivalentSystemTermination::invalid_input) return s + ": " + message;
  s += fmt::format("; {}; {}; {}; {}; {}", mode_line("zeta_d", modes.dutch_roll_damping_ratio, ""),
                   mode_line("omega_nd", modes.dutch_roll_natural_frequency, "rad/s"),
                   mode_line("tau_R", modes.roll_mode_time_constant, "s"),
                   mode_line("lambda_S", modes.spiral_root, "1/s"),
                   valid ? "valid" : fmt::format("NOT VALID ({} flags)", flags.size()));
  return s;
}

std::string EquivalentSystemSummary::FullReport() const {
  std::string s = BriefReport() + "\n\n";
  s += fmt::format("Termination: {} ({})\n", termination_name(termination), message);
  s += fmt::format("Record: {} samples, dt {} s, {} s; U0 {} ft/s, theta0 {} deg, {} axes\n",
                   samples, fmt_g(sample_interval_s), fmt_g(record_length_s),
                   fmt_g(condition.true_airspeed_ft_s), fmt_g(condition.theta0_deg),
                   condition.axes == DerivativeAxes::body ? "body" : "stability");
  s += fmt::format("Information matrix condition number (normalised): {}\n",
                   fmt_g(condition_number, 3));
  s += fmt::format("Time: {:.3f} s\n\n", total_time_s);
  s += fmt::format("{:<10} {:>13} {:>11} {:>11} {:>13}  {:<7} {}\n", "parameter", "value",
                   "CR sigma", "coloured", "start", "unit", "note");
  for (const auto& p : parameters) {
    s +=
        fmt::format("{:<10} {:>13} {:>11} {:>11} {:>13}  {:<7} {}{}\n", p.name, fmt_g(p.value, 6),
                    p.estimated ? fmt_g(p.standard_error, 3) : "held",
                    p.estimated ? fmt_g(p.standard_error_coloured, 3) : "", fmt_g(p.start_value, 6),
                    p.unit, p.estimated && !p.identifiable ? "[not identifiable] " : "", p.note);
  }
  s += "\nModes:\n";
  s += "  " + mode_line("zeta_d", modes.dutch_roll_damping_ratio, "") + "\n";
  s += "  " + mode_line("omega_nd", modes.dutch_roll_natural_frequency, "rad/s") + "\n";
  s += "  " + mode_line("tau_R", modes.roll_mode_time_constant, "s") + "\n";
  s += "  " + mode_line("lambda_S", modes.spiral_root, "1/s") + "\n";
  s += "  eigenvalues:";
  for (const auto& l : modes.eigenvalues)
    s += fmt::format(" {}{:+.4g}j", fmt_g(l.real()), l.imag());
  s += "\n\nChannels:\n";
  s += fmt::format("  {:<8} {:>12} {:>9} {:>12} {:>9}  unit\n", "channel", "residual RMS", "R^2",
                   "noise sigma", "rho(1)");
  for (const auto& c : channels)
    s += fmt::format("  {:<8} {:>12} {:>9.5f} {:>12} {:>9.3f}  {}\n", c.channel,
                     fmt_g(c.residual_rms, 3), c.r_squared, fmt_g(c.noise_sigma, 3),
                     c.residual_autocorrelation_lag1, c.unit);
  s += "\nValidity: ";
  s += valid ? "valid\n" : "NOT VALID\n";
  for (const auto& f : flags) s += fmt::format("  [{}] {}\n", f.code, f.reason);
  if (!notes.empty()) {
    s += "Notes:\n";
    for (const auto& n : notes) s += fmt::format("  {}\n", n);
  }
  return s;
}

}  // namespace fqcheck::flighttest
