// The solver's compiled constraint operator (sdp/src/constraint_operator.cpp): A(X) and A*(y)
// must be the numbers sdp::apply_A / apply_At give to the last bit (the solver's iterates
// depend on it), and the sums of absolute values behind the residuals' rounding floors must be
// those of their definition.
#include <random>

#include <gtest/gtest.h>

#include <sdp/problem.hpp>

#include "constraint_operator.hpp"

namespace delaylmi {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using sdp::BlockKind;

// Blocks 7 and 5 (symmetric), 4 (diagonal), 3 (symmetric). Constraint i has entries in a
// random subset of the blocks (none at all for i == 2), diagonal and off-diagonal, given in
// either triangle.
sdp::Problem random_problem(Index m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  sdp::Problem p;
  p.blocks = {{BlockKind::kSymmetric, 7},
              {BlockKind::kSymmetric, 5},
              {BlockKind::kDiagonal, 4},
              {BlockKind::kSymmetric, 3}};
  p.A.resize(static_cast<std::size_t>(m));
  p.b = Eigen::VectorXd::Zero(m);
  for (Index i = 0; i < m; ++i) {
    auto& A = p.A[static_cast<std::size_t>(i)];
    if (i == 2) continue;
    for (Index k = 0; k < 4; ++k) {
      if (u(rng) < 0.3) continue;
      const Index n = p.blocks[static_cast<std::size_t>(k)].size;
      const bool diagonal = p.blocks[static_cast<std::size_t>(k)].kind == BlockKind::kDiagonal;
      const int count = 1 + static_cast<int>(u(rng) * 6);
      for (int e = 0; e < count; ++e) {
        const auto r = static_cast<Index>(u(rng) * static_cast<double>(n));
        const auto c = diagonal ? r : static_cast<Index>(u(rng) * static_cast<double>(n));
        A.add(k, r, c, g(rng));
      }
    }
    A.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "A");
  }
  p.C.add(0, 0, 0, 1.0);
  p.C.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "C");
  p.validate();
  return p;
}

sdp::BlockMatrix random_symmetric(const sdp::Problem& p, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  sdp::BlockMatrix V = sdp::zeros(p.blocks);
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    auto& B = V.blocks[k];
    for (Index j = 0; j < B.cols(); ++j) {
      for (Index i = 0; i < B.rows(); ++i) B(i, j) = g(rng) * std::pow(10.0, g(rng));
    }
    if (p.blocks[k].kind == BlockKind::kSymmetric) B = (0.5 * (B + B.transpose())).eval();
  }
  return V;
}

bool same_bits(const sdp::BlockMatrix& a, const sdp::BlockMatrix& b) {
  if (a.blocks.size() != b.blocks.size()) return false;
  for (std::size_t k = 0; k < a.blocks.size(); ++k) {
    if (a.blocks[k].rows() != b.blocks[k].rows() || a.blocks[k].cols() != b.blocks[k].cols() ||
        !(a.blocks[k].array() == b.blocks[k].array()).all()) {
      return false;
    }
  }
  return true;
}

TEST(ConstraintOperator, MatchesApplyAAndApplyAtToTheLastBit) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const sdp::Problem p = random_problem(9, seed);
    const sdp::detail::ConstraintOperator op(p);
    std::mt19937_64 rng(seed + 100);
    std::normal_distribution<double> g;
    const sdp::BlockMatrix X = random_symmetric(p, rng);
    const Eigen::VectorXd ax = op.apply(X);
    const Eigen::VectorXd ref = sdp::apply_A(p, X);
    ASSERT_EQ(ax.size(), ref.size());
    EXPECT_TRUE((ax.array() == ref.array()).all()) << "seed " << seed;

    Eigen::VectorXd y(9);
    for (Index i = 0; i < y.size(); ++i) y[i] = i % 4 == 1 ? 0.0 : g(rng) * 1e3;
    sdp::BlockMatrix out = random_symmetric(p, rng);  // stale contents must be overwritten
    op.adjoint(y, out);
    EXPECT_TRUE(same_bits(out, sdp::apply_At(p, y))) << "seed " << seed;
  }
}

