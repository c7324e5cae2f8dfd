#pragma once
/// \file
/// Step lengths of the interior-point iteration: the longest step to the boundary of the cone,
/// α = 1 / max(0, −λmin(L⁻¹ dV L⁻ᵀ)) with V = L Lᵀ, and the accepted step, which keeps a
/// Cholesky factor of every block.

#include <vector>

#include <Eigen/Cholesky>

#include "ipm_state.hpp"

namespace delaylmi::sdp::detail {

constexpr Eigen::Index kLanczosMinSize = 80;  // blocks above this size use Lanczos steps
constexpr Eigen::Index kLanczosSteps = 30;

/// The largest α with V + α dV ⪰ 0 (per block: −1/λmin(L⁻¹ dV L⁻ᵀ) from the factors
/// `chol_V` of V's symmetric blocks, −1/min(dV/V) on diagonal blocks), exact when below
/// cap = (1 + 1e-12)/max_step_fraction, otherwise some value ≥ cap (callers use
/// min(1, γ·step)); +inf when dV ⪰ 0; NaN when dV is not finite. Blocks above
/// kLanczosMinSize estimate λmin by the Lanczos method. `binding` is the block that bound the
/// last step of this kind: it is tried first, and updated.
[[nodiscard]] double max_step(const std::vector<BlockSpec>& blocks, const BlockMatrix& V,
                              const BlockMatrix& dV,
                              const std::vector<Eigen::LLT<Eigen::MatrixXd>>& chol_V,
                              double max_step_fraction, StepWorkspace& ws, std::size_t& binding);

/// V += α dV with α reduced by 0.9 until every block of V has a Cholesky factor (at most 30
/// tries; false if none succeeds, V unchanged). With `factors`, the symmetric blocks' factors
/// of the new V are moved there.
bool take_step(const std::vector<BlockSpec>& blocks, BlockMatrix& V, const BlockMatrix& dV,
               double& alpha, StepWorkspace& ws,
               std::vector<Eigen::LLT<Eigen::MatrixXd>>* factors = nullptr);

/// Estimate of λmin(L⁻¹ D L⁻ᵀ) by the Lanczos method (kLanczosSteps steps at most).
[[nodiscard]] double lanczos_min_eigenvalue(const Eigen::LLT<Eigen::MatrixXd>& llt,
                                            const Eigen::MatrixXd& D);

}  // namespace delaylmi::sdp::detail
