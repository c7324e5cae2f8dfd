#pragma once
// Random SDPs with known answers (planted optimum, planted infeasibility certificates).

#include <Eigen/Dense>
#include <cstdint>
#include <random>
#include <vector>

#include <sdp/problem.hpp>

namespace delaylmi::test::random_sdp {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Spec {
  std::vector<Index> blocks;  // SDPA style: negative = diagonal block
  Index m = 10;
  double density = 1.0;       // probability that a constraint touches a block / an entry
};

struct Planted {
  sdp::Problem problem;
  double optimal_value = 0;  // <C, X*> = bᵀy*
  std::vector<MatrixXd> X_star;  // per block, full storage (diagonal blocks: a diagonal matrix)
};

inline std::vector<sdp::BlockSpec> block_specs(const Spec& s) {
  std::vector<sdp::BlockSpec> out;
  for (const Index b : s.blocks) {
    out.push_back(b < 0 ? sdp::BlockSpec{sdp::BlockKind::kDiagonal, -b}
                        : sdp::BlockSpec{sdp::BlockKind::kSymmetric, b});
  }
  return out;
}

inline MatrixXd random_orthogonal(Index n, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  MatrixXd G(n, n);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) G(i, j) = g(rng);
  Eigen::HouseholderQR<MatrixXd> qr(G);
  return qr.householderQ();
}

/// Adds the dense symmetric matrix S (full storage; diagonal blocks: its diagonal) to block k.
inline void add_dense(sdp::SparseSymMatrix& M, Index k, const MatrixXd& S, bool diagonal) {
  for (Index j = 0; j < S.cols(); ++j) {
    for (Index i = diagonal ? j : 0; i <= j; ++i) {
      if (S(i, j) != 0.0) M.add(k, i, j, S(i, j));
    }
  }
}

/// A random symmetric matrix of one block, with entries kept with probability `density`.
inline MatrixXd random_sym(Index n, bool diagonal, double density, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  MatrixXd S = MatrixXd::Zero(n, n);
  for (Index j = 0; j < n; ++j) {
    for (Index i = diagonal ? j : 0; i <= j; ++i) {
      if (u(rng) <= density) S(i, j) = S(j, i) = g(rng);
    }
  }
  return S;
}

/// Planted optimum (STYLE.md §6): X* = Q diag(λ, 0) Qᵀ, Z* = Q diag(0, ω) Qᵀ per block,
/// random y*, b = A(X*), C = A*(y*) + Z*. Strict complementarity holds by construction.
inline Planted planted_optimum(const Spec& spec, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0.5, 2.0);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  Planted out;
  auto& p = out.problem;
  p.blocks = block_specs(spec);
  const std::size_t nb = p.blocks.size();
  std::vector<MatrixXd> Xs(nb), Zs(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    const Index n = p.blocks[k].size;
    const Index r = std::max<Index>(1, n / 2);
    VectorXd lam = VectorXd::Zero(n), om = VectorXd::Zero(n);
    for (Index i = 0; i < n; ++i) (i < r ? lam[i] : om[i]) = pos(rng);
    if (p.blocks[k].kind == sdp::BlockKind::kDiagonal) {
      Xs[k] = lam.asDiagonal();
      Zs[k] = om.asDiagonal();
    } else {
      const MatrixXd Q = random_orthogonal(n, rng);
      Xs[k] = Q * lam.asDiagonal() * Q.transpose();
      Zs[k] = Q * om.asDiagonal() * Q.transpose();
    }
  }
  const Index m = spec.m;
  VectorXd y(m);
  for (Index i = 0; i < m; ++i) y[i] = g(rng);
  p.A.resize(static_cast<std::size_t>(m));
  p.b = VectorXd::Zero(m);
  std::vector<MatrixXd> C(nb);
  for (std::size_t k = 0; k < nb; ++k) C[k] = Zs[k];
  for (Index i = 0; i < m; ++i) {
    bool touched = false;
    for (std::size_t k = 0; k < nb; ++k) {
      if (u(rng) > spec.density && !(k + 1 == nb && !touched)) continue;
      touched = true;
      const bool diag = p.blocks[k].kind == sdp::BlockKind::kDiagonal;
      MatrixXd Ai = random_sym(p.blocks[k].size, diag, spec.density, rng);
      if (diag) Ai = MatrixXd(Ai.diagonal().asDiagonal());
      add_dense(p.A[static_cast<std::size_t>(i)], static_cast<Index>(k), Ai, diag);
      p.b[i] += Ai.cwiseProduct(Xs[k]).sum();
      C[k] += y[i] * Ai;
    }
    p.A[static_cast<std::size_t>(i)].canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "A");
  }
  for (std::size_t k = 0; k < nb; ++k) {
    add_dense(p.C, static_cast<Index>(k), C[k], p.blocks[k].kind == sdp::BlockKind::kDiagonal);
  }
  p.C.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "C");
  out.optimal_value = p.b.dot(y);
  out.X_star = Xs;
  return out;
}

