#pragma once
/// \file
/// Compiling an lmi::Problem to the block-diagonal SDP of sdp/ and solving it, with a
/// certificate for every constraint at the returned point.
///
/// **Compilation.** The used scalar decision variables become the free vector y of the
/// internal dual form  max bᵀy  s.t.  C − Σ y_k A_k ⪰ 0  (sdp/problem.hpp): a constraint
/// E(y) = E₀ + Σ y_k E_k ⪰ ε·I of size s > 1 becomes one dense block with C = E₀ − ε·I and
/// A_k = −E_k (only the nonzero E_k are stored); every 1×1 inequality becomes one entry of a
/// single diagonal (LP) block; an equality becomes, entry by entry (upper triangle when it is
/// symmetric), a pair of opposite LP rows, which sdp's equality presolve folds into a free
/// equation. Minimising f = f₀ + cᵀy sets b = −c, maximising b = c, feasibility b = 0.
/// Scalars that appear in no constraint and not in the objective are left out (their value is
/// 0 and they are listed); constant constraints are checked at compile time and left out;
/// exact duplicates of an earlier constraint are compiled once.
///
/// **Check.** After any solve, every constraint is evaluated at the returned point in double
/// precision from the problem data (not from solver internals): λmin of each (symmetric)
/// matrix inequality, the largest entry of each equality. A result is kFeasible/kOptimal only
/// when each of them holds within `SolveOptions::check_tolerance`; otherwise kNotVerified
/// names the worst violated constraint and by how much.

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <lmi/problem.hpp>
#include <sdp/definiteness.hpp>
#include <sdp/problem.hpp>
#include <sdp/result.hpp>
#include <sdp/settings.hpp>

namespace delaylmi::lmi {

/// Problem size as reported to users.
struct ProblemSize {
  Index scalar_variables = 0;       // all declared scalars
  Index used_scalar_variables = 0;  // the y of the compiled SDP
  Index constraints = 0;            // named constraints
  Index lmi_blocks = 0;             // dense SDP blocks
  Index lp_rows = 0;                // rows of the diagonal block (1×1 inequalities, equalities)
  std::vector<std::pair<Index, Index>> block_histogram;  // (size, count), largest first
  /// "18×16, 8×2, 7×4, 1×5 (LP)".
  [[nodiscard]] std::string block_summary() const;
};

/// Where a constraint landed in the compiled SDP.
struct Placement {
  enum class Kind { kBlock, kLpRows, kConstant, kDuplicate } kind = Kind::kBlock;
  Index block = -1;         // sdp block (kBlock), or the LP block (kLpRows)
  Index first_row = 0;      // kLpRows: first row inside the LP block
  Index rows = 0;           // kLpRows: number of rows
  Index duplicate_of = -1;  // kDuplicate: index of the earlier identical constraint
};

struct CompiledProblem {
  sdp::Problem sdp;
  std::vector<Index> y_to_scalar;             // y index → problem scalar index
  std::vector<Index> scalar_to_y;             // problem scalar → y index, or −1 (unused)
  std::vector<Placement> placement;           // one per constraint
  std::vector<std::string> unused_variables;  // variables none of whose scalars is used
  double objective_constant = 0;              // f₀
  double objective_sign = 0;  // f = f₀ + objective_sign·bᵀy (0 for feasibility)
  ProblemSize size;
  double compile_seconds = 0;
  /// The margin ε each constraint was compiled with (E ⪰ ε·I). Equal to Constraint::margin,
  /// except for a homogeneous feasibility problem (no objective, every E₀ = 0, some strict
  /// constraint): its solution set is a cone, so "E ≻ 0" is decided by E ⪰ 1·I, the same
  /// answer as for any ε > 0 but far better scaled (homogeneous_normalised is then true).
  std::vector<double> margins;
  bool homogeneous_normalised = false;
  /// Constant constraints that fail (name, λmin or largest entry): the problem is infeasible
  /// whatever the solver says.
  std::vector<std::pair<std::string, double>> constant_violations;

