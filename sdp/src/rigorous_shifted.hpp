#pragma once
// The shifted re-solve of the rigorous bounds (docs/sdp-solver.md §8). When the corrected X̂ of
// the equality form is not proved ⪰ ρ·I — the solver's X̃ lies on the boundary of the cone,
// closer than its residual — the problem shifted into the interior, X = X' + ε·I with X' ⪰ 0,
//
//   minimise <C, X'> + ε·tr(C)   subject to   A(X') = b − ε·A(I),   X' ⪰ 0,
//
// is solved again with the interior-point method. Its X̃' + ε·I is an approximate point of the
// original problem whose smallest eigenvalue is ≈ ε; its residual is removed by a correction
// in the range of the point (X̂ + W A*(μ) W, W ≈ X̂), which leaves that eigenvalue nearly
// intact, and the ordinary proof (8.3)–(8.4) is applied to it against the original data: the
// re-solve only supplies a better point, the bound is the same rigorous one.
#include <functional>
#include <string>

#include <sdp/problem.hpp>
#include <sdp/rigorous_bounds.hpp>

namespace delaylmi::sdp::rigorous {

/// One side of the bounds: the value, the status, how it was obtained or why it is infinite.
struct Side {
  double value = 0;
  BoundStatus status = BoundStatus::kFinite;
  std::string reason;
  double shortfall = 0;  // not proved: how far the failed block's λmin is from what was needed
};

/// The proof of the equality form's side (internal upper bound) from an approximate X of the
/// original problem.
using EqualityProof = std::function<Side(const BlockMatrix& X)>;

/// The identity of the problem's block structure (diagonal blocks: all ones).
[[nodiscard]] BlockMatrix identity_blocks(const Problem& p);

/// The problem with b' = b − ε·A(I) (C and A unchanged): its X' ⪰ 0 are the X ⪰ ε·I of `p`.
[[nodiscard]] Problem shifted_into_interior(const Problem& p, double epsilon);

/// `failed` (kNoInteriorEqualityForm, from the solver's X̃) replaced by the proof from X̃' + ε·I
/// of the shifted problem. ε = 10⁻¹³ times the scale of X̃ (its largest diagonal entry, ≥ 1),
/// growing tenfold per attempt, at most options.max_shifted_resolves solves; they stop early
/// when the solver finds the shifted problem infeasible (a larger ε only shrinks {X ⪰ ε·I}) or
/// returns no point. Without a proved point `failed` is returned with the attempts appended to
/// its reason.
[[nodiscard]] Side equality_side_shifted(const Problem& p, const BlockMatrix& X, Side failed,
                                         const EqualityProof& prove,
                                         const VerifyOptions& options);

}  // namespace delaylmi::sdp::rigorous
