// The Schur complement assembly (sdp/src/schur_assembly.cpp) against the definition
// M_ij = Σ_blocks tr(A_i X A_j W), on random data that uses all three FKN kernels, and the
// tabulated F1 rows (the default) against the row-by-row gathers (no table) and against
// tables split into several chunks: those must give the same numbers to the last bit.
#include <array>
#include <random>

#include <gtest/gtest.h>

#include <sdp/problem.hpp>
#include <sdp/schur_solver.hpp>

#include "schur_assembly.hpp"

namespace delaylmi {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

// Blocks 14 and 9 (symmetric) and 6 (diagonal). Constraint i: dense with full support
// (i % 4 == 0), dense on a random subset of rows/columns (i % 4 == 1), one or two entries
// (otherwise), in the symmetric blocks; a diagonal entry in the LP block for every third.
sdp::Problem mixed_problem(Index m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  sdp::Problem p;
  p.blocks = {{sdp::BlockKind::kSymmetric, 14},
              {sdp::BlockKind::kSymmetric, 9},
              {sdp::BlockKind::kDiagonal, 6}};
  p.A.resize(static_cast<std::size_t>(m));
  p.b = Eigen::VectorXd::Zero(m);
  for (Index i = 0; i < m; ++i) {
    auto& A = p.A[static_cast<std::size_t>(i)];
    for (Index k = 0; k < 2; ++k) {
      const Index n = p.blocks[static_cast<std::size_t>(k)].size;
      if (i % 4 == 0) {
        for (Index c = 0; c < n; ++c) {
          for (Index r = 0; r <= c; ++r) {
            if (u(rng) < 0.5 || r == c) A.add(k, r, c, g(rng));
          }
        }
      } else if (i % 4 == 1) {
        std::vector<Index> rows;
        for (Index r = 0; r < n; ++r) {
          if (u(rng) < 0.6) rows.push_back(r);
        }
        if (rows.empty()) rows.push_back(0);
        for (std::size_t x = 0; x < rows.size(); ++x) {
          for (std::size_t y = x; y < rows.size(); ++y) A.add(k, rows[x], rows[y], g(rng));
        }
      } else {
        const auto r = static_cast<Index>(u(rng) * static_cast<double>(n));
        const auto c = static_cast<Index>(u(rng) * static_cast<double>(n));
        A.add(k, std::min(r, c), std::max(r, c), g(rng));
        if (i % 2 == 0) A.add(k, 0, n - 1, g(rng));
      }
    }
    if (i % 3 == 0) A.add(2, i % 6, i % 6, g(rng));
    A.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "A");
  }
  p.C.add(0, 0, 0, 1.0);
  p.C.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "C");
  p.validate();
  return p;
}

sdp::BlockMatrix random_pd(const sdp::Problem& p, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  sdp::BlockMatrix V = sdp::zeros(p.blocks);
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    const Index n = p.blocks[k].size;
    if (p.blocks[k].kind == sdp::BlockKind::kDiagonal) {
      for (Index i = 0; i < n; ++i) V.blocks[k](i, 0) = 1 + std::abs(g(rng));
      continue;
    }
    MatrixXd R(n, n);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < n; ++j) R(i, j) = g(rng);
    V.blocks[k] = R * R.transpose() + MatrixXd::Identity(n, n);
  }
  return V;
}

// tr(A_i X A_j W) summed over the blocks, from dense copies.
MatrixXd definition(const sdp::Problem& p, const sdp::BlockMatrix& X, const sdp::BlockMatrix& W) {
  const Index m = p.num_constraints();
  std::vector<sdp::BlockMatrix> A;
  for (const auto& a : p.A) A.push_back(sdp::to_dense(a, p.blocks));
  MatrixXd M = MatrixXd::Zero(m, m);
  for (Index i = 0; i < m; ++i) {
    for (Index j = 0; j <= i; ++j) {
      double s = 0;
      for (std::size_t k = 0; k < p.blocks.size(); ++k) {
        const auto& Ai = A[static_cast<std::size_t>(i)].blocks[k];
        const auto& Aj = A[static_cast<std::size_t>(j)].blocks[k];
        if (p.blocks[k].kind == sdp::BlockKind::kDiagonal) {
          s += (Ai.array() * X.blocks[k].array() * Aj.array() * W.blocks[k].array()).sum();
        } else {
          s += (Ai * X.blocks[k] * Aj * W.blocks[k]).trace();
        }
      }
      M(i, j) = s;
    }
  }
  return M;
}

