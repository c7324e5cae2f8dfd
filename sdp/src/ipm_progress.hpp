#pragma once
/// \file
/// Progress of the interior-point iteration: whether the last iterate improved on the best, when
/// a stall near the optimum calls for the double-double end game, and when to stop.

#include <optional>
#include <string>

#include <sdp/settings.hpp>

#include "ipm_state.hpp"

namespace delaylmi::sdp::detail {

constexpr int kStallIterations = 10;  // iterations without progress before the iteration stops
// A shorter stall: this many iterations without progress, each with both step lengths below
// kShortStep — the method is stuck, typically diverging on an infeasible problem (infp1: the
// steps fall to 1e-2…1e-4 from iteration 2 while <C,X> grows), and the Farkas SDPs of solve()
// decide sooner.
constexpr int kStuckIterations = 4;
constexpr double kShortStep = 0.1;
// Iterations without progress near the optimum (best measure below kExtendedMeasure) after
// which the Newton system is solved in double-double (Settings::extended_max_work); one is
// enough when that iteration shows the residual stall (long steps, gap not following μ).
// 1e5, not 1e3: tests/data/reliability/stall_sparse_050.dat-s stalls at a relative gap of
// 2e-4 while its primal residual grows from 1e-13 to 50 (measure 2e4 at --tol 1e-8: it ended
// numerical_problems there, and was solved at --tol 1e-6, where the measure was 1e2); from
// the best iterate the end game solves it in 44 iterations (csdp: 25). Of the SDPLIB subset
// only hinf12 (numerical_problems either way) takes a different path.
constexpr int kExtendedAfter = 3;
constexpr double kExtendedMeasure = 1e5;

enum class Progress {
  kProgress,    // the best measure halved, or μ halved with the residuals in check
  kNoProgress,  // not this iteration
  kTryEndGame,  // no progress near the optimum: switch to the double-double system (once)
};

enum class Stall {
  kNoProgress,  // kStallIterations iterations without progress
  kShortSteps,  // kStuckIterations iterations without progress, each with short steps
};

class ProgressMonitor {
 public:
  /// Judges the iterate with residuals `r`, once per iteration; `best_measure` is the smallest
  /// optimality measure so far (including this iterate).
  Progress assess(const Residuals& r, double best_measure, const Settings& s);
  /// The iteration goes on from the best iterate (the end game): progress is counted afresh.
  void restart();
  /// The step lengths the iteration has just taken.
  void record_step(double primal, double dual);
  /// Whether the iteration has stalled (after assess), and how.
  [[nodiscard]] std::optional<Stall> stall() const;
  /// The message of a stall.
  [[nodiscard]] std::string describe(Stall stall) const;
  [[nodiscard]] double last_primal_step() const { return last_ap_; }
  [[nodiscard]] double last_dual_step() const { return last_ad_; }

 private:
  double best_merit_ = kInf;   // the best measure at the last progress
  double best_feas_ = kInf;    // the smallest max(pinf, dinf)/tolerance seen
  double progress_mu_ = kInf;  // μ at the last progress
  int since_best_ = 0;         // iterations since the last progress
  int short_steps_ = 0;        // consecutive iterations with both step lengths below kShortStep
  bool end_game_tried_ = false;  // the switch to the double-double system was considered
  double last_ap_ = 0, last_ad_ = 0;
};

}  // namespace delaylmi::sdp::detail
