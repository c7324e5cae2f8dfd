// The Bessel–Legendre hierarchy on seeded random systems (analysis/delay): each order's certified
// delay never above the exact delay margin (a bound above it is a soundness bug), and the bounds
// non-decreasing in N up to the search tolerance.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <analysis/delay/bessel_legendre_hierarchy.hpp>
#include <analysis/delay/crossings.hpp>

namespace {

namespace dl = delaylmi::analysis::delay;
using Eigen::MatrixXd;

MatrixXd random_matrix(std::mt19937& rng, Eigen::Index n) {
  std::normal_distribution<double> g(0.0, 1.0);
  MatrixXd M(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) M(i, j) = g(rng);
  return M;
}

double spectral_abscissa(const MatrixXd& M) {
  return Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues().real().maxCoeff();
}

TEST(BesselLegendreRandom, NeverAboveTheExactMarginAndMonotoneInOrder) {
  std::mt19937 rng(20261224);
  int systems = 0, certified_rows = 0;
  for (int attempt = 0; attempt < 200 && systems < 8; ++attempt) {
    const Eigen::Index n = 2 + attempt % 2;
    const MatrixXd X = random_matrix(rng, n), Y = random_matrix(rng, n);
    // A stable on its own, Ad large enough that the delay can destabilise it.
    const MatrixXd A = X - (spectral_abscissa(X) + 0.5) * MatrixXd::Identity(n, n);
    const MatrixXd Ad = 1.5 * Y / Y.operatorNorm();
    if (!(spectral_abscissa(A + Ad) < -0.05)) continue;
    const dl::LinearDelaySystem s{A, {{Ad, 1.0}}};
    const dl::ExactReport exact = dl::exact_delay_analysis(s);
    if (exact.outcome != dl::ExactOutcome::kDecided || !exact.delay_margin) continue;
    ++systems;
    const double margin = *exact.delay_margin;
    dl::SearchSettings search;
    search.start_delay = 0.05 * margin;
    double previous = 0;
    for (int N = 0; N <= 3; ++N) {
      SCOPED_TRACE(testing::Message() << "attempt " << attempt << ", n = " << n << ", N = " << N
                                      << ", exact margin " << margin);
      const dl::HierarchyBound b = dl::hierarchy_max_delay(s, N, {}, search);
      if (!b.certified_at_start) {
        EXPECT_EQ(previous, 0) << "a lower order certified the start delay, this one not";
        continue;
      }
      ASSERT_TRUE(b.upper.certified.has_value());
      const double h = *b.upper.certified;
      EXPECT_LE(h, margin) << "a certified delay above the exact margin";
      EXPECT_GE(h, previous * (1 - 2e-4));
      EXPECT_TRUE(b.upper.at_certified.proved_feasible);
      previous = h;
      ++certified_rows;
    }
  }
  EXPECT_EQ(systems, 8) << "too few random systems with a delay margin";
  EXPECT_GE(certified_rows, 16) << "too few certified rows for the test to mean something";
}

}  // namespace
