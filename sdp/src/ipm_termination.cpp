// Termination of the interior-point iteration (ipm.hpp): optimality of the iterate, of its
// polished version and of the affine-scaling point; Farkas certificates of infeasibility read
// off the iterate; the iteration and time limits; the result with its DIMACS errors.
#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/core.h>

#include "certificate_check.hpp"
#include "ipm.hpp"

namespace delaylmi::sdp::detail {
namespace {

// A candidate Farkas ray X/(−<C,X>) is projected onto A(X) = 0 when its violation is within
// this factor of tol_infeas (dual_infeasibility_certificate).
constexpr double kRayProjectionRange = 1e4;

}  // namespace

std::optional<Result> Ipm::try_polish(int k) {
  if (!(best_.measure < 1e3 && !(measure(r_) <= 1.0) && polish())) return std::nullopt;
  iterations_ = k;
  record(k, 0, 0, 0);
  return finish(Status::kOptimal, optimal_message() + " (after polishing)");
}

bool Ipm::polish() {
  // Near the optimum the remaining residuals are rounding errors of the Newton steps. Remove
  // them directly: X' = X + A*(G⁻¹ Rp) has A(X') = b (least-squares correction with the Gram
  // matrix), Z' = C − A*(y) has no dual residual. Accepted only if X' and Z' stay positive
  // definite; the residuals are then recomputed from scratch like for any iterate.
  // In kept workspaces (polish runs every iteration near the optimum); op_.adjoint sums as
  // apply_At does, to the bit.
  BlockMatrix& Xp = ws_.candidate.X;
  BlockMatrix& Zp = ws_.candidate.Z;
  BlockMatrix& T = ws_.At;
  Xp = it_.X;
  if (gram_.ok && r_.pinf > 0) {
    Eigen::VectorXd d = r_.Rp;
    gram_.solve(d);
    op_.adjoint(d, T);
    for (std::size_t k = 0; k < data_.p.blocks.size(); ++k) Xp.blocks[k] += T.blocks[k];
  }
  Zp = data_.C;
  op_.adjoint(it_.y, T);
  for (std::size_t k = 0; k < data_.p.blocks.size(); ++k) Zp.blocks[k] -= T.blocks[k];
  auto positive_definite = [&](const BlockMatrix& V) {
    for (std::size_t k = 0; k < data_.p.blocks.size(); ++k) {
      if (data_.is_diag(k)) {
        if (!(V.blocks[k].minCoeff() > 0)) return false;
      } else if (step_ws_.llt[k].compute(V.blocks[k]).info() != Eigen::Success) {
        return false;
      }
    }
    return true;
  };
  const bool x_ok = positive_definite(Xp);
  const bool z_ok = positive_definite(Zp);
  if (!x_ok && !z_ok) return false;
  const BlockMatrix& Xc = x_ok ? Xp : it_.X;
  const BlockMatrix& Zc = z_ok ? Zp : it_.Z;
  Residuals& rc = ws_.candidate_r;
  residuals(Xc, it_.y, Zc, rc);
  consider_best(Xc, it_.y, Zc, rc);
  if (!(measure(rc) <= 1.0)) return false;
  it_.X = Xc;
  it_.Z = Zc;
  r_ = rc;
  scaling_.factored = false;
  return true;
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

std::optional<Result> Ipm::try_affine_point(int k, const NewtonDirection& pred,
                                            StepLengths max) {
  // The affine-scaling point itself may already be optimal to tolerance (checked once the
  // iterates are close: its residuals cost two operator applications).
  if (!(best_.measure < 1e4)) return std::nullopt;
  Iterate& a = ws_.candidate;  // copies into kept storage (no allocation once sized)
  a.X = it_.X;
  a.Z = it_.Z;
  double ap = std::min(1.0, s_.max_step_fraction * max.primal);
  double ad = std::min(1.0, s_.max_step_fraction * max.dual);
  if (!(take_step(a.X, pred.dX, ap) && take_step(a.Z, pred.dZ, ad))) return std::nullopt;
  a.y = it_.y + ad * pred.dy;
  Residuals& ra = ws_.candidate_r;
  residuals(a.X, a.y, a.Z, ra);
  consider_best(a.X, a.y, a.Z, ra);
  if (!(measure(ra) <= 1.0)) return std::nullopt;
  it_.X = std::move(a.X);
  it_.Z = std::move(a.Z);
  it_.y = a.y;
  record(k, ap, ad, 0);
  r_ = ra;
  iterations_ = k + 1;
  record(k + 1, 0, 0, 0);  // the accepted point, like the last line of any run
  return finish(Status::kOptimal, optimal_message());
}

std::optional<Certificate> Ipm::primal_infeasibility_certificate() const {
  // Farkas: y with A*(y) ⪯ 0 and bᵀy > 0 proves (P) infeasible. Since Z ⪰ 0,
  // A*(y) = C − Rd − Z ⪯ C − Rd, so ‖C − Rd‖_F / bᵀy bounds λmax(A*(y / bᵀy)) cheaply.
  if (!(r_.dobj > 0)) return std::nullopt;
  double bound_sq = 0;
  for (std::size_t k = 0; k < data_.p.blocks.size(); ++k) {
    bound_sq += (data_.C.blocks[k] - r_.Rd.blocks[k]).squaredNorm();
  }
  if (!(std::sqrt(bound_sq) / r_.dobj <= 1e3 * s_.tol_infeas)) return std::nullopt;
  Certificate c;
  c.kind = Certificate::Kind::kPrimalInfeasible;
  c.y = it_.y / r_.dobj;
  if (!detail::certificate_stands(data_.p, c, s_, {&it_.X, nullptr, nullptr})) return std::nullopt;
  return c;
}

std::optional<Certificate> Ipm::dual_infeasibility_certificate() const {
  // Farkas: X ⪰ 0 with A(X) = 0 and <C,X> < 0 proves (D) infeasible. X ≻ 0 here, and
  // A(X) = b − Rp exactly, so the scaled iterate X / (−<C,X>) is the candidate.
  if (!(r_.pobj < 0)) return std::nullopt;
  const double violation = (data_.p.b - r_.Rp).norm() / (-r_.pobj);
  if (!(violation <= kRayProjectionRange * s_.tol_infeas)) return std::nullopt;
  Certificate c;
  c.kind = Certificate::Kind::kDualInfeasible;
  c.X = it_.X;
  for (auto& b : c.X.blocks) b /= -r_.pobj;
  c.violation = apply_A(data_.p, c.X).norm();  // recomputed from the data
  const detail::RayEvidence evidence{nullptr, &it_.y, &it_.Z};
  if (c.violation <= s_.tol_infeas) {
    if (!detail::certificate_stands(data_.p, c, s_, evidence)) return std::nullopt;
    return c;
  }
  // Not yet a ray to tolerance, but close: remove A(X̂) by the least-squares correction
  // X̃ = X̂ − A*(G⁻¹ A(X̂)) (the Gram matrix, as in polish) and accept X̃ / (−<C,X̃>) if it
  // is still positive semidefinite (smallest eigenvalue ≥ 0) — often several iterations
  // before X̂ itself is (infp1/infp2: the main iteration stalls first).
  if (!gram_.ok) return std::nullopt;
  Eigen::VectorXd d = apply_A(data_.p, c.X);
  gram_.solve(d);
  const BlockMatrix corr = apply_At(data_.p, d);
  for (std::size_t k = 0; k < data_.p.blocks.size(); ++k) c.X.blocks[k] -= corr.blocks[k];
  const double cx = inner(data_.p.C, c.X, data_.p.blocks);
  if (!(cx < 0)) return std::nullopt;
  for (auto& b : c.X.blocks) b /= -cx;
  if (!(min_eigenvalue(c.X, data_.p.blocks) >= 0)) return std::nullopt;
  if (!detail::certificate_stands(data_.p, c, s_, evidence)) return std::nullopt;
  return c;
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
  // DIMACS errors (unscaled).
  double norm_b1 = data_.p.b.lpNorm<1>();
  double norm_C1 = 0;
  for (const auto& part : data_.p.C.parts) {
    for (std::size_t t = 0; t < part.value.size(); ++t) {
      norm_C1 += (part.row[t] == part.col[t] ? 1.0 : 2.0) * std::abs(part.value[t]);
    }
  }
  const bool finite_iterate = r_.finite();
  if (finite_iterate) {
    const double denom = 1 + std::abs(r_.pobj) + std::abs(r_.dobj);
    info_.dimacs.err1 = r_.Rp.norm() / (1 + norm_b1);
    info_.dimacs.err2 = negative_part_of_min_eigenvalue(it_.X, data_.p.blocks) / (1 + norm_b1);
    info_.dimacs.err3 = frobenius_norm(r_.Rd) / (1 + norm_C1);
    info_.dimacs.err4 = negative_part_of_min_eigenvalue(it_.Z, data_.p.blocks) / (1 + norm_C1);
    info_.dimacs.err5 = (r_.pobj - r_.dobj) / denom;
    info_.dimacs.err6 = accurate_inner(it_.X, it_.Z) / denom;
    info_.complementarity_rel = std::abs(info_.dimacs.err6);
  }
  info_.solve_seconds = seconds_since(t0_);
  res.info = info_;
  // The iteration ends here: its point moves into the result.
  res.last_iterate = Solution{std::move(it_.X), it_.y, std::move(it_.Z), r_.pobj, r_.dobj};
  if (status == Status::kOptimal) res.solution = res.last_iterate;
  return res;
}

Result Ipm::stop(int k, const std::string& reason) {
  record(k, 0, 0, 0);
  return finish_best(k, reason);
}

}  // namespace delaylmi::sdp::detail
