// Progress and stall detection of the interior-point iteration (ipm_progress.hpp).
#include "ipm_progress.hpp"

#include <algorithm>

#include <fmt/core.h>

namespace delaylmi::sdp::detail {

Progress ProgressMonitor::assess(const Residuals& r, double best_measure, const Settings& s) {
  // Progress: the best measure halved, or — while the residuals stay within 10× the best
  // seen — μ halved. The second clause matters when both objectives shrink towards 0 with
  // μ: the relative gap stays ≈ 1 for many iterations although the method converges
  // (tests/data/placement/stepB_ms_tc1.dat-s: μ falls 1e3 → 6e-2 with the gap at 0.97).
  // But not while the objective gap is more than 10× ⟨X, Z⟩ (relative, or the tolerance):
  // then pobj − dobj = ⟨X, Z⟩ + ⟨X, Rd⟩ − yᵀRp is the residual terms', which a smaller μ
  // does not reduce — the stall of the double-precision Newton system (hinf1: μ 1e-6 →
  // 1e-9 with the gap at 7.9e-6 for six iterations before the end game started).
  const double feas = std::max(r.pinf, r.dinf) / s.tol_feas_rel;
  best_feas_ = std::min(best_feas_, feas);
  const bool gap_follows_mu = r.gap <= 10 * std::max(r.xz_gap, s.tol_gap_rel);
  // The stall of the double Newton system shows at once when the last steps were long and
  // the residuals are within tolerance, yet the gap no longer follows μ: the switch to the
  // double-double system need not wait kExtendedAfter iterations then (hinf1 42 → 40,
  // hinf4 32 → 30, qap8 42 → 40, qap10 47 → 45 iterations).
  const bool residual_stall = !gap_follows_mu && feas <= 1.0 && last_ap_ > 0.9 && last_ad_ > 0.9;
  const bool mu_progress =
      r.mu < 0.5 * progress_mu_ && feas <= 10 * std::max(best_feas_, 1.0) && gap_follows_mu;
  if (best_measure < 0.5 * best_merit_ || mu_progress) {
    best_merit_ = std::min(best_merit_, best_measure);
    progress_mu_ = std::min(progress_mu_, r.mu);
    since_best_ = 0;
    return Progress::kProgress;
  }
  ++since_best_;
  if ((since_best_ >= kExtendedAfter || residual_stall) && !end_game_tried_ &&
      best_measure < kExtendedMeasure && s.extended_max_work > 0) {
    end_game_tried_ = true;
    return Progress::kTryEndGame;
  }
  return Progress::kNoProgress;
}

void ProgressMonitor::restart() {
  since_best_ = 0;
  progress_mu_ = kInf;
  short_steps_ = 0;
}

void ProgressMonitor::record_step(double primal, double dual) {
  last_ap_ = primal;
  last_ad_ = dual;
  short_steps_ = std::max(primal, dual) < kShortStep ? short_steps_ + 1 : 0;
}

std::optional<Stall> ProgressMonitor::stall() const {
  if (since_best_ > kStallIterations) return Stall::kNoProgress;
  if (since_best_ >= kStuckIterations && short_steps_ >= kStuckIterations) {
    return Stall::kShortSteps;
  }
  return std::nullopt;
}

std::string ProgressMonitor::describe(Stall stall) const {
  switch (stall) {
    case Stall::kNoProgress:
      return fmt::format("stalled: no progress in {} iterations", kStallIterations);
    case Stall::kShortSteps:
      return fmt::format("stalled: no progress in {} iterations with steps below {}", since_best_,
                         kShortStep);
  }
  return "stalled";
}

}  // namespace delaylmi::sdp::detail
