#pragma once
// The dependent-constraint presolve: linearly dependent constraints make the Schur matrix M
// singular for every X, Z, so redundant ones are removed before the interior-point method,
// and exactly inconsistent ones give a Farkas certificate at once.

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <sdp/problem.hpp>
#include <sdp/result.hpp>

#include "schur_assembly.hpp"

namespace delaylmi::sdp::detail {

/// The Cholesky factor of the scaled Gram matrix Gs = D⁻¹ G D⁻¹ (G_ij = <A_i, A_j>,
/// D = diag ‖A_i‖_F) that the dependency presolve computed: G⁻¹ = D⁻¹ Gs⁻¹ D⁻¹.
struct GramFactor {
  Eigen::MatrixXd L;          // lower triangle significant
  std::vector<double> norms;  // D
  void solve(Eigen::VectorXd& x) const {
    for (Index i = 0; i < x.size(); ++i) x[i] /= norms[static_cast<std::size_t>(i)];
    L.triangularView<Eigen::Lower>().solveInPlace(x);
    L.triangularView<Eigen::Lower>().transpose().solveInPlace(x);
    for (Index i = 0; i < x.size(); ++i) x[i] /= norms[static_cast<std::size_t>(i)];
  }
};

/// A nearly dependent row i ≈ Σ c_j A_j (j in `basis`, rows that are not transformed).
struct NearDependentRow {
  Index row = 0;
  std::vector<Index> basis;
  Eigen::VectorXd c;
};

struct DependentRows {
  std::vector<Index> keep;            // constraints passed to the interior-point method
  std::optional<Certificate> farkas;  // (P) infeasible: inconsistent rows, exactly dependent
  Index removed = 0;                  // redundant rows (consistent right-hand sides) dropped
  // Nearly dependent, not consistent: kept, but as their residual (transform_near_dependent).
  std::vector<NearDependentRow> near_dependent;
  std::optional<GramFactor> gram;     // from the fast path (no dependent rows)
};

/// The same problem with each nearly dependent row i replaced by its residual
/// s_i (A_i − Σ c_j A_j, b_i − Σ c_j b_j), s_i = ‖A_i‖_F / ‖A_i − Σ c_j A_j‖_F: an invertible
/// row operation T (A' = T A, b' = T b, X unchanged) after which the rows are far from
/// dependent, so that the Schur matrix is not near-singular at every iterate (the method's
/// first steps went to 1e16–1e29 on A_1 = diag(1, 0), A_2 = diag(1, 1e-7)).
[[nodiscard]] Problem transform_near_dependent(const Problem& p,
                                               const std::vector<NearDependentRow>& rows,
                                               std::vector<double>& scales);
/// `scales` receives s_i per row (0 for a row left as it was: its residual vanished).
/// y = Tᵀ y' for the transformation above: a dual point or Farkas ray of the transformed
/// problem as one of the original (A*(y) and bᵀy unchanged).
[[nodiscard]] Eigen::VectorXd untransform_y(const std::vector<NearDependentRow>& rows,
                                            const std::vector<double>& scales,
                                            const Eigen::VectorXd& y_transformed);

/// Finds dependent constraints from the Gram matrix (dependent_rows.cpp). `assembler` must have
/// been built from `p`.
[[nodiscard]] DependentRows find_dependent_constraints(const Problem& p, SchurAssembler& assembler);

/// λmax(A*(y)) over all blocks (may be negative): the violation of a Farkas ray y of (P).
[[nodiscard]] double farkas_lambda_max(const Problem& p, const Eigen::VectorXd& y);

/// Σ |y_i| ‖A_i‖_F: the magnitude of the terms that cancel in A*(y) — the scale of the rounding
/// error of A*(y) computed in floating point.
[[nodiscard]] double farkas_scale(const Problem& p, const Eigen::VectorXd& y);

/// A primal Farkas ray y (bᵀy = 1) from the presolve is exact, not approximate: it is accepted
/// only when λmax₊(A*(y)) is at the level of the rounding error of A*(y), this factor times
/// farkas_scale. Rows whose ray is not are only nearly dependent and stay in the problem.
inline constexpr double kExactRayTol = 1e-12;

}  // namespace delaylmi::sdp::detail
