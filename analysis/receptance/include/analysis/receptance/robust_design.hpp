#pragma once
/// \file
/// Robust design of the free part kr of k = k0 + V kr (Araújo, Dantas, Dórea 2021, eq. (11)–
/// (12), as reconstructed in docs/receptance.md §3), with three interchangeable optimisers behind
/// KrOptimizer: an in-house genetic algorithm, Ipopt and NLopt.
///
/// Objectives:
///  * DesignObjective::kMatchMs ("paper mode"): J(kr) = (min_ω|1 + L| − 1/Ms)², i.e. the
///    Nyquist curve touches the Ms circle exactly, as the published designs do.
///  * DesignObjective::kMinGainNorm ("design mode"): J(kr) = ‖k‖² − ‖k0‖² = ‖kr‖² subject to
///    min_ω|1 + L| ≥ 1/Ms (Ms ≤ target). V is orthonormal and k0 ⟂ range(V), so this is the
///    smallest-norm gain that meets the target.
/// Both require every real-axis crossing right of −1 + 1/Ms and a zero Nyquist winding.
/// The GA and NLopt add violations as penalties (weight · violation, weight · |winding|).
/// Ipopt has one smooth formulation for both objectives: min ‖kr‖² s.t. |1 + L(jωᵢ)|² ≥ 1/Ms²
/// on the grid, Re L(0) ≥ −1 + 1/Ms, and Re L(jω_c) ≥ −1 + 1/Ms at crossings found violated in
/// earlier rounds (up to 6 rounds; each round also adds the refined minimiser of |1 + L|),
/// from ipopt_starts starting points (kr = 0, then seeded uniform points); the smallest-norm
/// result with winding 0 and no violated crossing wins.
/// In paper mode, if a crossing constraint rather than the Ms constraint is active at that
/// design, it is projected onto Ms = target along the segment to kr = 0 (bisection; k0 must
/// violate the target), keeping winding 0 and the crossings; otherwise the message says that
/// the target was not matched.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Dense>

#include "analysis/receptance/assignment.hpp"
#include "analysis/receptance/genetic_algorithm.hpp"
#include "analysis/receptance/loop_gain.hpp"

namespace delaylmi::analysis::receptance {

enum class DesignObjective { kMatchMs, kMinGainNorm };
enum class OptimizerKind { kGeneticAlgorithm, kIpopt, kNlopt };

std::string_view to_string(DesignObjective objective);  // "match_ms", "min_gain_norm"
std::string_view to_string(OptimizerKind kind);         // "ga", "ipopt", "nlopt"
/// Parses "ga", "ipopt", "nlopt"; nullopt otherwise.
std::optional<OptimizerKind> parse_optimizer(std::string_view name);
/// Parses "match_ms" (alias "paper"), "min_gain_norm" (alias "design"); nullopt otherwise.
std::optional<DesignObjective> parse_objective(std::string_view name);

/// Settings of the robust design.
struct DesignSettings {
  double target_ms = 1.75;  // Ms target, > 1
  DesignObjective objective = DesignObjective::kMatchMs;
  std::uint64_t seed = 1;               // GA and NLopt's stochastic global search
  double kr_bound = 1.0;                // kr ∈ [−kr_bound, kr_bound]^(2N − Np)
  double penalty_weight = 10;           // GA and NLopt: weight of violations and |winding|
  GaSettings ga;                        // the paper's settings by default
  int nlopt_global_evaluations = 6000;  // GN_ISRES budget (= GA population × generations)
  int nlopt_local_evaluations = 2000;   // LN_COBYLA polish budget
  int ipopt_max_iterations = 300;
  int ipopt_starts = 8;  // kr = 0, then seeded uniform points of the box
  FrequencyGrid grid;    // the optimiser's grid (docs/receptance.md §3)

