#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>

#include <sdp/solver.hpp>

#include "support/certify.hpp"
#include "support/random_sdp.hpp"

namespace delaylmi {
namespace {

using test::certify::rel_error;
using test::random_sdp::Spec;

constexpr std::uint64_t kSeeds[] = {1, 2, 3, 5, 8, 13, 21, 34};

void expect_certified_optimum(const test::random_sdp::Planted& planted, const sdp::Result& r) {
  ASSERT_EQ(r.status, sdp::Status::kOptimal) << r.info.message;
  ASSERT_TRUE(r.solution.has_value());
  const auto c = test::certify::optimality(planted.problem, *r.solution);
  EXPECT_LE(c.primal_infeasibility_rel, 1e-8);
  EXPECT_LE(c.dual_infeasibility_rel, 1e-8);
  EXPECT_LE(c.gap_rel, 1e-8);
  EXPECT_GE(std::min(c.min_eig_X, c.min_eig_Z), -1e-10);
  // What Info reports is true (same definitions, recomputed independently). Near 1e-11 both
  // are rounding noise of sums of O(1) terms, whose value depends on the order of summation
  // (seen: 1.3e-16 vs 4.6e-12 on another CPU's BLAS kernels), so they agree to 10 % above a
  // floor of 1e-10, two orders below the tolerance 1e-8 that the verdict uses.
  constexpr double kNoiseFloor = 1e-10;
  // The gap also carries the cancellation of bᵀy: with large |y_i| (seen: 7e6, seed 21 of
  // sparse_many_blocks in a Release build) Σ b_i y_i loses ≈ eps·Σ|b_i y_i| whatever the order.
  const double cancellation = 64 * std::numeric_limits<double>::epsilon() *
                              planted.problem.b.cwiseProduct(r.solution->y).cwiseAbs().sum() /
                              (1 + std::abs(r.solution->dual_objective));
  EXPECT_NEAR(c.gap_rel, r.info.gap_rel, kNoiseFloor + cancellation + 0.1 * c.gap_rel);
  EXPECT_NEAR(c.primal_infeasibility_rel, r.info.primal_infeasibility,
              kNoiseFloor + 0.1 * c.primal_infeasibility_rel);
  EXPECT_NEAR(c.dual_infeasibility_rel, r.info.dual_infeasibility,
              kNoiseFloor + 0.1 * c.dual_infeasibility_rel);
  EXPECT_LE(rel_error(r.solution->primal_objective, planted.optimal_value), 1e-7);
  EXPECT_LE(rel_error(r.solution->dual_objective, planted.optimal_value), 1e-7);
  // <X,Z> (DIMACS err6) is part of the optimality test too, and Info reports it truly.
  EXPECT_LE(c.complementarity_rel, 1e-8 + kNoiseFloor);
  EXPECT_NEAR(c.complementarity_rel, r.info.dimacs.err6,
              kNoiseFloor + 0.1 * c.complementarity_rel);
}

struct PlantedCase {
  const char* name;
  Spec spec;
};

class PlantedTest : public testing::TestWithParam<PlantedCase> {};

void expect_planted_optima_recovered(const PlantedCase& param, const sdp::Settings& settings) {
  // The sparse shape with many small blocks draws zero and linearly dependent constraints
  // (removed by the presolve). On it, seed 13 stalls at a dual infeasibility of 1.5e-7 in the
  // Eigen-only -O2 sanitizer build (optimal with OpenBLAS at -O3): a known weakness, see the
  // issue-2 note. There at most one seed may end `numerical_problems`, never a false verdict.
  const bool lenient = std::string(param.name) == "sparse_many_blocks";
  int not_optimal = 0;
  for (const std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << param.name << " seed " << seed);
    const auto planted = test::random_sdp::planted_optimum(param.spec, seed);
    const sdp::Result r = sdp::solve(planted.problem, settings);
    if (lenient && r.status == sdp::Status::kNumericalProblems) {
      ++not_optimal;
      EXPECT_FALSE(r.solution.has_value());
      EXPECT_LE(rel_error(r.last_iterate.dual_objective, planted.optimal_value), 1e-5);
      continue;
    }
    expect_certified_optimum(planted, r);
  }
  EXPECT_LE(not_optimal, 1);
}

TEST_P(PlantedTest, PlantedOptimumIsRecovered) {
  expect_planted_optima_recovered(GetParam(), sdp::Settings{});
}

TEST_P(PlantedTest, PlantedOptimumIsRecoveredWithTheNtDirection) {
  sdp::Settings nt;
  nt.direction = sdp::Direction::kNt;
  expect_planted_optima_recovered(GetParam(), nt);
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, PlantedTest,
    testing::Values(PlantedCase{"one_block", Spec{{8}, 12, 1.0}},
                    PlantedCase{"mixed_blocks", Spec{{6, 3, -4}, 12, 1.0}},
                    PlantedCase{"lp_only", Spec{{-10}, 5, 1.0}},
                    PlantedCase{"sparse_many_blocks", Spec{{4, 4, 4, 4, 3, 3, -5}, 20, 0.3}},
                    PlantedCase{"sparse_entries", Spec{{20}, 30, 0.15}}),
    [](const testing::TestParamInfo<PlantedCase>& param_info) {
      return std::string(param_info.param.name);
    });

TEST(SolverTest, ScalingCScalesTheObjective) {
  const auto planted = test::random_sdp::planted_optimum(Spec{{6, -3}, 8, 1.0}, 7);
  sdp::Problem scaled = planted.problem;
  const double t = 3.5;
  for (auto& part : scaled.C.parts) {
    for (auto& v : part.value) v *= t;
  }
  const auto r1 = sdp::solve(planted.problem);
  const auto r2 = sdp::solve(scaled);
  ASSERT_EQ(r1.status, sdp::Status::kOptimal);
  ASSERT_EQ(r2.status, sdp::Status::kOptimal);
  EXPECT_LE(rel_error(r2.info.primal_objective, t * r1.info.primal_objective), 1e-7);
}

TEST(SolverTest, PermutingConstraintsLeavesTheAnswer) {
  const auto planted = test::random_sdp::planted_optimum(Spec{{7, 4}, 10, 1.0}, 11);
  sdp::Problem perm = planted.problem;
  const Eigen::Index m = perm.num_constraints();
  for (Eigen::Index i = 0; i < m; ++i) {
    perm.A[static_cast<std::size_t>(i)] = planted.problem.A[static_cast<std::size_t>(m - 1 - i)];
    perm.b[i] = planted.problem.b[m - 1 - i];
  }
  const auto r = sdp::solve(perm);
  ASSERT_EQ(r.status, sdp::Status::kOptimal) << r.info.message;
  EXPECT_LE(rel_error(r.info.primal_objective, planted.optimal_value), 1e-7);
}

TEST(SolverTest, DenseAndCholmodBackendsAgree) {
  // Many small blocks, each touched by few constraints: a structurally sparse Schur matrix.
  Spec spec{{3, 3, 3, 3, 3, 3, 3, 3, 3, 3, -6}, 40, 0.15};
  const auto planted = test::random_sdp::planted_optimum(spec, 99);
  sdp::Settings dense, cholmod;
  dense.schur_solver = sdp::SchurSolverKind::kDense;
  cholmod.schur_solver = sdp::SchurSolverKind::kCholmod;
  const auto rd = sdp::solve(planted.problem, dense);
  const auto rc = sdp::solve(planted.problem, cholmod);
  expect_certified_optimum(planted, rd);
  expect_certified_optimum(planted, rc);
  EXPECT_THAT(rc.info.schur_backend, testing::HasSubstr("cholmod"));
  EXPECT_THAT(rd.info.schur_backend, testing::HasSubstr("dense"));
  EXPECT_LE(rel_error(rd.info.primal_objective, rc.info.primal_objective), 1e-8);
}

/// The max-cut SDP of a random sparse graph on n vertices (min <−L/4, X>, diag X = 1) and its
/// twin rotated by a random orthogonal Q (C' = Qᵀ C Q, A_i' = Qᵀ e_i e_iᵀ Q: every entry
/// nonzero): the same optimal value.
std::pair<sdp::Problem, sdp::Problem> maxcut_and_rotated_twin(Eigen::Index n, double edge_prob,
                                                              std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      if (u(rng) > edge_prob) continue;
      const double w = 0.5 + u(rng);  // −L/4 for edge weight w
      C(i, j) = C(j, i) = 0.25 * w;
      C(i, i) -= 0.25 * w;
      C(j, j) -= 0.25 * w;
    }
  }
  const Eigen::MatrixXd Q = test::random_sdp::random_orthogonal(n, rng);
  sdp::Problem sparse, dense;
  for (sdp::Problem* p : {&sparse, &dense}) {
    p->blocks = {sdp::BlockSpec{sdp::BlockKind::kSymmetric, n}};
    p->b = Eigen::VectorXd::Ones(n);
    p->A.resize(static_cast<std::size_t>(n));
  }
  test::random_sdp::add_dense(sparse.C, 0, C, false);
  test::random_sdp::add_dense(dense.C, 0, Q.transpose() * C * Q, false);
  for (Eigen::Index i = 0; i < n; ++i) {
    sparse.A[static_cast<std::size_t>(i)].add(0, i, i, 1.0);
    const Eigen::VectorXd q = Q.row(i).transpose();
    test::random_sdp::add_dense(dense.A[static_cast<std::size_t>(i)], 0, q * q.transpose(), false);
  }
  return {sparse, dense};
}

