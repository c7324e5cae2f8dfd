#include "problems/teleoperation/arm.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <fmt/core.h>

namespace delaylmi::problems::teleoperation {
namespace {

// Absolute link angles θ_k = q1 + … + qk.
Eigen::VectorXd absolute_angles(const Eigen::VectorXd& q) {
  Eigen::VectorXd theta(q.size());
  double s = 0;
  for (Eigen::Index k = 0; k < q.size(); ++k) theta(k) = s += q(k);
  return theta;
}

// J_i = ∂p_i/∂q for every point mass i (2×n, columns j > i zero):
// column j of J_i is Σ_{k=j}^{i} l_k (−sin θ_k, cos θ_k).
std::vector<Eigen::MatrixXd> point_jacobians(const PlanarArm& arm, const Eigen::VectorXd& theta) {
  const Eigen::Index n = arm.dof();
  std::vector<Eigen::MatrixXd> J(static_cast<std::size_t>(n), Eigen::MatrixXd::Zero(2, n));
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Vector2d col = Eigen::Vector2d::Zero();
    for (Eigen::Index j = i; j >= 0; --j) {
      col += arm.lengths(j) * Eigen::Vector2d(-std::sin(theta(j)), std::cos(theta(j)));
      J[static_cast<std::size_t>(i)].col(j) = col;
    }
  }
  return J;
}

void check_size(const PlanarArm& arm, const Eigen::VectorXd& v, const char* what) {
  if (v.size() != arm.dof()) {
    throw TeleoperationDataError(
        fmt::format("arm: {} has {} entries, the arm has {} joints", what, v.size(), arm.dof()));
  }
}

double lambda_min(const Eigen::MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues()(0);
}
double lambda_max(const Eigen::MatrixXd& M) {
  const auto ev =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues();
  return ev(ev.size() - 1);
}

// Golden-section minimisation of f on [a, b]; returns the best point seen.
double golden_section(const std::function<double(double)>& f, double a, double b, double tol) {
  const double r = (std::sqrt(5.0) - 1) / 2;  // 1/φ
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = f(c), fd = f(d);
  while (b - a > tol) {
    if (fc <= fd) {
      b = d, d = c, fd = fc;
      c = b - r * (b - a);
      fc = f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + r * (b - a);
      fd = f(d);
    }
  }
  return fc <= fd ? c : d;
}

// ϱ1 > 0 and ϱ2 finite, or the arm's data are too extreme for double precision.
void check_bounds(const InertiaBounds& b) {
  if (!(std::isfinite(b.rho2) && b.rho1 > 0 && b.rho1 <= b.rho2)) {
    throw TeleoperationDataError(fmt::format(
        "arm: the inertia bounds rho1 = {:g}, rho2 = {:g} are not 0 < rho1 <= rho2 < inf: the "
        "masses and lengths are too extreme for double precision",
        b.rho1,
        b.rho2));
  }
}

}  // namespace

void PlanarArm::validate(std::string_view name) const {
  if (masses.size() < 1)
    throw TeleoperationDataError(fmt::format("{}.masses: expected at least one link", name));
  if (lengths.size() != masses.size()) {
    throw TeleoperationDataError(fmt::format(
        "{}.lengths: has {} entries but masses has {}", name, lengths.size(), masses.size()));
  }
  for (Eigen::Index i = 0; i < masses.size(); ++i) {
    if (!(std::isfinite(masses(i)) && masses(i) > 0 && masses(i) <= kMaxLinkMass)) {
      throw TeleoperationDataError(fmt::format(
          "{}.masses: entry {} (m{}) = {:g}: expected a mass > 0 and <= {:g} kg{}",
          name,
          i + 1,
          i + 1,
          masses(i),
          kMaxLinkMass,
          masses(i) > kMaxLinkMass ? " (beyond that the inertia bounds lose their meaning and "
                                     "overflow double precision)"
                                   : ""));
    }
    if (!(std::isfinite(lengths(i)) && lengths(i) > 0 && lengths(i) <= kMaxLinkLength)) {
      throw TeleoperationDataError(fmt::format(
          "{}.lengths: entry {} (l{}) = {:g}: expected a length > 0 and <= {:g} m{}",
          name,
          i + 1,
          i + 1,
          lengths(i),
          kMaxLinkLength,
          lengths(i) > kMaxLinkLength ? " (beyond that the inertia bounds lose their meaning and "
                                        "overflow double precision)"
                                      : ""));
    }
  }
}

