// The shifted re-solve of the rigorous bounds (rigorous_shifted.hpp; docs/sdp-solver.md §8).
// Nothing here enters a bound directly: b' and X̃' + ε·I are formed in plain floating point,
// and the proof (the callback) is done against the original data.
#include "rigorous_shifted.hpp"

#include <algorithm>
#include <cmath>

#include <optional>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <fmt/core.h>

#include <sdp/solver.hpp>

namespace delaylmi::sdp::rigorous {

BlockMatrix identity_blocks(const Problem& p) {
  BlockMatrix D = delaylmi::sdp::zeros(p.blocks);
  for (std::size_t j = 0; j < D.blocks.size(); ++j) {
    Eigen::MatrixXd& B = D.blocks[j];
    if (p.blocks[j].kind == BlockKind::kDiagonal) B.setOnes(); else B.setIdentity();
  }
  return D;
}

Problem shifted_into_interior(const Problem& p, double epsilon) {
  Problem q = p;
  q.b = p.b - epsilon * apply_A(p, identity_blocks(p));
  return q;
}

namespace {

// The scale of X̃: its largest diagonal entry (≥ 1), a lower bound of λmax for X̃ ⪰ 0.
double scale_of(const BlockMatrix& X) {
  double scale = 1;
  for (const auto& B : X.blocks) {
    const double d = B.cols() == 1 ? B.col(0).maxCoeff() : B.diagonal().maxCoeff();
    if (std::isfinite(d)) scale = std::max(scale, d);
  }
  return scale;
}

// X̃' + ε·I.
BlockMatrix shifted_back(const Problem& p, BlockMatrix X, double epsilon) {
  const BlockMatrix I = identity_blocks(p);
  for (std::size_t j = 0; j < X.blocks.size(); ++j) X.blocks[j] += epsilon * I.blocks[j];
  return X;
}

// W A W for a sparse symmetric A, per block (dense; a diagonal block: w_p² a_p), through the
// support K of A in each block: W[:, K] A[K, K] W[K, :].
BlockMatrix congruence(const Problem& p, const SparseSymMatrix& A, const BlockMatrix& W) {
  BlockMatrix out = delaylmi::sdp::zeros(p.blocks);
  for (const auto& part : A.parts) {
    const auto j = static_cast<std::size_t>(part.block);
    const Eigen::MatrixXd& B = W.blocks[j];
    if (p.blocks[j].kind == BlockKind::kDiagonal) {
      for (std::size_t e = 0; e < part.value.size(); ++e)
        out.blocks[j](part.row[e], 0) = B(part.row[e], 0) * B(part.row[e], 0) * part.value[e];
      continue;
    }
    std::vector<Index> support(part.row.begin(), part.row.end());
    support.insert(support.end(), part.col.begin(), part.col.end());
    std::sort(support.begin(), support.end());
    support.erase(std::unique(support.begin(), support.end()), support.end());
    const auto k = static_cast<Index>(support.size());
    auto at = [&](Index v) {
      return std::lower_bound(support.begin(), support.end(), v) - support.begin();
    };
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(k, k);
    for (std::size_t e = 0; e < part.value.size(); ++e)
      a(at(part.row[e]), at(part.col[e])) = a(at(part.col[e]), at(part.row[e])) = part.value[e];
    Eigen::MatrixXd wk(B.rows(), k);
    for (Index c = 0; c < k; ++c) wk.col(c) = B.col(support[static_cast<std::size_t>(c)]);
    out.blocks[j] = wk * a * wk.transpose();
  }
  return out;
}

// X̂ = X̃ + W A*(μ) W, W = X̃ + δ·I (δ = 10⁻³ times the scale of X̃), with
// A(W A*(μ) W) = b − A(X̃) (the matrix M_ik = <A_i, W A_k W>), up to three steps while the
// residual drops. Unlike the least-squares correction A*(μ), it is damped by (δ/λmax)² on the
// near-null space of X̃, so the small eigenvalues of X̃ — the shift ε — survive it, and the
// proof's own correction has almost no residual left to remove (control1 is proved with a
// tenth of the ε it needs without it). On a degenerate face, where the constraints restricted
// to the range of X̃ do not span the residual, that part still goes through the near-null
// space (control2). δ > 0 keeps M well enough conditioned to be factored.
BlockMatrix range_correction(const Problem& p, BlockMatrix X, double delta) {
  const Index m = p.num_constraints();
  double residual = (p.b - apply_A(p, X)).norm();
  for (int step = 0; step < 3; ++step) {
    BlockMatrix W = X;
    const BlockMatrix I = identity_blocks(p);
    for (std::size_t j = 0; j < W.blocks.size(); ++j) W.blocks[j] += delta * I.blocks[j];
    Eigen::MatrixXd M(m, m);
    for (Index k = 0; k < m; ++k) {
      const BlockMatrix WAW = congruence(p, p.A[static_cast<std::size_t>(k)], W);
      for (Index i = 0; i < m; ++i)
        M(i, k) = inner(p.A[static_cast<std::size_t>(i)], WAW, p.blocks);
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (M + M.transpose()));
    if (llt.info() != Eigen::Success) break;
    const Eigen::VectorXd mu = llt.solve(p.b - apply_A(p, X));
    const BlockMatrix S = apply_At(p, mu);
    BlockMatrix next = X;
    for (std::size_t j = 0; j < X.blocks.size(); ++j) {
      const Eigen::MatrixXd& B = W.blocks[j];
      if (p.blocks[j].kind == BlockKind::kDiagonal) {
        next.blocks[j] += B.cwiseProduct(S.blocks[j]).cwiseProduct(B);
      } else {
        next.blocks[j] += B * S.blocks[j] * B;
        next.blocks[j] = (0.5 * (next.blocks[j] + next.blocks[j].transpose())).eval();
      }
    }
    const double r = (p.b - apply_A(p, next)).norm();
    if (!(r < residual)) break;
    X = std::move(next);
    residual = r;
  }
  return X;
}

// A constraint <A_i, X> = 0 with A_i ⪰ 0 or A_i ⪯ 0 and A_i ≠ 0 leaves the equality form no
// interior: every feasible X ⪰ 0 has A_i X = 0, so it is singular, and so is every X ⪰ ε·I
// shifted problem's point. (The gpp relaxations: <11ᵀ, X> = 0.) Found in floating point —
// eigenvalues within 10⁻¹² of the block's largest entry — and used only to skip re-solves that
// cannot succeed; the side stays infinite either way. A prefilter on the diagonal (a
// semidefinite matrix with a zero diagonal entry has that row zero) leaves few to decompose.
std::optional<Index> singular_face_constraint(const Problem& p) {
  for (Index i = 0; i < p.num_constraints(); ++i) {
    const SparseSymMatrix& A = p.A[static_cast<std::size_t>(i)];
    if (p.b(i) != 0 || A.parts.empty()) continue;
    int sign = 0;  // +1: all diagonals ≥ 0, −1: ≤ 0
    bool candidate = true;
    for (const auto& part : A.parts) {
      const Index n = p.blocks[static_cast<std::size_t>(part.block)].size;
      Eigen::VectorXd diag = Eigen::VectorXd::Zero(n);
      std::vector<bool> row_used(static_cast<std::size_t>(n), false);
      for (std::size_t e = 0; e < part.value.size(); ++e) {
        if (part.row[e] == part.col[e]) {
          diag(part.row[e]) = part.value[e];
        } else {
          row_used[static_cast<std::size_t>(part.row[e])] = true;
          row_used[static_cast<std::size_t>(part.col[e])] = true;
        }
      }
      for (Index r = 0; r < n && candidate; ++r) {
        const double d = diag(r);
        if (d == 0) {
          candidate = !row_used[static_cast<std::size_t>(r)];
          continue;
        }
        const int sd = d > 0 ? 1 : -1;
        candidate = sign == 0 || sign == sd;
        sign = sd;
      }
      if (!candidate) break;
    }
    if (!candidate || sign == 0) continue;
    bool semidefinite = true;
    for (const auto& part : A.parts) {
      const Index n = p.blocks[static_cast<std::size_t>(part.block)].size;
      if (p.blocks[static_cast<std::size_t>(part.block)].kind == BlockKind::kDiagonal) continue;
      Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
      for (std::size_t e = 0; e < part.value.size(); ++e)
        dense(part.row[e], part.col[e]) = dense(part.col[e], part.row[e]) = sign * part.value[e];
      const double scale = dense.cwiseAbs().maxCoeff();
      const double lmin =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense, Eigen::EigenvaluesOnly)
              .eigenvalues()
              .minCoeff();
      semidefinite = semidefinite && lmin >= -1e-12 * scale;
      if (!semidefinite) break;
    }
    if (semidefinite) return i;
  }
  return std::nullopt;
}

}  // namespace

