// A-priori trace bounds and exact PSD decisions from the problem data (rigorous_data.hpp).
#include "rigorous_data.hpp"

#include <algorithm>

#include <Eigen/SparseCore>
#include <sdp/definiteness.hpp>

#include "rigorous_kernels.hpp"

namespace delaylmi::sdp::rigorous {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A constraint whose matrix is diagonal with entries of one sign s fixes Σ_p a_p X_pp = b
// with all s·a_p ≥ 0 and X_pp ≥ 0, so X_pp ≤ s·b / (s·a_p), and tr(X_j) ≤ s·b / min_p s·a_p
// when it covers every diagonal entry of block j (a trace constraint, or diag(X) fixed).
std::vector<double> trace_bounds(const Problem& p) {
  const std::size_t nb = p.blocks.size();
  std::vector<std::vector<double>> entry(nb);
  std::vector<double> whole(nb, kInf);
  for (std::size_t j = 0; j < nb; ++j)
    entry[j].assign(static_cast<std::size_t>(p.blocks[j].size), kInf);
  for (Index i = 0; i < p.num_constraints(); ++i) {
    const SparseSymMatrix& A = p.A[static_cast<std::size_t>(i)];
    bool diagonal = true;
    bool nonneg = true;
    bool nonpos = true;
    for (const auto& part : A.parts) {
      for (std::size_t e = 0; e < part.value.size(); ++e) {
        diagonal = diagonal && part.row[e] == part.col[e];
        nonneg = nonneg && part.value[e] >= 0;
        nonpos = nonpos && part.value[e] <= 0;
      }
    }
    if (!diagonal || !(nonneg || nonpos) || A.parts.empty()) continue;
    const double s = nonneg ? 1.0 : -1.0;
    const double rhs = std::max(0.0, s * p.b[i]);  // rhs < 0: infeasible, any bound holds
    for (const auto& part : A.parts) {
      const auto j = static_cast<std::size_t>(part.block);
      double smallest = kInf;
      for (std::size_t e = 0; e < part.value.size(); ++e) {
        const double a = s * part.value[e];
        auto& u = entry[j][static_cast<std::size_t>(part.row[e])];
        u = std::min(u, up(rhs / a));
        smallest = std::min(smallest, a);
      }
      if (static_cast<Index>(part.value.size()) == p.blocks[j].size)
        whole[j] = std::min(whole[j], up(rhs / smallest));
    }
  }
  std::vector<double> t(nb);
  for (std::size_t j = 0; j < nb; ++j) {
    double sum = 0;
    for (const double u : entry[j]) sum = up(sum + u);
    t[j] = std::min(whole[j], sum);
  }
  return t;
}

// λmin(Z_j) ≥ 0 decided in rational arithmetic (definiteness.hpp) for entry `only` of a
// diagonal block (−1: the whole symmetric block).
bool exactly_psd(const Problem& p, const SparseSymMatrix* C, const VectorXd& y, std::size_t j,
                 Index only) {
  const bool diagonal = p.blocks[j].kind == BlockKind::kDiagonal;
  const Index n = diagonal ? 1 : p.blocks[j].size;
  MatrixXd constant = MatrixXd::Zero(n, n);
  std::vector<Eigen::Triplet<double>> t;
  auto place = [&](Index r, Index c, auto&& put) {
    if (diagonal) {
      if (r == only) put(0);
      return;
    }
    put(r + c * n);
    if (r != c) put(c + r * n);
  };
  if (C != nullptr) {
    for (const auto& part : C->parts) {
      if (static_cast<std::size_t>(part.block) != j) continue;
      for (std::size_t e = 0; e < part.value.size(); ++e)
        place(part.row[e], part.col[e], [&](Index at) { constant.data()[at] = part.value[e]; });
    }
  }
  for (Index i = 0; i < p.num_constraints(); ++i) {
    for (const auto& part : p.A[static_cast<std::size_t>(i)].parts) {
      if (static_cast<std::size_t>(part.block) != j) continue;
      for (std::size_t e = 0; e < part.value.size(); ++e)
        place(part.row[e], part.col[e], [&](Index at) { t.emplace_back(at, i, part.value[e]); });
    }
  }
  Eigen::SparseMatrix<double> coefficients(n * n, p.num_constraints());
  coefficients.setFromTriplets(t.begin(), t.end());
  return prove_eigenvalue_bound(constant, coefficients, -y, 0.0, false).verdict ==
         Verdict::kProved;
}

}  // namespace delaylmi::sdp::rigorous
