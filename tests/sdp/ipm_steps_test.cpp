// The steps of the interior-point iteration that have a contract of their own (sdp/src/ipm_*):
// the residuals of an iterate against their definitions, the optimality measure against the
// tolerances, the step length to the boundary of the cone against eigenvalues, the accepted
// step's backtracking, and the progress monitor's stall rules.
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <sdp/problem.hpp>
#include <sdp/settings.hpp>

#include "constraint_operator.hpp"
#include "ipm_progress.hpp"
#include "ipm_residuals.hpp"
#include "ipm_step_length.hpp"

namespace delaylmi {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using sdp::BlockKind;
using sdp::BlockMatrix;

// Blocks 6 (symmetric), 4 (diagonal), 3 (symmetric); m random sparse constraints.
sdp::Problem random_problem(Index m, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  std::uniform_int_distribution<int> pick(0, 5);
  sdp::Problem p;
  p.blocks = {{BlockKind::kSymmetric, 6}, {BlockKind::kDiagonal, 4}, {BlockKind::kSymmetric, 3}};
  p.A.resize(static_cast<std::size_t>(m));
  p.b = VectorXd::Zero(m);
  for (Index i = 0; i < m; ++i) {
    auto& A = p.A[static_cast<std::size_t>(i)];
    for (Index k = 0; k < 3; ++k) {
      const Index n = p.blocks[static_cast<std::size_t>(k)].size;
      const bool diagonal = p.blocks[static_cast<std::size_t>(k)].kind == BlockKind::kDiagonal;
      for (int e = 0; e < 3; ++e) {
        const Index r = pick(rng) % n;
        const Index c = diagonal ? r : pick(rng) % n;
        A.add(k, r, c, g(rng));
      }
    }
    A.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "A");
    p.b[i] = g(rng);
  }
  for (Index k = 0; k < 3; ++k) p.C.add(k, 0, 0, g(rng));
  p.C.add(0, 1, 2, g(rng));
  p.C.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "C");
  p.validate();
  return p;
}

// A positive definite block matrix (diagonal blocks: positive entries).
BlockMatrix random_positive(const sdp::Problem& p, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  BlockMatrix V = sdp::zeros(p.blocks);
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    auto& B = V.blocks[k];
    if (p.blocks[k].kind == BlockKind::kDiagonal) {
      for (Index i = 0; i < B.rows(); ++i) B(i, 0) = 0.5 + std::abs(g(rng));
    } else {
      const Index n = B.rows();
      MatrixXd R(n, n);
      for (Index j = 0; j < n; ++j) {
        for (Index i = 0; i < n; ++i) R(i, j) = g(rng);
      }
      B = R * R.transpose() + MatrixXd::Identity(n, n);
    }
  }
  return V;
}

BlockMatrix random_symmetric(const sdp::Problem& p, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  BlockMatrix V = sdp::zeros(p.blocks);
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    auto& B = V.blocks[k];
    for (Index j = 0; j < B.cols(); ++j) {
      for (Index i = 0; i < B.rows(); ++i) B(i, j) = g(rng);
    }
    if (p.blocks[k].kind != BlockKind::kDiagonal) B = (0.5 * (B + B.transpose())).eval();
  }
  return V;
}

std::vector<Eigen::LLT<MatrixXd>> factors(const sdp::Problem& p, const BlockMatrix& V) {
  std::vector<Eigen::LLT<MatrixXd>> f(p.blocks.size());
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    if (p.blocks[k].kind != BlockKind::kDiagonal) f[k].compute(V.blocks[k]);
  }
  return f;
}

// −1/λmin(L⁻¹ dV L⁻ᵀ) over all blocks by dense eigenvalues (+inf if dV ⪰ 0 in that metric).
double step_by_eigenvalues(const sdp::Problem& p, const BlockMatrix& V, const BlockMatrix& dV) {
  double step = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    double lmin = 0;
    if (p.blocks[k].kind == BlockKind::kDiagonal) {
      lmin = (dV.blocks[k].array() / V.blocks[k].array()).minCoeff();
    } else {
      const Eigen::LLT<MatrixXd> llt(V.blocks[k]);
      MatrixXd S = llt.matrixL().solve(dV.blocks[k]);
      S = llt.matrixL().solve(S.transpose()).eval();
      const Eigen::SelfAdjointEigenSolver<MatrixXd> es(0.5 * (S + S.transpose()));
      lmin = es.eigenvalues()(0);
    }
    if (lmin < 0) step = std::min(step, -1 / lmin);
  }
  return step;
}

