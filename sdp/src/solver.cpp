// Primal-dual infeasible-start path-following interior-point method for block-diagonal SDPs.
//
// Direction: HKM (Helmberg, Rendl, Vanderbei, Wolkowicz 1996; Kojima, Shindoh, Hara 1997;
// Monteiro 1997) with Mehrotra's predictor-corrector (Mehrotra 1992), as in CSDP (Borchers
// 1999) and SDPA (Fujisawa, Kojima, Nakata 1997). Newton system for the residuals
//   Rp = b − A(X),  Rd = C − A*(y) − Z,  target XZ = σμI (with the corrector term dXp dZp):
//   M dy = b − σμ A(Z⁻¹) + A(X Rd Z⁻¹) + A(dXp dZp Z⁻¹),   M_ij = tr(A_i X A_j Z⁻¹)
//   dZ   = Rd − A*(dy)
//   dX   = σμ Z⁻¹ − X − sym(X dZ Z⁻¹) − sym(dXp dZp Z⁻¹).
// Step lengths to the boundary: α = 1 / max(0, −λmin(L⁻¹ dX L⁻ᵀ)) with X = L Lᵀ.
//
// Option Direction::kNt: the Nesterov-Todd direction (Todd, Toh, Tütüncü 1998; as SDPT3 and
// SeDuMi), with the scaling W = G Gᵀ, W Z W = X, computed per block from X = Lx Lxᵀ,
// Z = Lz Lzᵀ and the eigendecomposition Lxᵀ Z Lx = Q D² Qᵀ: G = Lx Q D^(−1/2), so that
// G⁻¹ X G⁻ᵀ = Gᵀ Z G = D. The same Newton system with X → W and Z⁻¹ → W in M and in the
// dZ term, and the corrector term G K Gᵀ, K = L_D⁻¹(sym(G⁻¹ dXp G⁻ᵀ · Gᵀ dZp G)) with
// L_D(U) = (DU + UD)/2:
//   M dy = b − σμ A(Z⁻¹) + A(W Rd W) + A(G K Gᵀ),   M_ij = tr(A_i W A_j W)
//   dX   = σμ Z⁻¹ − X − W dZ W − G K Gᵀ.
// On diagonal (LP) blocks W = (x/z)^(1/2) and both directions coincide.
#include <sdp/solver.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <new>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "certificate_check.hpp"
#include "constraint_operator.hpp"
#include "dependent_rows.hpp"
#include "double_double.hpp"
#include "extended_newton.hpp"
#include "memory_estimate.hpp"
#include "presolve_equalities.hpp"
#include "schur_assembly.hpp"

#ifdef EIGEN_USE_BLAS
// LAPACK (OpenBLAS): the inverse from a Cholesky factor (gfortran ABI: the length of `uplo`).
extern "C" void dpotri_(const char* uplo, const int* n, double* a, const int* lda, int* info,
                        std::size_t uplo_len);
#endif

namespace delaylmi::sdp {
namespace {

using Clock = std::chrono::steady_clock;
using detail::GramFactor;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kStallIterations = 10;  // iterations without progress (see run())
// A shorter stall: this many iterations without progress, each with both step lengths below
// kShortStep — the method is stuck, typically diverging on an infeasible problem (infp1: the
// steps fall to 1e-2…1e-4 from iteration 2 while <C,X> grows), and the Farkas SDPs of solve()
// decide sooner.
constexpr int kStuckIterations = 4;
// Iterations without progress near the optimum (best measure below kExtendedMeasure) after
// which the Newton system is solved in double-double (Settings::extended_max_work); one is
// enough when that iteration shows the residual stall (long steps, gap not following μ: run()).
// 1e5, not 1e3: tests/data/reliability/stall_sparse_050.dat-s stalls at a relative gap of
// 2e-4 while its primal residual grows from 1e-13 to 50 (measure 2e4 at --tol 1e-8: it ended
// numerical_problems there, and was solved at --tol 1e-6, where the measure was 1e2); from
// the best iterate the end game solves it in 44 iterations (csdp: 25). Of the SDPLIB subset
// only hinf12 (numerical_problems either way) takes a different path.
constexpr int kExtendedAfter = 3;
constexpr double kExtendedMeasure = 1e5;
constexpr double kShortStep = 0.1;
// A candidate Farkas ray X/(−<C,X>) is projected onto A(X) = 0 when its violation is within
// this factor of tol_infeas (dual_infeasibility_certificate).
constexpr double kRayProjectionRange = 1e4;
constexpr Eigen::Index kLanczosMinSize = 80;  // blocks above this size use Lanczos steps
constexpr Eigen::Index kLanczosSteps = 30;
// Blocks above this order whose middle factor T has at most n²/16 nonzero entries form T W
// from T's entries (2·nnz·n operations) instead of by a dense product (2n³); they also form
// Z⁻¹ by LAPACK (inverse_from_factor). Smaller blocks keep the plain dense code.
constexpr Eigen::Index kSparseProductMinSize = 80;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct NewtonDirection {
  BlockMatrix dX;
  BlockMatrix dZ;
  Eigen::VectorXd dy;
};

struct Residuals {
  Eigen::VectorXd Rp;  // b − A(X)
  BlockMatrix Rd;      // C − A*(y) − Z
  double pobj = 0, dobj = 0, pinf = 0, dinf = 0, gap = 0, mu = 0;
  // ⟨X, Z⟩ / (1 + |pobj| + |dobj|) (DIMACS err6). pobj − dobj = ⟨X, Z⟩ + ⟨X, Rd⟩ − yᵀRp: with
  // a huge X or y the last two terms are not small although Rp and Rd are, and the objective
  // gap alone then under-states the distance to the optimum (hinf4, qap10). Both are tested.
  double xz_gap = 0;
  // What rounding alone leaves in pinf, dinf and gap at this point (see Ipm::residuals): a
  // residual below its floor is noise, so optimality is judged on max(value, floor). xz_gap
  // needs none: where it decides, it is summed in double-double (accurate_inner).
  double pinf_floor = 0, dinf_floor = 0, gap_floor = 0;
  [[nodiscard]] bool finite() const {
    return std::isfinite(pobj) && std::isfinite(dobj) && std::isfinite(pinf) &&
           std::isfinite(dinf) && std::isfinite(mu);
  }
};

/// ⟨X, Z⟩ summed in double-double from the exact products X_ij Z_ij: its rounding error is
/// ≈ eps·|⟨X, Z⟩| instead of ≈ eps·Σ|X_ij Z_ij|, which near the optimum, where the terms cancel,
/// can exceed the tolerance (gpp500-1: 1.6e-8 relative for a value of 5.6e-9).
double accurate_inner(const BlockMatrix& X, const BlockMatrix& Z) {
  detail::DD sum;
  for (std::size_t k = 0; k < X.blocks.size(); ++k) {
    const double* x = X.blocks[k].data();
    const double* z = Z.blocks[k].data();
    const Index n = X.blocks[k].size();
    for (Index t = 0; t < n; ++t) sum += detail::two_prod(x[t], z[t]);
  }
  return static_cast<double>(sum);
}

/// Symmetric part (M + Mᵀ)/2.
Eigen::MatrixXd sym(const Eigen::MatrixXd& M) { return 0.5 * (M + M.transpose()); }

/// M := sym(M) in place, without sym's temporary: the same (a + b)/2 per pair of entries
/// (addition commutes), so the same bits.
void symmetrize(Eigen::MatrixXd& M) {
  for (Index j = 0; j < M.cols(); ++j) {
    for (Index i = j; i < M.rows(); ++i) {
      const double v = 0.5 * (M(i, j) + M(j, i));
      M(i, j) = v;
      M(j, i) = v;
    }
  }
}

/// W := V⁻¹ from V = L Lᵀ, exactly symmetric. Blocks above kSparseProductMinSize, where Eigen
/// goes through BLAS (EIGEN_USE_BLAS), by LAPACK's dpotri (L⁻¹, then L⁻ᵀ L⁻¹: (2/3)n³
/// operations); else — and in the sanitizer build — by two triangular solves on the identity
/// (2n³), symmetrised.
bool inverse_from_factor(const Eigen::LLT<Eigen::MatrixXd>& llt, Eigen::MatrixXd& W) {
  const Index n = llt.matrixLLT().rows();
#ifdef EIGEN_USE_BLAS
  if (n > kSparseProductMinSize && n <= std::numeric_limits<int>::max()) {
    W = llt.matrixLLT();
    const int order = static_cast<int>(n);
    int info = 0;
    dpotri_("L", &order, W.data(), &order, &info, 1);
    if (info != 0) return false;
    W.triangularView<Eigen::StrictlyUpper>() = W.transpose();
    return W.allFinite();
  }
#endif
  W.setIdentity(n, n);
  llt.solveInPlace(W);
  symmetrize(W);
  return true;
}

/// The nonzero entries of a matrix by columns (workspace of sym_product).
struct SparseColumns {
  std::vector<Index> start;  // column j's entries are start[j] … start[j + 1] − 1
  std::vector<Index> row;
  std::vector<double> value;
};

/// Fills `s` with T's nonzero entries when there are at most T.size()/16 of them (then true);
/// stops scanning, and returns false, as soon as there are more.
bool sparse_columns(const Eigen::MatrixXd& T, SparseColumns& s) {
  const Index n = T.rows();
  const std::size_t limit = static_cast<std::size_t>(T.size()) / 16;
  s.start.assign(1, 0);
  s.row.clear();
  s.value.clear();
  for (Index j = 0; j < T.cols(); ++j) {
    const double* col = T.col(j).data();
    for (Index i = 0; i < n; ++i) {
      if (col[i] == 0) continue;
      if (s.row.size() == limit) return false;
      s.row.push_back(i);
      s.value.push_back(col[i]);
    }
    s.start.push_back(static_cast<Index>(s.row.size()));
  }
  return true;
}

/// TW := T W; with `sparse` (a workspace) and a block of order above kSparseProductMinSize, a
/// T with few nonzero entries forms it from them: (T W)(:, j) = Σ_k W(k, j) T(:, k), k
/// increasing. The dual direction dZ = Rd − A*(dy) and Rd keep the sparsity of C and the A_i
/// (maxcut, qpG: the graph's edges and the diagonal), so one of the two dense products of
/// sym(X T W) goes.
void product_TW(const Eigen::MatrixXd& T, const Eigen::MatrixXd& W, Eigen::MatrixXd& TW,
                SparseColumns* sparse) {
  const Index n = T.rows();
  if (sparse == nullptr || n <= kSparseProductMinSize || !sparse_columns(T, *sparse)) {
    TW.noalias() = T * W;
    return;
  }
  TW.resize(n, W.cols());
  const Index* start = sparse->start.data();
  const Index* row = sparse->row.data();
  const double* value = sparse->value.data();
  for (Index j = 0; j < W.cols(); ++j) {
    double* col = TW.col(j).data();
    const double* w = W.col(j).data();
    std::fill(col, col + n, 0.0);
    for (Index k = 0; k < n; ++k) {
      const double wk = w[k];
      for (Index e = start[k]; e < start[k + 1]; ++e) col[row[e]] += value[e] * wk;
    }
  }
}

/// out := sym(X (T W)) through the workspaces TW and XTW, without allocating once the
/// workspaces have their size; T W as product_TW forms it.
void sym_product(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T, const Eigen::MatrixXd& W,
                 Eigen::MatrixXd& TW, Eigen::MatrixXd& XTW, Eigen::MatrixXd& out,
                 SparseColumns* sparse = nullptr) {
  product_TW(T, W, TW, sparse);
  XTW.noalias() = X * TW;
  out = 0.5 * (XTW + XTW.transpose());
}

/// The union of the entries of every A_i in one symmetric block, when it is sparse enough
/// that sym(X T W) is cheaper on it than by dense products (T = A*(v) has no entry outside it,
/// and <A_i, ·> reads no entry outside it).
struct OperatorPattern {
  bool sparse = false;
  std::vector<Index> fr, fc;  // full pattern (both triangles)
  std::vector<Index> ur, uc;  // upper triangle (r ≤ c)
  std::vector<double> tv;     // workspace: T at the full pattern
};

/// out := sym(X TW) on the pattern of `op` (zero elsewhere):
/// (X TW)(r, c) = X(:, r)·TW(:, c) only where the pattern has an entry (2·nnz·n).
void sym_product_on_pattern(const Eigen::MatrixXd& X, const Eigen::MatrixXd& TW,
                            const OperatorPattern& op, Eigen::MatrixXd& out) {
  const Index n = X.rows();
  out.setZero(n, n);
  for (std::size_t e = 0; e < op.ur.size(); ++e) {
    const Index r = op.ur[e];
    const Index c = op.uc[e];
    const double f_rc = X.col(r).dot(TW.col(c));
    const double f_cr = r == c ? f_rc : X.col(c).dot(TW.col(r));
    out(r, c) = out(c, r) = 0.5 * (f_rc + f_cr);
  }
}

/// out := sym(X T W) on the pattern of `op` (zero elsewhere), for symmetric X and T with no
/// entry outside the pattern: TW = T W column by column from the pattern (nnz·n), then
/// (X TW)(r, c) = X(:, r)·TW(:, c) only where the pattern has an entry (2·nnz·n).
void sparse_sym_product(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                        const Eigen::MatrixXd& W, OperatorPattern& op, Eigen::MatrixXd& TW,
                        Eigen::MatrixXd& out) {
  const Index n = X.rows();
  const std::size_t nnz = op.fr.size();
  op.tv.resize(nnz);
  for (std::size_t e = 0; e < nnz; ++e) op.tv[e] = T(op.fr[e], op.fc[e]);
  TW.resize(n, n);
  const Index* fr = op.fr.data();
  const Index* fc = op.fc.data();
  const double* tv = op.tv.data();
  for (Index j = 0; j < n; ++j) {
    double* col = TW.col(j).data();
    const double* w = W.col(j).data();
    std::fill(col, col + n, 0.0);
    for (std::size_t e = 0; e < nnz; ++e) col[fr[e]] += tv[e] * w[fc[e]];
  }
  sym_product_on_pattern(X, TW, op, out);
}

/// out := sym(X T W) on the pattern of `op` (zero elsewhere) for any symmetric T (Rd has the
/// entries of C and Z besides the A_i's): T W as product_TW forms it, then only the entries
/// that <A_i, ·> reads (2·|pattern|·n).
void pattern_sym_product(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                         const Eigen::MatrixXd& W, const OperatorPattern& op,
                         Eigen::MatrixXd& TW, Eigen::MatrixXd& out, SparseColumns* sparse) {
  product_TW(T, W, TW, sparse);
  sym_product_on_pattern(X, TW, op, out);
}

/// max(0, −λmin(V)) over all blocks (DIMACS err2/err4). A block with a Cholesky factor counts
/// as 0: its λmin is at least −(the factorisation's backward error, a small multiple of
/// n·eps·‖V‖₂), the same size as the error of an eigenvalue the symmetric QR algorithm
/// computes, so that eigenvalue's sign would be rounding noise. Only blocks without one — not
/// an iterate of the method, which keeps X and Z factorable — get their eigenvalues (an
/// n = 1600 block's take seconds: qpG11).
double negative_part_of_min_eigenvalue(const BlockMatrix& V, const std::vector<BlockSpec>& spec) {
  double lmin = kInf;
  Eigen::LLT<Eigen::MatrixXd> llt;
  for (std::size_t k = 0; k < V.blocks.size(); ++k) {
    const Eigen::MatrixXd& B = V.blocks[k];
    if (spec[k].kind == BlockKind::kDiagonal) {
      lmin = std::min(lmin, B.minCoeff());
      continue;
    }
    llt.compute(B);
    if (B.allFinite() && llt.info() == Eigen::Success) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B, Eigen::EigenvaluesOnly);
    lmin = std::min(lmin, es.eigenvalues()(0));
  }
  return std::max(0.0, -lmin);
}

class Ipm {
 public:
  /// `assembler` must have been built from `p` (the presolve's is reused: it is not cheap),
  /// and `gram`, if given, from `p` too (then the Gram matrix is not assembled and factored
  /// a second time).
  Ipm(const Problem& p, const Settings& s, detail::SchurAssembler assembler,
      std::optional<GramFactor> gram = std::nullopt)
      : p_(p), s_(s), op_(p), assembler_(std::move(assembler)), gram_dense_(std::move(gram)) {}
  /// `t0`: when the solve began (solve_seconds and the time limit include the presolve).
  Result run(Clock::time_point t0);

