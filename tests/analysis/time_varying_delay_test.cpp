// The time-varying-delay condition (analysis/delay/time_varying_delay.hpp): soundness against the
// exact margin of the constant delay (a special case), monotonicity in the rate bound and in the
// lower end of the range, a system that the delay must stabilise, and bad input.
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include <analysis/delay/crossings.hpp>
#include <analysis/delay/time_varying_delay.hpp>

namespace {

namespace dl = delaylmi::analysis::delay;
using Eigen::MatrixXd;

dl::LinearDelaySystem benchmark1() {
  MatrixXd A(2, 2), Ad(2, 2);
  A << -2, 0, 0, -0.9;
  Ad << -1, 0, -1, -1;
  return {A, {{Ad, 1.0}}};
}

dl::LinearDelaySystem benchmark2() {  // unstable at h = 0, stable for h ∈ (0.10017, 1.71785)
  MatrixXd A(2, 2), Ad(2, 2);
  A << 0, 1, -2, 0.1;
  Ad << 0, 0, 1, 0;
  return {A, {{Ad, 1.0}}};
}

bool proved(const dl::LinearDelaySystem& s, double h_min, double h_max, std::optional<double> mu) {
  const dl::HierarchyTest t = dl::test_time_varying(s, {h_min, h_max, mu});
  return t.proved_feasible;
}

// The largest proved h_max in (lo, hi) by bisection to 1e-3 relative (lo proved, hi not).
double max_proved(const dl::LinearDelaySystem& s, double h_min, std::optional<double> mu,
                  double lo, double hi) {
  EXPECT_TRUE(proved(s, h_min, lo, mu)) << "not proved at the low end " << lo;
  EXPECT_FALSE(proved(s, h_min, hi, mu)) << "proved at the high end " << hi;
  while (hi - lo > 1e-3 * lo) {
    const double mid = 0.5 * (lo + hi);
    (proved(s, h_min, mid, mu) ? lo : hi) = mid;
  }
  return lo;
}

TEST(TimeVaryingDelay, BelowTheExactConstantDelayMarginAndMonotoneInTheRate) {
  const double exact = *dl::exact_delay_analysis(benchmark1()).delay_margin;  // 6.1725
  const double h0 = max_proved(benchmark1(), 0, 0.0, 0.5, 8.0);
  const double h01 = max_proved(benchmark1(), 0, 0.1, 0.5, 8.0);
  const double h05 = max_proved(benchmark1(), 0, 0.5, 0.5, 8.0);
  const double hfree = max_proved(benchmark1(), 0, std::nullopt, 0.2, 8.0);
  // ḣ = 0 is allowed for every rate bound ≥ 0, so every bound certifies the constant delays
  // up to it: above the exact margin would be a soundness bug.
  EXPECT_LT(h0, exact);
  EXPECT_LE(h01, h0 * (1 + 2e-3));
  EXPECT_LE(h05, h01 * (1 + 2e-3));
  EXPECT_LE(hfree, h05 * (1 + 2e-3));
  EXPECT_LT(hfree, h0);  // a fast-varying delay is harder than a slow one
  EXPECT_GT(hfree, 0.5);
}

TEST(TimeVaryingDelay, TheSearchFindsTheBisectionBound) {
  const double bisected = max_proved(benchmark1(), 0, 0.5, 0.5, 8.0);
  const dl::HierarchyBound b = dl::time_varying_max_delay(benchmark1(), 0, 0.5);
  ASSERT_TRUE(b.upper.converged) << b.message;
  EXPECT_NEAR(*b.upper.certified, bisected, 2e-3 * bisected);
  EXPECT_TRUE(b.upper.at_certified.proved_feasible);
  dl::SearchSettings below;
  below.start_delay = 0.2;
  EXPECT_THROW((void)dl::time_varying_max_delay(benchmark1(), 0.3, 0.5, {}, below),
               dl::InvalidDelaySystem);
}

TEST(TimeVaryingDelay, ALowerEndOfTheRangeOnlyHelps) {
  const double h_from_0 = max_proved(benchmark1(), 0, 0.5, 0.5, 8.0);
  const double h_from_1 = max_proved(benchmark1(), 1.0, 0.5, 1.5, 8.0);
  EXPECT_GE(h_from_1, h_from_0 * (1 - 2e-3));
}

TEST(TimeVaryingDelay, ASystemTheDelayMustStabilise) {
  // Unstable for h(t) ≡ 0: no range starting at 0 may be certified.
  EXPECT_FALSE(proved(benchmark2(), 0, 0.5, 0.0));
  EXPECT_FALSE(proved(benchmark2(), 0, 1.0, std::nullopt));
  // Inside the exact interval (0.10017, 1.71785), a slowly varying delay: certified; a range
  // reaching outside it: never.
  EXPECT_TRUE(proved(benchmark2(), 0.3, 0.6, 0.0));
  EXPECT_FALSE(proved(benchmark2(), 0.05, 0.6, 0.0));
  EXPECT_FALSE(proved(benchmark2(), 0.3, 1.8, 0.0));
}

TEST(TimeVaryingDelay, CertificateFields) {
  const dl::HierarchyTest t = dl::test_time_varying(benchmark1(), {0.0, 1.0, 0.2});
  EXPECT_TRUE(t.numerically_feasible);
  ASSERT_TRUE(t.proved_margin.has_value());
  ASSERT_TRUE(t.verified_margin.has_value());
  EXPECT_GT(*t.proved_margin, 0);
  EXPECT_LE(*t.proved_margin, *t.verified_margin * (1 + 1e-9));
  EXPECT_EQ(t.phi_order, 10);
  EXPECT_EQ(dl::test_time_varying(benchmark1(), {0.5, 1.0, 0.2}).phi_order, 14);
}

TEST(TimeVaryingDelay, BadInput) {
  EXPECT_THROW((void)dl::time_varying_problem(benchmark1(), {1.0, 1.0, 0.1}),
               dl::InvalidDelaySystem);
  EXPECT_THROW((void)dl::time_varying_problem(benchmark1(), {-0.1, 1.0, 0.1}),
               dl::InvalidDelaySystem);
  EXPECT_THROW((void)dl::time_varying_problem(benchmark1(), {0.0, NAN, 0.1}),
               dl::InvalidDelaySystem);
  EXPECT_THROW((void)dl::time_varying_problem(benchmark1(), {0.0, 1.0, INFINITY}),
               dl::InvalidDelaySystem);
  dl::LinearDelaySystem two = benchmark1();
  two.delays.push_back(two.delays[0]);
  EXPECT_THROW((void)dl::time_varying_problem(two, {0.0, 1.0, 0.1}), dl::InvalidDelaySystem);
}

}  // namespace
