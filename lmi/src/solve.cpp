// lmi::solve: compile, run a backend, map the point back, check every constraint.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <lmi/solve.hpp>
#include <sdp/sdpa_io.hpp>
#include <sdp/solver.hpp>

#include "external_solver.hpp"

namespace delaylmi::lmi {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr double kRetryStepFraction = 0.85;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double lambda_min_sym(const Eigen::MatrixXd& m) {
  if (m.rows() == 1) return m(0, 0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (m + m.transpose()),
                                                    Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

double spectral_norm_sym(const Eigen::MatrixXd& m) {
  if (m.rows() == 1) return std::abs(m(0, 0));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (m + m.transpose()),
                                                    Eigen::EigenvaluesOnly);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

// The worst failing check, as a sentence.
std::string violation_message(const std::vector<ConstraintCheck>& checks) {
  const ConstraintCheck* worst = nullptr;
  double worst_amount = 0;
  int failing = 0;
  for (const ConstraintCheck& c : checks) {
    if (c.satisfied) continue;
    ++failing;
    const double amount =
        c.relation == Relation::kPsd ? c.margin - c.min_eigenvalue : -c.min_eigenvalue;
    if (worst == nullptr || !(amount <= worst_amount)) {
      worst = &c;
      worst_amount = amount;
    }
  }
  if (worst == nullptr) return {};
  if (worst->relation == Relation::kEqual) {
    return fmt::format(
        "{} constraint(s) violated; worst: equality '{}' off by {:.3g} (tolerance {:.3g})",
        failing,
        worst->name,
        -worst->min_eigenvalue,
        worst->tolerance);
  }
  return fmt::format(
      "{} constraint(s) violated; worst: '{}' has λmin = {:.6g}, needs ≥ {:.6g}{} "
      "(tolerance {:.3g})",
      failing,
      worst->name,
      worst->min_eigenvalue,
      worst->margin,
      worst->strict ? " and > 0" : "",
      worst->tolerance);
}

// Names of the constraints whose block of the Farkas certificate X carries weight.
void support_from_certificate(const Problem& problem,
                              const CompiledProblem& compiled,
                              const sdp::BlockMatrix& X,
                              std::vector<std::string>& names) {
  double xmax = 0;
  for (const auto& b : X.blocks) xmax = std::max(xmax, b.norm());
  for (std::size_t ci = 0; ci < compiled.placement.size(); ++ci) {
    const Placement& pl = compiled.placement[ci];
    double w = 0;
    if (pl.kind == Placement::Kind::kBlock) {
      w = X.blocks[static_cast<std::size_t>(pl.block)].norm();
    } else if (pl.kind == Placement::Kind::kLpRows) {
      w = X.blocks[static_cast<std::size_t>(pl.block)].col(0).segment(pl.first_row, pl.rows).norm();
    }
    if (w > 1e-6 * xmax) names.push_back(problem.constraints()[ci].name);
  }
}

struct PhaseOne {
  sdp::Problem sdp;
};

// max t  s.t.  C − Σ y_k A_k − t·I ⪰ 0 on every inequality block/row, 1 − t ≥ 0 (own block).
PhaseOne phase_one_problem(const CompiledProblem& c) {
  PhaseOne ph;
  ph.sdp = c.sdp;
  const Index m = c.sdp.num_constraints();
  sdp::SparseSymMatrix At;
  const Index lp = c.sdp.blocks.back().kind == sdp::BlockKind::kDiagonal
                       ? static_cast<Index>(c.sdp.blocks.size()) - 1
                       : -1;
  for (std::size_t ci = 0; ci < c.placement.size(); ++ci) {
    const Placement& pl = c.placement[ci];
    if (pl.kind == Placement::Kind::kBlock) {
      for (Index i = 0; i < c.sdp.blocks[static_cast<std::size_t>(pl.block)].size; ++i)
        At.add(pl.block, i, i, 1.0);
    }
  }
  // LP rows: inequality rows get t, equality pairs do not (rows are in placement order).
  if (lp >= 0) {
    for (std::size_t ci = 0; ci < c.placement.size(); ++ci) {
      const Placement& pl = c.placement[ci];
      if (pl.kind != Placement::Kind::kLpRows || pl.rows != 1) continue;
      // A one-row placement is a 1×1 inequality (equalities always take row pairs).
      At.add(lp, pl.first_row, pl.first_row, 1.0);
    }
  }
  const Index tb = static_cast<Index>(ph.sdp.blocks.size());
  ph.sdp.blocks.push_back({sdp::BlockKind::kDiagonal, 1});
  ph.sdp.C.add(tb, 0, 0, 1.0);
  At.add(tb, 0, 0, 1.0);
  ph.sdp.C.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "C");
  At.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "A_t");
  ph.sdp.A.push_back(std::move(At));
  ph.sdp.b = Eigen::VectorXd::Zero(m + 1);
  ph.sdp.b[m] = 1.0;
  return ph;
}

}  // namespace