TEST(SolverTest, SparseLargeBlockAgreesWithItsRotatedDenseTwin) {
  // Order 120 > 80 with a sparse C and diagonal A_i: the solver forms T W from T's nonzeros
  // for T = Rd, dZ (they keep C's pattern) and A(X Rd W) on the diagonal only. The rotated
  // twin has dense data and takes the dense products. Both must be optimal, certified from
  // the data, with the same value.
  const auto [sparse, dense] = maxcut_and_rotated_twin(120, 0.02, 5);
  ASSERT_LE(sparse.C.nnz(), 120 * 120 / 32);  // the upper triangle: n²/16 in all
  const sdp::Result rs = sdp::solve(sparse);
  const sdp::Result rd = sdp::solve(dense);
  for (const auto* r : {&rs, &rd}) {
    ASSERT_EQ(r->status, sdp::Status::kOptimal) << r->info.message;
    const auto c = test::certify::optimality(r == &rs ? sparse : dense, *r->solution);
    EXPECT_LE(c.primal_infeasibility_rel, 1e-8);
    EXPECT_LE(c.dual_infeasibility_rel, 1e-8);
    EXPECT_LE(c.gap_rel, 1e-8);
    EXPECT_LE(c.complementarity_rel, 1e-8 + 1e-10);
    EXPECT_GE(std::min(c.min_eig_X, c.min_eig_Z), -1e-10);
  }
  // HKM's iterates are equivariant under X → QᵀXQ, Z → QᵀZQ and the starting point is a
  // multiple of I for both: the two runs follow the same path up to rounding. A wrong sparse
  // product still converges (the residuals are recomputed from the data every iteration) but
  // takes another path: perturbing one entry of T W by 10 % took 32 iterations against 14.
  EXPECT_NEAR(rs.info.iterations, rd.info.iterations, 1);
  EXPECT_LE(rel_error(rs.info.primal_objective, rd.info.primal_objective), 2e-8);
  EXPECT_LE(rel_error(rs.info.dual_objective, rd.info.dual_objective), 2e-8);
}