TEST(IpmResiduals, AreTheirDefinitions) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  const sdp::Problem p = random_problem(5, rng);
  const BlockMatrix X = random_positive(p, rng);
  const BlockMatrix Z = random_positive(p, rng);
  VectorXd y(5);
  for (Index i = 0; i < 5; ++i) y[i] = g(rng);
  sdp::Settings s;
  const sdp::detail::ProblemData data(p);
  const sdp::detail::ConstraintOperator op(p);
  sdp::detail::Workspace ws;
  ws.size_for(p.blocks);
  sdp::detail::Residuals r;
  sdp::detail::compute_residuals(data, op, s, X, y, Z, r, ws);

  const VectorXd Rp = p.b - sdp::apply_A(p, X);
  EXPECT_LE((r.Rp - Rp).norm(), 1e-13 * (1 + Rp.norm()));
  const BlockMatrix Aty = sdp::apply_At(p, y);
  BlockMatrix Rd = sdp::to_dense(p.C, p.blocks);
  double xz = 0;
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    Rd.blocks[k] -= Aty.blocks[k] + Z.blocks[k];
    EXPECT_LE((r.Rd.blocks[k] - Rd.blocks[k]).norm(), 1e-13 * (1 + Rd.blocks[k].norm()));
    xz += X.blocks[k].cwiseProduct(Z.blocks[k]).sum();
  }
  const double pobj = sdp::inner(p.C, X, p.blocks);
  const double dobj = p.b.dot(y);
  EXPECT_NEAR(r.pobj, pobj, 1e-13 * (1 + std::abs(pobj)));
  EXPECT_NEAR(r.dobj, dobj, 1e-13 * (1 + std::abs(dobj)));
  EXPECT_NEAR(r.pinf, Rp.norm() / (1 + p.b.norm()), 1e-13);
  EXPECT_NEAR(r.dinf, sdp::frobenius_norm(Rd) / (1 + sdp::frobenius_norm(p.C)), 1e-13);
  const double denom = 1 + std::abs(pobj) + std::abs(dobj);
  EXPECT_NEAR(r.gap, std::abs(pobj - dobj) / denom, 1e-13);
  EXPECT_NEAR(r.xz_gap, std::abs(xz) / denom, 1e-13);
  EXPECT_NEAR(r.mu, xz / 13.0, 1e-13 * xz);  // total order 6 + 4 + 3
  // The rounding floors are a few eps of the data's sizes: positive, and far below 1e-12.
  for (const double floor : {r.pinf_floor, r.dinf_floor, r.gap_floor}) {
    EXPECT_GT(floor, 0);
    EXPECT_LT(floor, 1e-12);
  }
  EXPECT_TRUE(r.finite());
}

TEST(IpmResiduals, MeasureIsAtMostOneExactlyWhenEveryToleranceHolds) {
  sdp::Settings s;
  s.tol_gap_rel = 1e-7;
  s.tol_feas_rel = 1e-6;
  sdp::detail::Residuals r;
  r.gap = 0.5e-7;
  r.xz_gap = 0.9e-7;
  r.pinf = 1e-6;
  r.dinf = 0.2e-6;
  EXPECT_DOUBLE_EQ(sdp::detail::optimality_measure(r, s), 1.0);
  r.dinf = 2e-6;  // one residual over its tolerance
  EXPECT_DOUBLE_EQ(sdp::detail::optimality_measure(r, s), 2.0);
  r.dinf = 0;
  r.gap_floor = 3e-7;  // a gap below what rounding resolves counts as its floor
  EXPECT_DOUBLE_EQ(sdp::detail::optimality_measure(r, s), 3.0);
  r.gap_floor = 0;
  r.pinf = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(sdp::detail::optimality_measure(r, s), std::numeric_limits<double>::infinity());
}

