#pragma once
/// \file
/// The dense kernels of the interior-point iteration: the symmetrised products sym(X T W) with
/// their sparse paths, the inverse from a Cholesky factor, the accurate ⟨X, Z⟩, and the
/// per-block operator patterns that choose the sparse path.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include <sdp/problem.hpp>

namespace delaylmi::sdp::detail {

// Blocks above this order whose middle factor T has at most n²/16 nonzero entries form T W
// from T's entries (2·nnz·n operations) instead of by a dense product (2n³); they also form
// Z⁻¹ by LAPACK (inverse_from_factor). Smaller blocks keep the plain dense code.
constexpr Eigen::Index kSparseProductMinSize = 80;

/// ⟨X, Z⟩ summed in double-double from the exact products X_ij Z_ij: its rounding error is
/// ≈ eps·|⟨X, Z⟩| instead of ≈ eps·Σ|X_ij Z_ij|, which near the optimum, where the terms cancel,
/// can exceed the tolerance (gpp500-1: 1.6e-8 relative for a value of 5.6e-9).
double accurate_inner(const BlockMatrix& X, const BlockMatrix& Z);

/// Symmetric part (M + Mᵀ)/2.
Eigen::MatrixXd sym(const Eigen::MatrixXd& M);

/// M := sym(M) in place, without sym's temporary: the same (a + b)/2 per pair of entries
/// (addition commutes), so the same bits.
void symmetrize(Eigen::MatrixXd& M);

/// W := V⁻¹ from V = L Lᵀ, exactly symmetric. Blocks above kSparseProductMinSize, where Eigen
/// goes through BLAS (EIGEN_USE_BLAS), by LAPACK's dpotri (L⁻¹, then L⁻ᵀ L⁻¹: (2/3)n³
/// operations); else — and in the sanitizer build — by two triangular solves on the identity
/// (2n³), symmetrised.
bool inverse_from_factor(const Eigen::LLT<Eigen::MatrixXd>& llt, Eigen::MatrixXd& W);

/// The nonzero entries of a matrix by columns (workspace of sym_product).
struct SparseColumns {
  std::vector<Index> start;  // column j's entries are start[j] … start[j + 1] − 1
  std::vector<Index> row;
  std::vector<double> value;
};

/// out := sym(X (T W)) through the workspaces TW and XTW, without allocating once the
/// workspaces have their size. With `sparse` (a workspace) and a block of order above
/// kSparseProductMinSize, a T with few nonzero entries forms T W from them.
void sym_product(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T, const Eigen::MatrixXd& W,
                 Eigen::MatrixXd& TW, Eigen::MatrixXd& XTW, Eigen::MatrixXd& out,
                 SparseColumns* sparse = nullptr);

/// The union of the entries of every A_i in one symmetric block, when it is sparse enough
/// that sym(X T W) is cheaper on it than by dense products (T = A*(v) has no entry outside it,
/// and <A_i, ·> reads no entry outside it).
struct OperatorPattern {
  bool sparse = false;
  std::vector<Index> fr, fc;  // full pattern (both triangles)
  std::vector<Index> ur, uc;  // upper triangle (r ≤ c)
  std::vector<double> tv;     // workspace: T at the full pattern
};

/// Per block: the sparse path of the operator products, chosen when the union of the A_i's
/// entries in a symmetric block of order ≥ 16 has at most n²/16 entries (mcp: the diagonal;
/// the dense products cost 2n³).
std::vector<OperatorPattern> operator_patterns(const Problem& p);

/// out := sym(X T W) on the pattern of `op` (zero elsewhere), for symmetric X and T with no
/// entry outside the pattern: TW = T W column by column from the pattern (nnz·n), then
/// (X TW)(r, c) = X(:, r)·TW(:, c) only where the pattern has an entry (2·nnz·n).
void sparse_sym_product(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                        const Eigen::MatrixXd& W, OperatorPattern& op, Eigen::MatrixXd& TW,
                        Eigen::MatrixXd& out);

/// out := sym(X T W) on the pattern of `op` (zero elsewhere) for any symmetric T (Rd has the
/// entries of C and Z besides the A_i's): T W as sym_product forms it, then only the entries
/// that <A_i, ·> reads (2·|pattern|·n).
void pattern_sym_product(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                         const Eigen::MatrixXd& W, const OperatorPattern& op,
                         Eigen::MatrixXd& TW, Eigen::MatrixXd& out, SparseColumns* sparse);

/// max(0, −λmin(V)) over all blocks (DIMACS err2/err4). A block with a Cholesky factor counts
/// as 0: its λmin is at least −(the factorisation's backward error, a small multiple of
/// n·eps·‖V‖₂), the same size as the error of an eigenvalue the symmetric QR algorithm
/// computes, so that eigenvalue's sign would be rounding noise. Only blocks without one — not
/// an iterate of the method, which keeps X and Z factorable — get their eigenvalues (an
/// n = 1600 block's take seconds: qpG11).
double negative_part_of_min_eigenvalue(const BlockMatrix& V, const std::vector<BlockSpec>& spec);

}  // namespace delaylmi::sdp::detail