PlanarArm make_2r_arm(double m1, double m2, double l1, double l2) {
  return PlanarArm{Eigen::Vector2d(m1, m2), Eigen::Vector2d(l1, l2)};
}

Eigen::MatrixXd mass_matrix(const PlanarArm& arm, const Eigen::VectorXd& q) {
  check_size(arm, q, "q");
  const auto J = point_jacobians(arm, absolute_angles(q));
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(arm.dof(), arm.dof());
  for (Eigen::Index i = 0; i < arm.dof(); ++i) {
    const auto& Ji = J[static_cast<std::size_t>(i)];
    M.noalias() += arm.masses(i) * Ji.transpose() * Ji;
  }
  return M;
}

Eigen::Matrix2d mass_matrix_2r(double m1, double m2, double l1, double l2, double q2) {
  const double c2 = std::cos(q2);
  Eigen::Matrix2d M;
  M(0, 0) = m2 * l2 * l2 + (m1 + m2) * l1 * l1 + 2 * m2 * l1 * l2 * c2;
  M(0, 1) = M(1, 0) = m2 * (l2 * l2 + l1 * l2 * c2);
  M(1, 1) = m2 * l2 * l2;
  return M;
}

std::vector<Eigen::MatrixXd> mass_matrix_derivatives(const PlanarArm& arm,
                                                     const Eigen::VectorXd& q) {
  check_size(arm, q, "q");
  const Eigen::Index n = arm.dof();
  const Eigen::VectorXd theta = absolute_angles(q);
  const auto J = point_jacobians(arm, theta);
  std::vector<Eigen::MatrixXd> dM(static_cast<std::size_t>(n), Eigen::MatrixXd::Zero(n, n));
  // ∂θ_k/∂q_r = 1 for k ≥ r, so column j of ∂J_i/∂q_r is Σ_{k=max(j,r)}^{i} −l_k (cos θ_k,
  // sin θ_k) for j, r ≤ i, and ∂M/∂q_r = Σ_i m_i (∂J_iᵀ J_i + J_iᵀ ∂J_i).
  Eigen::MatrixXd dJ(2, n);
  for (Eigen::Index r = 0; r < n; ++r) {
    for (Eigen::Index i = r; i < n; ++i) {
      dJ.setZero();
      Eigen::Vector2d col = Eigen::Vector2d::Zero();
      for (Eigen::Index j = i; j >= 0; --j) {
        if (j >= r) col -= arm.lengths(j) * Eigen::Vector2d(std::cos(theta(j)), std::sin(theta(j)));
        dJ.col(j) = col;
      }
      const auto& Ji = J[static_cast<std::size_t>(i)];
      const Eigen::MatrixXd S = Ji.transpose() * dJ;
      dM[static_cast<std::size_t>(r)] += arm.masses(i) * (S + S.transpose());
    }
  }
  return dM;
}

Eigen::MatrixXd coriolis_matrix(const PlanarArm& arm,
                                const Eigen::VectorXd& q,
                                const Eigen::VectorXd& dq) {
  check_size(arm, dq, "dq");
  const Eigen::Index n = arm.dof();
  const auto dM = mass_matrix_derivatives(arm, q);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index j = 0; j < n; ++j) {
      double c = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        // Christoffel symbol c_ijk = ½(∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k).
        c += 0.5 *
             (dM[static_cast<std::size_t>(i)](k, j) + dM[static_cast<std::size_t>(j)](k, i) -
              dM[static_cast<std::size_t>(k)](i, j)) *
             dq(i);
      }
      C(k, j) = c;
    }
  }
  return C;
}

Eigen::VectorXd gravity_torque(const PlanarArm& arm, const Eigen::VectorXd& q, double g0) {
  check_size(arm, q, "q");
  const auto J = point_jacobians(arm, absolute_angles(q));
  Eigen::VectorXd g = Eigen::VectorXd::Zero(arm.dof());
  for (Eigen::Index i = 0; i < arm.dof(); ++i)
    g += g0 * arm.masses(i) * J[static_cast<std::size_t>(i)].row(1).transpose();
  return g;
}

double potential_energy(const PlanarArm& arm, const Eigen::VectorXd& q, double g0) {
  check_size(arm, q, "q");
  const Eigen::VectorXd theta = absolute_angles(q);
  double y = 0, V = 0;
  for (Eigen::Index i = 0; i < arm.dof(); ++i) {
    y += arm.lengths(i) * std::sin(theta(i));
    V += g0 * arm.masses(i) * y;
  }
  return V;
}