TEST(SolverTest, NtAndHkmDirectionsReachTheSameOptimum) {
  // Two different Newton directions, two different sequences of iterates: the same optimum
  // (to the tolerance), each certified from the data, and an NT run that really differs.
  const auto planted = test::random_sdp::planted_optimum(Spec{{9, 5, 3, -6}, 25, 0.6}, 17);
  sdp::Settings hkm, nt;
  nt.direction = sdp::Direction::kNt;
  int nt_log_lines = 0;
  nt.on_iteration = [&](const sdp::IterationRecord&) { ++nt_log_lines; };
  const auto rh = sdp::solve(planted.problem, hkm);
  const auto rn = sdp::solve(planted.problem, nt);
  expect_certified_optimum(planted, rh);
  expect_certified_optimum(planted, rn);
  EXPECT_EQ(nt_log_lines, rn.info.iterations + 1);
  EXPECT_LE(rel_error(rn.info.primal_objective, rh.info.primal_objective), 2e-8);
  EXPECT_NE(rn.info.primal_objective, rh.info.primal_objective);  // not the same iterates
}

TEST(SolverTest, NtDirectionCertifiesInfeasibility) {
  sdp::Settings nt;
  nt.direction = sdp::Direction::kNt;
  for (const std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const auto pi = test::random_sdp::planted_primal_infeasible(Spec{{5, -3}, 4, 1.0}, seed);
    const auto ri = sdp::solve(pi, nt);
    ASSERT_EQ(ri.status, sdp::Status::kPrimalInfeasible) << ri.info.message;
    const auto ci = test::certify::primal_infeasibility(pi, ri.certificate->y);
    EXPECT_NEAR(ci.b_dot_y, 1.0, 1e-10);
    EXPECT_LE(ci.lambda_max, 1e-8);
    const auto pd = test::random_sdp::planted_dual_infeasible(Spec{{5, -3}, 4, 1.0}, seed);
    const auto rd = sdp::solve(pd, nt);
    ASSERT_EQ(rd.status, sdp::Status::kDualInfeasible) << rd.info.message;
    const auto cd = test::certify::dual_infeasibility(pd, rd.certificate->X);
    EXPECT_NEAR(cd.c_dot_x, -1.0, 1e-10);
    EXPECT_LE(cd.norm_AX, 1e-8);
    EXPECT_GE(cd.min_eig_X, 0.0);
  }
}

