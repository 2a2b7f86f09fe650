#include "fqcheck/modal/modal_analysis.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "balance.hpp"
#include "fqcheck/core/error.hpp"

namespace fqcheck::modal {
namespace {

void require_valid_system(const StateSpace& system) {
  const Eigen::MatrixXd& A = system.A;
  if (A.rows() == 0 || A.cols() == 0)
    throw std::invalid_argument("analyze_modes: empty state matrix A");
  if (A.rows() != A.cols())
    throw std::invalid_argument("analyze_modes: state matrix A is not square");
  if (!A.allFinite()) throw std::invalid_argument("analyze_modes: non-finite entry in A");
  if (static_cast<Eigen::Index>(system.states.size()) != A.rows()) {
    throw std::invalid_argument("analyze_modes: number of state names differs from the size of A");
  }
}

constexpr std::array<std::string_view, 5> airframe_state_names{"beta", "p", "r", "phi", "psi"};

bool is_airframe_state(std::string_view name) {
  return std::find(airframe_state_names.begin(), airframe_state_names.end(), name) !=
         airframe_state_names.end();
}

double participation_of(const Mode& mode, const StateSpace& system, std::string_view name) {
  const auto index = system.state_index(name);
  return index ? mode.participation[static_cast<std::size_t>(*index)] : 0.0;
}

void fill_mode_numbers(Mode& mode, std::complex<double> lambda, double zero_threshold) {
  mode.real_part_per_s = lambda.real();
  mode.imaginary_part_rad_s = std::abs(lambda.imag());
  mode.oscillatory = lambda.imag() != 0.0;
  mode.natural_frequency_rad_s = std::abs(lambda);
  mode.damped_frequency_rad_s = std::abs(lambda.imag());
  if (mode.natural_frequency_rad_s > zero_threshold) {
    mode.damping_ratio = -lambda.real() / mode.natural_frequency_rad_s;
  }
  if (mode.oscillatory) mode.period_s = 2.0 * std::numbers::pi / mode.damped_frequency_rad_s;
  if (lambda.real() != 0.0 && std::abs(lambda.real()) > zero_threshold) {
    mode.time_constant_s = 1.0 / std::abs(lambda.real());
    if (lambda.real() < 0.0) {
      mode.time_to_half_s = std::numbers::ln2 / -lambda.real();
    } else {
      mode.time_to_double_s = std::numbers::ln2 / lambda.real();
    }
  }
}

}  // namespace

std::string_view mode_kind_name(ModeKind kind) {
  switch (kind) {
    case ModeKind::dutch_roll:
      return "dutch_roll";
    case ModeKind::coupled_oscillatory:
      return "coupled_oscillatory";
    case ModeKind::roll:
      return "roll";
    case ModeKind::spiral:
      return "spiral";
    case ModeKind::heading:
      return "heading";
    case ModeKind::augmentation_real:
      return "augmentation_real";
    case ModeKind::augmentation_oscillatory:
      return "augmentation_oscillatory";
    case ModeKind::unidentified:
      return "unidentified";
  }
  return "unidentified";
}

ModalAnalysis analyze_modes(const StateSpace& system, const ModeIdentificationOptions& options) {
  require_valid_system(system);
  const Eigen::MatrixXd& A = system.A;
  const Eigen::Index n = A.rows();
  // Zero test per eigenvalue, from its own conditioning: a computed eigenvalue carries an
  // error of about eps ||A|| kappa_i (kappa_i = ||v_i|| ||w_i|| / |w_i^H v_i|, the
  // eigenvalue condition number; Wilkinson), so |lambda_i| <= zero_tolerance_factor * eps
  // ||A||_F kappa_i cannot be told from zero. A threshold on ||A|| alone (the old 1e-9
  // ||A||_1) is 0.005 rad/s for the MC-135 SAS, whose servo poles make ||A|| large, and
  // swallowed its -0.00416 1/s spiral root.
  // Eigenvalues of the balanced matrix B = D^-1 A D (Parlett-Reinsch, as LAPACK's gebal
  // without permutations): the same eigenvalues, computed with errors of eps ||B|| rather
  // than eps ||A|| (augmented loops mix 1e-3 airframe and 1e2 servo scales). Eigenvectors
  // of A are D times those of B.
  Eigen::MatrixXd B = A;
  const Eigen::VectorXd d = detail::balance(B);
  const double norm_a = B.norm();

  Eigen::EigenSolver<Eigen::MatrixXd> solver(B, /*computeEigenvectors=*/true);
  if (solver.info() != Eigen::Success) {
    throw NumericalError("analyze_modes: eigenvalue iteration did not converge");
  }
  const Eigen::VectorXcd eigenvalues = solver.eigenvalues();
  const Eigen::MatrixXcd V_balanced = solver.eigenvectors();
  const Eigen::MatrixXcd V = d.cast<std::complex<double>>().asDiagonal() * V_balanced;
  // condition numbers in the balanced basis (where the eigenvalues were computed)
  std::vector<double> kappa(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  {
    const Eigen::FullPivLU<Eigen::MatrixXcd> lub(V_balanced);
    if (lub.isInvertible() && lub.rcond() > 1e-14) {
      const Eigen::MatrixXcd Wb = lub.inverse();
      for (Eigen::Index i = 0; i < n; ++i)
        kappa[static_cast<std::size_t>(i)] = V_balanced.col(i).norm() * Wb.row(i).norm();
    }
  }

  ModalAnalysis result;
  // Participation factors from the left eigenvectors W = V^-1.
  Eigen::MatrixXcd P(n, n);
  const Eigen::FullPivLU<Eigen::MatrixXcd> lu(V);
  const bool invertible = lu.isInvertible() && lu.rcond() > 1e-12;
  if (invertible) {
    const Eigen::MatrixXcd W = lu.inverse();
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index k = 0; k < n; ++k) P(k, i) = W(i, k) * V(k, i);
    }
  } else {
    P = V;
    result.notes.push_back(
        "eigenvector matrix is numerically singular (defective A): participation taken from "
        "right-eigenvector magnitudes");
  }

