#include <sdp/status.hpp>

namespace delaylmi::sdp {

std::string_view to_string(Status s) {
  switch (s) {
    case Status::kUnsolved: return "unsolved";
    case Status::kOptimal: return "optimal";
    case Status::kPrimalInfeasible: return "primal_infeasible";
    case Status::kDualInfeasible: return "dual_infeasible";
    case Status::kMaxIterations: return "max_iterations";
    case Status::kTimeLimit: return "time_limit";
    case Status::kNumericalProblems: return "numerical_problems";
    case Status::kInvalidInput: return "invalid_input";
    case Status::kOutOfMemory: return "out_of_memory";
  }
  return "unknown";
}

}  // namespace delaylmi::sdp
