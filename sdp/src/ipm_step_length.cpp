// Step lengths of the interior-point iteration (ipm_step_length.hpp).
#include "ipm_step_length.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace delaylmi::sdp::detail {

void StepWorkspace::size_for(const std::vector<BlockSpec>& blocks) {
  work.resize(blocks.size());
  sym.resize(blocks.size());
  llt.resize(blocks.size());
  eig.resize(blocks.size());
  trial = zeros(blocks);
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

double max_step(const std::vector<BlockSpec>& blocks, const BlockMatrix& V,
                const BlockMatrix& dV, const std::vector<Eigen::LLT<Eigen::MatrixXd>>& chol_V,
                double max_step_fraction, StepWorkspace& ws, std::size_t& binding) {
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
  const double cap = (1 + 1e-12) / max_step_fraction;
  const std::size_t nb = blocks.size();
  double step = kInf;
  for (std::size_t k = 0; k < nb; ++k) {
    if (blocks[k].kind != BlockKind::kDiagonal) continue;
    const double lmin = (dV.blocks[k].array() / V.blocks[k].array()).minCoeff();
    if (!std::isfinite(lmin)) return std::numeric_limits<double>::quiet_NaN();
    if (lmin < 0) step = std::min(step, -1.0 / lmin);
  }
  // The block that bound the last step of this kind goes first: it usually binds again, and
  // the bound it gives lets the Cholesky test skip the others.
  const std::size_t first = binding < nb ? binding : 0;
  std::size_t new_binding = nb;
  for (std::size_t j = 0; j < nb; ++j) {
    const std::size_t k = j == 0 ? first : (j <= first ? j - 1 : j);
    if (blocks[k].kind == BlockKind::kDiagonal) continue;
    const Eigen::MatrixXd& D = dV.blocks[k];
    if (!D.allFinite()) return std::numeric_limits<double>::quiet_NaN();
    double lmin = 0;
    const auto& llt = chol_V[k];
    // S = L⁻¹ dV L⁻ᵀ (symmetric), λmin(S) < 0 bounds the step.
    if (D.rows() > kLanczosMinSize) {
      lmin = lanczos_min_eigenvalue(llt, D);
    } else {
      const double s = std::min(step, cap);
      Eigen::MatrixXd& T = ws.work[k];
      T = V.blocks[k] + ((1 + kSkipMargin) * s) * D;
      ws.llt[k].compute(T);
      if (ws.llt[k].info() == Eigen::Success) continue;
      Eigen::MatrixXd& S = ws.work[k];
      S = llt.matrixL().solve(D);
      S.transposeInPlace();
      llt.matrixL().solveInPlace(S);
      ws.sym[k] = 0.5 * (S + S.transpose());
      ws.eig[k].compute(ws.sym[k], Eigen::EigenvaluesOnly);
      lmin = ws.eig[k].eigenvalues()(0);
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

bool take_step(const std::vector<BlockSpec>& blocks, BlockMatrix& V, const BlockMatrix& dV,
               double& alpha, StepWorkspace& ws,
               std::vector<Eigen::LLT<Eigen::MatrixXd>>* factors) {
  for (int attempt = 0; attempt < 30; ++attempt, alpha *= 0.9) {
    bool ok = true;
    BlockMatrix& trial = ws.trial;
    for (std::size_t k = 0; k < blocks.size() && ok; ++k) {
      trial.blocks[k] = V.blocks[k];
      trial.blocks[k] += alpha * dV.blocks[k];
      if (blocks[k].kind == BlockKind::kDiagonal) {
        ok = trial.blocks[k].minCoeff() > 0;
      } else {
        ws.llt[k].compute(trial.blocks[k]);
        ok = ws.llt[k].info() == Eigen::Success;
      }
    }
    if (ok) {
      V.blocks.swap(trial.blocks);
      if (factors != nullptr) {
        for (std::size_t k = 0; k < blocks.size(); ++k) {
          if (blocks[k].kind != BlockKind::kDiagonal) std::swap((*factors)[k], ws.llt[k]);
        }
      }
      return true;
    }
  }
  return false;
}

}  // namespace delaylmi::sdp::detail