MatrixXd assemble(const sdp::Problem& p, const sdp::BlockMatrix& X, const sdp::BlockMatrix& W,
                  std::size_t table_bytes, std::array<Index, 4>* counts = nullptr) {
  sdp::detail::SchurAssembler assembler(p, table_bytes);
  if (counts != nullptr) *counts = assembler.kernel_counts();
  sdp::SchurMatrix M;
  assembler.prepare(sdp::SchurStorage::kDense, M);
  assembler.assemble(X, W, M);
  assembler.assemble(X, W, M);  // a second call reuses the workspace: the same numbers
  return M.dense.triangularView<Eigen::Lower>();
}

TEST(SchurAssembly, MatchesTheDefinitionWithEveryKernel) {
  const sdp::Problem p = mixed_problem(40, 7);
  std::mt19937_64 rng(11);
  const sdp::BlockMatrix X = random_pd(p, rng);
  const sdp::BlockMatrix W = random_pd(p, rng);
  std::array<Index, 4> counts{};
  const MatrixXd M = assemble(p, X, W, sdp::detail::SchurAssembler::kTableBytes, &counts);
  EXPECT_GT(counts[0], 8) << "F1 parts";
  EXPECT_GT(counts[2], 0) << "F3 parts";
  EXPECT_EQ(counts[3], counts[0]) << "every F1 part tabulated";
  const MatrixXd ref = definition(p, X, W);
  EXPECT_LE((M - ref).norm(), 1e-12 * ref.norm());
}

TEST(SchurAssembly, TabulatedRowsAreBitIdenticalToTheGathers) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const sdp::Problem p = mixed_problem(30 + 7 * static_cast<Index>(seed), seed);
    std::mt19937_64 rng(100 + seed);
    const sdp::BlockMatrix X = random_pd(p, rng);
    const sdp::BlockMatrix W = random_pd(p, rng);
    std::array<Index, 4> counts{};
    const MatrixXd gathers = assemble(p, X, W, 0, &counts);
    EXPECT_EQ(counts[3], 0) << "no table without memory for one";
    const MatrixXd tabulated = assemble(p, X, W, sdp::detail::SchurAssembler::kTableBytes);
    EXPECT_TRUE(tabulated == gathers) << "seed " << seed << ": differences up to "
                                      << (tabulated - gathers).cwiseAbs().maxCoeff();
    // Budgets for 8, 9, 13 F1 parts per table of the 14-block (105 positions at most): the
    // rows come from several tables, some of them partly filled.
    for (const std::size_t parts : {8u, 9u, 13u}) {
      const MatrixXd chunked = assemble(p, X, W, parts * 105 * sizeof(double), &counts);
      EXPECT_GT(counts[3], 0) << parts;
      EXPECT_TRUE(chunked == gathers) << "seed " << seed << ", " << parts << " parts per table";
    }
  }
}

TEST(SchurAssembly, SparseStorageHoldsTheSameValues) {
  const sdp::Problem p = mixed_problem(24, 5);
  std::mt19937_64 rng(3);
  const sdp::BlockMatrix X = random_pd(p, rng);
  const sdp::BlockMatrix W = random_pd(p, rng);
  const MatrixXd dense = assemble(p, X, W, sdp::detail::SchurAssembler::kTableBytes);
  sdp::detail::SchurAssembler assembler(p);
  sdp::SchurMatrix M;
  assembler.prepare(sdp::SchurStorage::kSparseLower, M);
  assembler.assemble(X, W, M);
  EXPECT_TRUE(MatrixXd(M.sparse) == dense);
}

}  // namespace
}  // namespace delaylmi
