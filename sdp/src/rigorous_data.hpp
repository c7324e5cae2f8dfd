#pragma once
// What the rigorous bounds (rigorous_bounds.cpp) read off the problem data exactly: a-priori
// trace bounds of every feasible X, and exact PSD decisions of small slack blocks.
#include <vector>

#include <Eigen/Core>
#include <sdp/problem.hpp>

namespace delaylmi::sdp::rigorous {

/// Blocks up to this order whose floating-point proof fails are decided exactly (a singular
/// PSD slack, such as a Farkas ray's, has λmin = 0 exactly).
constexpr Index kExactMaxOrder = 40;

/// t̄_j ≥ tr(X_j) for every X ⪰ 0 with A(X) = b (+∞ where the data give none), rounded up.
[[nodiscard]] std::vector<double> trace_bounds(const Problem& p);

/// λmin(C_j − Σ y_i A_ij) ≥ 0 decided in rational arithmetic (definiteness.hpp) for entry
/// `only` of a diagonal block j (−1: the whole symmetric block); C null means C = 0.
[[nodiscard]] bool exactly_psd(const Problem& p, const SparseSymMatrix* C,
                               const Eigen::VectorXd& y, std::size_t j, Index only);

}  // namespace delaylmi::sdp::rigorous