 private:
  [[nodiscard]] bool is_diag(std::size_t k) const {
    return p_.blocks[k].kind == BlockKind::kDiagonal;
  }
  void initial_point();
  /// From now on the NT direction (its scaling computed by factor_cones; workspaces sized).
  void enable_nt();
  /// r := the residuals of (X, y, Z); r's storage is reused (no allocation once sized).
  void residuals(const BlockMatrix& X, const Eigen::VectorXd& y, const BlockMatrix& Z,
                 Residuals& r) const;
  /// max(gap/tol, xz_gap/tol, pinf/tol, dinf/tol): ≤ 1 iff optimal to tolerance.
  [[nodiscard]] double measure(const Residuals& r) const;
  /// Keeps the iterate with the smallest measure (CSDP keeps its best solution the same way).
  void consider_best(const BlockMatrix& X, const Eigen::VectorXd& y, const BlockMatrix& Z,
                     const Residuals& r);
  void restore_best();
  /// Tries the polished point (exact primal and dual feasibility restored); true if optimal.
  bool polish();
  bool factor_cones();  // Cholesky of X and Z, W = Z⁻¹; false if an iterate left the cone
  /// The NT scaling of symmetric block k from chol_X_[k], chol_Z_[k] (see the file comment);
  /// false unless every computed eigenvalue of Lxᵀ Z Lx is positive and finite (an iterate at
  /// the boundary of the cone to rounding).
  bool nt_scaling(std::size_t k);
  /// The two matrices of the scaling: M_ij = tr(A_i L A_j R), dX ∋ −sym(L dZ R). HKM: L = X,
  /// R = Z⁻¹; NT: L = R = W.
  [[nodiscard]] const BlockMatrix& scale_left() const { return nt_ ? nt_W_ : X_; }
  [[nodiscard]] const BlockMatrix& scale_right() const { return nt_ ? nt_W_ : W_; }
  /// out := the corrector's second-order term of block k: sym(dXp dZp Z⁻¹) (HKM) or G K Gᵀ (NT).
  void second_order_term(std::size_t k, const NewtonDirection& pred, Eigen::MatrixXd& out);
  void direction(double target, const NewtonDirection* predictor, NewtonDirection& d);
  [[nodiscard]] double max_step(const BlockMatrix& dV, bool primal) const;
  /// M·v through the operators, A(L A*(v) R) with L, R of scale_left/right (HKM: X, Z⁻¹),
  /// without the assembled M.
  [[nodiscard]] Eigen::VectorXd schur_operator(const Eigen::VectorXd& v) const;
  /// Chooses, per symmetric block, the sparse path of schur_operator: when the union of the
  /// A_i's entries has at most n²/16 entries (mcp: the diagonal; the dense products cost 2n³).
  void setup_operator_patterns();
  /// Iterative refinement of M dy = rhs against schur_operator (CSDP's device): near the
  /// optimum M is ill-conditioned and the assembled M and the operator that defines dX differ
  /// by rounding; without this the primal residual A(X) − b grows in the last iterations.
  void refine(const Eigen::VectorXd& rhs, Eigen::VectorXd& dy) const;
  /// V += α dV with α reduced by 0.9 until every block of V has a Cholesky factor (≤ 30 tries).
  /// With `factors`, the symmetric blocks' factors of the new V are moved there.
  bool take_step(BlockMatrix& V, const BlockMatrix& dV, double& alpha,
                 std::vector<Eigen::LLT<Eigen::MatrixXd>>* factors = nullptr) const;
  std::optional<Result> check_termination(int k);
  Result finish(Status status, const std::string& message);
  /// Ends with the best iterate seen: optimal if it meets the tolerances, else
  /// kNumericalProblems naming `reason`.
  Result finish_best(int k, const std::string& reason);
  [[nodiscard]] std::string residual_text() const;
  [[nodiscard]] std::string optimal_message() const;
  std::optional<Certificate> primal_infeasibility_certificate() const;
  std::optional<Certificate> dual_infeasibility_certificate() const;
  void record(int k, double ap, double ad, double sigma) const;

  const Problem& p_;
  const Settings& s_;
  detail::ConstraintOperator op_;  // A(·) and A*(·) of p_, compiled once
  detail::SchurAssembler assembler_;
  std::unique_ptr<SchurSolver> schur_solver_;
  std::optional<detail::ExtendedNewton> extended_;  // engaged once the end game switched to it
  bool extended_factored_ = false;  // this iteration's M is factored in double-double
  SchurMatrix M_;
  bool shifted_before_ = false;  // some M needed a diagonal shift: factor copies of M from now
  std::unique_ptr<SchurSolver> gram_solver_;  // factor of G = [<A_i, A_j>]
  SchurMatrix G_;
  std::optional<GramFactor> gram_dense_;  // the presolve's factor, used instead if present
  bool gram_ok_ = false;
  Clock::time_point t0_;

  BlockMatrix C_;  // dense copy of C
  double norm_b_ = 0, norm_C_ = 0;
  double n_total_ = 0;