/// (P) infeasible: a planted y with A*(y) = −S ≺ 0 and bᵀy = 1; (D) strictly feasible.
inline sdp::Problem planted_primal_infeasible(const Spec& spec, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  sdp::Problem p;
  p.blocks = block_specs(spec);
  const std::size_t nb = p.blocks.size();
  const Index m = spec.m;
  VectorXd y(m);
  for (Index i = 0; i < m; ++i) y[i] = g(rng);
  y[m - 1] = 1.0 + std::abs(y[m - 1]);
  p.A.resize(static_cast<std::size_t>(m));
  for (std::size_t k = 0; k < nb; ++k) {
    const Index n = p.blocks[k].size;
    const bool diag = p.blocks[k].kind == sdp::BlockKind::kDiagonal;
    MatrixXd sum = MatrixXd::Zero(n, n);
    for (Index i = 0; i + 1 < m; ++i) {
      MatrixXd Ai = random_sym(n, diag, 1.0, rng);
      if (diag) Ai = MatrixXd(Ai.diagonal().asDiagonal());
      add_dense(p.A[static_cast<std::size_t>(i)], static_cast<Index>(k), Ai, diag);
      sum += y[i] * Ai;
    }
    MatrixXd S = random_sym(n, diag, 1.0, rng);
    S = S * S.transpose() + MatrixXd::Identity(n, n);
    if (diag) S = MatrixXd(S.diagonal().asDiagonal());
    const MatrixXd Alast = (-S - sum) / y[m - 1];
    add_dense(p.A[static_cast<std::size_t>(m - 1)], static_cast<Index>(k), Alast, diag);
    add_dense(p.C, static_cast<Index>(k), MatrixXd::Identity(n, n), diag);
  }
  for (auto& A : p.A) A.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "A");
  p.C.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "C");
  // b with bᵀy = 1.
  p.b = VectorXd(m);
  for (Index i = 0; i < m; ++i) p.b[i] = g(rng);
  p.b += (1.0 - p.b.dot(y)) / y.squaredNorm() * y;
  return p;
}

/// (D) infeasible: a planted X0 ≻ 0 with A(X0) = 0 and <C,X0> = −1; (P) strictly feasible.
inline sdp::Problem planted_dual_infeasible(const Spec& spec, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  sdp::Problem p;
  p.blocks = block_specs(spec);
  const std::size_t nb = p.blocks.size();
  const Index m = spec.m;
  std::vector<MatrixXd> X0(nb);
  double x0norm2 = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const Index n = p.blocks[k].size;
    const bool diag = p.blocks[k].kind == sdp::BlockKind::kDiagonal;
    MatrixXd S = random_sym(n, diag, 1.0, rng);
    X0[k] = S * S.transpose() + MatrixXd::Identity(n, n);
    if (diag) X0[k] = MatrixXd(X0[k].diagonal().asDiagonal());
    x0norm2 += X0[k].squaredNorm();
  }
  p.A.resize(static_cast<std::size_t>(m));
  p.b = VectorXd(m);
  for (Index i = 0; i < m; ++i) {
    std::vector<MatrixXd> Ai(nb);
    double ip = 0;
    for (std::size_t k = 0; k < nb; ++k) {
      const bool diag = p.blocks[k].kind == sdp::BlockKind::kDiagonal;
      Ai[k] = random_sym(p.blocks[k].size, diag, 1.0, rng);
      if (diag) Ai[k] = MatrixXd(Ai[k].diagonal().asDiagonal());
      ip += Ai[k].cwiseProduct(X0[k]).sum();
    }
    // Make <A_i, X0> = 0; b = A(X1) for X1 = I so (P) has a strictly feasible point.
    p.b[i] = 0;
    for (std::size_t k = 0; k < nb; ++k) {
      Ai[k] -= ip / x0norm2 * X0[k];
      const bool diag = p.blocks[k].kind == sdp::BlockKind::kDiagonal;
      add_dense(p.A[static_cast<std::size_t>(i)], static_cast<Index>(k), Ai[k], diag);
      p.b[i] += Ai[k].trace();
    }
    p.A[static_cast<std::size_t>(i)].canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "A");
  }
  // C with <C, X0> = −1.
  std::vector<MatrixXd> C(nb);
  double cx = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const bool diag = p.blocks[k].kind == sdp::BlockKind::kDiagonal;
    C[k] = random_sym(p.blocks[k].size, diag, 1.0, rng);
    if (diag) C[k] = MatrixXd(C[k].diagonal().asDiagonal());
    cx += C[k].cwiseProduct(X0[k]).sum();
  }
  for (std::size_t k = 0; k < nb; ++k) {
    C[k] -= (cx + 1.0) / x0norm2 * X0[k];
    add_dense(p.C, static_cast<Index>(k), C[k], p.blocks[k].kind == sdp::BlockKind::kDiagonal);
  }
  p.C.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "C");
  return p;
}

}  // namespace delaylmi::test::random_sdp