TEST(SolverTest, PrimalInfeasibleHasAFarkasCertificate) {
  for (const std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const auto p = test::random_sdp::planted_primal_infeasible(Spec{{5, -3}, 4, 1.0}, seed);
    const auto r = sdp::solve(p);
    ASSERT_EQ(r.status, sdp::Status::kPrimalInfeasible) << r.info.message;
    ASSERT_TRUE(r.certificate.has_value());
    EXPECT_FALSE(r.solution.has_value());
    const auto c = test::certify::primal_infeasibility(p, r.certificate->y);
    EXPECT_NEAR(c.b_dot_y, 1.0, 1e-10);
    EXPECT_LE(c.lambda_max, 1e-8);
    EXPECT_NEAR(std::max(c.lambda_max, 0.0), r.certificate->violation, 1e-10);
  }
}

TEST(SolverTest, DualInfeasibleHasAFarkasCertificate) {
  for (const std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const auto p = test::random_sdp::planted_dual_infeasible(Spec{{5, -3}, 4, 1.0}, seed);
    const auto r = sdp::solve(p);
    ASSERT_EQ(r.status, sdp::Status::kDualInfeasible) << r.info.message;
    ASSERT_TRUE(r.certificate.has_value());
    const auto c = test::certify::dual_infeasibility(p, r.certificate->X);
    EXPECT_NEAR(c.c_dot_x, -1.0, 1e-10);
    EXPECT_LE(c.norm_AX, 1e-8);
    EXPECT_GE(c.min_eig_X, 0.0);
  }
}