std::string to_string(Backend b) {
  switch (b) {
    case Backend::kDelaylmi:
      return "delaylmi";
    case Backend::kCsdp:
      return "csdp";
    case Backend::kSdpa:
      return "sdpa";
  }
  return "?";
}

Backend parse_backend(const std::string& name) {
  if (name == "delaylmi") return Backend::kDelaylmi;
  if (name == "csdp") return Backend::kCsdp;
  if (name == "sdpa") return Backend::kSdpa;
  throw InvalidModel(fmt::format("solver '{}': expected delaylmi, csdp or sdpa", name));
}

std::string to_string(Status s) {
  switch (s) {
    case Status::kOptimal:
      return "optimal";
    case Status::kFeasible:
      return "feasible";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kUnbounded:
      return "unbounded";
    case Status::kNotVerified:
      return "not_verified";
    case Status::kSolverFailure:
      return "solver_failure";
    case Status::kBackendUnavailable:
      return "backend_unavailable";
  }
  return "?";
}

std::vector<ConstraintCheck> check_constraints(const Problem& problem,
                                               const Eigen::VectorXd& y,
                                               double check_tolerance,
                                               const std::vector<double>* margins,
                                               const sdp::ProofOptions& proof_options) {
  std::vector<ConstraintCheck> out;
  out.reserve(problem.constraints().size());
  for (std::size_t ci = 0; ci < problem.constraints().size(); ++ci) {
    const Constraint& c = problem.constraints()[ci];
    ConstraintCheck k;
    k.name = c.name;
    k.relation = c.relation;
    k.strict = c.strict;
    k.margin = margins != nullptr ? (*margins)[ci] : c.margin;
    const Eigen::MatrixXd e = c.expr.evaluate(y);
    if (!e.allFinite()) {
      k.size = e.rows();
      k.min_eigenvalue = std::numeric_limits<double>::quiet_NaN();
      k.satisfied = false;
      out.push_back(k);
      continue;
    }
    sdp::DefinitenessProof proof;
    if (c.relation == Relation::kPsd) {
      k.size = e.rows();
      k.min_eigenvalue = lambda_min_sym(e);
      k.tolerance = check_tolerance * (1.0 + spectral_norm_sym(e));
      k.satisfied =
          k.min_eigenvalue >= k.margin - k.tolerance && (!c.strict || k.min_eigenvalue > 0.0);
      // λmin ≥ ε, and > 0 for a strict constraint: with ε > 0 the first implies the second.
      proof = sdp::prove_eigenvalue_bound(c.expr.constant(), c.expr.coefficients(), y, k.margin,
                                          c.strict && k.margin <= 0, proof_options);
    } else {
      k.size = e.size();
      k.min_eigenvalue = -e.cwiseAbs().maxCoeff();
      k.tolerance = check_tolerance * (1.0 + c.expr.constant().cwiseAbs().maxCoeff());
      k.satisfied = -k.min_eigenvalue <= k.tolerance;
      proof = sdp::prove_zero(c.expr.constant(), c.expr.coefficients(), y);
    }
    k.proof = proof.verdict;
    k.proof_method = proof.method;
    k.proved_lower_bound = proof.verdict == sdp::Verdict::kProved ? proof.lower_bound : -kInf;
    k.proof_note = std::move(proof.reason);
    out.push_back(k);
  }
  return out;
}

