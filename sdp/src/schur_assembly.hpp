#pragma once
// Assembly of the HKM Schur complement M_ij = Σ_blocks tr(A_i X A_j Z⁻¹), exploiting the
// sparsity of the A_i (Fujisawa, Kojima, Nakata 1997, "Exploiting sparsity in primal-dual
// interior-point methods for semidefinite programming", Math. Prog. 79: strategies F1-F3).

#include <vector>

#include <sdp/problem.hpp>
#include <sdp/schur_solver.hpp>

namespace delaylmi::sdp::detail {

/// One constraint's entries inside one block, expanded for the kernels.
struct ConstraintPart {
  Index constraint = 0;      // global constraint index i
  std::vector<Index> fr;     // full (both triangles) entry list: rows
  std::vector<Index> fc;     //   columns
  std::vector<double> fv;    //   values
  std::vector<Index> ur;     // upper-triangle entries (as stored)
  std::vector<Index> uc;
  std::vector<double> uv;
  std::vector<Index> support;     // K: sorted unique row/col indices
  std::vector<Index> fr_local;    // fr mapped to positions in `support`
  std::vector<Index> fc_local;    // fc mapped to positions in `support`
  // <A, F> = Σ_t uw[t]·(F[uo1[t]] + F[uo2[t]]) over the upper-triangle entries, with column-major
  // offsets uo1 = (r, c), uo2 = (c, r) into an n×n F and uw = value, or value/2 on the diagonal
  // (uo1 = uo2 there; (v/2)·(F + F) rounds exactly like v·F).
  std::vector<Index> uo1;
  std::vector<Index> uo2;
  std::vector<double> uw;
};

struct BlockPlan {
  Index block = 0;
  BlockKind kind = BlockKind::kSymmetric;
  Index n = 0;
  std::vector<ConstraintPart> parts;  // sorted by nnz, densest first
  std::vector<double> suffix_nnz;     // Σ_{b ≥ a} full nnz of parts[b]
  std::vector<int> sparse_pos;        // kSparseLower: value index of pair (a, b), a ≤ b
  // Diagonal blocks: for each position p, the (part, value) pairs with an entry at p.
  std::vector<std::vector<std::pair<Index, double>>> lp_entries;
};

class SchurAssembler {
 public:
  explicit SchurAssembler(const Problem& problem);
  /// Chooses the storage and, for kSparseLower, builds the pattern of M in `m`.
  void prepare(SchurStorage storage, SchurMatrix& m);
  /// Fraction of the lower triangle of M that is structurally nonzero.
  [[nodiscard]] double density() const { return density_; }
  /// M := Σ_blocks tr(A_i X A_j W) with W = Z⁻¹ (lower triangle).
  void assemble(const BlockMatrix& X, const BlockMatrix& W, SchurMatrix& m) const;

 private:
  Index m_ = 0;
  std::vector<BlockPlan> plans_;
  double density_ = 1.0;
  double pattern_nnz_ = 0;
};

}  // namespace delaylmi::sdp::detail
