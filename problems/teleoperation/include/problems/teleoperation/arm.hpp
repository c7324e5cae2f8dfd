#pragma once
/// \file
/// An n-link planar serial arm with point masses at the link ends (the model of eq. (16) of
/// de Lima & Souza, docs/teleoperation.md §1, generalised to n links).
///
/// Conventions. Joint i turns link i relative to link i−1 (q are relative angles, q1 from the
/// base X axis); θ_k = q1 + … + qk is the absolute angle of link k. Point mass m_i sits at the
/// distal end of link i: p_i = Σ_{k≤i} l_k (cos θ_k, sin θ_k), base at the origin. The plane of
/// motion is the vertical X-Y plane with gravity along −Y (docs/teleoperation.md §5: the wall
/// is y = 0.5 and the forces act along Y), so the potential is V = g0 Σ m_i y_i. For n = 2 the
/// mass matrix is the printed M(q2) of docs/teleoperation.md §1 (checked by `mass_matrix_2r`),
/// and C is the Spong (Christoffel) Coriolis matrix, C q̇ = [−β(2q̇1q̇2 + q̇2²), βq̇1²] with
/// β = m2 l1 l2 sin q2 (docs/teleoperation.md §5).

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace delaylmi::problems::teleoperation {

/// The invalid-input error of problems/teleoperation: a bad arm, a bad data file or bad
/// settings. The message names the key (and "<file>:<line>:<column>:" where known).
class TeleoperationDataError : public std::invalid_argument {
 public:
  explicit TeleoperationDataError(const std::string& message) : std::invalid_argument(message) {}
};

/// The largest link mass and length accepted: far beyond any arm, and small enough that the
/// mass matrix (≈ n² m l²) and its eigenvalues stay well inside double precision.
inline constexpr double kMaxLinkMass = 1e9;    // kg
inline constexpr double kMaxLinkLength = 1e4;  // m

/// Masses [kg] and lengths [m] of the links, both of size n ≥ 1.
struct PlanarArm {
  Eigen::VectorXd masses;   // m_i: point mass at the end of link i
  Eigen::VectorXd lengths;  // l_i

  [[nodiscard]] Eigen::Index dof() const { return masses.size(); }
  /// Throws TeleoperationDataError naming `name` (e.g. "master") unless the sizes agree, n ≥ 1
  /// and every mass is in (0, kMaxLinkMass] and every length in (0, kMaxLinkLength].
  void validate(std::string_view name) const;
};

/// The 2R arm of docs/teleoperation.md §1 with masses m1, m2 and lengths l1, l2.
PlanarArm make_2r_arm(double m1, double m2, double l1, double l2);

/// M(q), n×n, symmetric positive definite: M = Σ_i m_i J_iᵀ J_i with J_i = ∂p_i/∂q.
Eigen::MatrixXd mass_matrix(const PlanarArm& arm, const Eigen::VectorXd& q);
/// The printed 2R formula (docs/teleoperation.md §1):
/// M(q2) = [[m2 l2² + (m1+m2) l1² + 2 m2 l1 l2 cos q2, m2(l2² + l1 l2 cos q2)], [*, m2 l2²]].
Eigen::Matrix2d mass_matrix_2r(double m1, double m2, double l1, double l2, double q2);
/// ∂M/∂q_r for r = 0…n−1 (analytic).
std::vector<Eigen::MatrixXd> mass_matrix_derivatives(const PlanarArm& arm,
                                                     const Eigen::VectorXd& q);
/// The Coriolis matrix from the Christoffel symbols of M,
/// C_kj = Σ_i ½(∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i, so that Ṁ − 2C is skew-symmetric.
Eigen::MatrixXd coriolis_matrix(const PlanarArm& arm,
                                const Eigen::VectorXd& q,
                                const Eigen::VectorXd& dq);
/// g(q) = ∂V/∂q with V = g0 Σ m_i y_i [N·m]; `g0` in m/s² (gravity along −Y).
Eigen::VectorXd gravity_torque(const PlanarArm& arm, const Eigen::VectorXd& q, double g0);
/// V(q) = g0 Σ m_i y_i [J].
double potential_energy(const PlanarArm& arm, const Eigen::VectorXd& q, double g0);
/// The tip (end of link n) in the base frame [m].
Eigen::Vector2d tip_position(const PlanarArm& arm, const Eigen::VectorXd& q);
/// The tip Jacobian ∂p_n/∂q, 2×n; a tip force f gives the joint torques Jᵀ f.
Eigen::MatrixXd jacobian(const PlanarArm& arm, const Eigen::VectorXd& q);
/// q̈ = M⁻¹(τ − C q̇ − g) (Cholesky of M).
Eigen::VectorXd forward_dynamics(const PlanarArm& arm,
                                 const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& dq,
                                 const Eigen::VectorXd& tau,
                                 double g0);

/// How `inertia_bounds` searches the relative angles q2…qn (M does not depend on q1).
struct InertiaBoundsSettings {
  int grid_points_2r = 7200;       // n = 2: grid of q2 over [0, 2π), step 2π/7200 = 0.05°
  int grid_points_total = 200000;  // n ≥ 3: about this many points over the (n−1)-torus
  double x_tolerance = 1e-10;      // golden-section stop on the angle [rad]
  int refinement_sweeps = 50;      // n ≥ 3: cyclic coordinate sweeps at most
};

/// ϱ1 = min_q λmin(M(q)) and ϱ2 = max_q λmax(M(q)), so ϱ1 I ⪯ M(q) ⪯ ϱ2 I
/// (docs/teleoperation.md §1).
///
/// Method: a dense grid over q2…qn ∈ [0, 2π)^(n−1) (for n = 2, 7200 points), then, from the
/// best grid point, golden-section refinement on ±1 grid step (n = 2), or cyclic
/// coordinate-wise golden sections (n ≥ 3) until a sweep changes nothing. Accuracy: for n = 2
/// λmin and λmax are smooth in q2 (the eigenvalues of M are distinct), so the refinement
/// converges to the extremum of its bracket and the value is exact to ≈ 1e-15 relative
/// (an x error δ costs O(δ²)); the global extremum is found as long as it is not narrower than
/// the grid step. For n ≥ 3 the result is a local refinement of the best grid point: it is
/// exact for smooth extrema and is never worse than the grid value; where eigenvalues cross
/// (λmin not smooth) coordinate search may stop at a kink, by at most the grid's resolution.
/// n = 1: M = m1 l1² is constant.
struct InertiaBounds {
  double rho1 = 0;        // ϱ1 [kg m²]
  double rho2 = 0;        // ϱ2 [kg m²]
  Eigen::VectorXd q_min;  // a minimiser (q1 = 0)
  Eigen::VectorXd q_max;  // a maximiser (q1 = 0)
  double grid_rho1 = 0;   // the best grid values before refinement
  double grid_rho2 = 0;
  int evaluations = 0;  // eigenvalue problems solved
};
InertiaBounds inertia_bounds(const PlanarArm& arm, const InertiaBoundsSettings& settings = {});

}  // namespace delaylmi::problems::teleoperation