Side equality_side_shifted(const Problem& p, const BlockMatrix& X, Side failed,
                           const EqualityProof& prove, const VerifyOptions& options) {
  if (failed.status != BoundStatus::kNoInteriorEqualityForm || options.max_shifted_resolves <= 0)
    return failed;
  if (const std::optional<Index> i = singular_face_constraint(p)) {
    failed.reason += fmt::format(
        "; no shifted re-solve: constraint {} has b = 0 and a semidefinite matrix (floating-point "
        "eigenvalues), so every feasible X is singular",
        *i + 1);
    return failed;
  }
  Settings settings = options.settings;
  settings.on_iteration = nullptr;  // the re-solves are part of the verification: no log
  // ε·tr(Z*) is what the shift costs the bound (Z* the optimal slack, up to 10⁶ on the
  // near-null space of X* in the control problems), so ε starts small, near the rounding level
  // of the proof's Cholesky test relative to the scale of X̃, and grows tenfold. (The shortfall
  // measured on the solver's point does not predict the shifted point's: that comes from the
  // re-solve's own residual.)
  double epsilon = 1e-13 * scale_of(X);
  if (!std::isfinite(epsilon)) return failed;
  std::vector<std::string> tried;
  for (int attempt = 1; attempt <= options.max_shifted_resolves; ++attempt, epsilon *= 10) {
    const Result r = solve(shifted_into_interior(p, epsilon), settings);
    if (r.status == Status::kPrimalInfeasible) {
      tried.push_back(fmt::format(
          "ε = {:.3g}: the solver finds the shifted problem infeasible (no X ⪰ ε·I with "
          "A(X) = b)",
          epsilon));
      break;
    }
    const Solution& point = r.solution ? *r.solution : r.last_iterate;
    if (point.X.blocks.size() != p.blocks.size()) {
      tried.push_back(fmt::format("ε = {:.3g}: the re-solve ended {} without a point", epsilon,
                                  to_string(r.status)));
      break;
    }
    Side s = prove(range_correction(p, shifted_back(p, point.X, epsilon), 1e-3 * scale_of(X)));
    if (s.status == BoundStatus::kFinite) {
      s.reason = fmt::format("shifted re-solve, ε = {:.3g} (X = X' + ε·I, re-solve {}{}): {}",
                             epsilon, to_string(r.status),
                             attempt > 1 ? fmt::format(", attempt {}", attempt) : "", s.reason);
      return s;
    }
    tried.push_back(fmt::format("ε = {:.3g} (re-solve {}): X̃' + ε·I not proved, {}", epsilon,
                                to_string(r.status),
                                s.status == BoundStatus::kNoInteriorEqualityForm
                                    ? fmt::format("λmin short by {:.3g}", s.shortfall)
                                    : std::string(to_string(s.status))));
    if (s.status != BoundStatus::kNoInteriorEqualityForm) break;
    // A shifted problem without interior is what makes the solver stall: a larger ε only
    // makes that worse (qap, hinf).
    if (r.status == Status::kNumericalProblems) break;
  }
  std::string list;
  for (const auto& t : tried) list += (list.empty() ? "" : "; ") + t;
  failed.reason += fmt::format("; nor from the shifted re-solves X = X' + ε·I: {}", list);
  return failed;
}

}  // namespace delaylmi::sdp::rigorous