  BlockMatrix X_, Z_;
  Eigen::VectorXd y_;
  BlockMatrix W_;                                        // Z⁻¹
  bool nt_ = false;                                      // Direction::kNt
  BlockMatrix nt_W_;                                     // NT scaling W (W Z W = X)
  std::vector<Eigen::MatrixXd> nt_G_, nt_Ginv_;          // W = G Gᵀ and G⁻¹, per block
  std::vector<Eigen::VectorXd> nt_d_;                    // G⁻¹ X G⁻ᵀ = Gᵀ Z G = diag(d)
  std::vector<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>> nt_eig_;
  std::vector<Eigen::MatrixXd> nt_ws1_, nt_ws2_;         // workspaces of the NT products
  std::vector<Eigen::LLT<Eigen::MatrixXd>> chol_X_, chol_Z_;
  // chol_X_, chol_Z_ are already the factors of the current X_, Z_ (left by the last step's
  // take_step); cleared by factor_cones and wherever X_ or Z_ are replaced.
  bool cones_factored_ = false;
  Residuals r_;
  Eigen::VectorXd AW_;       // A(Z⁻¹)
  Eigen::VectorXd AXRdW_;    // A(X Rd Z⁻¹) (HKM) or A(W Rd W) (NT)
  Info info_;
  int iterations_ = 0;
  double last_ap_ = 0, last_ad_ = 0;
  double best_measure_ = kInf;
  BlockMatrix best_X_, best_Z_;
  Eigen::VectorXd best_y_;
  Residuals best_r_;
  // Per-block workspaces of max_step (allocated once, in run()).
  mutable std::vector<Eigen::MatrixXd> step_work_, step_sym_;
  mutable std::vector<Eigen::LLT<Eigen::MatrixXd>> step_llt_;
  mutable std::vector<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>> step_eig_;
  mutable std::size_t last_binding_[2] = {0, 0};  // block that bound the last primal/dual step
  // Workspaces of the operators (A*(·), sym(X T W), trial steps), sized in run().
  mutable BlockMatrix ws_At_, ws_second_, ws_trial_, ws_abs_;
  mutable Eigen::VectorXd ws_ax_abs_;  // residuals(): ⟨|A_i|, |X|⟩
  BlockMatrix ws_Xa_, ws_Za_;          // the affine-scaling point tested in run()
  Residuals ws_ra_;                    //   and its residuals (also polish()'s)
  BlockMatrix ws_Xp_, ws_Zp_, ws_polish_;  // polish(): the corrected X, Z; A*(·)
  mutable std::vector<Eigen::MatrixXd> ws_TW_, ws_XTW_, ws_sym_;
  mutable SparseColumns ws_sparse_;  // sym_product's sparse path
  // Per block: the sparse path of schur_operator (set up in run()).
  mutable std::vector<OperatorPattern> op_pattern_;
};

void Ipm::enable_nt() {
  if (nt_) return;
  nt_ = true;
  nt_W_ = zeros(p_.blocks);
  nt_G_.resize(p_.blocks.size());
  nt_Ginv_.resize(p_.blocks.size());
  nt_d_.resize(p_.blocks.size());
  nt_eig_.resize(p_.blocks.size());
  nt_ws1_.resize(p_.blocks.size());
  nt_ws2_.resize(p_.blocks.size());
}

void Ipm::initial_point() {
  // CSDP's default starting point (Borchers 1999, initsoln): X = 10αI, Z = 10βI, y = 0 with
  // α = n·max_i (1 + |b_i|)/(1 + ‖A_i‖_F) and β = (1 + max(max_i ‖A_i‖_F, ‖C‖_F))/√n.
  double alpha = 0;
  double max_norm_A = 0;
  for (Index i = 0; i < p_.num_constraints(); ++i) {
    const double nA = frobenius_norm(p_.A[static_cast<std::size_t>(i)]);
    max_norm_A = std::max(max_norm_A, nA);
    alpha = std::max(alpha, (1 + std::abs(p_.b[i])) / (1 + nA));
  }
  alpha *= n_total_;
  const double beta = (1 + std::max(max_norm_A, norm_C_)) / std::sqrt(n_total_);
  X_ = zeros(p_.blocks);
  Z_ = zeros(p_.blocks);
  for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
    if (is_diag(k)) {
      X_.blocks[k].setConstant(10 * alpha);
      Z_.blocks[k].setConstant(10 * beta);
    } else {
      X_.blocks[k].diagonal().setConstant(10 * alpha);
      Z_.blocks[k].diagonal().setConstant(10 * beta);
    }
  }
  y_ = Eigen::VectorXd::Zero(p_.num_constraints());
}

void Ipm::residuals(const BlockMatrix& X, const Eigen::VectorXd& y, const BlockMatrix& Z,
                    Residuals& r) const {
  op_.apply(X, r.Rp);
  r.Rp = p_.b - r.Rp;
  BlockMatrix& Aty = ws_At_;
  op_.adjoint(y, Aty);
  r.Rd = C_;
  double xz = 0;
  for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
    r.Rd.blocks[k] -= Aty.blocks[k] + Z.blocks[k];
    xz += X.blocks[k].cwiseProduct(Z.blocks[k]).sum();
  }
  r.pobj = inner(p_.C, X, p_.blocks);
  r.dobj = p_.b.dot(y);
  r.pinf = r.Rp.norm() / (1 + norm_b_);
  r.dinf = frobenius_norm(r.Rd) / (1 + norm_C_);
  const double denom = 1 + std::abs(r.pobj) + std::abs(r.dobj);
  r.gap = std::abs(r.pobj - r.dobj) / denom;
  r.xz_gap = std::abs(xz) / denom;
  r.mu = xz / n_total_;
  // Rounding floors: eps times the sums of absolute values that the residuals are computed
  // from — ⟨|A_i|, |X|⟩ for A(X), Σ|y_i||A_i| for A*(y), |b_i y_i| and ⟨|C|, |X|⟩ for the
  // objectives. With a huge y (hinf12: a polished point with A*(y) ≈ 1e12 cancelling against
  // C − Z) the computed residual can be 0 while the same point evaluated in another order
  // misses by 4e-4: such a point must not be called optimal.
  constexpr double eps = std::numeric_limits<double>::epsilon();
  Eigen::VectorXd& ax_abs = ws_ax_abs_;
  BlockMatrix& aty_abs = ws_abs_;
  op_.absolute_sums(X, y, ax_abs, aty_abs);
  double cx_abs = 0;
  for (const auto& part : p_.C.parts) {
    const auto b = static_cast<std::size_t>(part.block);
    for (std::size_t t = 0; t < part.value.size(); ++t) {
      const Index row = part.row[t];
      const Index col = part.col[t];
      const double x = is_diag(b) ? X.blocks[b](row, 0) : X.blocks[b](row, col);
      cx_abs += (!is_diag(b) && row != col ? 2.0 : 1.0) * std::abs(part.value[t] * x);
    }
  }
  r.pinf_floor = eps * (ax_abs.norm() + norm_b_) / (1 + norm_b_);
  r.dinf_floor = eps * (frobenius_norm(aty_abs) + norm_C_ + frobenius_norm(Z)) / (1 + norm_C_);
  r.gap_floor = eps * (p_.b.cwiseProduct(y).cwiseAbs().sum() + cx_abs) / denom;
  // Where the verdict may hinge on it, ⟨X, Z⟩ again in double-double (the plain sum's error
  // ≈ eps·Σ|X_ij Z_ij| can exceed the tolerance near the optimum, where the terms cancel; the
  // accurate sum costs a software fma per entry on baseline x86-64, so not every time).
  if (std::max(r.gap, r.gap_floor) <= s_.tol_gap_rel &&
      std::max(r.pinf, r.pinf_floor) <= s_.tol_feas_rel &&
      std::max(r.dinf, r.dinf_floor) <= s_.tol_feas_rel) {
    r.xz_gap = std::abs(accurate_inner(X, Z)) / denom;
  }
}

double Ipm::measure(const Residuals& r) const {
  // ≤ 1 exactly when every optimality criterion holds; NaN-safe (NaN gives +inf).
  const double m = std::max({std::max(r.gap, r.gap_floor) / s_.tol_gap_rel,
                             r.xz_gap / s_.tol_gap_rel,
                             std::max(r.pinf, r.pinf_floor) / s_.tol_feas_rel,
                             std::max(r.dinf, r.dinf_floor) / s_.tol_feas_rel});
  return std::isfinite(m) ? m : kInf;
}

void Ipm::consider_best(const BlockMatrix& X, const Eigen::VectorXd& y, const BlockMatrix& Z,
                        const Residuals& r) {
  const double m = measure(r);
  if (m < best_measure_) {
    best_measure_ = m;
    best_X_ = X;
    best_y_ = y;
    best_Z_ = Z;
    best_r_ = r;
  }
}

bool Ipm::polish() {
  // Near the optimum the remaining residuals are rounding errors of the Newton steps. Remove
  // them directly: X' = X + A*(G⁻¹ Rp) has A(X') = b (least-squares correction with the Gram
  // matrix), Z' = C − A*(y) has no dual residual. Accepted only if X' and Z' stay positive
  // definite; the residuals are then recomputed from scratch like for any iterate.
  // In kept workspaces (polish runs every iteration near the optimum); op_.adjoint sums as
  // apply_At does, to the bit.
  BlockMatrix& Xp = ws_Xp_;
  BlockMatrix& Zp = ws_Zp_;
  BlockMatrix& T = ws_polish_;
  Xp = X_;
  if (gram_ok_ && r_.pinf > 0) {
    Eigen::VectorXd d = r_.Rp;
    if (gram_dense_) {
      gram_dense_->solve(d);
    } else {
      gram_solver_->solve(d);
    }
    op_.adjoint(d, T);
    for (std::size_t k = 0; k < p_.blocks.size(); ++k) Xp.blocks[k] += T.blocks[k];
  }
  Zp = C_;
  op_.adjoint(y_, T);
  for (std::size_t k = 0; k < p_.blocks.size(); ++k) Zp.blocks[k] -= T.blocks[k];
  auto positive_definite = [&](const BlockMatrix& V) {
    for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
      if (is_diag(k)) {
        if (!(V.blocks[k].minCoeff() > 0)) return false;
      } else if (step_llt_[k].compute(V.blocks[k]).info() != Eigen::Success) {
        return false;
      }
    }
    return true;
  };
  const bool x_ok = positive_definite(Xp);
  const bool z_ok = positive_definite(Zp);
  if (!x_ok && !z_ok) return false;
  const BlockMatrix& Xc = x_ok ? Xp : X_;
  const BlockMatrix& Zc = z_ok ? Zp : Z_;
  Residuals& rc = ws_ra_;
  residuals(Xc, y_, Zc, rc);
  consider_best(Xc, y_, Zc, rc);
  if (!(measure(rc) <= 1.0)) return false;
  X_ = Xc;
  Z_ = Zc;
  r_ = rc;
  cones_factored_ = false;
  return true;
}

void Ipm::restore_best() {
  if (!std::isfinite(best_measure_)) return;
  X_ = best_X_;
  y_ = best_y_;
  Z_ = best_Z_;
  r_ = best_r_;
  cones_factored_ = false;
}

bool Ipm::factor_cones() {
  const bool reuse = cones_factored_;  // the same matrices, factored by the same code
  cones_factored_ = false;
  for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
    if (is_diag(k)) {
      if (!(X_.blocks[k].minCoeff() > 0) || !(Z_.blocks[k].minCoeff() > 0)) return false;
      W_.blocks[k] = Z_.blocks[k].cwiseInverse();
      if (nt_) nt_W_.blocks[k] = X_.blocks[k].cwiseProduct(W_.blocks[k]).cwiseSqrt();
      continue;
    }
    if (!reuse) {
      chol_X_[k].compute(X_.blocks[k]);
      chol_Z_[k].compute(Z_.blocks[k]);
    }
    if (chol_X_[k].info() != Eigen::Success || chol_Z_[k].info() != Eigen::Success) return false;
    if (!inverse_from_factor(chol_Z_[k], W_.blocks[k])) return false;
    if (nt_ && !nt_scaling(k)) return false;
  }
  return true;
}

bool Ipm::nt_scaling(std::size_t k) {
  Eigen::MatrixXd& Lx = nt_ws1_[k];
  Eigen::MatrixXd& B = nt_ws2_[k];
  Lx = chol_X_[k].matrixL();
  B.noalias() = chol_Z_[k].matrixU() * Lx;  // Lzᵀ Lx
  Eigen::MatrixXd& T = nt_G_[k];            // Lxᵀ Z Lx = Bᵀ B, exactly symmetric
  T.setZero(B.cols(), B.cols());
  T.selfadjointView<Eigen::Lower>().rankUpdate(B.transpose());
  auto& eig = nt_eig_[k];
  eig.compute(T.selfadjointView<Eigen::Lower>());
  if (eig.info() != Eigen::Success) return false;
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  if (!(lambda.minCoeff() > 0) || !std::isfinite(lambda.maxCoeff())) return false;
  Eigen::VectorXd& d = nt_d_[k];
  d = lambda.cwiseSqrt();
  const Eigen::VectorXd root_d = d.cwiseSqrt();
  const Eigen::MatrixXd& Q = eig.eigenvectors();
  Eigen::MatrixXd& G = nt_G_[k];
  G.noalias() = chol_X_[k].matrixL() * Q;
  G = G * root_d.cwiseInverse().asDiagonal();  // G = Lx Q D^(−1/2)
  B = Q;
  chol_X_[k].matrixU().solveInPlace(B);       // Lx⁻ᵀ Q
  nt_Ginv_[k].noalias() = root_d.asDiagonal() * B.transpose();  // G⁻¹ = D^(1/2) Qᵀ Lx⁻¹
  Eigen::MatrixXd& W = nt_W_.blocks[k];
  W.setZero(G.rows(), G.rows());
  W.selfadjointView<Eigen::Lower>().rankUpdate(G);  // W = G Gᵀ
  W.triangularView<Eigen::StrictlyUpper>() = W.transpose();
  return W.allFinite() && nt_Ginv_[k].allFinite();
}

