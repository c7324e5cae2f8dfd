#pragma once
/// \file
/// The delay-independent Lyapunov–Krasovskii test of ẋ = A x(t) + Σ_i A_i x(t − h_i): with
/// V = xᵀP x + Σ_i ∫_{t−h_i}^t xᵀS_i x, stability for all delays h_i ≥ 0 follows from
///   P ≻ 0, S_i ≻ 0,  M = [[AᵀP + PA + Σ_i S_i, P A_1, …, P A_K], [A_1ᵀ P, −S_1, 0 …], …,
///                         [A_Kᵀ P, 0, …, −S_K]] ≺ 0
/// (e.g. Gu, Kharitonov & Chen, Stability of Time-Delay Systems, 2003, §3.4; K = 1 is
/// [[AᵀP + PA + S, P Ad], [Adᵀ P, −S]] ≺ 0). Solved in margin form like the hierarchy: maximise
/// t with P, S_i, −M ⪰ t·I and tr P + Σ tr S_i = 1; proved when λmin > 0 is proved for the exact
/// matrices at the returned point.

#include <optional>
#include <string>

#include "analysis/delay/bessel_legendre_hierarchy.hpp"

namespace delaylmi::analysis::delay {

struct DelayIndependentTest {
  bool feasible = false;              // the verdict HierarchyOptions::decide_on chose
  bool numerically_feasible = false;  // every LMI's λmin, computed in double, is > 0
  bool proved_feasible = false;       // λmin > 0 proved for the exact matrices
  std::optional<double> verified_margin;
  std::optional<double> proved_margin;
  lmi::Status status = lmi::Status::kSolverFailure;
  std::string message;
  Eigen::Index scalars = 0;
  double seconds = 0;
};

/// Throws InvalidDelaySystem for invalid data.
[[nodiscard]] DelayIndependentTest test_delay_independent(const LinearDelaySystem& system,
                                                          const HierarchyOptions& options = {});

}  // namespace delaylmi::analysis::delay
