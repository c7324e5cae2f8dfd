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
//
// One iteration (Ipm::run), with the files of its steps (ipm.hpp):
//   1. residuals of (X, y, Z), the best iterate kept                     ipm_residuals.cpp
//   2. termination: the polished point, optimality, a Farkas ray, limits  ipm_termination.cpp
//   3. progress: a stall near the optimum switches to the double-double
//      end game (once); any other stall ends at the best iterate          ipm_progress.cpp
//   4. Cholesky factors of X and Z, the scaling (Z⁻¹; NT: W)             ipm_scaling.cpp
//   5. the Schur complement M factored, with diagonal shifts if needed    ipm_newton.cpp
//   6. predictor (σ = 0) and its step lengths to the boundary             ipm_step_length.cpp
//   7. the affine-scaling point, if it is optimal already                 ipm_termination.cpp
//   8. corrector with Mehrotra's centring target σμ and second-order term
//   9. the step, backtracked until X and Z keep Cholesky factors
#include "ipm.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/core.h>

#include "ipm_residuals.hpp"
#include "ipm_step_length.hpp"

namespace delaylmi::sdp::detail {

Ipm::Ipm(const Problem& p, const Settings& s, SchurAssembler assembler,
         std::optional<GramFactor> gram)
    : s_(s), data_(p), op_(p), schur_(std::move(assembler)) {
  gram_.dense = std::move(gram);
}

Result Ipm::run(Clock::time_point t0) {
  set_up(t0);
  NewtonDirection predictor, corrector;
  for (int k = 0;; ++k) {
    iterations_ = k;
    // 1. Residuals.
    residuals(it_.X, it_.y, it_.Z, r_);
    consider_best(it_.X, it_.y, it_.Z, r_);
    // 2. Termination.
    if (auto done = try_polish(k)) return *done;
    if (auto done = check_termination(k)) {
      record(k, 0, 0, 0);
      return *done;
    }
    // 3. Progress.
    if (progress_.assess(r_, best_.measure, s_) == Progress::kTryEndGame && start_end_game(k)) {
      continue;
    }
    if (const auto stall = progress_.stall()) return stop(k, progress_.describe(*stall));
    // 4. Scaling.
    if (!factor_cones()) {
      return stop(k, scaling_.nt ? "iterate left the cone (Cholesky of X or Z, or the NT "
                                   "scaling, failed)"
                                 : "iterate left the cone (Cholesky of X or Z failed)");
    }
    // 5. The Newton system.
    if (const auto failure = factor_newton_system()) return stop(k, *failure);
    // 6. Predictor.
    direction(0.0, nullptr, predictor);
    const StepLengths affine_max = max_steps(predictor);
    const StepLengths affine{std::min(1.0, affine_max.primal), std::min(1.0, affine_max.dual)};
    if (!std::isfinite(affine.primal) || !std::isfinite(affine.dual)) {
      return stop(k, "predictor step became NaN");
    }
    // 7. The affine-scaling point.
    if (auto done = try_affine_point(k, predictor, affine_max)) return *done;
    // 8. Corrector.
    const double target = centring_target(predictor, affine);
    direction(target, &predictor, corrector);
    // 9. Step.
    if (auto done = step(k, corrector, target / r_.mu)) return *done;
  }
}

void Ipm::set_up(Clock::time_point t0) {
  t0_ = t0;
  const Index m = data_.p.num_constraints();
  // Backend choice: CHOLMOD when M is structurally sparse.
  SchurSolverKind kind = s_.schur_solver;
  if (kind == SchurSolverKind::kAuto) {
    kind = (m >= 100 && schur_.assembler.density() < 0.2) ? SchurSolverKind::kCholmod
                                                    : SchurSolverKind::kDense;
  }
  schur_.solver = make_schur_solver(kind);
  schur_.assembler.prepare(schur_.solver->storage(), schur_.M);
  schur_.solver->analyze(schur_.M);
  info_.schur_backend =
      fmt::format("{} (m = {}, structural density of M {:.3f})", schur_.solver->name(), m,
                  schur_.assembler.density());

  // Gram matrix G = [<A_i, A_j>] = M at X = Z = I, same pattern and backend as M.
  if (gram_.dense) {
    gram_.ok = m > 0;
  } else {
    gram_.solver = make_schur_solver(kind);
    schur_.assembler.prepare(gram_.solver->storage(), gram_.G);
    BlockMatrix I = zeros(data_.p.blocks);
    for (std::size_t k = 0; k < data_.p.blocks.size(); ++k) {
      if (data_.is_diag(k)) {
        I.blocks[k].setOnes();
      } else {
        I.blocks[k].setIdentity();
      }
    }
    schur_.assembler.assemble(I, I, gram_.G);
    gram_.solver->analyze(gram_.G);
    gram_.ok = m > 0 && gram_.solver->factorize_in_place(gram_.G).status == FactorStatus::kOk;
  }
  const std::vector<BlockSpec>& blocks = data_.p.blocks;
  scaling_.chol_X.resize(blocks.size());
  scaling_.chol_Z.resize(blocks.size());
  scaling_.Zinv = zeros(blocks);
  step_ws_.size_for(blocks);
  ws_.size_for(blocks);
  schur_.pattern = operator_patterns(data_.p);
  if (s_.direction == sdp::Direction::kNt) enable_nt();
  initial_point();
}

void Workspace::size_for(const std::vector<BlockSpec>& blocks) {
  At = zeros(blocks);  // op.adjoint writes into a sized block matrix
  second = zeros(blocks);
  TW.resize(blocks.size());
  XTW.resize(blocks.size());
  sym.resize(blocks.size());
}

void Ipm::enable_nt() {
  if (scaling_.nt) return;
  scaling_.nt = true;
  scaling_.nts.W = zeros(data_.p.blocks);
  scaling_.nts.G.resize(data_.p.blocks.size());
  scaling_.nts.Ginv.resize(data_.p.blocks.size());
  scaling_.nts.d.resize(data_.p.blocks.size());
  scaling_.nts.eig.resize(data_.p.blocks.size());
  scaling_.nts.ws1.resize(data_.p.blocks.size());
  scaling_.nts.ws2.resize(data_.p.blocks.size());
}

void Ipm::initial_point() {
  // CSDP's default starting point (Borchers 1999, initsoln): X = 10αI, Z = 10βI, y = 0 with
  // α = n·max_i (1 + |b_i|)/(1 + ‖A_i‖_F) and β = (1 + max(max_i ‖A_i‖_F, ‖C‖_F))/√n.
  double alpha = 0;
  double max_norm_A = 0;
  for (Index i = 0; i < data_.p.num_constraints(); ++i) {
    const double nA = frobenius_norm(data_.p.A[static_cast<std::size_t>(i)]);
    max_norm_A = std::max(max_norm_A, nA);
    alpha = std::max(alpha, (1 + std::abs(data_.p.b[i])) / (1 + nA));
  }
  alpha *= data_.n_total;
  const double beta = (1 + std::max(max_norm_A, data_.norm_C)) / std::sqrt(data_.n_total);
  it_.X = zeros(data_.p.blocks);
  it_.Z = zeros(data_.p.blocks);
  for (std::size_t k = 0; k < data_.p.blocks.size(); ++k) {
    if (data_.is_diag(k)) {
      it_.X.blocks[k].setConstant(10 * alpha);
      it_.Z.blocks[k].setConstant(10 * beta);
    } else {
      it_.X.blocks[k].diagonal().setConstant(10 * alpha);
      it_.Z.blocks[k].diagonal().setConstant(10 * beta);
    }
  }
  it_.y = Eigen::VectorXd::Zero(data_.p.num_constraints());
}

void Ipm::consider_best(const BlockMatrix& X, const Eigen::VectorXd& y, const BlockMatrix& Z,
                        const Residuals& r) {
  const double m = measure(r);
  if (m < best_.measure) {
    best_.measure = m;
    best_.point.X = X;
    best_.point.y = y;
    best_.point.Z = Z;
    best_.r = r;
  }
}

void Ipm::restore_best() {
  if (!std::isfinite(best_.measure)) return;
  it_ = best_.point;
  r_ = best_.r;
  scaling_.factored = false;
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

double Ipm::centring_target(const NewtonDirection& pred, StepLengths affine) const {
  double xz_aff = 0;
  for (std::size_t b = 0; b < data_.p.blocks.size(); ++b) {
    xz_aff += (it_.X.blocks[b] + affine.primal * pred.dX.blocks[b])
                  .cwiseProduct(it_.Z.blocks[b] + affine.dual * pred.dZ.blocks[b])
                  .sum();
  }
  const double mu_aff = xz_aff / data_.n_total;
  // Centring (Borchers' CSDP rule): with γ = μ_aff/μ, σ = γ^(αp+αd) of the last step while
  // both residuals are well inside tolerance and the steps were long, else σ = min(γ, 0.9);
  // σ ≤ 1/2 once both residuals are within tolerance.
  const double g = std::max(mu_aff, 0.0) / r_.mu;
  const double tol = s_.tol_feas_rel;
  const double last_ap = progress_.last_primal_step();
  const double last_ad = progress_.last_dual_step();
  double sigma = std::min(g, 0.9);
  if (r_.pinf < 0.1 * tol && r_.dinf < 0.1 * tol && last_ap > 0.2 && last_ad > 0.2 &&
      last_ap + last_ad > 1.0 && g < 1.0) {
    sigma = std::pow(g, last_ap + last_ad);
  }
  if (r_.pinf < 0.9 * tol && r_.dinf < 0.9 * tol) sigma = std::min(sigma, 0.5);
  // Do not aim below the complementarity the gap tolerance needs: a smaller μ only worsens
  // the conditioning of M and of Z⁻¹ and costs primal accuracy in the last iterations.
  const double mu_floor =
      0.25 * s_.tol_gap_rel * (1 + std::abs(r_.pobj) + std::abs(r_.dobj)) / data_.n_total;
  return std::max(sigma * r_.mu, std::min(mu_floor, r_.mu));
}

std::optional<Result> Ipm::step(int k, const NewtonDirection& corr, double sigma) {
  const StepLengths max = max_steps(corr);
  const double gamma = s_.max_step_fraction;
  const double ap = std::min(1.0, gamma * max.primal);
  const double ad = std::min(1.0, gamma * max.dual);
  if (!std::isfinite(ap) || !std::isfinite(ad)) {
    record(k, 0, 0, sigma);
    return finish_best(k, "step length became NaN");
  }
  // The eigenvalue bound is exact only up to rounding: accept a step only when the new
  // iterate has a Cholesky factor, backtracking by 0.9 otherwise.
  double ap_taken = ap;
  double ad_taken = ad;
  if (!take_step(it_.X, corr.dX, ap_taken, &scaling_.chol_X) ||
      !take_step(it_.Z, corr.dZ, ad_taken, &scaling_.chol_Z)) {
    record(k, ap_taken, ad_taken, sigma);
    return finish_best(k, "no step keeps X and Z positive definite");
  }
  record(k, ap_taken, ad_taken, sigma);
  if (schur_.extended_factored) ++info_.extended_iterations;
  progress_.record_step(ap_taken, ad_taken);
  it_.y += ad_taken * corr.dy;
  scaling_.factored = true;  // take_step left the factors of the new X and Z in chol_X, chol_Z
  return std::nullopt;
}

StepLengths Ipm::max_steps(const NewtonDirection& d) {
  const Stopwatch timer(info_.step_seconds);
  StepLengths s;
  s.primal = max_step(data_.p.blocks, it_.X, d.dX, scaling_.chol_X, s_.max_step_fraction,
                      step_ws_, step_ws_.binding[0]);
  s.dual = max_step(data_.p.blocks, it_.Z, d.dZ, scaling_.chol_Z, s_.max_step_fraction,
                    step_ws_, step_ws_.binding[1]);
  return s;
}

bool Ipm::take_step(BlockMatrix& V, const BlockMatrix& dV, double& alpha,
                    std::vector<Eigen::LLT<Eigen::MatrixXd>>* factors) {
  return detail::take_step(data_.p.blocks, V, dV, alpha, step_ws_, factors);
}

void Ipm::residuals(const BlockMatrix& X, const Eigen::VectorXd& y, const BlockMatrix& Z,
                    Residuals& r) {
  compute_residuals(data_, op_, s_, X, y, Z, r, ws_);
}

double Ipm::measure(const Residuals& r) const { return optimality_measure(r, s_); }

}  // namespace delaylmi::sdp::detail