void Ipm::second_order_term(std::size_t k, const NewtonDirection& pred, Eigen::MatrixXd& out) {
  const auto& dX = pred.dX.blocks[k];
  const auto& dZ = pred.dZ.blocks[k];
  if (!nt_) {
    sym_product(dX, dZ, W_.blocks[k], ws_TW_[k], ws_XTW_[k], out, &ws_sparse_);
    return;
  }
  const auto& G = nt_G_[k];
  const auto& Gi = nt_Ginv_[k];
  const auto& d = nt_d_[k];
  Eigen::MatrixXd& A = nt_ws1_[k];
  Eigen::MatrixXd& B = nt_ws2_[k];
  Eigen::MatrixXd& Xs = ws_TW_[k];
  Eigen::MatrixXd& Zs = ws_XTW_[k];
  A.noalias() = Gi * dX;
  Xs.noalias() = A * Gi.transpose();  // G⁻¹ dXp G⁻ᵀ
  A.noalias() = G.transpose() * dZ;
  Zs.noalias() = A * G;               // Gᵀ dZp G
  B.noalias() = Xs * Zs;
  const Index n = B.rows();
  for (Index j = 0; j < n; ++j) {     // K = L_D⁻¹(sym(B)), K_ij = (B_ij + B_ji)/(d_i + d_j)
    for (Index i = j; i < n; ++i) {
      const double v = (B(i, j) + B(j, i)) / (d[i] + d[j]);
      Xs(i, j) = v;
      Xs(j, i) = v;
    }
  }
  A.noalias() = G * Xs;
  B.noalias() = A * G.transpose();    // G K Gᵀ
  out = sym(B);
}

void Ipm::direction(double target, const NewtonDirection* pred, NewtonDirection& d) {
  // Right-hand side of M dy = b − target·A(W) + A(X Rd W) + A(dXp dZp W) with W = Z⁻¹ (HKM;
  // NT: A(W Rd W) and A(G K Gᵀ) with the NT scaling W, see the file comment).
  BlockMatrix& second = ws_second_;  // sym(dXp dZp W) or G K Gᵀ, corrector only
  if (pred != nullptr) {
    for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
      if (is_diag(k)) {
        second.blocks[k] = pred->dX.blocks[k].cwiseProduct(pred->dZ.blocks[k])
                               .cwiseProduct(W_.blocks[k]);
      } else {
        second_order_term(k, *pred, second.blocks[k]);
      }
    }
  }
  if (extended_factored_) {  // the whole system in double-double (extended_newton.hpp)
    extended_->solve(scale_left(), scale_right(), W_, X_, r_.Rd,
                     pred != nullptr ? &second : nullptr, target, d.dy, d.dX, d.dZ);
    return;
  }
  Eigen::VectorXd rhs = p_.b - target * AW_ + AXRdW_;
  if (pred != nullptr) rhs += op_.apply(second);
  d.dy = rhs;
  schur_solver_->solve(d.dy);
  refine(rhs, d.dy);
  BlockMatrix& Atdy = ws_At_;
  op_.adjoint(d.dy, Atdy);
  d.dZ = r_.Rd;
  if (d.dX.blocks.size() != p_.blocks.size()) d.dX = zeros(p_.blocks);
  const BlockMatrix& left = scale_left();
  const BlockMatrix& right = scale_right();
  for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
    d.dZ.blocks[k] -= Atdy.blocks[k];
    const auto& X = X_.blocks[k];
    const auto& W = W_.blocks[k];
    const auto& L = left.blocks[k];
    const auto& R = right.blocks[k];
    if (is_diag(k)) {
      d.dX.blocks[k] = target * W - X - L.cwiseProduct(d.dZ.blocks[k]).cwiseProduct(R);
    } else {
      sym_product(L, d.dZ.blocks[k], R, ws_TW_[k], ws_XTW_[k], ws_sym_[k], &ws_sparse_);
      d.dX.blocks[k] = target * W - X - ws_sym_[k];
    }
    if (pred != nullptr) d.dX.blocks[k] -= second.blocks[k];
  }
}

void Ipm::setup_operator_patterns() {
  // Only symmetric blocks of order ≥ 16 can take the sparse path. Their distinct upper-triangle
  // positions, in (row, col) order: found with a marker array of n² bytes per block while all
  // of them together stay within kMarkerBytes (no sort of every entry), else by sort + unique.
  constexpr std::size_t kMarkerBytes = std::size_t{16} << 20;
  const std::size_t nb = p_.blocks.size();
  std::vector<std::vector<std::pair<Index, Index>>> upper(nb);
  std::vector<std::vector<unsigned char>> marker(nb);
  auto candidate = [&](std::size_t k) { return !is_diag(k) && p_.blocks[k].size >= 16; };
  std::size_t marker_bytes = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const auto n = static_cast<std::size_t>(p_.blocks[k].size);
    if (candidate(k) && marker_bytes + n * n <= kMarkerBytes) {
      marker[k].assign(n * n, 0);
      marker_bytes += n * n;
    }
  }
  for (const auto& A : p_.A) {
    for (const auto& part : A.parts) {
      const auto k = static_cast<std::size_t>(part.block);
      if (!candidate(k)) continue;
      const Index n = p_.blocks[k].size;
      auto& mark = marker[k];
      for (std::size_t t = 0; t < part.value.size(); ++t) {
        const Index r = std::min(part.row[t], part.col[t]);
        const Index c = std::max(part.row[t], part.col[t]);
        if (!mark.empty()) {
          unsigned char& seen = mark[static_cast<std::size_t>(r + c * n)];
          if (seen != 0) continue;
          seen = 1;
        }
        upper[k].emplace_back(r, c);
      }
    }
  }
  op_pattern_.assign(nb, OperatorPattern{});
  for (std::size_t k = 0; k < nb; ++k) {
    if (!candidate(k)) continue;
    auto& u = upper[k];
    std::sort(u.begin(), u.end());
    u.erase(std::unique(u.begin(), u.end()), u.end());
    const auto n = static_cast<double>(p_.blocks[k].size);
    const double full = 2.0 * static_cast<double>(u.size());
    if (!(full <= n * n / 16)) continue;
    OperatorPattern& op = op_pattern_[k];
    op.sparse = true;
    for (const auto& [r, c] : u) {
      op.ur.push_back(r);
      op.uc.push_back(c);
      op.fr.push_back(r);
      op.fc.push_back(c);
      if (r != c) {
        op.fr.push_back(c);
        op.fc.push_back(r);
      }
    }
  }
}

Eigen::VectorXd Ipm::schur_operator(const Eigen::VectorXd& v) const {
  BlockMatrix& T = ws_At_;
  op_.adjoint(v, T);
  const BlockMatrix& left = scale_left();
  const BlockMatrix& right = scale_right();
  for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
    const auto& L = left.blocks[k];
    const auto& R = right.blocks[k];
    if (is_diag(k)) {
      T.blocks[k] = L.cwiseProduct(T.blocks[k]).cwiseProduct(R);
    } else if (op_pattern_[k].sparse) {
      sparse_sym_product(L, T.blocks[k], R, op_pattern_[k], ws_TW_[k], ws_sym_[k]);
      T.blocks[k].swap(ws_sym_[k]);
    } else {
      sym_product(L, T.blocks[k], R, ws_TW_[k], ws_XTW_[k], ws_sym_[k]);
      T.blocks[k].swap(ws_sym_[k]);
    }
  }
  return op_.apply(T);
}

void Ipm::refine(const Eigen::VectorXd& rhs, Eigen::VectorXd& dy) const {
  // Each pass costs one operator application. The residual r = rhs − M_op dy is exactly the
  // primal residual a full step would leave. Far from the optimum a thousandth of the
  // primal tolerance is enough; near it, refine until three passes bring no improvement.
  // Far from the optimum (all residuals above 1e-3·tolerance⁻¹... i.e. measure > 1e5) the
  // rounding errors are irrelevant next to the residuals themselves: no refinement.
  if (best_measure_ > 1e5) return;
  const double scale = 1 + rhs.norm();
  const double goal = best_measure_ > 1e3 ? 1e-3 * s_.tol_feas_rel * (1 + norm_b_) : 0.0;
  Eigen::VectorXd r = rhs - schur_operator(dy);
  double best = r.norm();
  Eigen::VectorXd best_dy = dy;
  int last_improvement = 0;
  for (int it = 1; it <= 10 && it - last_improvement < 3 && best > goal &&
                   best > 1e-15 * scale;
       ++it) {
    schur_solver_->solve(r);
    dy += r;
    r = rhs - schur_operator(dy);
    const double err = r.norm();
    if (err < best) {
      best = err;
      best_dy = dy;
      last_improvement = it;
    }
  }
  dy = best_dy;
}

