// The shifted re-solve of the rigorous bounds (rigorous_shifted.hpp; docs/sdp-solver.md §8).
// Nothing here enters a bound directly: b' and X̃' + ε·I are formed in plain floating point,
// and the proof (the callback) is done against the original data.
#include "rigorous_shifted.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

}  // namespace

Side equality_side_shifted(const Problem& p, const BlockMatrix& X, Side failed,
                           const EqualityProof& prove, const VerifyOptions& options) {
  if (failed.status != BoundStatus::kNoInteriorEqualityForm || options.max_shifted_resolves <= 0)
    return failed;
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
    Side s = prove(shifted_back(p, point.X, epsilon));
    if (s.status == BoundStatus::kFinite) {
      s.reason = fmt::format("shifted re-solve, ε = {:.3g} (X = X' + ε·I, {}{}): {}", epsilon,
                             to_string(r.status),
                             attempt > 1 ? fmt::format(", attempt {}", attempt) : "", s.reason);
      return s;
    }
    tried.push_back(fmt::format("ε = {:.3g} ({}): {}", epsilon, to_string(r.status),
                                s.status == BoundStatus::kNoInteriorEqualityForm
                                    ? fmt::format("shortfall {:.3g}", s.shortfall)
                                    : std::string(to_string(s.status))));
    if (s.status != BoundStatus::kNoInteriorEqualityForm) break;
  }
  std::string list;
  for (const auto& t : tried) list += (list.empty() ? "" : "; ") + t;
  failed.reason += fmt::format("; nor from the shifted re-solves X = X' + ε·I: {}", list);
  return failed;
}

}  // namespace delaylmi::sdp::rigorous
