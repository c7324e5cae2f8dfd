#pragma once
/// \file
/// The primal-dual interior-point iteration on one SDP (the method and its equations: ipm.cpp).
/// Its steps live in their own files:
///   ipm_residuals.cpp    residuals of an iterate and the optimality measure
///   ipm_progress.cpp     progress and stall detection (when to switch to the end game, stop)
///   ipm_scaling.cpp      Cholesky factors of X and Z, the NT scaling, the corrector's term
///   ipm_newton.cpp       the Schur complement system: factorisation, direction, refinement
///   ipm_step_length.cpp  the step to the boundary of the cone and the accepted step
///   ipm_termination.cpp  optimality (with polishing), infeasibility certificates, limits

#include <memory>
#include <optional>
#include <string>

#include <sdp/result.hpp>
#include <sdp/schur_solver.hpp>
#include <sdp/settings.hpp>

#include "constraint_operator.hpp"
#include "dependent_rows.hpp"
#include "extended_newton.hpp"
#include "ipm_progress.hpp"
#include "ipm_state.hpp"
#include "schur_assembly.hpp"

namespace delaylmi::sdp::detail {

/// The Schur complement system M dy = rhs of the direction, in double precision, or in
/// double-double once the end game has switched to it.
struct SchurSystem {
  explicit SchurSystem(SchurAssembler a) : assembler(std::move(a)) {}
  SchurAssembler assembler;
  std::unique_ptr<SchurSolver> solver;
  SchurMatrix M;
  bool shifted_before = false;  // some M needed a diagonal shift: factor copies of M from now
  std::optional<ExtendedNewton> extended;  // engaged once the end game switched to it
  bool extended_factored = false;          // this iteration's M is factored in double-double
  std::vector<OperatorPattern> pattern;    // per block: the sparse path of the products
  Eigen::VectorXd AW;     // A(Z⁻¹)
  Eigen::VectorXd AXRdW;  // A(X Rd Z⁻¹) (HKM) or A(W Rd W) (NT)
};

/// The Gram matrix G = [<A_i, A_j>] factored (polish, the projection of Farkas rays).
struct GramSystem {
  std::unique_ptr<SchurSolver> solver;
  SchurMatrix G;
  std::optional<GramFactor> dense;  // the presolve's factor, used instead if present
  bool ok = false;
  /// d := G⁻¹ d.
  void solve(Eigen::VectorXd& d) const;
};

class Ipm {
 public:
  /// `assembler` must have been built from `p` (the presolve's is reused: it is not cheap),
  /// and `gram`, if given, from `p` too (then the Gram matrix is not assembled and factored
  /// a second time).
  Ipm(const Problem& p, const Settings& s, SchurAssembler assembler,
      std::optional<GramFactor> gram = std::nullopt);
  /// `t0`: when the solve began (solve_seconds and the time limit include the presolve).
  Result run(Clock::time_point t0);

 private:
  // Set-up (ipm.cpp).
  void set_up(Clock::time_point t0);
  void initial_point();
  /// From now on the NT direction (its scaling computed by factor_cones; workspaces sized).
  void enable_nt();
  void consider_best(const BlockMatrix& X, const Eigen::VectorXd& y, const BlockMatrix& Z,
                     const Residuals& r);
  void restore_best();
  void record(int k, double ap, double ad, double sigma) const;
  /// The centring target σμ of the corrector from the predictor's step lengths.
  [[nodiscard]] double centring_target(const NewtonDirection& pred, StepLengths affine) const;
  /// Takes the corrector's step (the iteration's end on failure).
  std::optional<Result> step(int k, const NewtonDirection& corr, double sigma);

  // Residuals (ipm_residuals.cpp).
  void residuals(const BlockMatrix& X, const Eigen::VectorXd& y, const BlockMatrix& Z,
                 Residuals& r);
  [[nodiscard]] double measure(const Residuals& r) const;

  // Scaling (ipm_scaling.cpp).
  bool factor_cones();  // Cholesky of X and Z, Z⁻¹ (and W); false if an iterate left the cone
  bool nt_scaling(std::size_t k);
  /// out := the corrector's second-order term of block k: sym(dXp dZp Z⁻¹) (HKM) or G K Gᵀ (NT).
  void second_order_term(std::size_t k, const NewtonDirection& pred, Eigen::MatrixXd& out);

  // The Newton system (ipm_newton.cpp).
  /// Stalled near the optimum: go on from the best iterate with the system in double-double
  /// and the NT direction, if that is affordable (false: it is not).
  bool start_end_game(int k);
  /// M factored (with a diagonal shift if needed) and the right-hand side's constants formed;
  /// the reason on failure.
  std::optional<std::string> factor_newton_system();
  void assemble_schur_complement();
  /// M's Cholesky factorisation; a near-singular M is shifted on its diagonal (up to 3 times).
  FactorReport factor_schur_complement();
  /// A(X Rd Z⁻¹) (NT: A(W Rd W)) and A(Z⁻¹), shared by predictor and corrector.
  void form_rhs_constants();
  void direction(double target, const NewtonDirection* pred, NewtonDirection& d);
  /// M·v through the operators, A(L A*(v) R), without the assembled M.
  [[nodiscard]] Eigen::VectorXd schur_operator(const Eigen::VectorXd& v);
  /// Iterative refinement of M dy = rhs against schur_operator.
  void refine(const Eigen::VectorXd& rhs, Eigen::VectorXd& dy);

  // Step lengths (ipm_step_length.cpp through these two).
  [[nodiscard]] StepLengths max_steps(const NewtonDirection& d);
  bool take_step(BlockMatrix& V, const BlockMatrix& dV, double& alpha,
                 std::vector<Eigen::LLT<Eigen::MatrixXd>>* factors = nullptr);

  // Termination (ipm_termination.cpp).
  /// The polished point, when it is optimal.
  std::optional<Result> try_polish(int k);
  bool polish();
  std::optional<Result> check_termination(int k);
  /// The affine-scaling point, when it is optimal.
  std::optional<Result> try_affine_point(int k, const NewtonDirection& pred, StepLengths max);
  std::optional<Certificate> primal_infeasibility_certificate() const;
  std::optional<Certificate> dual_infeasibility_certificate() const;
  Result finish(Status status, const std::string& message);
  /// Ends with the best iterate seen: optimal if it meets the tolerances, else
  /// kNumericalProblems naming `reason`.
  Result finish_best(int k, const std::string& reason);
  /// record(k) and finish_best(k, reason).
  Result stop(int k, const std::string& reason);
  [[nodiscard]] std::string residual_text() const;
  [[nodiscard]] std::string optimal_message() const;

  const Settings& s_;
  ProblemData data_;
  ConstraintOperator op_;  // A(·) and A*(·) of the problem, compiled once
  SchurSystem schur_;
  GramSystem gram_;
  Iterate it_;
  Residuals r_;
  ConeScaling scaling_;
  BestIterate best_;
  ProgressMonitor progress_;
  StepWorkspace step_ws_;
  Workspace ws_;
  Info info_;
  int iterations_ = 0;
  Clock::time_point t0_;
};

}  // namespace delaylmi::sdp::detail