/// Estimate of λmin(L⁻¹ D L⁻ᵀ) by the Lanczos method with full reorthogonalisation
/// (deterministic start vector), as the smallest Ritz value minus its residual bound
/// β_k |s_k| (Kahan: an eigenvalue lies within it). O(k n²) instead of O(n³). The step built
/// on it is verified by a Cholesky factorisation in take_step, which backtracks if the
/// estimate was too optimistic.
double lanczos_min_eigenvalue(const Eigen::LLT<Eigen::MatrixXd>& llt, const Eigen::MatrixXd& D) {
  const Index n = D.rows();
  const Index kmax = std::min<Index>(n, kLanczosSteps);
  Eigen::MatrixXd Q(n, kmax + 1);
  Eigen::VectorXd alpha = Eigen::VectorXd::Zero(kmax);
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(kmax);
  Eigen::VectorXd q(n);
  for (Index i = 0; i < n; ++i) q[i] = 1.0 + 0.5 * std::sin(0.7 * static_cast<double>(i) + 0.3);
  Q.col(0) = q.normalized();
  Eigen::VectorXd w(n);
  Index k = 0;
  for (; k < kmax; ++k) {
    w = llt.matrixU().solve(Q.col(k));
    w = (D * w).eval();
    llt.matrixL().solveInPlace(w);
    alpha[k] = Q.col(k).dot(w);
    for (int pass = 0; pass < 2; ++pass) {  // full reorthogonalisation, twice is enough
      w.noalias() -= Q.leftCols(k + 1) * (Q.leftCols(k + 1).transpose() * w);
    }
    beta[k] = w.norm();
    if (!(beta[k] > 1e-14 * (std::abs(alpha[k]) + 1e-300))) {
      ++k;
      beta[k - 1] = 0;
      break;  // invariant subspace: the Ritz values are exact eigenvalues
    }
    Q.col(k + 1) = w / beta[k];
  }
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(k, k);
  for (Index i = 0; i < k; ++i) {
    T(i, i) = alpha[i];
    if (i + 1 < k) T(i, i + 1) = T(i + 1, i) = beta[i];
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(T);
  const double theta = es.eigenvalues()(0);
  const double residual = std::abs(beta[k - 1] * es.eigenvectors()(k - 1, 0));
  return theta - residual;
}

double Ipm::max_step(const BlockMatrix& dV, bool primal) const {
  // Callers use min(1, γ·step) with γ = max_step_fraction < 1 (and min(1, step)), so only a
  // bound below cap = 1/γ matters: the result is exact when below cap, else some value ≥ cap.
  // A block for which V + (1 + δ)·s·dV is positive definite, s = min(bound so far, cap), has
  // a bound above (1 + δ)·s and cannot lower the minimum: its eigenvalues are skipped (one
  // Cholesky factorisation instead of an eigenvalue decomposition). The margin δ keeps every
  // block whose bound is close to the minimum on the eigenvalue path, so the minimum is the
  // same value as without the skipping (a Cholesky test and an eigenvalue of L⁻¹dV L⁻ᵀ can
  // disagree by rounding on which of two nearly equal bounds is smaller). Diagonal blocks
  // first: they are cheap and give the first bound.
  constexpr double kSkipMargin = 1e-3;  // δ
  const double cap = (1 + 1e-12) / s_.max_step_fraction;
  double step = kInf;
  const BlockMatrix& V = primal ? X_ : Z_;
  for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
    if (!is_diag(k)) continue;
    const double lmin = (dV.blocks[k].array() / V.blocks[k].array()).minCoeff();
    if (!std::isfinite(lmin)) return std::numeric_limits<double>::quiet_NaN();
    if (lmin < 0) step = std::min(step, -1.0 / lmin);
  }
  // The block that bound the last step of this kind goes first: it usually binds again, and
  // the bound it gives lets the Cholesky test skip the others.
  std::size_t& binding = last_binding_[primal ? 0 : 1];
  const std::size_t nb = p_.blocks.size();
  const std::size_t first = binding < nb ? binding : 0;
  std::size_t new_binding = nb;
  for (std::size_t j = 0; j < nb; ++j) {
    const std::size_t k = j == 0 ? first : (j <= first ? j - 1 : j);
    if (is_diag(k)) continue;
    const Eigen::MatrixXd& D = dV.blocks[k];
    if (!D.allFinite()) return std::numeric_limits<double>::quiet_NaN();
    double lmin = 0;
    const auto& llt = primal ? chol_X_[k] : chol_Z_[k];
    // S = L⁻¹ dV L⁻ᵀ (symmetric), λmin(S) < 0 bounds the step.
    if (D.rows() > kLanczosMinSize) {
      lmin = lanczos_min_eigenvalue(llt, D);
    } else {
      const double s = std::min(step, cap);
      Eigen::MatrixXd& T = step_work_[k];
      T = V.blocks[k] + ((1 + kSkipMargin) * s) * D;
      step_llt_[k].compute(T);
      if (step_llt_[k].info() == Eigen::Success) continue;
      Eigen::MatrixXd& S = step_work_[k];
      S = llt.matrixL().solve(D);
      S.transposeInPlace();
      llt.matrixL().solveInPlace(S);
      step_sym_[k] = 0.5 * (S + S.transpose());
      step_eig_[k].compute(step_sym_[k], Eigen::EigenvaluesOnly);
      lmin = step_eig_[k].eigenvalues()(0);
    }
    if (!std::isfinite(lmin)) return std::numeric_limits<double>::quiet_NaN();
    if (lmin < 0 && -1.0 / lmin < step) {
      step = -1.0 / lmin;
      new_binding = k;
    }
  }
  binding = new_binding;
  return step;
}

bool Ipm::take_step(BlockMatrix& V, const BlockMatrix& dV, double& alpha,
                    std::vector<Eigen::LLT<Eigen::MatrixXd>>* factors) const {
  for (int attempt = 0; attempt < 30; ++attempt, alpha *= 0.9) {
    bool ok = true;
    BlockMatrix& trial = ws_trial_;
    for (std::size_t k = 0; k < p_.blocks.size() && ok; ++k) {
      trial.blocks[k] = V.blocks[k];
      trial.blocks[k] += alpha * dV.blocks[k];
      if (is_diag(k)) {
        ok = trial.blocks[k].minCoeff() > 0;
      } else {
        step_llt_[k].compute(trial.blocks[k]);
        ok = step_llt_[k].info() == Eigen::Success;
      }
    }
    if (ok) {
      V.blocks.swap(trial.blocks);
      if (factors != nullptr) {
        for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
          if (!is_diag(k)) std::swap((*factors)[k], step_llt_[k]);
        }
      }
      return true;
    }
  }
  return false;
}

std::optional<Certificate> Ipm::primal_infeasibility_certificate() const {
  // Farkas: y with A*(y) ⪯ 0 and bᵀy > 0 proves (P) infeasible. Since Z ⪰ 0,
  // A*(y) = C − Rd − Z ⪯ C − Rd, so ‖C − Rd‖_F / bᵀy bounds λmax(A*(y / bᵀy)) cheaply.
  if (!(r_.dobj > 0)) return std::nullopt;
  double bound_sq = 0;
  for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
    bound_sq += (C_.blocks[k] - r_.Rd.blocks[k]).squaredNorm();
  }
  if (!(std::sqrt(bound_sq) / r_.dobj <= 1e3 * s_.tol_infeas)) return std::nullopt;
  Certificate c;
  c.kind = Certificate::Kind::kPrimalInfeasible;
  c.y = y_ / r_.dobj;
  if (!detail::certificate_stands(p_, c, s_, {&X_, nullptr, nullptr})) return std::nullopt;
  return c;
}

std::optional<Certificate> Ipm::dual_infeasibility_certificate() const {
  // Farkas: X ⪰ 0 with A(X) = 0 and <C,X> < 0 proves (D) infeasible. X ≻ 0 here, and
  // A(X) = b − Rp exactly, so the scaled iterate X / (−<C,X>) is the candidate.
  if (!(r_.pobj < 0)) return std::nullopt;
  const double violation = (p_.b - r_.Rp).norm() / (-r_.pobj);
  if (!(violation <= kRayProjectionRange * s_.tol_infeas)) return std::nullopt;
  Certificate c;
  c.kind = Certificate::Kind::kDualInfeasible;
  c.X = X_;
  for (auto& b : c.X.blocks) b /= -r_.pobj;
  c.violation = apply_A(p_, c.X).norm();  // recomputed from the data
  const detail::RayEvidence evidence{nullptr, &y_, &Z_};
  if (c.violation <= s_.tol_infeas) {
    if (!detail::certificate_stands(p_, c, s_, evidence)) return std::nullopt;
    return c;
  }
  // Not yet a ray to tolerance, but close: remove A(X̂) by the least-squares correction
  // X̃ = X̂ − A*(G⁻¹ A(X̂)) (the Gram matrix, as in polish) and accept X̃ / (−<C,X̃>) if it
  // is still positive semidefinite (smallest eigenvalue ≥ 0) — often several iterations
  // before X̂ itself is (infp1/infp2: the main iteration stalls first).
  if (!gram_ok_) return std::nullopt;
  Eigen::VectorXd d = apply_A(p_, c.X);
  if (gram_dense_) {
    gram_dense_->solve(d);
  } else {
    gram_solver_->solve(d);
  }
  const BlockMatrix corr = apply_At(p_, d);
  for (std::size_t k = 0; k < p_.blocks.size(); ++k) c.X.blocks[k] -= corr.blocks[k];
  const double cx = inner(p_.C, c.X, p_.blocks);
  if (!(cx < 0)) return std::nullopt;
  for (auto& b : c.X.blocks) b /= -cx;
  if (!(min_eigenvalue(c.X, p_.blocks) >= 0)) return std::nullopt;
  if (!detail::certificate_stands(p_, c, s_, evidence)) return std::nullopt;
  return c;
}

void Ipm::record(int k, double ap, double ad, double sigma) const {
  if (!s_.on_iteration) return;
  IterationRecord rec;
  rec.iteration = k;
  rec.primal_objective = r_.pobj;
  rec.dual_objective = r_.dobj;
  rec.gap_rel = r_.gap;
  rec.primal_infeasibility = r_.pinf;
  rec.dual_infeasibility = r_.dinf;
  rec.mu = r_.mu;
  rec.primal_step = ap;
  rec.dual_step = ad;
  rec.sigma = sigma;
  s_.on_iteration(rec);
}

std::string Ipm::residual_text() const {
  std::string t = fmt::format(
      "relative gap {:.2e} (<X,Z> {:.2e}), primal infeasibility {:.2e}, dual infeasibility {:.2e}",
      r_.gap, r_.xz_gap, r_.pinf, r_.dinf);
  if (r_.gap_floor > s_.tol_gap_rel || r_.pinf_floor > s_.tol_feas_rel ||
      r_.dinf_floor > s_.tol_feas_rel) {
    t += fmt::format(" (below what rounding resolves at this point: floors {:.1e}, {:.1e}, {:.1e})",
                     r_.gap_floor, r_.pinf_floor, r_.dinf_floor);
  }
  return t;
}

std::string Ipm::optimal_message() const { return "optimal: " + residual_text(); }

Result Ipm::finish_best(int k, const std::string& reason) {
  restore_best();
  if (measure(r_) <= 1.0) return finish(Status::kOptimal, optimal_message());
  return finish(Status::kNumericalProblems,
                fmt::format("{} at iteration {}; best iterate: {}", reason, k, residual_text()));
}

Result Ipm::finish(Status status, const std::string& message) {
  Result res;
  res.status = status;
  info_.iterations = iterations_;
  info_.primal_objective = r_.pobj;
  info_.dual_objective = r_.dobj;
  info_.gap_rel = r_.gap;
  info_.primal_infeasibility = r_.pinf;
  info_.dual_infeasibility = r_.dinf;
  info_.mu = r_.mu;
  info_.message = message;
  if (schur_solver_) info_.factor_seconds += 0;  // accumulated in run()
  // DIMACS errors (unscaled).
  double norm_b1 = p_.b.lpNorm<1>();
  double norm_C1 = 0;
  for (const auto& part : p_.C.parts) {
    for (std::size_t t = 0; t < part.value.size(); ++t) {
      norm_C1 += (part.row[t] == part.col[t] ? 1.0 : 2.0) * std::abs(part.value[t]);
    }
  }
  const bool finite_iterate = r_.finite();
  if (finite_iterate) {
    const double denom = 1 + std::abs(r_.pobj) + std::abs(r_.dobj);
    info_.dimacs.err1 = r_.Rp.norm() / (1 + norm_b1);
    info_.dimacs.err2 = negative_part_of_min_eigenvalue(X_, p_.blocks) / (1 + norm_b1);
    info_.dimacs.err3 = frobenius_norm(r_.Rd) / (1 + norm_C1);
    info_.dimacs.err4 = negative_part_of_min_eigenvalue(Z_, p_.blocks) / (1 + norm_C1);
    info_.dimacs.err5 = (r_.pobj - r_.dobj) / denom;
    info_.dimacs.err6 = accurate_inner(X_, Z_) / denom;
    info_.complementarity_rel = std::abs(info_.dimacs.err6);
  }
  info_.solve_seconds = seconds_since(t0_);
  res.info = info_;
  res.last_iterate = Solution{X_, y_, Z_, r_.pobj, r_.dobj};
  if (status == Status::kOptimal) res.solution = res.last_iterate;
  return res;
}

