#pragma once
#include <functional>
#include <limits>

#include <sdp/status.hpp>

namespace delaylmi::sdp {

struct IterationRecord;

enum class SchurSolverKind {
  kAuto,     // CHOLMOD when the Schur pattern is sparse enough, dense LLT otherwise
  kDense,    // Eigen LLT on the dense m×m matrix
  kCholmod,  // SuiteSparse CHOLMOD supernodal Cholesky on the sparse lower triangle
};

enum class Direction {
  kHkm,  // Helmberg-Kojima-Monteiro (H..K..M) direction (CSDP, SDPA); the default
  kNt,   // Nesterov-Todd direction (SDPT3, SeDuMi): symmetric scaling W Z W = X; costs an
         // eigendecomposition and a few more products per block and iteration
};

/// Solver settings. Every tolerance is relative and defined in result.hpp (Info); each must
/// lie in (0, 1e-2].
struct Settings {
  double tol_gap_rel = 1e-8;   // |pobj − dobj| / (1 + |pobj| + |dobj|)
  double tol_feas_rel = 1e-8;  // ‖A(X) − b‖₂ / (1 + ‖b‖₂) and ‖C − A*(y) − Z‖_F / (1 + ‖C‖_F)
  double tol_infeas = 1e-8;    // certificate violation accepted for an infeasibility verdict
  int max_iterations = 100;
  /// > 0; a run stopped by it ends Status::kTimeLimit.
  double time_limit_seconds = std::numeric_limits<double>::infinity();
  /// Bytes the solve may use (sdp/src/memory_estimate.hpp estimates them before allocating;
  /// over it the solve ends Status::kOutOfMemory at once). 0: the memory the machine has
  /// available now (Linux: MemAvailable of /proc/meminfo); infinity: no limit.
  double max_memory_bytes = 0;
  double max_step_fraction = 0.95;  // fraction of the step to the boundary of the cone
  SchurSolverKind schur_solver = SchurSolverKind::kAuto;
  Direction direction = Direction::kHkm;
  /// End game in double-double arithmetic: once the method stops making progress near the
  /// optimum (the best iterate within 1000× the tolerances), the Newton system is assembled,
  /// factored and solved in double-double (≈ 106 bits; sdp/src/extended_newton.hpp) from the
  /// best iterate on, with the NT direction — if its estimated operation count per iteration
  /// is at most this. 0 disables it. One unit is one double-double operation: ≈ 0.35–1.1 ns
  /// with the AVX2+FMA kernels (qap10, 4.1e8: 0.15 s per iteration; control7, 3.8e8: 0.4 s;
  /// measured on this project's 2-core VMs), several times that on a CPU without FMA (each FMA a call into libm).
  double extended_max_work = 1e9;
  /// Called once per iteration with the iteration log line (the library never prints).
  std::function<void(const IterationRecord&)> on_iteration;

  /// Throws InvalidInput naming the first bad field.
  void validate() const;
};

}  // namespace delaylmi::sdp
