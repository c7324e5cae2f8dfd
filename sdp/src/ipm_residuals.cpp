// Residuals of an iterate and the optimality measure (ipm_residuals.hpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "ipm_residuals.hpp"

namespace delaylmi::sdp::detail {

ProblemData::ProblemData(const Problem& problem)
    : p(problem),
      C(to_dense(problem.C, problem.blocks)),
      norm_b(problem.b.norm()),
      norm_C(frobenius_norm(problem.C)),
      n_total(static_cast<double>(problem.total_dimension())) {}

void compute_residuals(const ProblemData& data, const ConstraintOperator& op,
                       const Settings& s, const BlockMatrix& X, const Eigen::VectorXd& y,
                       const BlockMatrix& Z, Residuals& r, Workspace& ws) {
  const Problem& p = data.p;
  op.apply(X, r.Rp);
  r.Rp = p.b - r.Rp;
  BlockMatrix& Aty = ws.At;
  op.adjoint(y, Aty);
  r.Rd = data.C;
  double xz = 0;
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    r.Rd.blocks[k] -= Aty.blocks[k] + Z.blocks[k];
    xz += X.blocks[k].cwiseProduct(Z.blocks[k]).sum();
  }
  r.pobj = inner(p.C, X, p.blocks);
  r.dobj = p.b.dot(y);
  r.pinf = r.Rp.norm() / (1 + data.norm_b);
  r.dinf = frobenius_norm(r.Rd) / (1 + data.norm_C);
  const double denom = 1 + std::abs(r.pobj) + std::abs(r.dobj);
  r.gap = std::abs(r.pobj - r.dobj) / denom;
  r.xz_gap = std::abs(xz) / denom;
  r.mu = xz / data.n_total;
  // Rounding floors: eps times the sums of absolute values that the residuals are computed
  // from — ⟨|A_i|, |X|⟩ for A(X), Σ|y_i||A_i| for A*(y), |b_i y_i| and ⟨|C|, |X|⟩ for the
  // objectives. With a huge y (hinf12: a polished point with A*(y) ≈ 1e12 cancelling against
  // C − Z) the computed residual can be 0 while the same point evaluated in another order
  // misses by 4e-4: such a point must not be called optimal.
  constexpr double eps = std::numeric_limits<double>::epsilon();
  Eigen::VectorXd& ax_abs = ws.ax_abs;
  BlockMatrix& aty_abs = ws.At;  // A*(y) is used up
  op.absolute_sums(X, y, ax_abs, aty_abs);
  double cx_abs = 0;
  for (const auto& part : p.C.parts) {
    const auto b = static_cast<std::size_t>(part.block);
    for (std::size_t t = 0; t < part.value.size(); ++t) {
      const Index row = part.row[t];
      const Index col = part.col[t];
      const bool diag = data.is_diag(b);
      const double x = diag ? X.blocks[b](row, 0) : X.blocks[b](row, col);
      cx_abs += (!diag && row != col ? 2.0 : 1.0) * std::abs(part.value[t] * x);
    }
  }
  r.pinf_floor = eps * (ax_abs.norm() + data.norm_b) / (1 + data.norm_b);
  r.dinf_floor =
      eps * (frobenius_norm(aty_abs) + data.norm_C + frobenius_norm(Z)) / (1 + data.norm_C);
  r.gap_floor = eps * (p.b.cwiseProduct(y).cwiseAbs().sum() + cx_abs) / denom;
  // Where the verdict may hinge on it, ⟨X, Z⟩ again in double-double (the plain sum's error
  // ≈ eps·Σ|X_ij Z_ij| can exceed the tolerance near the optimum, where the terms cancel; the
  // accurate sum costs a software fma per entry on baseline x86-64, so not every time).
  if (std::max(r.gap, r.gap_floor) <= s.tol_gap_rel &&
      std::max(r.pinf, r.pinf_floor) <= s.tol_feas_rel &&
      std::max(r.dinf, r.dinf_floor) <= s.tol_feas_rel) {
    r.xz_gap = std::abs(accurate_inner(X, Z)) / denom;
  }
}

double optimality_measure(const Residuals& r, const Settings& s) {
  // Every term is tested for finiteness: std::max passes a NaN through only in some argument
  // positions, and a NaN residual must never count as within tolerance.
  const double terms[] = {std::max(r.gap, r.gap_floor) / s.tol_gap_rel,
                          r.xz_gap / s.tol_gap_rel,
                          std::max(r.pinf, r.pinf_floor) / s.tol_feas_rel,
                          std::max(r.dinf, r.dinf_floor) / s.tol_feas_rel};
  double m = 0;
  for (const double t : terms) {
    if (!std::isfinite(t)) return kInf;
    m = std::max(m, t);
  }
  return m;
}

}  // namespace delaylmi::sdp::detail
