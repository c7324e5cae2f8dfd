#pragma once
// The test every infeasibility certificate passes before the solver returns a verdict, wherever
// the ray came from (the dependent-row presolve, the iteration, the Farkas SDPs of solve()).

#include <Eigen/Core>
#include <sdp/problem.hpp>
#include <sdp/result.hpp>
#include <sdp/settings.hpp>

namespace delaylmi::sdp::detail {

/// An approximate ray is also the mark of a feasible problem whose solutions are huge: a y with
/// bᵀy = 1 and λmax(A*(y)) = v only proves tr X ≥ 1/v for every feasible X (A_1 = diag(1, 0),
/// A_2 = diag(1, 1e-7), b = (1, 1.5): v = 2e-7, and X = diag(1, 5e6) is feasible). What tells
/// the two apart is invariant under every rescaling of rows, blocks and objective: for a
/// nearly feasible X ⪰ 0, <A*(y), X> = bᵀy − yᵀ(b − A(X)) ≈ 1, while an infeasible (P) leaves
/// the residual of every X ⪰ 0 in the direction y at least about 1. So a ray is refused while
/// an iterate overlaps it by more than this (<A*(y), X> resp. yᵀA(X_r) + <Z, X_r> for the dual
/// ray X_r with <C, X_r> = −1):
inline constexpr double kMaxRayOverlap = 0.5;

/// What a candidate certificate is checked against: the iterate that the method reached (none
/// for the presolve, whose rays are exact to rounding: dependent_rows.hpp).
struct RayEvidence {
  const BlockMatrix* X = nullptr;      // a primal iterate, X ⪰ 0
  const Eigen::VectorXd* y = nullptr;  // a dual iterate with its slack Z ⪰ 0
  const BlockMatrix* Z = nullptr;
};

/// Recomputes c.violation from the data and returns true iff the certificate stands:
/// the normalisation holds (bᵀy = 1 resp. <C,X> = −1, X ⪰ 0, to 1e-8 relative), the violation
/// is at most settings.tol_infeas, and no iterate of `evidence` overlaps the ray by more than
/// kMaxRayOverlap. `why` receives the reason for a refusal.
[[nodiscard]] bool certificate_stands(const Problem& p, Certificate& c, const Settings& settings,
                                      const RayEvidence& evidence, std::string* why = nullptr);

}  // namespace delaylmi::sdp::detail