  /// Throws InvalidInput naming the first bad field.
  void validate(std::string_view where = "design") const;
};

/// The objective of the robust design on the optimiser grid, for kr of dimension 2N − Np.
class RobustDesignProblem {
 public:
  /// Terms of one evaluation.
  struct Evaluation {
    double min_distance = 0;        // min |1 + L| (grid, then refined around the best minima)
    double crossing_violation = 0;  // Σ max(0, −1 + 1/Ms − Re L) over crossings (interpolated)
    int winding = 0;                // Nyquist winding (clockwise encirclements of −1)
    double objective = 0;           // J(kr) without penalties
    double fitness = 0;             // J + penalties (what the GA and NLopt minimise)
  };

  /// Keeps references to `grid` and `assignment`: both must outlive the problem.
  RobustDesignProblem(const LoopGainGrid& grid,
                      const Assignment& assignment,
                      const DesignSettings& settings);

  [[nodiscard]] Eigen::Index dimension() const { return assignment_->V.cols(); }
  [[nodiscard]] const DesignSettings& settings() const { return settings_; }
  [[nodiscard]] const LoopGainGrid& grid() const { return *grid_; }
  [[nodiscard]] const Assignment& assignment() const { return *assignment_; }
  [[nodiscard]] Eigen::VectorXd gain(const Eigen::VectorXd& kr) const {
    return assignment_->gain(kr);
  }

  /// Evaluates J and the penalties at kr. A non-finite value gives fitness = +∞.
  [[nodiscard]] Evaluation evaluate(const Eigen::VectorXd& kr) const;
  [[nodiscard]] double fitness(const Eigen::VectorXd& kr) const { return evaluate(kr).fitness; }

  /// 1 + L(jωᵢ) = constant()ᵢ + slope().row(i) kr on the grid (L is affine in k).
  [[nodiscard]] const Eigen::VectorXcd& constant() const { return constant_; }
  [[nodiscard]] const Eigen::MatrixXcd& slope() const { return slope_; }

 private:
  const LoopGainGrid* grid_;
  const Assignment* assignment_;
  DesignSettings settings_;
  Eigen::VectorXcd constant_;
  Eigen::MatrixXcd slope_;
};

/// What an optimiser returned.
struct OptimizerOutcome {
  bool converged = false;  // the optimiser's own stopping test was met
  Eigen::VectorXd kr;
  double fitness = 0;   // J + penalties at kr (RobustDesignProblem::evaluate)
  int evaluations = 0;  // objective (and for Ipopt, constraint) evaluations
  int iterations = 0;   // GA generations, Ipopt iterations (all rounds), NLopt: 0
  std::string message;
};

/// One optimiser of kr. Implementations are deterministic for a given settings.seed.
class KrOptimizer {
 public:
  KrOptimizer() = default;
  KrOptimizer(const KrOptimizer&) = delete;
  KrOptimizer& operator=(const KrOptimizer&) = delete;
  KrOptimizer(KrOptimizer&&) = delete;
  KrOptimizer& operator=(KrOptimizer&&) = delete;
  virtual ~KrOptimizer() = default;
  [[nodiscard]] virtual OptimizerKind kind() const = 0;
  [[nodiscard]] virtual OptimizerOutcome minimize(const RobustDesignProblem& problem) const = 0;
};

std::unique_ptr<KrOptimizer> make_optimizer(OptimizerKind kind);

/// A finished design: the optimiser's kr, the gain, and its robustness on the report grid.
struct Design {
  OptimizerKind optimizer = OptimizerKind::kGeneticAlgorithm;
  OptimizerOutcome outcome;
  Eigen::VectorXd k;      // k0 + V kr
  Robustness robustness;  // on the report grid (step 0.01, refined)
  /// Paper mode: |Ms − target| ≤ 1e-4·target; design mode: Ms ≤ target·(1 + 1e-4); and in
  /// both, crossings right of the circle and winding 0.
  bool target_met = false;
};

/// Runs one optimiser and reports the result on `report_grid`. Validates settings; throws
/// InvalidInput if there is no free parameter (Np = 2N).
Design design_robust_gain(const Receptance& receptance,
                          const Delays& delays,
                          const Assignment& assignment,
                          OptimizerKind optimizer,
                          const DesignSettings& settings,
                          const FrequencyGrid& report_grid = FrequencyGrid{.step = 0.01});

}  // namespace delaylmi::analysis::receptance