std::optional<Result> Ipm::check_termination(int k) {
  if (!r_.finite()) {
    return finish_best(k, "an iterate became non-finite");
  }
  if (measure(r_) <= 1.0) return finish(Status::kOptimal, optimal_message());
  if (auto c = primal_infeasibility_certificate()) {
    Result res = finish(Status::kPrimalInfeasible,
                        c->violation > 0
                            ? fmt::format("primal infeasible: y with bᵀy = 1 and λmax(A*(y)) = "
                                          "{:.2e} (no feasible X with tr X < {:.2e})",
                                          c->violation, 1 / c->violation)
                            : std::string("primal infeasible: y with bᵀy = 1 and A*(y) ⪯ 0"));
    res.certificate = std::move(c);
    return res;
  }
  if (auto c = dual_infeasibility_certificate()) {
    Result res = finish(Status::kDualInfeasible,
                        fmt::format("dual infeasible: X ⪰ 0 with <C,X> = −1 and ‖A(X)‖ = {:.2e}",
                                    c->violation));
    res.certificate = std::move(c);
    return res;
  }
  if (k >= s_.max_iterations) {
    restore_best();
    if (measure(r_) <= 1.0) return finish(Status::kOptimal, optimal_message());
    return finish(Status::kMaxIterations,
                  fmt::format("iteration limit {} reached; best iterate: {}", s_.max_iterations,
                              residual_text()));
  }
  if (seconds_since(t0_) > s_.time_limit_seconds) {
    restore_best();
    if (measure(r_) <= 1.0) return finish(Status::kOptimal, optimal_message());
    return finish(Status::kTimeLimit,
                  fmt::format("time limit {:g} s reached after {} iterations; best iterate: {}",
                              s_.time_limit_seconds, k, residual_text()));
  }
  return std::nullopt;
}

Result Ipm::run(Clock::time_point t0) {
  t0_ = t0;
  C_ = to_dense(p_.C, p_.blocks);
  norm_b_ = p_.b.norm();
  norm_C_ = frobenius_norm(p_.C);
  n_total_ = static_cast<double>(p_.total_dimension());
  const Index m = p_.num_constraints();
  // Backend choice: CHOLMOD when M is structurally sparse.
  SchurSolverKind kind = s_.schur_solver;
  if (kind == SchurSolverKind::kAuto) {
    kind = (m >= 100 && assembler_.density() < 0.2) ? SchurSolverKind::kCholmod
                                                    : SchurSolverKind::kDense;
  }
  schur_solver_ = make_schur_solver(kind);
  assembler_.prepare(schur_solver_->storage(), M_);
  schur_solver_->analyze(M_);
  info_.schur_backend =
      fmt::format("{} (m = {}, structural density of M {:.3f})", schur_solver_->name(), m,
                  assembler_.density());

  // Gram matrix G = [<A_i, A_j>] = M at X = Z = I, same pattern and backend as M.
  if (gram_dense_) {
    gram_ok_ = m > 0;
  } else {
    gram_solver_ = make_schur_solver(kind);
    assembler_.prepare(gram_solver_->storage(), G_);
    BlockMatrix I = zeros(p_.blocks);
    for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
      if (is_diag(k)) {
        I.blocks[k].setOnes();
      } else {
        I.blocks[k].setIdentity();
      }
    }
    assembler_.assemble(I, I, G_);
    gram_solver_->analyze(G_);
    gram_ok_ = m > 0 && gram_solver_->factorize_in_place(G_).status == FactorStatus::kOk;
  }
  chol_X_.resize(p_.blocks.size());
  chol_Z_.resize(p_.blocks.size());
  step_work_.resize(p_.blocks.size());
  step_sym_.resize(p_.blocks.size());
  step_llt_.resize(p_.blocks.size());
  step_eig_.resize(p_.blocks.size());
  ws_At_ = zeros(p_.blocks);
  ws_second_ = zeros(p_.blocks);
  ws_trial_ = zeros(p_.blocks);
  ws_abs_ = zeros(p_.blocks);
  ws_polish_ = zeros(p_.blocks);  // op_.adjoint writes into a sized block matrix
  ws_TW_.resize(p_.blocks.size());
  ws_XTW_.resize(p_.blocks.size());
  ws_sym_.resize(p_.blocks.size());
  setup_operator_patterns();
  W_ = zeros(p_.blocks);
  if (s_.direction == sdp::Direction::kNt) enable_nt();
  initial_point();

  NewtonDirection pred, corr;
  double best_merit = kInf;
  double best_feas = kInf;
  double progress_mu = kInf;
  int since_best = 0;
  int short_steps = 0;  // consecutive iterations with both step lengths below kShortStep
  bool extended_tried = false;  // the switch to the double-double system was considered
  for (int k = 0;; ++k) {
    iterations_ = k;
    residuals(X_, y_, Z_, r_);
    consider_best(X_, y_, Z_, r_);
    if (best_measure_ < 1e3 && !(measure(r_) <= 1.0) && polish()) {
      iterations_ = k;
      record(k, 0, 0, 0);
      return finish(Status::kOptimal, optimal_message() + " (after polishing)");
    }
    if (auto done = check_termination(k)) {
      record(k, 0, 0, 0);
      return *done;
    }
    // Progress: the best measure halved, or — while the residuals stay within 10× the best
    // seen — μ halved. The second clause matters when both objectives shrink towards 0 with
    // μ: the relative gap stays ≈ 1 for many iterations although the method converges
    // (tests/data/placement/stepB_ms_tc1.dat-s: μ falls 1e3 → 6e-2 with the gap at 0.97).
    // But not while the objective gap is more than 10× ⟨X, Z⟩ (relative, or the tolerance):
    // then pobj − dobj = ⟨X, Z⟩ + ⟨X, Rd⟩ − yᵀRp is the residual terms', which a smaller μ
    // does not reduce — the stall of the double-precision Newton system (hinf1: μ 1e-6 →
    // 1e-9 with the gap at 7.9e-6 for six iterations before the end game started).
    const double feas = std::max(r_.pinf, r_.dinf) / s_.tol_feas_rel;
    best_feas = std::min(best_feas, feas);
    const bool gap_follows_mu = r_.gap <= 10 * std::max(r_.xz_gap, s_.tol_gap_rel);
    // The stall of the double Newton system shows at once when the last steps were long and
    // the residuals are within tolerance, yet the gap no longer follows μ: the switch to the
    // double-double system need not wait kExtendedAfter iterations then (hinf1 42 → 40,
    // hinf4 32 → 30, qap8 42 → 40, qap10 47 → 45 iterations).
    const bool residual_stall = !gap_follows_mu && feas <= 1.0 && last_ap_ > 0.9 && last_ad_ > 0.9;
    const bool mu_progress = r_.mu < 0.5 * progress_mu &&
                             feas <= 10 * std::max(best_feas, 1.0) && gap_follows_mu;
    if (best_measure_ < 0.5 * best_merit || mu_progress) {
      best_merit = std::min(best_merit, best_measure_);
      progress_mu = std::min(progress_mu, r_.mu);
      since_best = 0;
    } else if ((++since_best >= kExtendedAfter || residual_stall) &&
               !extended_tried &&
               best_measure_ < kExtendedMeasure && s_.extended_max_work > 0) {
      // Stalled near the optimum: typically the defect of the double-precision Newton system
      // (see extended_newton.hpp). Go on from the best iterate with the system in
      // double-double if that is affordable; else the stall rules below decide as before.
      extended_tried = true;
      detail::ExtendedNewton ext(p_);
      info_.extended_work = ext.estimated_work();
      if (ext.estimated_work() <= s_.extended_max_work) {
        extended_.emplace(std::move(ext));
        // And with the NT direction: HKM's iterates on qap8 keep stalling there with steps of
        // 0.1–0.6 even with the exact system; NT's symmetric scaling converges.
        enable_nt();
        record(k, 0, 0, 0);
        restore_best();
        since_best = 0;
        progress_mu = kInf;
        short_steps = 0;
        continue;
      }
    }
    if (since_best > kStallIterations) {
      record(k, 0, 0, 0);
      return finish_best(k, fmt::format("stalled: no progress in {} iterations",
                                        kStallIterations));
    } else if (since_best >= kStuckIterations && short_steps >= kStuckIterations) {
      record(k, 0, 0, 0);
      return finish_best(k, fmt::format("stalled: no progress in {} iterations with steps "
                                        "below {}",
                                        since_best, kShortStep));
    }
    const auto tc = Clock::now();
    const bool in_cone = factor_cones();
    info_.cone_seconds += seconds_since(tc);
    if (!in_cone) {
      record(k, 0, 0, 0);
      return finish_best(k, nt_ ? "iterate left the cone (Cholesky of X or Z, or the NT "
                                  "scaling, failed)"
                                : "iterate left the cone (Cholesky of X or Z failed)");
    }
    if (extended_) {
      // The Newton system in double-double (the end game); the double M only if M is not
      // positive definite in double-double.
      const auto tx = Clock::now();
      extended_factored_ = extended_->factor(scale_left(), scale_right());
      info_.factor_seconds += seconds_since(tx);
    }
    if (!extended_factored_) {
      const auto ts = Clock::now();
      assembler_.assemble(scale_left(), scale_right(), M_);
      info_.schur_seconds += seconds_since(ts);
      auto tf = Clock::now();
      // In place (dense M: no m×m copy) until M first needs a shift; a failed in-place attempt
      // has overwritten M_, so that retry assembles M again, and from then on M is factored
      // from a copy (a near-singular M tends to stay so: qap8/qap10 need 16 shifts). Only the
      // destructive path reads max M_ii beforehand; otherwise M_ is intact when a shift is due.
      const bool in_place =
          !shifted_before_ && schur_solver_->storage() == SchurStorage::kDense;
      double max_diagonal = in_place ? M_.max_diagonal() : 0.0;
      FactorReport fr =
          in_place ? schur_solver_->factorize_in_place(M_) : schur_solver_->factorize(M_);
      if (fr.status == FactorStatus::kNotPositiveDefinite && !in_place) {
        max_diagonal = M_.max_diagonal();
      }
      double shift = 0;
      for (int attempt = 0; fr.status == FactorStatus::kNotPositiveDefinite && attempt < 3;
           ++attempt) {
        // Near-singular M: a documented diagonal shift, grown by 1e-14·10^(2·attempt)·max M_ii.
        const double increment =
            1e-14 * std::pow(100.0, attempt) * std::max(max_diagonal + shift, 1e-300);
        shift += increment;
        ++info_.schur_shifts;
        if (in_place && attempt == 0) {
          info_.factor_seconds += seconds_since(tf);
          const auto tr = Clock::now();
          assembler_.assemble(scale_left(), scale_right(), M_);
          M_.add_to_diagonal(shift);
          info_.schur_seconds += seconds_since(tr);
          tf = Clock::now();
        } else {
          M_.add_to_diagonal(increment);
        }
        shifted_before_ = true;
        fr = schur_solver_->factorize(M_);
      }
      info_.factor_seconds += seconds_since(tf);
      if (fr.status != FactorStatus::kOk) {
        record(k, 0, 0, 0);
        return finish_best(k,
                      "Schur complement factorisation failed: " + fr.message);
      }
    }
    // Per-iteration constants of the double right-hand side (the double-double system forms
    // its own).
    if (!extended_factored_) {
      BlockMatrix& XRdW = ws_At_;
      const BlockMatrix& left = scale_left();
      const BlockMatrix& right = scale_right();
      for (std::size_t b = 0; b < p_.blocks.size(); ++b) {
        if (is_diag(b)) {
          XRdW.blocks[b] =
              left.blocks[b].cwiseProduct(r_.Rd.blocks[b]).cwiseProduct(right.blocks[b]);
        } else if (op_pattern_[b].sparse && p_.blocks[b].size > kSparseProductMinSize) {
          // Only A(·) of it is used: its entries on the A_i's pattern suffice.
          pattern_sym_product(left.blocks[b], r_.Rd.blocks[b], right.blocks[b], op_pattern_[b],
                              ws_TW_[b], XRdW.blocks[b], &ws_sparse_);
        } else {
          sym_product(left.blocks[b], r_.Rd.blocks[b], right.blocks[b], ws_TW_[b], ws_XTW_[b],
                      XRdW.blocks[b], &ws_sparse_);
        }
      }
      op_.apply(XRdW, AXRdW_);
      op_.apply(W_, AW_);
    }

    // Predictor (affine scaling, σ = 0).
    auto td = Clock::now();
    direction(0.0, nullptr, pred);
    info_.direction_seconds += seconds_since(td);
    auto tst = Clock::now();
    const double ap_max_aff = max_step(pred.dX, true);
    const double ad_max_aff = max_step(pred.dZ, false);
    info_.step_seconds += seconds_since(tst);
    const double ap_aff = std::min(1.0, ap_max_aff);
    const double ad_aff = std::min(1.0, ad_max_aff);
    if (!std::isfinite(ap_aff) || !std::isfinite(ad_aff)) {
      record(k, 0, 0, 0);
      return finish_best(k,
                    "predictor step became NaN");
    }
    // The affine-scaling point itself may already be optimal to tolerance (checked once the
    // iterates are close: its residuals cost two operator applications).
    if (best_measure_ < 1e4) {
      BlockMatrix& Xa = ws_Xa_;  // copies into kept storage (no allocation once sized)
      BlockMatrix& Za = ws_Za_;
      Xa = X_;
      Za = Z_;
      double ap_t = std::min(1.0, s_.max_step_fraction * ap_max_aff);
      double ad_t = std::min(1.0, s_.max_step_fraction * ad_max_aff);
      if (take_step(Xa, pred.dX, ap_t) && take_step(Za, pred.dZ, ad_t)) {
        const Eigen::VectorXd ya = y_ + ad_t * pred.dy;
        Residuals& ra = ws_ra_;
        residuals(Xa, ya, Za, ra);
        consider_best(Xa, ya, Za, ra);
        if (measure(ra) <= 1.0) {
          X_ = std::move(Xa);
          Z_ = std::move(Za);
          y_ = ya;
          record(k, ap_t, ad_t, 0);
          r_ = ra;
          iterations_ = k + 1;
          record(k + 1, 0, 0, 0);  // the accepted point, like the last line of any run
          return finish(Status::kOptimal, optimal_message());
        }
      }
    }
    double xz_aff = 0;
    for (std::size_t b = 0; b < p_.blocks.size(); ++b) {
      xz_aff += (X_.blocks[b] + ap_aff * pred.dX.blocks[b])
                    .cwiseProduct(Z_.blocks[b] + ad_aff * pred.dZ.blocks[b])
                    .sum();
    }
    const double mu_aff = xz_aff / n_total_;
    // Centring (Borchers' CSDP rule): with γ = μ_aff/μ, σ = γ^(αp+αd) of the last step while
    // both residuals are well inside tolerance and the steps were long, else σ = min(γ, 0.9);
    // σ ≤ 1/2 once both residuals are within tolerance.
    const double g = std::max(mu_aff, 0.0) / r_.mu;
    const double tol = s_.tol_feas_rel;
    double sigma = std::min(g, 0.9);
    if (r_.pinf < 0.1 * tol && r_.dinf < 0.1 * tol && last_ap_ > 0.2 && last_ad_ > 0.2 &&
        last_ap_ + last_ad_ > 1.0 && g < 1.0) {
      sigma = std::pow(g, last_ap_ + last_ad_);
    }
    if (r_.pinf < 0.9 * tol && r_.dinf < 0.9 * tol) sigma = std::min(sigma, 0.5);

    // Corrector (centring σμ and the second-order term).
    // Do not aim below the complementarity the gap tolerance needs: a smaller μ only worsens
    // the conditioning of M and of Z⁻¹ and costs primal accuracy in the last iterations.
    const double mu_floor =
        0.25 * s_.tol_gap_rel * (1 + std::abs(r_.pobj) + std::abs(r_.dobj)) / n_total_;
    const double target = std::max(sigma * r_.mu, std::min(mu_floor, r_.mu));
    sigma = target / r_.mu;
    td = Clock::now();
    direction(target, &pred, corr);
    info_.direction_seconds += seconds_since(td);
    tst = Clock::now();
    const double gamma = s_.max_step_fraction;
    const double ap = std::min(1.0, gamma * max_step(corr.dX, true));
    const double ad = std::min(1.0, gamma * max_step(corr.dZ, false));
    info_.step_seconds += seconds_since(tst);
    if (!std::isfinite(ap) || !std::isfinite(ad)) {
      record(k, 0, 0, sigma);
      return finish_best(k,
                    "step length became NaN");
    }
    // The eigenvalue bound is exact only up to rounding: accept a step only when the new
    // iterate has a Cholesky factor, backtracking by 0.9 otherwise.
    double ap_taken = ap;
    double ad_taken = ad;
    if (!take_step(X_, corr.dX, ap_taken, &chol_X_) ||
        !take_step(Z_, corr.dZ, ad_taken, &chol_Z_)) {
      record(k, ap_taken, ad_taken, sigma);
      return finish_best(k,
                    "no step keeps X and Z positive definite");
    }
    record(k, ap_taken, ad_taken, sigma);
    if (extended_factored_) ++info_.extended_iterations;
    last_ap_ = ap_taken;
    last_ad_ = ad_taken;
    short_steps = std::max(ap_taken, ad_taken) < kShortStep ? short_steps + 1 : 0;
    y_ += ad_taken * corr.dy;
    cones_factored_ = true;  // take_step left the factors of the new X and Z in chol_X_, chol_Z_
  }
}

}  // namespace

