#pragma once
// Presolve of linear equalities written as pairs of LP rows (the SDPA/YALMIP way to state an
// equality in the LMI form): two diagonal-block positions p, q with C[q] = −C[p] and
// A_i[q] = −A_i[p] for every i say Z_p = C_p − aᵀy ≥ 0 and −Z_p ≥ 0, i.e. aᵀy = c with
// a_i = A_i[p], c = C[p]. Such a pair leaves (D) without an interior point and the primal
// multipliers X_p, X_q unbounded, which stalls an interior-point method. The presolve
// eliminates one variable per equality, y_j = (c − Σ_{i≠j} a_i y_i)/a_j with j = argmax|a_i|:
//   A'_i = A_i − (a_i/a_j) A_j,   b'_i = b_i − (a_i/a_j) b_j,   C' = C − (c/a_j) A_j,
// removes both rows from their diagonal block (a block left empty is removed), and maps
// solutions and certificates of the reduced problem back exactly (see expand_*).

#include <optional>
#include <vector>

#include <sdp/problem.hpp>
#include <sdp/result.hpp>

namespace delaylmi::sdp::detail {

struct EliminatedEquality {
  Index variable = 0;  // j, index in the problem *before* this elimination
  Eigen::VectorXd a;   // coefficients a_i over the variables before elimination
  double c = 0;        // right-hand side
  // Where the two rows were, in the problem before this elimination: the "plus" row has
  // A_i = a_i, C = c (Z_plus = c − aᵀy), the "minus" row the negated data. The two rows may
  // lie in different diagonal blocks.
  Index block_plus = 0, position_plus = 0;
  Index block_minus = 0, position_minus = 0;
  // What inverting the step needs, all of the problem before this elimination.
  SparseSymMatrix A_j;                // the eliminated constraint matrix (with both rows)
  double b_j = 0;                     // its right-hand side
  std::vector<BlockSpec> blocks;      // the block structure
  std::vector<Index> removed_blocks;  // diagonal blocks left empty and dropped (sorted)
};

struct EqualityPresolve {
  Problem reduced;                        // the problem the interior-point method solves
  std::vector<EliminatedEquality> steps;  // in elimination order
  double objective_offset = 0;            // bᵀy = b'ᵀy' + offset, <C,X> = <C',X'> + offset
  [[nodiscard]] bool empty() const { return steps.empty(); }
};

/// Finds exact negated LP row pairs and eliminates them (at most one variable each). Returns
/// an empty presolve when there is none (then `reduced` is either left empty — no pair found,
/// the data are not copied — or a copy of the original: the original problem applies). Rows whose a is zero are left
/// alone (0 = c is either redundant or infeasible: the IPM and its certificates handle it), and
/// so is a pair whose removal would leave no block at all. Pairs are found once, on
/// `original`, by sorting per-row signatures; the eliminations then run one after the other,
/// each on the problem of the previous one (exact negation survives them: the same
/// operations on negated data give bitwise negated results). `reduced` is canonical and
/// passes validate(). Absolute residuals and the absolute gap carry over (up to rounding) through
/// the expand_* maps, but the relative ones do not: they are normalised by 1 + ‖b‖, 1 + ‖C‖ and 1 +
/// |pobj| + |dobj|, and objective_offset shifts both objectives.
[[nodiscard]] EqualityPresolve presolve_equalities(const Problem& original);

/// Maps an optimal point of `reduced` to one of the original problem: y_j recovered from the
/// equality, Z zero on the two rows, X on the two rows (λ⁺, λ⁻) with λ = (b_j − <A_j, X>)/a_j
/// split into its positive and negative parts.
[[nodiscard]] Solution expand_solution(const EqualityPresolve& pre,
                                       const Problem& original,
                                       const Solution& reduced_solution);
/// Maps Farkas rays of `reduced` back (formulas in presolve_equalities.cpp). The violation is
/// recomputed here on the original data (λmax₊(A*(y)) resp. ‖A(X)‖₂).
[[nodiscard]] Certificate expand_certificate(const EqualityPresolve& pre,
                                             const Problem& original,
                                             const Certificate& reduced_certificate);

}  // namespace delaylmi::sdp::detail