TEST(ConstraintOperator, HandComputedValues) {
  // A_0 = [[1, 2], [2, 3]] in block 0 and 5 at entry 1 of the diagonal block 1; A_1 = −4 at (0, 0).
  sdp::Problem p;
  p.blocks = {{BlockKind::kSymmetric, 2}, {BlockKind::kDiagonal, 2}};
  p.A.resize(2);
  p.A[0].add(0, 0, 0, 1);
  p.A[0].add(0, 1, 0, 2);  // lower triangle: stored as (0, 1)
  p.A[0].add(0, 1, 1, 3);
  p.A[0].add(1, 1, 1, 5);
  p.A[1].add(0, 0, 0, -4);
  for (auto& A : p.A) A.canonicalize(sdp::SparseSymMatrix::Duplicates::kReject, "A");
  p.b = Eigen::VectorXd::Zero(2);
  p.validate();
  const sdp::detail::ConstraintOperator op(p);
  sdp::BlockMatrix X = sdp::zeros(p.blocks);
  X.blocks[0] << 10, 20, 20, 30;
  X.blocks[1] << 7, 11;
  const Eigen::VectorXd ax = op.apply(X);
  EXPECT_EQ(ax[0], 1 * 10 + 2 * 2 * 20 + 3 * 30 + 5 * 11);
  EXPECT_EQ(ax[1], -40);
  sdp::BlockMatrix out = sdp::zeros(p.blocks);
  op.adjoint(Eigen::Vector2d(2, 1), out);
  MatrixXd expected(2, 2);
  expected << 2 - 4, 4, 4, 6;
  EXPECT_EQ(out.blocks[0], expected);
  EXPECT_EQ(out.blocks[1], Eigen::Vector2d(0, 10));

  Eigen::VectorXd ax_abs;
  sdp::BlockMatrix abs_out = sdp::zeros(p.blocks);
  X.blocks[0](0, 1) = X.blocks[0](1, 0) = -20;
  op.absolute_sums(X, Eigen::Vector2d(-2, 0), ax_abs, abs_out);
  EXPECT_EQ(ax_abs[0], 10 + 2 * 2 * 20 + 3 * 30 + 5 * 11);
  EXPECT_EQ(ax_abs[1], 40);
  expected << 2, 4, 4, 6;  // |y_1| = 0 adds nothing
  EXPECT_EQ(abs_out.blocks[0], expected);
  EXPECT_EQ(abs_out.blocks[1], Eigen::Vector2d(0, 10));
}

TEST(ConstraintOperator, AbsoluteSumsFollowTheirDefinition) {
  const sdp::Problem p = random_problem(11, 7);
  const sdp::detail::ConstraintOperator op(p);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  const sdp::BlockMatrix X = random_symmetric(p, rng);
  Eigen::VectorXd y(11);
  for (Index i = 0; i < y.size(); ++i) y[i] = g(rng);
  Eigen::VectorXd ax_abs;
  sdp::BlockMatrix abs_out = random_symmetric(p, rng);
  op.absolute_sums(X, y, ax_abs, abs_out);
  // Reference: the same sums written from the definition, |A_i| and |X| entry by entry.
  sdp::Problem q = p;
  sdp::BlockMatrix Xabs = X;
  for (auto& B : Xabs.blocks) B = B.cwiseAbs();
  for (auto& A : q.A) {
    for (auto& part : A.parts) {
      for (auto& v : part.value) v = std::abs(v);
    }
  }
  const Eigen::VectorXd ref = sdp::apply_A(q, Xabs);
  EXPECT_TRUE((ax_abs.array() == ref.array()).all());
  EXPECT_TRUE(same_bits(abs_out, sdp::apply_At(q, y.cwiseAbs())));
}

}  // namespace
}  // namespace delaylmi