namespace {

void evaluate(const Problem& p, const Solution& s, Info& info);

/// The interior-point method on `work` without the redundant rows of `pre` (their multipliers
/// are 0: A*(y) is unchanged), or with every row when there are none or when the rows turn
/// out not to be implied. `assembler` was built from `work`; `note` is added to the message.
Result solve_rows(const Problem& work, detail::DependentRows& pre,
                  detail::SchurAssembler assembler, const Settings& settings,
                  Clock::time_point t0, std::string note) {
  auto solve_all_rows = [&] {
    Ipm ipm(work, settings, std::move(assembler), std::move(pre.gram));
    Result r = ipm.run(t0);
    r.info.message += note;
    return r;
  };
  if (pre.removed == 0) return solve_all_rows();
  const Index m = work.num_constraints();
  Problem reduced;
  reduced.blocks = work.blocks;
  reduced.C = work.C;
  reduced.b.resize(static_cast<Index>(pre.keep.size()));
  for (std::size_t a = 0; a < pre.keep.size(); ++a) {
    reduced.A.push_back(work.A[static_cast<std::size_t>(pre.keep[a])]);
    reduced.b[static_cast<Index>(a)] = work.b[pre.keep[a]];
  }
  Ipm ipm(reduced, settings, detail::SchurAssembler(reduced));
  Result r = ipm.run(t0);
  auto expand = [&](const Eigen::VectorXd& yr) {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(m);
    for (std::size_t a = 0; a < pre.keep.size(); ++a) y[pre.keep[a]] = yr[static_cast<Index>(a)];
    return y;
  };
  r.last_iterate.y = expand(r.last_iterate.y);
  if (r.solution) r.solution->y = expand(r.solution->y);
  if (r.certificate && r.certificate->kind == Certificate::Kind::kPrimalInfeasible) {
    r.certificate->y = expand(r.certificate->y);
  }
  // Residuals of the full problem: the removed rows are implied up to rounding; recompute.
  const Eigen::VectorXd Rp = work.b - apply_A(work, r.last_iterate.X);
  r.info.primal_infeasibility = Rp.norm() / (1 + work.b.norm());
  if (r.status == Status::kOptimal && !(r.info.primal_infeasibility <= settings.tol_feas_rel)) {
    // The removed rows were only nearly implied: solve with every row instead.
    note += fmt::format(" (the problem without {} nearly dependent rows violated them by {:.2e}: "
                        "solved with every row)",
                        pre.removed, r.info.primal_infeasibility);
    pre.gram.reset();
    return solve_all_rows();
  }
  r.info.message += fmt::format(" ({} linearly dependent constraints removed)", pre.removed) + note;
  return r;
}

/// Presolve (dependent constraints) and the interior-point method, on validated data.
Result solve_validated(const Problem& problem, const Settings& settings) {
  const auto t0 = Clock::now();
  detail::SchurAssembler assembler(problem);
  const Index m = problem.num_constraints();
  // Before the first block-sized allocation (the presolve's identity): refuse a solve that
  // cannot fit. M is dense unless run() will choose CHOLMOD for it.
  const bool sparse_schur = settings.schur_solver == SchurSolverKind::kCholmod ||
                            (settings.schur_solver == SchurSolverKind::kAuto && m >= 100 &&
                             assembler.density() < 0.2);
  if (auto refusal =
          detail::refuse_memory(problem, sparse_schur ? assembler.density() : 1.0, settings)) {
    Result r;
    r.status = Status::kOutOfMemory;
    r.info.message = std::move(*refusal);
    r.info.solve_seconds = seconds_since(t0);
    return r;
  }
  detail::DependentRows pre = detail::find_dependent_constraints(problem, assembler);
  std::string note;
  if (pre.farkas) {
    std::string why;
    if (detail::certificate_stands(problem, *pre.farkas, settings, {}, &why)) {
      Result r;
      r.status = Status::kPrimalInfeasible;
      r.info.message = fmt::format(
          "primal infeasible: linearly dependent constraints with inconsistent right-hand sides "
          "(Farkas y with bᵀy = 1 and A*(y) = 0 up to {:.2e})",
          pre.farkas->violation);
      r.certificate = std::move(pre.farkas);
      r.info.solve_seconds = seconds_since(t0);
      return r;
    }
    // Refused (a ray of huge y, whose rounding exceeds the tolerance): all rows are kept.
    note += fmt::format(" (dependent constraints with inconsistent right-hand sides kept: their "
                        "ray does not pass the certificate test: {})",
                        why);
    pre.removed = 0;
    pre.gram.reset();
    pre.near_dependent.clear();
  }
  if (pre.near_dependent.empty()) {
    Result r = solve_rows(problem, pre, std::move(assembler), settings, t0, note);
    r.info.solve_seconds = seconds_since(t0);
    return r;
  }
  // Nearly dependent rows: solved as their residuals, the result mapped back and re-verified.
  std::vector<double> scales;
  const Problem work = detail::transform_near_dependent(problem, pre.near_dependent, scales);
  note += fmt::format(" ({} nearly dependent constraint(s) kept as their residual: not "
                      "consistent, not exactly dependent)",
                      pre.near_dependent.size());
  Result r = solve_rows(work, pre, detail::SchurAssembler(work), settings, t0, note);
  auto back = [&](Eigen::VectorXd& y) {
    if (y.size() == m) y = detail::untransform_y(pre.near_dependent, scales, y);
  };
  back(r.last_iterate.y);
  if (r.solution) back(r.solution->y);
  if (r.certificate && r.certificate->kind == Certificate::Kind::kPrimalInfeasible) {
    back(r.certificate->y);
  }
  const Solution& point = r.solution ? *r.solution : r.last_iterate;
  if (point.X.blocks.size() == problem.blocks.size() && point.y.size() == m) {
    evaluate(problem, point, r.info);
  }
  if (r.status == Status::kOptimal &&
      !(r.info.primal_infeasibility <= settings.tol_feas_rel &&
        r.info.dual_infeasibility <= settings.tol_feas_rel)) {
    r.status = Status::kNumericalProblems;
    r.solution.reset();
    r.info.message = fmt::format(
        "the problem with nearly dependent rows replaced by their residuals was solved, but on "
        "the original rows: primal infeasibility {:.2e}, dual infeasibility {:.2e}",
        r.info.primal_infeasibility, r.info.dual_infeasibility);
  }
  if (r.certificate) {
    std::string why;
    const detail::RayEvidence evidence{&r.last_iterate.X, &r.last_iterate.y, &r.last_iterate.Z};
    if (!detail::certificate_stands(problem, *r.certificate, settings, evidence, &why)) {
      r.status = Status::kNumericalProblems;
      r.info.message += "; the certificate mapped back to the original rows fails: " + why;
      r.certificate.reset();
    }
  }
  r.info.solve_seconds = seconds_since(t0);
  return r;
}

SparseSymMatrix sparse_identity(const std::vector<BlockSpec>& blocks, double scale) {
  SparseSymMatrix S;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    for (Index i = 0; i < blocks[k].size; ++i) S.add(static_cast<Index>(k), i, i, scale);
  }
  S.canonicalize(SparseSymMatrix::Duplicates::kSum, "I");
  return S;
}