Eigen::MatrixXd Result::value(const Variable& v) const {
  if (!y)
    throw InvalidModel(
        fmt::format("value of '{}': the solve returned no point ({})", v.name, message));
  return v.expr.evaluate(*y);
}

const ConstraintCheck& Result::check(const std::string& name) const {
  for (const ConstraintCheck& c : checks) {
    if (c.name == name) return c;
  }
  throw InvalidModel(fmt::format("no checked constraint called '{}'", name));
}

bool Result::proved() const {
  return ok() && std::all_of(checks.begin(), checks.end(), [](const ConstraintCheck& c) {
           return c.proof == sdp::Verdict::kProved;
         });
}

const char* Result::evidence() const {
  if (proved()) return "proved";
  return ok() ? "numerically verified" : "not verified";
}

double Result::proved_slack() const {
  double w = kInf;
  for (const ConstraintCheck& c : checks) {
    if (c.relation != Relation::kPsd) continue;
    w = std::min(w, c.proof == sdp::Verdict::kProved ? c.proved_lower_bound - c.margin : -kInf);
  }
  return w;
}

double Result::worst_slack() const {
  double w = std::numeric_limits<double>::infinity();
  for (const ConstraintCheck& c : checks) {
    if (c.relation == Relation::kPsd) w = std::min(w, c.min_eigenvalue - c.margin);
  }
  return w;
}

Result solve(const Problem& problem, const SolveOptions& options) {
  return solve(problem, compile(problem), options);
}

namespace {
Result solve_once(const Problem& problem,
                  const CompiledProblem& compiled,
                  const SolveOptions& options);

bool conclusive(Status s) {
  return s == Status::kOptimal || s == Status::kFeasible || s == Status::kInfeasible ||
         s == Status::kUnbounded;
}

bool point_verified(const Result& r) {
  return r.y && !r.checks.empty() &&
         std::all_of(r.checks.begin(), r.checks.end(), [](const ConstraintCheck& c) {
           return c.satisfied;
         });
}
}  // namespace

Result solve(const Problem& problem, const CompiledProblem& compiled, const SolveOptions& options) {
  Result first = solve_once(problem, compiled, options);
  if (options.backend != Backend::kDelaylmi || !options.retry_with_shorter_steps ||
      conclusive(first.status)) {
    return first;
  }
  // The in-house solver sometimes stalls on degenerate problems (infima that are not attained,
  // as in Observation 2 of the teleoperation case); shorter steps usually get further.
  SolveOptions again = options;
  again.sdp.max_step_fraction = std::min(kRetryStepFraction, 0.9 * options.sdp.max_step_fraction);
  Result second = solve_once(problem, compiled, again);
  second.attempts = 2;
  first.attempts = 2;
  const std::string note = fmt::format("retried with step fraction {:g} after: {}",
                                       again.sdp.max_step_fraction,
                                       to_string(first.status));
  if (conclusive(second.status)) {
    second.message = note + "; " + second.message;
    return second;
  }
  // Neither conclusive: keep the verified point with the better objective (or the first).
  const bool v1 = point_verified(first);
  const bool v2 = point_verified(second);
  bool take_second = v2 && !v1;
  if (v1 && v2 && first.objective && second.objective) {
    take_second = problem.sense() == Sense::kMinimize ? *second.objective < *first.objective
                                                      : *second.objective > *first.objective;
  }
  Result& best = take_second ? second : first;
  best.message =
      note + "; kept the " + (take_second ? "second" : "first") + " attempt: " + best.message;
  best.solve_seconds = first.solve_seconds + second.solve_seconds;
  return best;
}