  /// The full scalar vector of the Problem from a y of the SDP (unused scalars 0).
  [[nodiscard]] Eigen::VectorXd expand(const Eigen::VectorXd& y) const;
};

/// Compiles (does not solve). Throws InvalidModel if the problem has no constraints and no
/// objective, or an objective that is not 1×1.
[[nodiscard]] CompiledProblem compile(const Problem& problem);

enum class Backend {
  kDelaylmi,  // the in-house solver (sdp::solve)
  kCsdp,      // the `csdp` program (coinor-csdp), through a temporary .dat-s
  kSdpa,      // the `sdpa` program, through a temporary .dat-s
};
/// "delaylmi", "csdp", "sdpa"; parse_backend throws InvalidModel for anything else.
[[nodiscard]] std::string to_string(Backend b);
[[nodiscard]] Backend parse_backend(const std::string& name);

struct SolveOptions {
  Backend backend = Backend::kDelaylmi;
  sdp::Settings sdp;  // for kDelaylmi
  /// A matrix inequality E ⪰ ε·I holds when λmin(E) ≥ ε − check_tolerance·(1 + ‖E‖₂), and a
  /// strict one in addition needs λmin(E) > 0; an equality when max|E_ij| ≤
  /// check_tolerance·(1 + max|E₀_ij|).
  double check_tolerance = 1e-7;
  /// Executable for kCsdp/kSdpa; empty = "csdp"/"sdpa" on PATH.
  std::string external_program;
  /// Feasibility problems are solved in the phase-one form  max t  s.t.  E_c − ε_c·I ⪰ t·I
  /// (every inequality), equalities as they are, t ≤ 1: always strictly feasible, so the
  /// interior-point method is well posed either way (in-house backend only); feasible iff the
  /// verified point holds, infeasible iff t* < 0 and the dual X passes as a Farkas certificate.
  /// Off: solve as given.
  bool phase_one = true;
  /// In-house backend: when a solve ends without a conclusive status (optimal, feasible,
  /// infeasible, unbounded), solve once more with max_step_fraction = min(0.85, 0.9·current)
  /// and keep the conclusive or better verified result; Result::message says so.
  bool retry_with_shorter_steps = true;
  /// The proofs of ConstraintCheck::proof. The exact rational fallback is off by default
  /// (exact_max_order = 0: floating-point proofs only, undecided where their rounding bound is
  /// too coarse) because it costs far more than the check near singular constraints; an analysis
  /// whose verdict rests on the proof turns it on (the teleoperation search: order ≤ 40).
  sdp::ProofOptions proof = no_exact_proof();
  [[nodiscard]] static sdp::ProofOptions no_exact_proof() {
    sdp::ProofOptions o;
    o.exact_max_order = 0;
    return o;
  }
  /// When set, the compiled problem is also written there in SDPA sparse format.
  std::optional<std::filesystem::path> export_path;
};

enum class Status {
  kOptimal,             // objective problem solved, every constraint verified at the point
  kFeasible,            // feasibility problem, every constraint verified at the point
  kInfeasible,          // certified: a Farkas certificate (or a violated constant constraint)
  kUnbounded,           // the objective is unbounded (certificate from the solver)
  kNotVerified,         // the solver returned a point, but a constraint fails the check
  kSolverFailure,       // no point: iteration limit, numerical problems, external program error
  kBackendUnavailable,  // the external program is not installed
};
/// "optimal", "feasible", "infeasible", "unbounded", "not_verified", "solver_failure",
/// "backend_unavailable".
[[nodiscard]] std::string to_string(Status s);

/// The certificate of one constraint at the returned point.
struct ConstraintCheck {
  std::string name;
  Relation relation = Relation::kPsd;
  bool strict = false;
  Index size = 0;             // rows of the matrix (equalities: entries checked)
  double margin = 0;          // ε of E ⪰ ε·I
  double min_eigenvalue = 0;  // λmin(E(y)) (kPsd); −max|E_ij(y)| (kEqual)
  double tolerance = 0;       // what λmin was allowed to fall below ε
  bool satisfied = false;     // numerically verified: holds within `tolerance`
  /// The proof at the point (sdp/definiteness.hpp), about the exact matrix built from the data
  /// and y: kProved when λmin(E(y)) ≥ ε (and > 0 for a strict constraint) holds exactly, or, for
  /// an equality, every entry is exactly 0; kRefuted when that is proved false.
  sdp::Verdict proof = sdp::Verdict::kUndecided;
  sdp::ProofMethod proof_method = sdp::ProofMethod::kNone;
  double proved_lower_bound = -std::numeric_limits<double>::infinity();  // rigorous, ≤ λmin
  std::string proof_note;  // how it was decided, or why not
};

struct Result {
  Status status = Status::kSolverFailure;
  std::string message;
  Backend backend = Backend::kDelaylmi;
  /// All scalars of the Problem at the returned point (engaged whenever the solver returned a
  /// point, also for kNotVerified/kSolverFailure: the last iterate, for diagnosis).
  std::optional<Eigen::VectorXd> y;
  std::optional<double> objective;      // f at the returned point (objective problems)
  std::vector<ConstraintCheck> checks;  // one per constraint (empty without a point)
  /// Constraints that carry the infeasibility certificate (kInfeasible).
  std::vector<std::string> infeasibility_support;
  sdp::Status sdp_status = sdp::Status::kUnsolved;
  sdp::Info sdp_info;  // in-house solver statistics (kDelaylmi)
  ProblemSize size;
  double compile_seconds = 0;
  double solve_seconds = 0;  // solver, incl. external process and file I/O
  double check_seconds = 0;
  int attempts = 1;  // 2 when retried with shorter steps
  /// Phase one (feasibility problems): the optimal uniform margin t* of the inequalities.
  std::optional<double> phase_one_margin;

