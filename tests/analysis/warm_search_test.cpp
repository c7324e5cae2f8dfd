// The search's starting knowledge (SearchSettings::Hints, analysis/delay/
// bessel_legendre_hierarchy.hpp): an order starts from the lower orders' bounds and first tries
// the exact margin. Wrong hints must not change the answer, only cost SDPs; right ones save them.
#include <cmath>

#include <gtest/gtest.h>

#include <analysis/delay/bessel_legendre_hierarchy.hpp>
#include <analysis/delay/delay_system_analysis.hpp>

namespace {

namespace dl = delaylmi::analysis::delay;
using Eigen::MatrixXd;

// A synthetic test: certified exactly for h < bound, with the margin (bound − h)^1.5.
std::function<dl::HierarchyTest(double)> synthetic(double bound, int* calls) {
  return [bound, calls](double h) {
    ++*calls;
    dl::HierarchyTest t;
    t.delay = h;
    const double m = h < bound ? std::pow(bound - h, 1.5) : 0.0;
    t.verified_margin = m;
    t.feasible = t.numerically_feasible = t.proved_feasible = h < bound;
    return t;
  };
}

dl::SearchSettings settings() {
  dl::SearchSettings s;
  s.start_delay = 1;
  s.tolerance = 1e-4;
  return s;
}

void expect_brackets(const dl::HierarchyBound& b, double bound) {
  ASSERT_TRUE(b.upper.converged) << b.message;
  EXPECT_LT(*b.upper.certified, bound);
  EXPECT_GE(*b.upper.failed, bound);
  EXPECT_LE(*b.upper.failed - *b.upper.certified, 1e-4 * *b.upper.certified);
}

TEST(WarmSearch, RightHintsSaveSdpsAndKeepTheAnswer) {
  int cold_calls = 0, warm_calls = 0;
  const dl::HierarchyBound cold = dl::max_certified_delay(synthetic(5.3, &cold_calls), 0, settings());
  dl::SearchSettings s = settings();
  s.hints.certified_above = 5.2;
  s.hints.fails_above = 5.4;
  const dl::HierarchyBound warm = dl::max_certified_delay(synthetic(5.3, &warm_calls), 0, s);
  expect_brackets(cold, 5.3);
  expect_brackets(warm, 5.3);
  EXPECT_EQ(warm.sdps, warm_calls);
  EXPECT_LT(warm.sdps, cold.sdps);
  EXPECT_EQ(warm.steps.front().delay, 5.2);  // started from the hint, not from start_delay
  EXPECT_EQ(warm.steps[1].delay, 5.4);       // and tried the failing hint first
}

TEST(WarmSearch, WrongHintsCostSdpsButNotTheAnswer) {
  int calls = 0;
  dl::SearchSettings s = settings();
  s.hints.certified_above = 7.0;  // not certified: the search falls back to start_delay
  s.hints.fails_above = 4.0;      // certified: the search keeps growing past it
  const dl::HierarchyBound b = dl::max_certified_delay(synthetic(5.3, &calls), 0, s);
  expect_brackets(b, 5.3);
  EXPECT_EQ(b.steps[0].delay, 7.0);
  EXPECT_FALSE(b.steps[0].feasible);
  EXPECT_EQ(b.steps[1].delay, 1.0);
  EXPECT_EQ(b.steps[2].delay, 4.0);
  EXPECT_TRUE(b.steps[2].feasible);
}

TEST(WarmSearch, HintsOutsideTheLimitsAreIgnored) {
  int calls = 0;
  dl::SearchSettings s = settings();
  s.hints.certified_above = 0.5;  // below the start: not a start of the upper end
  s.hints.fails_above = 2e3;      // above max_delay
  const dl::HierarchyBound b = dl::max_certified_delay(synthetic(5.3, &calls), 0, s);
  expect_brackets(b, 5.3);
  EXPECT_EQ(b.steps[0].delay, 1.0);
  EXPECT_EQ(b.steps[1].delay, 2.0);
}

TEST(WarmSearch, TheHierarchyOfBenchmark1NeedsFewerSdpsAndGivesTheSameBounds) {
  // Seuret & Gouaisbaut (2015), Example 1, orders 0..4.
  MatrixXd A(2, 2), Ad(2, 2);
  A << -2, 0, 0, -0.9;
  Ad << -1, 0, -1, -1;
  const dl::LinearDelaySystem sys{A, {{Ad, 1.0}}};
  dl::DelaySystemOptions o;
  o.orders = {0, 1, 2, 3, 4};
  o.delay_independent_test = false;
  const dl::DelaySystemReport warm = dl::analyse_delay_system(sys, o);
  o.warm_start = false;
  const dl::DelaySystemReport cold = dl::analyse_delay_system(sys, o);
  int warm_sdps = 0, cold_sdps = 0;
  for (std::size_t i = 0; i < o.orders.size(); ++i) {
    const dl::SearchEnd& w = warm.rows[i].bound.upper;
    const dl::SearchEnd& c = cold.rows[i].bound.upper;
    ASSERT_TRUE(w.converged && c.converged);
    EXPECT_FALSE(warm.rows[i].outside_exact);
    // Both brackets hold the order's bound: they overlap.
    EXPECT_LT(*w.certified, *c.failed) << "N = " << o.orders[i];
    EXPECT_LT(*c.certified, *w.failed) << "N = " << o.orders[i];
    warm_sdps += warm.rows[i].bound.sdps;
    cold_sdps += cold.rows[i].bound.sdps;
    if (o.orders[i] >= 2) {
      EXPECT_LE(warm.rows[i].bound.sdps, 12) << "N = " << o.orders[i];
    }
  }
  EXPECT_LT(warm_sdps, 0.75 * cold_sdps);
}

TEST(WarmSearch, OrdersAreSearchedFromTheLowestAndReportedAsGiven) {
  MatrixXd A(2, 2), Ad(2, 2);
  A << -2, 0, 0, -0.9;
  Ad << -1, 0, -1, -1;
  const dl::LinearDelaySystem sys{A, {{Ad, 1.0}}};
  dl::DelaySystemOptions o;
  o.orders = {2, 0};
  o.delay_independent_test = false;
  o.search.lower_end = true;  // stable at h = 0: the lower end is the cap min_delay
  const dl::DelaySystemReport r = dl::analyse_delay_system(sys, o);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].bound.order, 2);
  EXPECT_EQ(r.rows[1].bound.order, 0);
  const dl::HierarchyBound& n2 = r.rows[0].bound;
  ASSERT_TRUE(n2.lower && n2.lower->at_limit);
  // N = 2 started both ends from N = 0's: its first SDPs are at N = 0's certified ends.
  EXPECT_EQ(n2.steps[0].delay, *r.rows[1].bound.upper.certified);
  EXPECT_EQ(n2.steps[1].delay, o.search.min_delay);
  EXPECT_TRUE(n2.steps[1].feasible);
  EXPECT_LT(n2.sdps, r.rows[1].bound.sdps);
}

}  // namespace
