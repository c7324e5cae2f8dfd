#pragma once
// The Newton system of the interior-point method solved in double-double arithmetic (≈ 106
// significant bits, double_double.hpp), for the end game of ill-conditioned problems.
//
// Why: near the optimum of a degenerate problem (hinf1, hinf4: no strictly complementary
// solution; M's condition grows like ‖Z⁻¹‖·‖X‖) the Schur complement M = [tr(A_i L A_j R)]
// assembled and factored in double is so inaccurate that its dy leaves a primal residual
// b − A(X + dX) of 1e-9…1e-7 after a full step, whatever refinement does (refinement with the
// double factor converges only while cond(M)·ε < 1). The method then stalls with a relative
// gap of 1e-6. In double-double the same system, built from the same double iterates (L, R,
// Z⁻¹, X, Rd and the corrector term are exact inputs), is solved consistently to
// ≈ 1e-32·cond(M): the defect A(dX) − Rp shrinks to the rounding of dX to double.
//
// Outputs (dy, dX, dZ) are rounded to double; nothing else of the method changes (but the
// solver takes the NT direction, L = R = W, once it uses this: see ipm_newton.cpp). Cost per
// iteration, with K_j the rows of A_j's support in a block of order n: Σ_j (2·nnz_j·n +
// |K_j|·n²) for the products L A_j R, Σ_blocks parts·nnz/2 for M's entries (read on A_i's
// entries only), m³/3 for the Cholesky factor, 4n³ per block for the right-hand sides and dX;
// each a double-double operation (≈ 12 double operations in the unnormalised updates of the
// factor, the products and the triangular solves; ≈ 20 in the renormalised inner products of
// M's entries). estimated_work() returns that
// count, for the caller's budget. On x86-64 the kernels also exist compiled for AVX2 and FMA,
// used when the CPU has them (same results; see extended_newton.cpp).

#include <vector>

#include <sdp/problem.hpp>

#include "double_double.hpp"

namespace delaylmi::sdp::detail {

class ExtendedNewton {
 public:
  /// kAuto: the AVX2+FMA kernels where the CPU has them, else the baseline ones (the same
  /// numbers, bit for bit; kBaseline forces the latter, for tests).
  enum class Kernels { kAuto, kBaseline };
  explicit ExtendedNewton(const Problem& p, Kernels kernels = Kernels::kAuto);

  /// Whether kAuto uses the AVX2+FMA kernels on this CPU.
  [[nodiscard]] static bool fma_kernels_available();

  /// Operation count of one solve() (see the file comment), an estimate for budgets.
  [[nodiscard]] double estimated_work() const { return work_; }

  /// Assembles M_ij = tr(A_i L A_j R) and its Cholesky factor for the following solve()s
  /// (the predictor and the corrector of one iteration share them). False if M is not
  /// positive definite in double-double.
  bool factor(const BlockMatrix& L, const BlockMatrix& R);

  /// After a successful factor(), with its M (whose L, R must be passed again): solves
  /// M dy = b − target·A(W) + A(sym(L Rd R)) + A(second) and returns dy, dZ = Rd − A*(dy),
  /// dX = target·W − X − sym(L dZ R) − second (second may be null: predictor), all rounded to
  /// double (dX, dZ in the block structure of the problem; diagonal blocks as n×1 columns).
  void solve(const BlockMatrix& L, const BlockMatrix& R, const BlockMatrix& W,
             const BlockMatrix& X, const BlockMatrix& Rd, const BlockMatrix* second,
             double target, Eigen::VectorXd& dy, BlockMatrix& dX, BlockMatrix& dZ) const;

  struct Part {  // one constraint's entries in one block, upper triangle (r ≤ c)
    Index constraint = 0;
    std::vector<Index> row, col;
    std::vector<double> value;
    std::vector<Index> support;  // distinct indices of rows and columns, ascending
  };

 private:
  const Problem& p_;
  Index m_ = 0;
  std::vector<std::vector<Part>> parts_;  // per block, in the order of the constraints
  double work_ = 0;
  bool fma_ = false;  // the AVX2+FMA kernels
  // The factor of M: m×m, column-major, lower triangle, as two arrays (high and low parts of
  // the double-double entries: SIMD-friendly loops).
  std::vector<double> chol_hi_, chol_lo_;
};

}  // namespace delaylmi::sdp::detail