namespace {
Result solve_once(const Problem& problem,
                  const CompiledProblem& compiled,
                  const SolveOptions& options) {
  if (!(options.check_tolerance > 0.0) || !std::isfinite(options.check_tolerance)) {
    throw InvalidModel(
        fmt::format("SolveOptions::check_tolerance = {}: expected a finite value > 0 "
                    "(1e-7 works well)",
                    options.check_tolerance));
  }
  Result r;
  r.backend = options.backend;
  r.size = compiled.size;
  r.compile_seconds = compiled.compile_seconds;
  if (options.export_path) sdp::write_sdpa(compiled.sdp, *options.export_path);

  if (!compiled.constant_violations.empty()) {
    const auto& [name, value] = compiled.constant_violations.front();
    r.status = Status::kInfeasible;
    r.message = fmt::format(
        "constraint '{}' has no variables and does not hold (λmin or entry {:.6g})", name, value);
    for (const auto& v : compiled.constant_violations) r.infeasibility_support.push_back(v.first);
    return r;
  }

  const auto t0 = std::chrono::steady_clock::now();
  ExternalOutcome ext;
  std::optional<Eigen::VectorXd> ysdp;
  const bool phase_one = options.phase_one && problem.sense() == Sense::kFeasibility;
  if (phase_one && options.backend == Backend::kDelaylmi) {
    const PhaseOne ph = phase_one_problem(compiled);
    const sdp::Result s = sdp::solve(ph.sdp, options.sdp);
    r.sdp_status = s.status;
    r.sdp_info = s.info;
    r.message = s.info.message;
    const Index m = compiled.sdp.num_constraints();
    // A certificate is a certificate whatever the solver's status: the optimal point, or else
    // the last iterate, is tested both ways (point against the constraints, X as Farkas ray).
    const sdp::Solution& sol = s.solution ? *s.solution : s.last_iterate;
    const bool usable =
        sol.y.size() == m + 1 && sol.y.allFinite() && sol.X.blocks.size() == ph.sdp.blocks.size();
    ext.kind = s.status == sdp::Status::kOptimal ? ExternalOutcome::Kind::kPoint
                                                 : ExternalOutcome::Kind::kFailure;
    if (usable) {
      const double t = sol.y[m];
      r.phase_one_margin = t;
      ysdp = sol.y.head(m);
      r.message = fmt::format("phase one: {} margin t* = {:.6g}{}",
                              s.status == sdp::Status::kOptimal ? "optimal" : "last-iterate",
                              t,
                              s.status == sdp::Status::kOptimal ? "" : " (" + s.info.message + ")");
      if (t < 0) {
        // The dual X (without the t ≤ 1 block) is a Farkas certificate for the original
        // inequalities if, scaled to <C,X> = −1, A(X) vanishes to the infeasibility tolerance.
        sdp::BlockMatrix X;
        X.blocks.assign(sol.X.blocks.begin(), sol.X.blocks.end() - 1);
        const double cx = sdp::inner(compiled.sdp.C, X, compiled.sdp.blocks);
        const double ax = cx < 0 ? sdp::apply_A(compiled.sdp, X).norm() / -cx : HUGE_VAL;
        const double xmin = cx < 0 ? sdp::min_eigenvalue(X, compiled.sdp.blocks) / -cx : -HUGE_VAL;
        if (cx < 0 && ax <= options.sdp.tol_infeas * 10 && xmin >= -options.sdp.tol_infeas) {
          ext.kind = ExternalOutcome::Kind::kInfeasible;
          r.message += fmt::format("; infeasible: X ⪰ 0 with <C,X> = −1 and ‖A(X)‖ = {:.2g}", ax);
          support_from_certificate(problem, compiled, X, r.infeasibility_support);
        } else {
          r.message += fmt::format(
              "; t* < 0 but the dual certificate is too weak (‖A(X)‖/|<C,X>| = "
              "{:.2g}): borderline",
              ax);
        }
      }
    }
  } else if (options.backend == Backend::kDelaylmi) {
    const sdp::Result s = sdp::solve(compiled.sdp, options.sdp);
    r.sdp_status = s.status;
    r.sdp_info = s.info;
    r.message = s.info.message;
    switch (s.status) {
      case sdp::Status::kOptimal:
        ext.kind = ExternalOutcome::Kind::kPoint;
        ysdp = s.solution->y;
        break;
      case sdp::Status::kDualInfeasible: {
        // Internal (D) infeasible: X ⪰ 0, A(X) = 0, <C,X> = −1. Its support names the LMIs.
        ext.kind = ExternalOutcome::Kind::kInfeasible;
        support_from_certificate(problem, compiled, s.certificate->X, r.infeasibility_support);
        break;
      }
      case sdp::Status::kPrimalInfeasible:
        ext.kind = ExternalOutcome::Kind::kUnbounded;
        break;
      default:
        ext.kind = ExternalOutcome::Kind::kFailure;
        if (s.last_iterate.y.size() == compiled.sdp.num_constraints() &&
            s.last_iterate.y.allFinite()) {
          ysdp = s.last_iterate.y;
        }
        break;
    }
  } else {
    ext = solve_external(compiled.sdp, options.backend, options.external_program);
    r.message = ext.message;
    ysdp = ext.y;
    if (ext.kind == ExternalOutcome::Kind::kUnavailable) {
      r.status = Status::kBackendUnavailable;
      r.solve_seconds = seconds_since(t0);
      return r;
    }
  }
  r.solve_seconds = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  if (ysdp) {
    r.y = compiled.expand(*ysdp);
    r.checks = check_constraints(problem, *r.y, options.check_tolerance, &compiled.margins,
                                 options.proof);
    if (problem.sense() != Sense::kFeasibility)
      r.objective = problem.objective().evaluate(*r.y)(0, 0);
  }
  r.check_seconds = seconds_since(t1);

  const bool all_ok = !r.checks.empty() &&
                      std::all_of(r.checks.begin(), r.checks.end(), [](const ConstraintCheck& c) {
                        return c.satisfied;
                      });
  const bool feasibility = problem.sense() == Sense::kFeasibility;
  switch (ext.kind) {
    case ExternalOutcome::Kind::kInfeasible:
      r.status = Status::kInfeasible;
      if (!r.infeasibility_support.empty()) {
        std::string names;
        for (const auto& n : r.infeasibility_support) names += (names.empty() ? "" : ", ") + n;
        r.message += fmt::format("; the certificate involves: {}", names);
      }
      break;
    case ExternalOutcome::Kind::kUnbounded:
      r.status = Status::kUnbounded;
      break;
    case ExternalOutcome::Kind::kPoint:
      if (all_ok) {
        r.status = feasibility ? Status::kFeasible : Status::kOptimal;
      } else {
        r.status = Status::kNotVerified;
        r.message += (r.message.empty() ? "" : "; ") + violation_message(r.checks);
      }
      break;
    case ExternalOutcome::Kind::kFailure:
    case ExternalOutcome::Kind::kUnavailable:
      // A feasibility problem is answered by any point that passes the check.
      if (feasibility && all_ok) {
        r.status = Status::kFeasible;
        r.message += "; the last iterate satisfies every constraint";
      } else {
        r.status = Status::kSolverFailure;
        if (ysdp && all_ok) {
          r.message += "; the last iterate satisfies every constraint (its objective is not "
                       "proved optimal)";
        } else if (ysdp) {
          r.message +=
              (r.message.empty() ? "" : "; at the last iterate: ") + violation_message(r.checks);
        }
      }
      break;
  }
  return r;
}

}  // namespace

}  // namespace delaylmi::lmi