  for (Eigen::Index i = 0; i < n; ++i) {
    const std::complex<double> lambda = eigenvalues(i);
    if (lambda.imag() < 0.0) continue;  // the conjugate of a pair already taken
    Mode mode;
    // W = V^-1 gives w_i^T v_i = 1, so kappa_i = ||v_i|| ||w_i||; a defective A: kappa huge
    mode.condition_number = kappa[static_cast<std::size_t>(i)];
    mode.zero_threshold_rad_s =
        std::isfinite(mode.condition_number)
            ? options.zero_tolerance_factor * std::numeric_limits<double>::epsilon() * norm_a *
                  mode.condition_number
            : options.zero_tolerance * std::max(1.0, A.cwiseAbs().colwise().sum().maxCoeff());
    const double zero_threshold = mode.zero_threshold_rad_s;
    fill_mode_numbers(mode, lambda, zero_threshold);
    mode.participation.resize(static_cast<std::size_t>(n));
    double total = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) total += std::abs(P(k, i));
    for (Eigen::Index k = 0; k < n; ++k) {
      mode.participation[static_cast<std::size_t>(k)] =
          total > 0.0 ? std::abs(P(k, i)) / total : 0.0;
      if (is_airframe_state(system.states[static_cast<std::size_t>(k)].name)) {
        mode.airframe_participation += mode.participation[static_cast<std::size_t>(k)];
      }
    }
    Eigen::VectorXcd v = V.col(i);
    Eigen::Index largest = 0;
    v.cwiseAbs().maxCoeff(&largest);
    if (std::abs(v(largest)) > 0.0) v /= v(largest);
    mode.eigenvector = v;
    result.modes.push_back(std::move(mode));
  }
  std::stable_sort(result.modes.begin(), result.modes.end(), [](const Mode& a, const Mode& b) {
    return a.natural_frequency_rad_s < b.natural_frequency_rad_s;
  });

  // Identification (see header).
  auto share = [&](const Mode& m, std::string_view name) {
    return participation_of(m, system, name);
  };
  std::optional<std::size_t> heading, dutch_roll, roll, spiral;
  double best_heading = -1.0, best_dutch_roll = -1.0, best_roll = -1.0;
  for (std::size_t i = 0; i < result.modes.size(); ++i) {
    Mode& m = result.modes[i];
    if (m.airframe_participation < options.minimum_airframe_participation) {
      if (!m.oscillatory) {
        m.kind = ModeKind::augmentation_real;
      } else if (m.airframe_participation >= options.minimum_coupled_participation &&
                 m.natural_frequency_rad_s <= options.max_dutch_roll_natural_frequency_rad_s) {
        m.kind = ModeKind::coupled_oscillatory;
      } else {
        m.kind = ModeKind::augmentation_oscillatory;
      }
      continue;
    }
    if (m.natural_frequency_rad_s <= m.zero_threshold_rad_s) {
      m.kind = ModeKind::unidentified;
      if (system.state_index("psi") && share(m, "psi") > best_heading) {
        best_heading = share(m, "psi");
        heading = i;
      }
      continue;
    }
    if (m.oscillatory) {
      m.kind = ModeKind::coupled_oscillatory;
      const double score = share(m, "beta") + share(m, "r");
      if (system.state_index("beta") &&
          m.natural_frequency_rad_s <= options.max_dutch_roll_natural_frequency_rad_s &&
          m.damping_ratio.value_or(1.0) <= options.max_dutch_roll_damping_ratio &&
          score > best_dutch_roll) {
        best_dutch_roll = score;
        dutch_roll = i;
      }
      continue;
    }
    m.kind = ModeKind::unidentified;
    if (system.state_index("p") && share(m, "p") > best_roll) {
      best_roll = share(m, "p");
      roll = i;
    }
  }
  // Roll must be p-dominated among the airframe states, otherwise it is not called roll.
  if (roll) {
    const Mode& m = result.modes[*roll];
    const double p_share = share(m, "p");
    if (!(p_share >= share(m, "beta") && p_share >= share(m, "r") && p_share >= share(m, "phi") &&
          p_share >= share(m, "psi"))) {
      roll.reset();
    }
  }
  for (std::size_t i = 0; i < result.modes.size(); ++i) {
    const Mode& m = result.modes[i];
    if (m.kind != ModeKind::unidentified || m.oscillatory ||
        m.natural_frequency_rad_s <= m.zero_threshold_rad_s || (roll && i == *roll)) {
      continue;
    }
    if (!spiral || m.natural_frequency_rad_s < result.modes[*spiral].natural_frequency_rad_s)
      spiral = i;
  }
  if (spiral) {
    const Mode& m = result.modes[*spiral];
    if (!(share(m, "phi") + share(m, "psi") > share(m, "p"))) spiral.reset();
  }

  if (heading) result.modes[*heading].kind = ModeKind::heading;
  if (roll) result.modes[*roll].kind = ModeKind::roll;
  if (spiral) result.modes[*spiral].kind = ModeKind::spiral;
  if (dutch_roll) {
    Mode& m = result.modes[*dutch_roll];
    m.kind = ModeKind::dutch_roll;
    const auto beta = system.state_index("beta");
    const auto phi = system.state_index("phi");
    const auto p = system.state_index("p");
    const double beta_amplitude = std::abs(m.eigenvector(*beta));
    // phi from the phi state, else from p = lambda phi.
    const std::optional<double> phi_amplitude =
        phi ? std::optional<double>(std::abs(m.eigenvector(*phi)))
            : (p ? std::optional<double>(std::abs(m.eigenvector(*p)) / m.natural_frequency_rad_s)
                 : std::nullopt);
    if (phi_amplitude && beta_amplitude > 0.0) {
      m.phi_to_beta_ratio = *phi_amplitude / beta_amplitude;
      m.omega_n_squared_phi_to_beta_rad2_s2 =
          m.natural_frequency_rad_s * m.natural_frequency_rad_s * *m.phi_to_beta_ratio;
    } else {
      result.notes.push_back(
          "Dutch roll: no sideslip or bank-angle component, |phi/beta| indeterminate");
    }
  }
  result.dutch_roll = dutch_roll;
  result.roll = roll;
  result.spiral = spiral;
  result.heading = heading;
  if (!dutch_roll) result.notes.push_back("no Dutch-roll mode identified");
  if (!roll) result.notes.push_back("no real roll mode identified");
  if (!spiral) result.notes.push_back("no spiral mode identified");
  return result;
}

const Mode* find_mode(const ModalAnalysis& analysis, ModeKind kind) {
  for (const Mode& m : analysis.modes) {
    if (m.kind == kind) return &m;
  }
  return nullptr;
}

}  // namespace fqcheck::modal