  /// Value of a variable at the returned point; throws InvalidModel without a point.
  [[nodiscard]] Eigen::MatrixXd value(const Variable& v) const;
  /// The check of the constraint called `name`; throws InvalidModel if unknown.
  [[nodiscard]] const ConstraintCheck& check(const std::string& name) const;
  /// The smallest λmin − ε over all inequality constraints (the verified uniform margin).
  [[nodiscard]] double worst_slack() const;
  /// True for kOptimal and kFeasible.
  [[nodiscard]] bool ok() const {
    return status == Status::kOptimal || status == Status::kFeasible;
  }
  /// True when ok() and every constraint is proved at the point (not only numerically verified).
  [[nodiscard]] bool proved() const;
  /// "proved" when proved(), "numerically verified" when only ok(), else "not verified".
  [[nodiscard]] const char* evidence() const;
  /// The smallest proved lower bound of λmin − ε over the inequality constraints (−∞ when one is
  /// not proved): the proved uniform margin.
  [[nodiscard]] double proved_slack() const;
};

/// Checks every constraint of `problem` at y (all scalars).
/// Checks every constraint of `problem` at y (all scalars) against its own margin, or against
/// `margins` (one per constraint) when given: numerically (λmin within the tolerance) and by a
/// proof (ConstraintCheck::proof).
[[nodiscard]] std::vector<ConstraintCheck> check_constraints(
    const Problem& problem,
    const Eigen::VectorXd& y,
    double check_tolerance,
    const std::vector<double>* margins = nullptr,
    const sdp::ProofOptions& proof = {});

/// Compiles and solves. Total for the solve itself (solver trouble is a Status); throws
/// InvalidModel only for what compile() rejects or bad options.
[[nodiscard]] Result solve(const Problem& problem, const SolveOptions& options = {});
/// Solves an already compiled problem (reuse the compilation for repeated solves).
[[nodiscard]] Result solve(const Problem& problem,
                           const CompiledProblem& compiled,
                           const SolveOptions& options = {});

}  // namespace delaylmi::lmi
