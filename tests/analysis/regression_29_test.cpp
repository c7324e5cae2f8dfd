// Issue 29, item 5: eigenvalues of ill-conditioned nonsymmetric matrices are computed on the
// balanced matrix and come with condition numbers.
#include <cmath>
#include <complex>
#include <vector>

#include <gtest/gtest.h>

#include <analysis/statespace/placement.hpp>
#include <analysis/statespace/poles.hpp>

namespace {

namespace ss = delaylmi::analysis::statespace;

// The integrator chain of order n: A = shift, B = e_n.
Eigen::MatrixXd chain_a(int n) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A.diagonal(1).setOnes();
  return A;
}
Eigen::MatrixXd chain_b(int n) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, 1);
  B(n - 1, 0) = 1;
  return B;
}
std::vector<std::complex<double>> minus_one_to(int n) {
  std::vector<std::complex<double>> poles;
  for (int i = 1; i <= n; ++i) poles.emplace_back(-i, 0);
  return poles;
}

}  // namespace

TEST(Regression29Test, ChainClosedLoopPolesAreAccurateAndIllConditioned) {
  const int n = 20;
  const ss::PlacementResult r = ss::place(chain_a(n), chain_b(n), minus_one_to(n));
  // Without balancing: max relative error 1.7e3. Balanced (LAPACK or Eigen): 5e-3 … 1.5e-2.
  EXPECT_LE(r.max_pole_error, 5e-2);
  ASSERT_EQ(r.closed_loop_detail.size(), static_cast<std::size_t>(n));
  double worst = 0;
  for (const auto& e : r.closed_loop_detail) {
    worst = std::max(worst, e.condition);
    EXPECT_GE(e.condition, 1.0);
    EXPECT_GE(e.error_bound, 0.0);
  }
  EXPECT_GT(worst, 1e10);  // ≈ 5e13
}

TEST(Regression29Test, ThirtyStateChainIsNotAllZeros) {
  const int n = 30;
  const ss::PlacementResult r = ss::place(chain_a(n), chain_b(n), minus_one_to(n));
  double smallest = HUGE_VAL;  // before: every computed pole was 0
  for (const auto& p : r.closed_loop) smallest = std::min(smallest, std::abs(p));
  EXPECT_GT(smallest, 0.5);
  double worst = 0;  // and the result says why it is inaccurate
  for (const auto& e : r.closed_loop_detail) worst = std::max(worst, e.condition);
  EXPECT_GT(worst, 1e12);
}

TEST(Regression29Test, NormalMatrixIsWellConditioned) {
  Eigen::MatrixXd M(3, 3);
  M << -1, 2, 0, -2, -1, 0, 0, 0, -3;  // normal: κ = 1 for every eigenvalue
  const auto e = ss::eigenvalues_with_condition(M);
  ASSERT_EQ(e.size(), 3U);
  for (const auto& x : e) {
    EXPECT_NEAR(x.condition, 1.0, 1e-12);
    EXPECT_LE(x.error_bound, 1e-14);
  }
  EXPECT_NEAR(e[0].value.real(), -3, 1e-14);
  EXPECT_NEAR(std::abs(e[1].value - std::complex<double>(-1, -2)), 0, 1e-14);
}

TEST(Regression29Test, JordanBlockIsReportedDefective) {
  const auto e = ss::eigenvalues_with_condition(chain_a(4));
  for (const auto& x : e) EXPECT_GT(x.condition, ss::kIllConditioned);
}
