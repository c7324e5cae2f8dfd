#pragma once
/// \file
/// Rigorous bounds on the optimal value of an SDP from an approximate solution, and proofs of
/// infeasibility certificates — statements about the exact problem built from the double data
/// that rounding cannot fool (Jansson, Chaykin and Keil, "Rigorous error bounds for the optimal
/// value in semidefinite programming", SIAM J. Numer. Anal. 46 (2007); docs/sdp-solver.md §8).
///
/// In the internal form of problem.hpp, with p* = inf{<C,X> : A(X) = b, X ⪰ 0}:
///  - lower ≤ p*, from ỹ: Z̃ = C − A*(ỹ) with proved λ_j ≤ λmin(Z̃_j) gives, for every feasible
///    X, <C,X> = bᵀỹ + <Z̃,X> ≥ bᵀỹ + Σ_j min(0, λ_j)·t̄_j, t̄_j an a-priori bound on tr(X_j)
///    (needed only where λ_j < 0; found in the data, e.g. a constraint that fixes a trace);
///  - p* ≤ upper, from X̃: X̂ = X̃ + A*(μ) with A A*(μ) ≈ b − A(X̃); the exact correction to an
///    exactly feasible X has ‖ΔX‖_F ≤ ρ = ‖b − A(X̂)‖₂ / √σ, σ ≤ λmin(A A*) proved; if
///    λmin(X̂_j) ≥ ρ is proved for every block, X ⪰ 0 and p* ≤ <C,X̂> + ‖C‖_F·ρ; when X̃ lies
///    too close to the boundary, X̃ comes from a re-solve shifted into the interior (VerifyOptions).
/// An infinite side says why (BoundStatus). The SDPA file convention (SDPA-D optimal value
/// = −p*) is applied by sdpa_io.hpp.
#include <limits>
#include <string>

#include <sdp/problem.hpp>
#include <sdp/result.hpp>
#include <sdp/settings.hpp>

namespace delaylmi::sdp {

/// Why a side of the bounds is infinite. The names are those of the two forms of the problem,
/// which the internal and SDPA conventions share: the LMI form (Z = C − Σ y_i A_i ⪰ 0, SDPA-P)
/// and the equality form (<A_i,X> = b_i, X ⪰ 0, SDPA-D).
enum class BoundStatus {
  kFinite,
  kNoApproximateSolution,   // the solve returned no point to start from
  kNoInteriorLmiForm,       // λmin(C − A*(ỹ)) not proved ≥ 0 and no a-priori trace bound
  kNoInteriorEqualityForm,  // the corrected X̂ not proved ⪰ ρ·I: no interior point found
  kDependentConstraints,    // λmin(A A*) not proved > 0: the correction is not determined
  kNonFinite,               // overflow or non-finite numbers
};

/// Whether the infeasibility certificate of the solve is proved.
enum class InfeasibilityProof {
  kNotClaimed,  // the solve returned no certificate
  kProved,      // the Farkas ray's conditions hold for the exact data
  kUndecided,   // they could not be shown (the reason says which)
};

/// "finite", "no_approximate_solution", "no_interior_lmi_form", "no_interior_equality_form",
/// "dependent_constraints", "non_finite"; "not_claimed", "proved", "undecided".
[[nodiscard]] const char* to_string(BoundStatus s);
[[nodiscard]] const char* to_string(InfeasibilityProof p);

struct RigorousBounds {
  /// lower ≤ p* ≤ upper for the internal (P) (±∞ when not finite).
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  BoundStatus lower_status = BoundStatus::kNoApproximateSolution;
  BoundStatus upper_status = BoundStatus::kNoApproximateSolution;
  std::string lower_reason;  // how the side was obtained, or why it is infinite (measured)
  std::string upper_reason;
  InfeasibilityProof infeasibility = InfeasibilityProof::kNotClaimed;
  std::string infeasibility_reason;
  double verify_seconds = 0;
};

/// How far verify_bounds may go beyond the solver's point.
struct VerifyOptions {
  /// When the equality form's corrected X̂ is not proved ⪰ ρ·I, up to this many solves of the
  /// problem shifted into the interior (X = X' + ε·I, X' ⪰ 0: b' = b − ε·A(I), ε = 10⁻¹³ times
  /// the scale of X̃, growing tenfold per attempt) supply the point X̃' + ε·I, which is then
  /// proved against the original data (docs/sdp-solver.md §8). 0: no re-solve. Their time
  /// counts in verify_seconds.
  int max_shifted_resolves = 3;
  /// The settings of those solves (on_iteration is not called).
  Settings settings;
};

/// Bounds from the result's solution (or its last iterate when there is none), and the proof of
/// its certificate when the status is an infeasibility. `problem` must be the solved one.
[[nodiscard]] RigorousBounds verify_bounds(const Problem& problem, const Result& result,
                                           const VerifyOptions& options = {});

/// The two sides separately, from any approximate points (the internal form):
/// lower from ỹ (y.size() == m), upper from X̃ (the blocks of problem.blocks).
[[nodiscard]] RigorousBounds bound_from_y(const Problem& problem, const Eigen::VectorXd& y);
[[nodiscard]] RigorousBounds bound_from_x(const Problem& problem, const BlockMatrix& X);

}  // namespace delaylmi::sdp
