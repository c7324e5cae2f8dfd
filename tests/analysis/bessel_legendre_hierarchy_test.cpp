// The Bessel–Legendre hierarchy (analysis/delay/bessel_legendre_hierarchy.hpp): the published
// Jensen and Wirtinger bounds, monotonicity in N, soundness against the exact margin, and the
// two searches.
#include <cmath>

#include <gtest/gtest.h>

#include <analysis/delay/bessel_legendre_hierarchy.hpp>
#include <analysis/delay/crossings.hpp>
#include <analysis/delay/delay_independent.hpp>

namespace {

namespace dl = delaylmi::analysis::delay;
using Eigen::MatrixXd;

dl::LinearDelaySystem benchmark1() {
  MatrixXd A(2, 2), Ad(2, 2);
  A << -2, 0, 0, -0.9;
  Ad << -1, 0, -1, -1;
  return {A, {{Ad, 1.0}}};
}

dl::LinearDelaySystem benchmark2() {
  MatrixXd A(2, 2), Ad(2, 2);
  A << 0, 1, -2, 0.1;
  Ad << 0, 0, 1, 0;
  return {A, {{Ad, 1.0}}};
}

double exact_margin() { return *dl::exact_delay_analysis(benchmark1()).delay_margin; }

TEST(BesselLegendre, JensenAndWirtingerBounds) {
  // Seuret & Gouaisbaut (2015), Example 1: N = 0 4.472, N = 1 6.059.
  const dl::HierarchyBound b0 = dl::hierarchy_max_delay(benchmark1(), 0);
  const dl::HierarchyBound b1 = dl::hierarchy_max_delay(benchmark1(), 1);
  ASSERT_TRUE(b0.upper.converged) << b0.message;
  ASSERT_TRUE(b1.upper.converged) << b1.message;
  EXPECT_NEAR(*b0.upper.certified, 4.472, 1e-3);
  EXPECT_NEAR(*b1.upper.certified, 6.059, 1e-3);
  // The bound rests on a proof at the certified delay.
  EXPECT_TRUE(b0.upper.at_certified.proved_feasible);
  EXPECT_TRUE(b1.upper.at_certified.proved_feasible);
  EXPECT_GT(*b1.upper.at_certified.proved_margin, 0);
}

TEST(BesselLegendre, MonotoneInOrderAndBelowExact) {
  const double exact = exact_margin();
  double previous = 0;
  for (int N = 0; N <= 5; ++N) {
    const dl::HierarchyBound b = dl::hierarchy_max_delay(benchmark1(), N);
    ASSERT_TRUE(b.upper.converged) << "N = " << N << ": " << b.message;
    const double h = *b.upper.certified;
    // Each bound is within the search tolerance (1e-4 relative) of the order's true bound, so
    // allow that much below the previous order.
    EXPECT_GE(h, previous * (1 - 2e-4)) << "N = " << N;
    EXPECT_LE(h, exact) << "N = " << N << ": a certified delay above the exact margin";
    previous = h;
  }
  EXPECT_GT(previous, 6.17);  // N = 5 is within 0.05 % of the exact margin
}

TEST(BesselLegendre, InfeasibleJustAboveTheExactMargin) {
  // The check of the derivation: every order must fail just above the exact margin (the
  // system is unstable there); and N = 8 must pass just below it, so the test can tell.
  const double exact = exact_margin();
  for (int N = 0; N <= dl::kMaxLegendreOrder; ++N) {
    const dl::HierarchyTest t = dl::test_hierarchy(benchmark1(), exact * (1 + 1e-3), N);
    EXPECT_FALSE(t.numerically_feasible) << "N = " << N;
    EXPECT_FALSE(t.proved_feasible) << "N = " << N;
  }
  const dl::HierarchyTest below = dl::test_hierarchy(benchmark1(), exact * (1 - 1e-3), 8);
  EXPECT_TRUE(below.proved_feasible) << below.message;
}

TEST(BesselLegendre, SizeOfTheLmi) {
  const dl::HierarchyTest t = dl::test_hierarchy(benchmark1(), 1.0, 2);
  EXPECT_EQ(t.phi_order, 8);  // (N + 2)n
  // P_N: 6×6 symmetric (21), S, R: 3 each, t: 1.
  EXPECT_EQ(t.scalars, 28);
  EXPECT_TRUE(t.proved_feasible);
}

TEST(BesselLegendre, BothSearchesAgree) {
  dl::SearchSettings s;
  s.method = dl::SearchMethod::kBisection;
  const dl::HierarchyBound bis = dl::hierarchy_max_delay(benchmark1(), 2, {}, s);
  s.method = dl::SearchMethod::kPowerLaw;
  const dl::HierarchyBound pl = dl::hierarchy_max_delay(benchmark1(), 2, {}, s);
  for (const dl::HierarchyBound* b : {&bis, &pl}) {
    ASSERT_TRUE(b->upper.converged) << b->message;
    ASSERT_TRUE(b->upper.failed);
    EXPECT_GT(*b->upper.failed, *b->upper.certified);
    EXPECT_LE(*b->upper.failed - *b->upper.certified, 1e-4 * *b->upper.certified);
    EXPECT_EQ(b->sdps, static_cast<int>(b->steps.size()));
  }
  EXPECT_NEAR(*bis.upper.certified, *pl.upper.certified, 2e-4 * *bis.upper.certified);
}

TEST(BesselLegendre, IntervalOfASystemStabilisedByDelay) {
  // Benchmark 2 is unstable at h = 0 and exactly stable on (0.10017, 1.71785).
  const dl::ExactReport ex = dl::exact_delay_analysis(benchmark2());
  ASSERT_EQ(ex.stability_intervals.size(), 1u);
  dl::SearchSettings s;
  s.lower_end = true;
  const dl::HierarchyBound b0 = dl::hierarchy_max_delay(benchmark2(), 0, {}, s);
  EXPECT_FALSE(b0.certified_at_start);  // Jensen cannot certify it at h = 1
  const dl::HierarchyBound b2 = dl::hierarchy_max_delay(benchmark2(), 2, {}, s);
  ASSERT_TRUE(b2.certified_at_start) << b2.message;
  ASSERT_TRUE(b2.lower && b2.lower->converged && b2.upper.converged) << b2.message;
  EXPECT_GE(*b2.lower->certified, ex.stability_intervals[0].lower);
  EXPECT_LE(*b2.upper.certified, *ex.stability_intervals[0].upper);
  EXPECT_LT(*b2.lower->certified, 0.1003);
  EXPECT_GT(*b2.upper.certified, 1.70);
}

TEST(BesselLegendre, InvalidArguments) {
  EXPECT_THROW((void)dl::test_hierarchy(benchmark1(), 1.0, 9), dl::InvalidDelaySystem);
  EXPECT_THROW((void)dl::test_hierarchy(benchmark1(), 1.0, -1), dl::InvalidDelaySystem);
  EXPECT_THROW((void)dl::test_hierarchy(benchmark1(), -1.0, 1), dl::InvalidDelaySystem);
  EXPECT_THROW((void)dl::test_hierarchy(benchmark1(), std::nan(""), 1), dl::InvalidDelaySystem);
  dl::LinearDelaySystem two = benchmark1();
  two.delays.push_back({MatrixXd::Zero(2, 2), 0.0});
  two.delays[0].nominal = 0;  // every delay 0: nothing to analyse
  EXPECT_THROW((void)dl::test_hierarchy(two, 1.0, 1), dl::InvalidDelaySystem);
  dl::SearchSettings s;
  s.tolerance = 0;
  EXPECT_THROW((void)dl::hierarchy_max_delay(benchmark1(), 1, {}, s), dl::InvalidDelaySystem);
}

}  // namespace

namespace {

TEST(DelayIndependentLmi, ProvedForADelayIndependentSystemOnly) {
  Eigen::MatrixXd A(2, 2), Ad(2, 2);
  A << -2, 0, 0, -3;
  Ad << 0.5, 0, 0, 1;
  const dl::DelayIndependentTest yes = dl::test_delay_independent({A, {{Ad, 1.0}}});
  EXPECT_TRUE(yes.proved_feasible) << yes.message;
  EXPECT_TRUE(dl::exact_delay_analysis({A, {{Ad, 1.0}}}).delay_independent);
  // Benchmark 1 loses stability at 6.1725: the test must fail.
  const dl::DelayIndependentTest no = dl::test_delay_independent(benchmark1());
  EXPECT_FALSE(no.numerically_feasible);
  EXPECT_FALSE(no.proved_feasible);
}

}  // namespace
