#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include <sdp/schur_solver.hpp>

namespace delaylmi {
namespace {

// SPD matrix with condition number kappa and a sparse (banded + random) pattern.
Eigen::MatrixXd spd_with_condition(Eigen::Index n, double kappa, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd G(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) G(i, j) = g(rng);
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(G).householderQ();
  Eigen::VectorXd lam(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    lam[i] = std::pow(kappa, -static_cast<double>(i) / static_cast<double>(n - 1));
  }
  return Q * lam.asDiagonal() * Q.transpose();
}

sdp::SchurMatrix to_storage(const Eigen::MatrixXd& M, sdp::SchurStorage storage) {
  sdp::SchurMatrix s;
  s.storage = storage;
  if (storage == sdp::SchurStorage::kDense) {
    s.dense = M;
  } else {
    s.sparse = M.triangularView<Eigen::Lower>().toDenseMatrix().sparseView();
    s.sparse.makeCompressed();
  }
  return s;
}

class SchurSolverTest : public testing::TestWithParam<sdp::SchurSolverKind> {};

TEST_P(SchurSolverTest, SolvesToConditionTimesEps) {
  for (const double kappa : {1e2, 1e6, 1e10}) {
    SCOPED_TRACE(testing::Message() << "kappa " << kappa);
    const Eigen::Index n = 40;
    const Eigen::MatrixXd M = spd_with_condition(n, kappa, 17);
    auto solver = sdp::make_schur_solver(GetParam());
    const auto s = to_storage(M, solver->storage());
    solver->analyze(s);
    for (int repeat = 0; repeat < 2; ++repeat) {  // repeated factorize after one analyze
      ASSERT_EQ(solver->factorize(s).status, sdp::FactorStatus::kOk);
      const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n, -1, 2);
      Eigen::VectorXd x = r;
      solver->solve(x);
      // Backward error ‖Mx − r‖/(‖M‖‖x‖) is O(n·eps); forward residual ≤ c·κ·eps.
      EXPECT_LE((M * x - r).norm() / r.norm(), 100 * kappa * 2.2e-16);
    }
    EXPECT_EQ(solver->stats().factorizations, 2);
  }
}

TEST_P(SchurSolverTest, IndefiniteMatrixIsReportedNotSolved) {
  Eigen::MatrixXd M = spd_with_condition(10, 10, 3);
  M(4, 4) = -5;
  auto solver = sdp::make_schur_solver(GetParam());
  const auto s = to_storage(M, solver->storage());
  const Eigen::MatrixXd before = M;
  solver->analyze(s);
  EXPECT_EQ(solver->factorize(s).status, sdp::FactorStatus::kNotPositiveDefinite);
  if (s.storage == sdp::SchurStorage::kDense) {
    EXPECT_EQ(s.dense, before);  // input unmodified
  }
}

TEST_P(SchurSolverTest, InPlaceFactorisationSolvesLikeTheCopy) {
  const Eigen::Index n = 40;
  const Eigen::MatrixXd M = spd_with_condition(n, 1e6, 5);
  auto copying = sdp::make_schur_solver(GetParam());
  auto in_place = sdp::make_schur_solver(GetParam());
  const auto s = to_storage(M, copying->storage());
  auto t = to_storage(M, in_place->storage());
  copying->analyze(s);
  in_place->analyze(t);
  ASSERT_EQ(copying->factorize(s).status, sdp::FactorStatus::kOk);
  for (int repeat = 0; repeat < 2; ++repeat) {
    if (repeat == 1) t = to_storage(M, in_place->storage());  // refilled, as each iteration
    ASSERT_EQ(in_place->factorize_in_place(t).status, sdp::FactorStatus::kOk);
    const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n, -1, 2);
    Eigen::VectorXd x = r;
    Eigen::VectorXd y = r;
    copying->solve(x);
    in_place->solve(y);
    EXPECT_EQ(x, y);  // same algorithm, same rounding
    EXPECT_LE((M * y - r).norm() / r.norm(), 100 * 1e6 * 2.2e-16);
  }
  // After an in-place factorisation the copying one still works (and vice versa).
  ASSERT_EQ(in_place->factorize(s).status, sdp::FactorStatus::kOk);
  Eigen::VectorXd z = Eigen::VectorXd::Ones(n);
  in_place->solve(z);
  EXPECT_LE((M * z - Eigen::VectorXd::Ones(n)).norm() / std::sqrt(double(n)), 100 * 1e6 * 2.2e-16);
}

TEST_P(SchurSolverTest, InPlaceReportsAnIndefiniteMatrix) {
  Eigen::MatrixXd M = spd_with_condition(10, 10, 3);
  M(4, 4) = -5;
  auto solver = sdp::make_schur_solver(GetParam());
  auto s = to_storage(M, solver->storage());
  solver->analyze(s);
  EXPECT_EQ(solver->factorize_in_place(s).status, sdp::FactorStatus::kNotPositiveDefinite);
}

INSTANTIATE_TEST_SUITE_P(Backends, SchurSolverTest,
                         testing::Values(sdp::SchurSolverKind::kDense,
                                         sdp::SchurSolverKind::kCholmod),
                         [](const testing::TestParamInfo<sdp::SchurSolverKind>& param_info) {
                           return param_info.param == sdp::SchurSolverKind::kDense ? "dense"
                                                                                   : "cholmod";
                         });

}  // namespace
}  // namespace delaylmi
