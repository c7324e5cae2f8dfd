// sdp::solve: validation, the presolve (equalities given as LP row pairs, linearly dependent
// and nearly dependent constraints), the interior-point iteration (ipm.hpp) on what remains,
// and, when the iteration neither converges nor finds a Farkas ray, the Farkas systems solved
// as SDPs of their own.
#include <sdp/solver.hpp>

#include <algorithm>
#include <cmath>
#include <new>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "certificate_check.hpp"
#include "dependent_rows.hpp"
#include "ipm.hpp"
#include "memory_estimate.hpp"
#include "presolve_equalities.hpp"
#include "schur_assembly.hpp"

namespace delaylmi::sdp {
namespace {

using detail::Clock;
using detail::Ipm;
using detail::seconds_since;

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
