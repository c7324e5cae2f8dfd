#pragma once
// Assembly of the HKM Schur complement M_ij = Σ_blocks tr(A_i X A_j Z⁻¹), exploiting the
// sparsity of the A_i (Fujisawa, Kojima, Nakata 1997, "Exploiting sparsity in primal-dual
// interior-point methods for semidefinite programming", Math. Prog. 79: strategies F1-F3).

#include <array>
#include <memory>
#include <memory_resource>
#include <vector>

#include <sdp/problem.hpp>
#include <sdp/schur_solver.hpp>

namespace delaylmi::sdp::detail {

/// One constraint's entries inside one block, expanded for the kernels (in a diagonal block
/// only ur/uc/uv and fv, the same entries, are filled).
struct ConstraintPart {
  /// Every list from `arena` (the assembler's: a part's many small lists are allocated by
  /// bumping a pointer and released all at once).
  explicit ConstraintPart(std::pmr::memory_resource* arena)
      : fr(arena), fc(arena), fv(arena), ur(arena), uc(arena), uv(arena), support(arena),
        fr_local(arena), fc_local(arena), uo1(arena), uo2(arena), uw(arena), up(arena),
        tptr(arena), tc(arena), tv(arena) {}
  Index constraint = 0;                 // global constraint index i
  std::pmr::vector<Index> fr;           // full (both triangles) entry list: rows
  std::pmr::vector<Index> fc;           //   columns
  std::pmr::vector<double> fv;          //   values
  std::pmr::vector<Index> ur;           // upper-triangle entries (as stored)
  std::pmr::vector<Index> uc;
  std::pmr::vector<double> uv;
  std::pmr::vector<Index> support;      // K: sorted unique row/col indices
  std::pmr::vector<Index> fr_local;     // fr mapped to positions in `support`
  std::pmr::vector<Index> fc_local;     // fc mapped to positions in `support`
  // <A, F> = Σ_t uw[t]·(F[uo1[t]] + F[uo2[t]]) over the upper-triangle entries, with column-major
  // offsets uo1 = (r, c), uo2 = (c, r) into an n×n F and uw = value, or value/2 on the diagonal
  // (uo1 = uo2 there; (v/2)·(F + F) rounds exactly like v·F).
  std::pmr::vector<Index> uo1;
  std::pmr::vector<Index> uo2;
  std::pmr::vector<double> uw;
  // Row of each upper-triangle entry in the block's table of F1 products (BlockPlan::pos_o1):
  // <A, F> = Σ_t uw[t]·S[up[t]] with S[p] = F[pos_o1[p]] + F[pos_o2[p]].
  std::pmr::vector<Index> up;
  // The full entry list grouped by fr_local (stable: each group in entry order), for F1's
  // (A W)ᵀ[:, K]: column s gets Σ tv[e]·W[:, tc[e]] over e in [tptr[s], tptr[s+1]). Only for
  // F1 parts with full_support in blocks of order ≤ 64 (the others take one axpy per entry).
  std::pmr::vector<Index> tptr;
  std::pmr::vector<Index> tc;
  std::pmr::vector<double> tv;
  bool full_support = false;  // support == 0..n−1 (then X[:, K] is X)
};

/// FKN's three ways of forming the row a of M in one block.
enum class Kernel : unsigned char { kF1, kF2, kF3 };

struct BlockPlan {
  Index block = 0;
  BlockKind kind = BlockKind::kSymmetric;
  Index n = 0;
  std::vector<ConstraintPart> parts;  // sorted by nnz, densest first
  std::vector<double> suffix_nnz;     // Σ_{b ≥ a} full nnz of parts[b]
  std::vector<int> sparse_pos;        // kSparseLower: value index of pair (a, b), a ≤ b
  std::vector<Kernel> kernel;         // per part (fixed by the data: FKN's cost estimates)
  // The F1 parts in order, and the upper-triangle positions any part has an entry at
  // (column-major offsets (r, c) and (c, r), r ≤ c): the F1 products are tabulated by position
  // with the parts side by side, so that the inner products of one part b with all F1 rows
  // a ≤ b run over contiguous memory (several a at once) instead of one gather chain per pair.
  std::vector<std::size_t> f1_parts;
  std::vector<Index> pos_o1;
  std::vector<Index> pos_o2;
  std::size_t f1_chunk = 0;           // F1 parts per table (memory bound); 0: no table
  // Diagonal blocks: for each position p, the (part, value) pairs with an entry at p.
  std::vector<std::vector<std::pair<Index, double>>> lp_entries;
};

/// Workspace of SchurAssembler::assemble, kept between calls (no allocation per assembly).
struct AssemblyWork {
  Eigen::MatrixXd Tt;               // F1: (A_a W)ᵀ[:, K]
  Eigen::MatrixXd XK;               // F1: X[:, K]
  Eigen::MatrixXd F;                // F1: X[:, K]·Ttᵀ
  std::vector<double> table;        // the F1 table (BlockPlan)
  Eigen::MatrixXd H;                // F2
  Eigen::MatrixXd Ht;
  Eigen::MatrixXd WK;
  Eigen::MatrixXd Xt;               // F3: Xᵀ
};

class SchurAssembler {
 public:
  /// `table_bytes` bounds the memory of the table of F1 products per block (see BlockPlan).
  explicit SchurAssembler(const Problem& problem, std::size_t table_bytes = kTableBytes);
  static constexpr std::size_t kTableBytes = std::size_t{8} << 20;
  /// Chooses the storage and, for kSparseLower, builds the pattern of M in `m`.
  void prepare(SchurStorage storage, SchurMatrix& m);
  /// Fraction of the lower triangle of M that is structurally nonzero.
  [[nodiscard]] double density() const { return density_; }
  /// Parts (constraint, symmetric block) per FKN kernel, {F1, F2, F3}, and of them the F1
  /// parts whose rows go through a table (for tests and diagnostics).
  [[nodiscard]] std::array<Index, 4> kernel_counts() const;
  /// M := Σ_blocks tr(A_i X A_j W) with W = Z⁻¹ (lower triangle).
  void assemble(const BlockMatrix& X, const BlockMatrix& W, SchurMatrix& m) const;

 private:
  Index m_ = 0;
  // The parts' lists: tens of thousands of small vectors on problems with many small blocks
  // (SDPLIB truss2: ≈ 7 000 allocations, 10 % of its instructions in building and freeing
  // them). Declared before plans_, so destroyed after them; held by pointer, so a moved
  // assembler's parts keep a valid resource.
  std::unique_ptr<std::pmr::monotonic_buffer_resource> arena_ =
      std::make_unique<std::pmr::monotonic_buffer_resource>();
  std::vector<BlockPlan> plans_;
  mutable AssemblyWork work_;  // workspace of assemble() (so: one thread at a time)
  double density_ = 1.0;
  double pattern_nnz_ = 0;
};

}  // namespace delaylmi::sdp::detail