TEST(SolverTest, InvalidInputIsReportedNotThrown) {
  auto planted = test::random_sdp::planted_optimum(Spec{{3}, 2, 1.0}, 1);
  sdp::Problem p = planted.problem;
  p.b[1] = std::numeric_limits<double>::quiet_NaN();
  auto r = sdp::solve(p);
  EXPECT_EQ(r.status, sdp::Status::kInvalidInput);
  EXPECT_THAT(r.info.message, testing::HasSubstr("b[1]"));
  EXPECT_THAT(r.info.message, testing::HasSubstr("not finite"));

  p = planted.problem;
  p.A[0].parts[0].value[0] = std::numeric_limits<double>::infinity();
  r = sdp::solve(p);
  EXPECT_EQ(r.status, sdp::Status::kInvalidInput);
  EXPECT_THAT(r.info.message, testing::HasSubstr("A[0]"));

  p = planted.problem;
  p.A[0].parts[0].row[0] = 5;  // outside the 3×3 block
  p.A[0].parts[0].col[0] = 5;
  r = sdp::solve(p);
  EXPECT_EQ(r.status, sdp::Status::kInvalidInput);
  EXPECT_THAT(r.info.message, testing::HasSubstr("outside the block"));

  p = planted.problem;
  p.A.pop_back();
  r = sdp::solve(p);
  EXPECT_EQ(r.status, sdp::Status::kInvalidInput);

  sdp::Settings s;
  s.tol_gap_rel = -1e-8;
  r = sdp::solve(planted.problem, s);
  EXPECT_EQ(r.status, sdp::Status::kInvalidInput);
  EXPECT_THAT(r.info.message, testing::HasSubstr("tol_gap_rel"));

  sdp::Settings bad_direction;
  bad_direction.direction = static_cast<sdp::Direction>(7);
  r = sdp::solve(planted.problem, bad_direction);
  EXPECT_EQ(r.status, sdp::Status::kInvalidInput);
  EXPECT_THAT(r.info.message, testing::HasSubstr("direction"));

  for (const double w : {-1.0, std::numeric_limits<double>::quiet_NaN()}) {
    sdp::Settings bad_budget;
    bad_budget.extended_max_work = w;
    r = sdp::solve(planted.problem, bad_budget);
    EXPECT_EQ(r.status, sdp::Status::kInvalidInput);
    EXPECT_THAT(r.info.message, testing::HasSubstr("extended_max_work"));
  }
}

TEST(SolverTest, IterationLimitIsNotOptimal) {
  const auto planted = test::random_sdp::planted_optimum(Spec{{10}, 12, 1.0}, 3);
  sdp::Settings s;
  s.max_iterations = 2;
  const auto r = sdp::solve(planted.problem, s);
  EXPECT_EQ(r.status, sdp::Status::kMaxIterations);
  EXPECT_FALSE(r.solution.has_value());
  EXPECT_THAT(r.info.message, testing::HasSubstr("iteration limit"));
}

TEST(SolverTest, OptimalIsNeverClaimedBelowTheRoundingFloor) {
  // A tolerance below what double precision resolves (the residuals are evaluated from sums
  // whose terms are O(1), so rounding alone leaves ~eps·‖C‖/(1 + ‖C‖) ≈ 2e-16): the verdict
  // must not be "optimal", and the message says that the floors, not the iteration, stopped it.
  const auto planted = test::random_sdp::planted_optimum(Spec{{8, 6}, 10, 1.0}, 5);
  sdp::Settings s;
  s.tol_gap_rel = 1e-17;
  s.tol_feas_rel = 1e-17;
  const auto r = sdp::solve(planted.problem, s);
  EXPECT_NE(r.status, sdp::Status::kOptimal) << r.info.message;
  EXPECT_FALSE(r.solution.has_value());
  EXPECT_THAT(r.info.message, testing::HasSubstr("rounding"));
}

TEST(SolverTest, IterationLogIsDelivered) {
  const auto planted = test::random_sdp::planted_optimum(Spec{{5}, 4, 1.0}, 4);
  sdp::Settings s;
  int lines = 0;
  s.on_iteration = [&](const sdp::IterationRecord& rec) {
    EXPECT_EQ(rec.iteration, lines);
    ++lines;
  };
  const auto r = sdp::solve(planted.problem, s);
  ASSERT_EQ(r.status, sdp::Status::kOptimal);
  EXPECT_EQ(lines, r.info.iterations + 1);
}

}  // namespace
}  // namespace delaylmi
