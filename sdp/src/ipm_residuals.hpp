#pragma once
/// \file
/// The residuals of an iterate and the optimality measure of the interior-point iteration.

#include <sdp/settings.hpp>

#include "constraint_operator.hpp"
#include "ipm_state.hpp"

namespace delaylmi::sdp::detail {

/// r := the residuals of (X, y, Z): Rp = b − A(X), Rd = C − A*(y) − Z, the objectives
/// pobj = <C, X> and dobj = bᵀy, the relative residuals (Info's definitions), the relative gaps
/// and μ = ⟨X, Z⟩/n, with the rounding floors of pinf, dinf and gap. r's storage is reused (no
/// allocation once sized); ws.At and ws.ax_abs are overwritten.
void compute_residuals(const ProblemData& data, const ConstraintOperator& op,
                       const Settings& s, const BlockMatrix& X, const Eigen::VectorXd& y,
                       const BlockMatrix& Z, Residuals& r, Workspace& ws);

/// max(gap/tol, xz_gap/tol, pinf/tol, dinf/tol), each residual no smaller than its rounding
/// floor: ≤ 1 exactly when every optimality criterion holds; +inf for a non-finite residual.
[[nodiscard]] double optimality_measure(const Residuals& r, const Settings& s);

}  // namespace delaylmi::sdp::detail