Eigen::Vector2d tip_position(const PlanarArm& arm, const Eigen::VectorXd& q) {
  check_size(arm, q, "q");
  const Eigen::VectorXd theta = absolute_angles(q);
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (Eigen::Index k = 0; k < arm.dof(); ++k)
    p += arm.lengths(k) * Eigen::Vector2d(std::cos(theta(k)), std::sin(theta(k)));
  return p;
}

Eigen::MatrixXd jacobian(const PlanarArm& arm, const Eigen::VectorXd& q) {
  check_size(arm, q, "q");
  return point_jacobians(arm, absolute_angles(q)).back();
}

Eigen::VectorXd forward_dynamics(const PlanarArm& arm,
                                 const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& dq,
                                 const Eigen::VectorXd& tau,
                                 double g0) {
  check_size(arm, tau, "tau");
  const Eigen::VectorXd rhs = tau - coriolis_matrix(arm, q, dq) * dq - gravity_torque(arm, q, g0);
  return mass_matrix(arm, q).llt().solve(rhs);
}

InertiaBounds inertia_bounds(const PlanarArm& arm, const InertiaBoundsSettings& settings) {
  arm.validate("arm");
  const Eigen::Index n = arm.dof();
  InertiaBounds b;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  if (n == 1) {
    b.rho1 = b.rho2 = b.grid_rho1 = b.grid_rho2 = lambda_min(mass_matrix(arm, q));
    b.q_min = b.q_max = q;
    b.evaluations = 1;
    check_bounds(b);
    return b;
  }
  const Eigen::Index dims = n - 1;  // q2 … qn
  const int per_dim = dims == 1 ? settings.grid_points_2r
                                : std::max(8,
                                           static_cast<int>(std::floor(std::pow(
                                               static_cast<double>(settings.grid_points_total),
                                               1.0 / static_cast<double>(dims)))));
  const double step = 2 * std::numbers::pi / per_dim;
  // λmin(M(q)) (sign = +1) or −λmax(M(q)) (sign = −1): both searches minimise.
  const auto objective = [&](const Eigen::VectorXd& x, double sign) {
    ++b.evaluations;
    const Eigen::MatrixXd M = mass_matrix(arm, x);
    return sign > 0 ? lambda_min(M) : -lambda_max(M);
  };
  Eigen::VectorXd best_min = q, best_max = q;
  double f_min = objective(q, +1), f_max = objective(q, -1);
  std::vector<int> index(static_cast<std::size_t>(dims), 0);
  for (;;) {  // odometer over the grid
    std::size_t d = 0;
    while (d < index.size() && ++index[d] == per_dim) index[d++] = 0;
    if (d == index.size()) break;
    for (Eigen::Index k = 0; k < dims; ++k) q(k + 1) = step * index[static_cast<std::size_t>(k)];
    if (const double f = objective(q, +1); f < f_min) f_min = f, best_min = q;
    if (const double f = objective(q, -1); f < f_max) f_max = f, best_max = q;
  }
  b.grid_rho1 = f_min;
  b.grid_rho2 = -f_max;
  const auto refine = [&](Eigen::VectorXd x, double f, double sign) {
    const int sweeps = dims == 1 ? 1 : settings.refinement_sweeps;
    for (int s = 0; s < sweeps; ++s) {
      bool changed = false;
      for (Eigen::Index k = 1; k < n; ++k) {
        Eigen::VectorXd y = x;
        const double centre = x(k);
        const double t = golden_section(
            [&](double v) {
              y(k) = v;
              return objective(y, sign);
            },
            centre - step,
            centre + step,
            settings.x_tolerance);
        y(k) = t;
        if (const double fy = objective(y, sign); fy < f) {
          changed = changed || std::abs(t - centre) > settings.x_tolerance;
          f = fy;
          x = y;
        }
      }
      if (!changed) break;
    }
    return std::pair{x, f};
  };
  const auto [xmin, fmin] = refine(best_min, f_min, +1);
  const auto [xmax, fmax] = refine(best_max, f_max, -1);
  b.rho1 = fmin;
  b.rho2 = -fmax;
  b.q_min = xmin;
  b.q_max = xmax;
  check_bounds(b);
  return b;
}

}  // namespace delaylmi::problems::teleoperation