TEST(IpmStepLength, IsTheDistanceToTheBoundaryOfTheCone) {
  std::mt19937_64 rng(11);
  const sdp::Problem p = random_problem(2, rng);
  sdp::detail::StepWorkspace ws;
  ws.size_for(p.blocks);
  for (int trial = 0; trial < 20; ++trial) {
    const BlockMatrix V = random_positive(p, rng);
    const BlockMatrix dV = random_symmetric(p, rng);
    const auto f = factors(p, V);
    std::size_t binding = 0;
    const double expected = step_by_eigenvalues(p, V, dV);
    // γ = 0.5: steps below cap = 2 are exact; larger ones only need to be ≥ cap.
    const double step = sdp::detail::max_step(p.blocks, V, dV, f, 0.5, ws, binding);
    if (expected < 2) {
      EXPECT_NEAR(step, expected, 1e-10 * expected) << "trial " << trial;
    } else {
      EXPECT_GE(step, 2.0) << "trial " << trial;
    }
  }
  // A direction into the cone has no bound.
  const BlockMatrix V = random_positive(p, rng);
  const BlockMatrix dV = random_positive(p, rng);
  std::size_t binding = 0;
  EXPECT_EQ(sdp::detail::max_step(p.blocks, V, dV, factors(p, V), 0.9, ws, binding),
            std::numeric_limits<double>::infinity());
  // A non-finite direction gives NaN (the iteration stops on it).
  BlockMatrix bad = dV;
  bad.blocks[0](1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(sdp::detail::max_step(p.blocks, V, bad, factors(p, V), 0.9, ws, binding)));
}

TEST(IpmStepLength, LanczosEstimateOfLargeBlocksKeepsTheStepInsideTheCone) {
  std::mt19937_64 rng(3);
  sdp::Problem p;
  p.blocks = {{BlockKind::kSymmetric, 120}};  // above kLanczosMinSize
  p.b = VectorXd::Zero(0);
  const BlockMatrix V = random_positive(p, rng);
  const BlockMatrix dV = random_symmetric(p, rng);
  sdp::detail::StepWorkspace ws;
  ws.size_for(p.blocks);
  std::size_t binding = 0;
  const double step = sdp::detail::max_step(p.blocks, V, dV, factors(p, V), 0.9, ws, binding);
  const double exact = step_by_eigenvalues(p, V, dV);
  // The Ritz value minus its residual bound: within a few per cent of the exact value here.
  EXPECT_NEAR(step, exact, 0.05 * exact);
  BlockMatrix W = V;
  double alpha = std::min(1.0, 0.9 * step);
  ASSERT_TRUE(sdp::detail::take_step(p.blocks, W, dV, alpha, ws));
  EXPECT_EQ(Eigen::LLT<MatrixXd>(W.blocks[0]).info(), Eigen::Success);
}

TEST(IpmStepLength, TakeStepBacktracksUntilEveryBlockHasACholeskyFactor) {
  std::mt19937_64 rng(5);
  const sdp::Problem p = random_problem(2, rng);
  sdp::detail::StepWorkspace ws;
  ws.size_for(p.blocks);
  BlockMatrix dV = random_symmetric(p, rng);
  const BlockMatrix V = random_positive(p, rng);
  const double boundary = step_by_eigenvalues(p, V, dV);
  ASSERT_TRUE(std::isfinite(boundary));
  // Asked for twice the distance to the boundary: 0.9-fold reductions until inside.
  BlockMatrix W = V;
  double alpha = 2 * boundary;
  // The factors of V, as the iteration keeps them (take_step swaps in those of the new point).
  std::vector<Eigen::LLT<MatrixXd>> f = factors(p, V);
  ASSERT_TRUE(sdp::detail::take_step(p.blocks, W, dV, alpha, ws, &f));
  EXPECT_LT(alpha, boundary);
  EXPECT_GT(alpha, 0.9 * 0.9 * boundary);  // the first reduction below the boundary
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    const MatrixXd expected = V.blocks[k] + alpha * dV.blocks[k];
    EXPECT_LE((W.blocks[k] - expected).norm(), 1e-14 * expected.norm());
    if (p.blocks[k].kind == BlockKind::kDiagonal) continue;
    const MatrixXd L = f[k].matrixL();  // the factor of the new block, handed back
    EXPECT_LE((L * L.transpose() - W.blocks[k]).norm(), 1e-12 * W.blocks[k].norm());
  }
  // A direction that leaves the cone at once for every α ≥ 0.9^30·α₀: refused, V unchanged.
  BlockMatrix U = V;
  double a = 1e6 * boundary;
  EXPECT_FALSE(sdp::detail::take_step(p.blocks, U, dV, a, ws));
  for (std::size_t k = 0; k < p.blocks.size(); ++k) EXPECT_EQ(U.blocks[k], V.blocks[k]);
}

