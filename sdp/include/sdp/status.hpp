#pragma once
#include <ostream>
#include <string_view>

namespace delaylmi::sdp {

/// Outcome of a solve, in the internal (P)/(D) convention of problem.hpp.
enum class Status {
  kUnsolved,
  kOptimal,            // recomputed, unscaled relative residuals and gap all ≤ tolerance
  kPrimalInfeasible,   // certificate: y with A*(y) ⪯ 0 (to tolerance), bᵀy = 1
  kDualInfeasible,     // certificate: X ⪰ 0, ‖A(X)‖ ≤ tolerance, <C,X> = −1
  kMaxIterations,      // Settings::max_iterations reached
  kTimeLimit,          // Settings::time_limit_seconds reached
  kNumericalProblems,  // stalled, factorisation failed, or an iterate went non-finite
  kInvalidInput,       // only from the front door sdp::solve()
  kOutOfMemory,        // refused before allocating (estimate over the limit) or allocation failed
};

/// JSON/CLI name: "optimal", "primal_infeasible", "dual_infeasible", "max_iterations",
/// "time_limit", "numerical_problems", "invalid_input", "out_of_memory", "unsolved".
[[nodiscard]] std::string_view to_string(Status s);
inline std::ostream& operator<<(std::ostream& os, Status s) { return os << to_string(s); }

}  // namespace delaylmi::sdp