SparseSymMatrix combine(const SparseSymMatrix& A, double a, const SparseSymMatrix& B, double b) {
  SparseSymMatrix S;
  for (const auto& part : A.parts) {
    for (std::size_t t = 0; t < part.value.size(); ++t) {
      S.add(part.block, part.row[t], part.col[t], a * part.value[t]);
    }
  }
  for (const auto& part : B.parts) {
    for (std::size_t t = 0; t < part.value.size(); ++t) {
      S.add(part.block, part.row[t], part.col[t], b * part.value[t]);
    }
  }
  S.canonicalize(SparseSymMatrix::Duplicates::kSum, "combination");
  return S;
}

/// A Farkas ray for (D) as an SDP of its own (used when the main iteration could not reach
/// one): min tr X s.t. A(X) = 0, <C,X> = −1, X ⪰ 0. Its dual, max −y₀ s.t.
/// Σ y_i A_i + y₀C ⪯ I, is strictly feasible, so the method converges when a ray exists.
std::optional<Certificate> dual_ray(const Problem& p, const Settings& settings,
                                    const detail::RayEvidence& evidence) {
  Problem aux;
  aux.blocks = p.blocks;
  aux.A = p.A;
  aux.A.push_back(p.C);
  aux.b = Eigen::VectorXd::Zero(p.num_constraints() + 1);
  aux.b[p.num_constraints()] = -1;
  aux.C = sparse_identity(p.blocks, 1.0);
  const Result r = solve_validated(aux, settings);
  if (r.status != Status::kOptimal) return std::nullopt;
  Certificate c;
  c.kind = Certificate::Kind::kDualInfeasible;
  c.X = r.solution->X;
  const double cx = inner(p.C, c.X, p.blocks);
  if (!(cx < 0)) return std::nullopt;
  for (auto& b : c.X.blocks) b /= -cx;
  if (!(min_eigenvalue(c.X, p.blocks) >= 0)) return std::nullopt;
  if (!detail::certificate_stands(p, c, settings, evidence)) return std::nullopt;
  return c;
}

/// A Farkas ray for (P): y with bᵀy = 1 minimising t = λmax(A*(y)). With j = argmax |b_j|,
/// y_j = (1 − Σ_{i≠j} b_i y_i)/b_j and Â_i = A_i − (b_i/b_j) A_j:
/// max −t s.t. Σ_{i≠j} y_i Â_i − t I ⪯ −A_j/b_j. The ray certifies (P) infeasible if t ≤ tol.
std::optional<Certificate> primal_ray(const Problem& p, const Settings& settings,
                                      const detail::RayEvidence& evidence) {
  const Index m = p.num_constraints();
  if (m == 0) return std::nullopt;
  Index j = 0;
  p.b.cwiseAbs().maxCoeff(&j);
  const double bj = p.b[j];
  if (!(std::abs(bj) > 0)) return std::nullopt;
  Problem aux;
  aux.blocks = p.blocks;
  for (Index i = 0; i < m; ++i) {
    if (i == j) continue;
    aux.A.push_back(combine(p.A[static_cast<std::size_t>(i)], 1.0,
                            p.A[static_cast<std::size_t>(j)], -p.b[i] / bj));
  }
  aux.A.push_back(sparse_identity(p.blocks, -1.0));
  aux.b = Eigen::VectorXd::Zero(m);
  aux.b[m - 1] = -1;
  aux.C = combine(p.A[static_cast<std::size_t>(j)], -1.0 / bj, SparseSymMatrix{}, 0.0);
  const Result r = solve_validated(aux, settings);
  if (r.status != Status::kOptimal) return std::nullopt;
  Certificate c;
  c.kind = Certificate::Kind::kPrimalInfeasible;
  c.y = Eigen::VectorXd::Zero(m);
  double rest = 0;
  for (Index i = 0, a = 0; i < m; ++i) {
    if (i == j) continue;
    c.y[i] = r.solution->y[a++];
    rest += p.b[i] * c.y[i];
  }
  c.y[j] = (1 - rest) / bj;
  if (!detail::certificate_stands(p, c, settings, evidence)) return std::nullopt;
  return c;
}

/// Relative residuals of a point on the original data (the definitions of Info).
void evaluate(const Problem& p, const Solution& s, Info& info) {
  const Eigen::VectorXd Rp = p.b - apply_A(p, s.X);
  const BlockMatrix Aty = apply_At(p, s.y);
  BlockMatrix Rd = to_dense(p.C, p.blocks);
  for (std::size_t k = 0; k < p.blocks.size(); ++k) Rd.blocks[k] -= Aty.blocks[k] + s.Z.blocks[k];
  info.primal_objective = inner(p.C, s.X, p.blocks);
  info.dual_objective = p.b.dot(s.y);
  info.primal_infeasibility = Rp.norm() / (1 + p.b.norm());
  info.dual_infeasibility = frobenius_norm(Rd) / (1 + frobenius_norm(p.C));
  info.gap_rel = std::abs(info.primal_objective - info.dual_objective) /
                 (1 + std::abs(info.primal_objective) + std::abs(info.dual_objective));
}

/// Equalities written as negated LP row pairs are eliminated first (presolve_equalities.hpp);
/// the reduced problem is solved with tolerances tightened by the ratio of the residual
/// normalisations, and the expanded point is re-verified on the original data.
Result solve_with_equality_presolve(const Problem& problem, const Settings& settings) {
  detail::EqualityPresolve pre = detail::presolve_equalities(problem);
  if (pre.empty()) return solve_validated(problem, settings);
  const auto t0 = Clock::now();
  const Problem& red = pre.reduced;
  const double ratio_p = (1 + problem.b.norm()) / (1 + red.b.norm());
  const double ratio_d = (1 + frobenius_norm(problem.C)) / (1 + frobenius_norm(red.C));
  Settings s = settings;
  s.tol_feas_rel = settings.tol_feas_rel * std::min({1.0, ratio_p, ratio_d});
  s.tol_gap_rel = 0.1 * settings.tol_gap_rel;
  Result r = solve_validated(red, s);
  auto expand_point = [&](const Solution& sol) { return detail::expand_solution(pre, problem, sol); };
  r.last_iterate = expand_point(r.last_iterate);
  evaluate(problem, r.last_iterate, r.info);
  const std::string note = fmt::format(" ({} equality constraint(s) given as LP row pairs eliminated)",
                                       pre.steps.size());
  if (r.solution) {
    r.solution = expand_point(*r.solution);
    evaluate(problem, *r.solution, r.info);
    if (!(r.info.primal_infeasibility <= settings.tol_feas_rel &&
          r.info.dual_infeasibility <= settings.tol_feas_rel && r.info.gap_rel <= settings.tol_gap_rel)) {
      r.status = Status::kNumericalProblems;
      r.solution.reset();
      r.info.message = fmt::format(
          "the reduced problem was solved, but on the original data: relative gap {:.2e}, "
          "primal infeasibility {:.2e}, dual infeasibility {:.2e}",
          r.info.gap_rel, r.info.primal_infeasibility, r.info.dual_infeasibility);
    } else {
      r.info.message = "optimal: " + fmt::format("relative gap {:.2e}, primal infeasibility {:.2e}, "
                                                 "dual infeasibility {:.2e}",
                                                 r.info.gap_rel, r.info.primal_infeasibility,
                                                 r.info.dual_infeasibility) + note;
    }
  } else {
    r.info.message += note;
  }
  if (r.certificate) {
    r.certificate = detail::expand_certificate(pre, problem, *r.certificate);
    if (!(r.certificate->violation <= settings.tol_infeas)) {
      r.status = Status::kNumericalProblems;
      r.info.message += fmt::format("; the expanded Farkas ray violates by {:.2e}",
                                    r.certificate->violation);
      r.certificate.reset();
    }
  }
  r.info.solve_seconds = seconds_since(t0);
  return r;
}

/// The solve on validated input; the Farkas SDPs when the iteration neither converged nor
/// found a ray.
Result solve_with_limits(const Problem& problem, const Settings& settings) {
  const auto t0 = Clock::now();
  Result r = solve_with_equality_presolve(problem, settings);
  const bool failed =
      r.status == Status::kNumericalProblems || r.status == Status::kMaxIterations;
  if (!failed) return r;
  // The iteration neither converged nor found a ray: look for a ray by solving the Farkas
  // systems as SDPs of their own (only the side whose residual did not vanish).
  Settings aux = settings;
  aux.on_iteration = nullptr;
  if (std::isfinite(settings.time_limit_seconds)) {
    aux.time_limit_seconds = std::max(1e-3, settings.time_limit_seconds - seconds_since(t0));
  }
  // The iterate the main iteration ended at is the evidence a ray must not contradict.
  const Solution& last = r.last_iterate;
  const bool have_primal = last.X.blocks.size() == problem.blocks.size();
  const bool have_dual = have_primal && last.y.size() == problem.num_constraints() &&
                         last.Z.blocks.size() == problem.blocks.size();
  const detail::RayEvidence evidence{have_primal ? &last.X : nullptr,
                                     have_dual ? &last.y : nullptr, have_dual ? &last.Z : nullptr};
  std::optional<Certificate> cert;
  if (!(r.info.dual_infeasibility <= settings.tol_feas_rel)) {
    cert = dual_ray(problem, aux, evidence);
  }
  if (!cert && !(r.info.primal_infeasibility <= settings.tol_feas_rel)) {
    cert = primal_ray(problem, aux, evidence);
  }
  if (cert) {
    const bool primal = cert->kind == Certificate::Kind::kPrimalInfeasible;
    r.status = primal ? Status::kPrimalInfeasible : Status::kDualInfeasible;
    r.info.message = fmt::format(
        "{} infeasible: the iteration stalled ({}), and the Farkas system solved as an SDP gives "
        "a ray with violation {:.2e}",
        primal ? "primal" : "dual", r.info.message, cert->violation);
    r.certificate = std::move(cert);
    r.solution.reset();
  }
  r.info.solve_seconds = seconds_since(t0);
  return r;
}

}  // namespace

Result solve(const Problem& problem, const Settings& settings) {
  try {
    settings.validate();
    problem.validate();
  } catch (const InvalidInput& e) {
    Result r;
    r.status = Status::kInvalidInput;
    r.info.message = e.what();
    return r;
  }
  try {
    return solve_with_limits(problem, settings);
  } catch (const std::bad_alloc&) {
    Result r;
    r.status = Status::kOutOfMemory;
    r.info.message = fmt::format(
        "out of memory: an allocation failed during the solve (m = {}, {} blocks, total order "
        "{}); a smaller problem or more memory is needed",
        problem.num_constraints(), problem.blocks.size(), problem.total_dimension());
    return r;
  }
}

}  // namespace delaylmi::sdp