// Residuals of an iterate that makes no progress: the same numbers every iteration.
sdp::detail::Residuals still(double mu) {
  sdp::detail::Residuals r;
  r.gap = 1e-3;
  r.xz_gap = 1e-3;
  r.pinf = 1e-9;
  r.dinf = 1e-9;
  r.mu = mu;
  return r;
}

TEST(IpmProgress, StallsAfterTheStatedNumberOfIterationsWithoutProgress) {
  sdp::Settings s;
  s.extended_max_work = 0;  // no end game
  sdp::detail::ProgressMonitor m;
  EXPECT_EQ(m.assess(still(1.0), 1e3, s), sdp::detail::Progress::kProgress);  // the first
  for (int k = 1; k <= sdp::detail::kStallIterations; ++k) {
    EXPECT_EQ(m.assess(still(1.0), 1e3, s), sdp::detail::Progress::kNoProgress);
    m.record_step(1.0, 1.0);
    EXPECT_FALSE(m.stall().has_value()) << k;
  }
  EXPECT_EQ(m.assess(still(1.0), 1e3, s), sdp::detail::Progress::kNoProgress);
  ASSERT_TRUE(m.stall().has_value());
  EXPECT_EQ(*m.stall(), sdp::detail::Stall::kNoProgress);
  // Progress again (μ halved, residuals in check) clears it.
  EXPECT_EQ(m.assess(still(0.25), 1e3, s), sdp::detail::Progress::kProgress);
  EXPECT_FALSE(m.stall().has_value());
}

TEST(IpmProgress, ShortStepsStallSooner) {
  sdp::Settings s;
  s.extended_max_work = 0;
  sdp::detail::ProgressMonitor m;
  (void)m.assess(still(1.0), 1e3, s);
  for (int k = 1; k < sdp::detail::kStuckIterations; ++k) {
    (void)m.assess(still(1.0), 1e3, s);
    m.record_step(0.01, 0.02);
    EXPECT_FALSE(m.stall().has_value()) << k;
  }
  (void)m.assess(still(1.0), 1e3, s);
  m.record_step(0.01, 0.02);
  ASSERT_TRUE(m.stall().has_value());
  EXPECT_EQ(*m.stall(), sdp::detail::Stall::kShortSteps);
}

TEST(IpmProgress, OffersTheEndGameOnceNearTheOptimum) {
  sdp::Settings s;  // extended_max_work > 0 by default
  ASSERT_GT(s.extended_max_work, 0);
  sdp::detail::ProgressMonitor m;
  (void)m.assess(still(1.0), 10.0, s);
  int offers = 0;
  int first_offer = -1;
  for (int k = 1; k <= 8; ++k) {
    if (m.assess(still(1.0), 10.0, s) == sdp::detail::Progress::kTryEndGame) {
      ++offers;
      if (first_offer < 0) first_offer = k;
    }
    m.record_step(0.5, 0.5);
  }
  EXPECT_EQ(offers, 1);
  EXPECT_EQ(first_offer, sdp::detail::kExtendedAfter);
  // Far from the optimum (best measure above kExtendedMeasure) it is never offered.
  sdp::detail::ProgressMonitor far;
  (void)far.assess(still(1.0), 1e9, s);
  for (int k = 1; k <= 8; ++k) {
    EXPECT_NE(far.assess(still(1.0), 1e9, s), sdp::detail::Progress::kTryEndGame);
  }
}

}  // namespace
}  // namespace delaylmi
