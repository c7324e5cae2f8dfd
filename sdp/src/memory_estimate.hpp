#pragma once
// What a solve will allocate, estimated from the sizes alone before anything is allocated, and
// the memory it may use (Settings::max_memory_bytes, or what the machine has available).

#include <optional>
#include <string>

#include <sdp/problem.hpp>
#include <sdp/settings.hpp>

namespace delaylmi::sdp::detail {

/// Block-sized dense matrices the interior-point method keeps at once: X, Z, their Cholesky
/// factors, Z⁻¹, C, the best iterate, the residual Rd (three times), the predictor and
/// corrector steps, and the workspaces of the products, the step length and the candidate
/// points (ipm_state.hpp: 28 with HKM, 34 with NT), rounded for the temporaries of the
/// eigenvalue computations.
inline constexpr double kBlockSizedMatrices = 30;
/// m×m matrices with a dense Schur matrix: M, its factor, and the Gram matrix of the
/// dependency presolve.
inline constexpr double kSchurSizedMatrices = 3;

struct MemoryEstimate {
  double block_bytes = 0;  // kBlockSizedMatrices × Σ (n² for a dense block, n for a diagonal one)
  double schur_bytes = 0;  // kSchurSizedMatrices × m² × schur_density
  Index largest_block = 0;
  [[nodiscard]] double total() const { return block_bytes + schur_bytes; }
};

/// `schur_density`: the fraction of the m×m Schur matrix that is stored (1 when it is dense).
[[nodiscard]] MemoryEstimate estimate_memory(const Problem& p, double schur_density);

/// Bytes the machine has available now (Linux: MemAvailable of /proc/meminfo; else the free
/// physical pages), or nullopt when it cannot tell.
[[nodiscard]] std::optional<double> available_memory_bytes();

/// nullopt when the estimate fits the limit (Settings::max_memory_bytes; 0: what is
/// available, consulted only for estimates above 64 MB); otherwise the message of the refusal: what is needed, for what, and the limit.
[[nodiscard]] std::optional<std::string> refuse_memory(const Problem& p, double schur_density,
                                                       const Settings& settings);

}  // namespace delaylmi::sdp::detail
