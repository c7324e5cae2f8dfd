// The hierarchy for several delays h_i = c·nominal_i (analysis/delay/bessel_legendre_hierarchy.hpp):
// equal delays are one delay with the matrices added, a system stable for all delays is
// certified up to the cap, and a two-delay system's certified scale never exceeds the exact
// one found from the delayed spectrum along the ray (analysis/receptance/spectrum.hpp).
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <analysis/delay/bessel_legendre_hierarchy.hpp>
#include <analysis/delay/delay_independent.hpp>
#include <analysis/delay/delay_system_analysis.hpp>
#include <analysis/receptance/spectrum.hpp>

namespace {

namespace dl = delaylmi::analysis::delay;
namespace rc = delaylmi::analysis::receptance;
using Eigen::MatrixXd;

TEST(SeveralDelays, EqualNominalDelaysAreOneDelay) {
  MatrixXd A(2, 2), A1(2, 2), A2(2, 2);
  A << -2, 0, 0, -0.9;
  A1 << -0.4, 0, -1, -0.3;
  A2 << -0.6, 0, 0, -0.7;  // A1 + A2 = benchmark 1's Ad
  const dl::LinearDelaySystem two{A, {{A1, 1.0}, {A2, 1.0}}};
  const dl::LinearDelaySystem one{A, {{A1 + A2, 1.0}}};
  for (const int N : {0, 1, 2}) {
    const dl::HierarchyBound b2 = dl::hierarchy_max_delay(two, N);
    const dl::HierarchyBound b1 = dl::hierarchy_max_delay(one, N);
    ASSERT_TRUE(b2.upper.certified && b1.upper.certified) << b2.message << b1.message;
    EXPECT_EQ(*b2.upper.certified, *b1.upper.certified) << "N = " << N;
    EXPECT_EQ(b2.scalars, b1.scalars);
  }
}

TEST(SeveralDelays, StableForAllDelays) {
  // ẋ = diag(−3, −2) x + diag(1, 0.5) x(t − h1) + diag(−1, 0.5) x(t − h2): each row has
  // |a| > |a1| + |a2|, stable for all delays (e.g. Hale & Verduyn Lunel, §5.1).
  MatrixXd A(2, 2), A1(2, 2), A2(2, 2);
  A << -3, 0, 0, -2;
  A1 << 1, 0, 0, 0.5;
  A2 << -1, 0, 0, 0.5;
  const dl::LinearDelaySystem s{A, {{A1, 1.0}, {A2, 3.0}}};
  EXPECT_TRUE(dl::test_delay_independent(s).proved_feasible);
  dl::SearchSettings search;
  search.max_delay = 50;
  const dl::HierarchyBound b = dl::hierarchy_max_delay(s, 1, {}, search);
  EXPECT_TRUE(b.upper.at_limit) << b.message;
  // A delay-dependent two-delay system fails the delay-independent test.
  MatrixXd B1(2, 2);
  B1 << -1, 0, -1, -1;
  EXPECT_FALSE(dl::test_delay_independent({A, {{3 * B1, 1.0}, {A2, 2.0}}})
                   .numerically_feasible);
}

// ẍ + ẋ + x = −1.5 ẋ(t − τf) − 0.5 x(t − τg) as x' = A x + A1 x(t − h1) + A2 x(t − h2).
bool spectrum_stable(double c) {
  const rc::SecondOrderSystem plant{MatrixXd::Identity(1, 1), MatrixXd::Identity(1, 1),
                                    MatrixXd::Identity(1, 1), Eigen::VectorXd::Ones(1)};
  Eigen::VectorXd k(2);
  k << -1.5, -0.5;
  return rc::delayed_spectrum(plant, {c * 1.0, c * 2.0}, k).abscissa() < 0;
}

TEST(SeveralDelays, NeverAboveTheDelayedSpectrum) {
  MatrixXd A(2, 2), A1 = MatrixXd::Zero(2, 2), A2 = MatrixXd::Zero(2, 2);
  A << 0, 1, -1, -1;
  A1(1, 1) = -1.5;
  A2(1, 0) = -0.5;
  const dl::LinearDelaySystem s{A, {{A1, 1.0}, {A2, 2.0}}};
  // The exact scale: stable at a small scale, bisection on the rightmost root to 1e-6.
  ASSERT_TRUE(spectrum_stable(0.05));
  double lo = 0.05, hi = 0.05;
  while (spectrum_stable(hi)) {
    hi *= 2;
    ASSERT_LT(hi, 100) << "stable along the whole ray";
  }
  while (hi - lo > 1e-6 * hi) (spectrum_stable(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  RecordProperty("exact_scale", std::to_string(lo));
  dl::SearchSettings search;
  search.start_delay = 0.05;
  double previous = 0;
  for (const int N : {0, 1, 2}) {
    const dl::HierarchyBound b = dl::hierarchy_max_delay(s, N, {}, search);
    ASSERT_TRUE(b.upper.certified) << b.message;
    EXPECT_LE(*b.upper.certified, lo) << "N = " << N << ": a certified scale above the exact one";
    EXPECT_GE(*b.upper.certified, previous * (1 - 1e-3)) << "N = " << N;
    previous = *b.upper.certified;
  }
  EXPECT_GT(previous, 0.5 * lo);  // the hierarchy comes close
  // The exact crossing analysis of the commensurate delays (1 : 2) agrees with the spectrum.
  const dl::DelaySystemReport r = dl::analyse_delay_system(s, {});
  ASSERT_EQ(r.exact.outcome, dl::ExactOutcome::kDecided) << r.exact.note;
  ASSERT_TRUE(r.exact.delay_margin.has_value());
  EXPECT_NEAR(*r.exact.delay_margin, lo, 2e-6 * lo);
  EXPECT_EQ(r.exact.multiples, (std::vector<int>{1, 2}));
  EXPECT_FALSE(r.rows.empty());
  for (const dl::HierarchyRow& row : r.rows) EXPECT_FALSE(row.outside_exact);
}

// Commensurate delays with nominal values 2 and 3 (τ = 1): just inside each exact stability
// interval the rightmost root of the delayed spectrum (analysis/receptance/spectrum.hpp, a
// second-order loop with delayed velocity and position feedback) is in the left half plane,
// just outside it in the right one.
bool loop_stable(double c, double kf, double kg) {
  const rc::SecondOrderSystem plant{MatrixXd::Identity(1, 1), MatrixXd::Constant(1, 1, 0.4),
                                    MatrixXd::Constant(1, 1, 2.0), Eigen::VectorXd::Ones(1)};
  Eigen::VectorXd k(2);
  k << kf, kg;
  rc::SpectrumSettings near_axis;  // only the rightmost roots matter
  near_axis.sigma = -0.5;
  return rc::delayed_spectrum(plant, {c * 2.0, c * 3.0}, k, near_axis).abscissa() < 0;
}

TEST(SeveralDelays, ExactIntervalsOfACommensurateLoopMatchTheSpectrum) {
  // ẍ + 0.4ẋ + 2x = kf ẋ(t − 2c) + kg x(t − 3c).
  for (const auto& [kf, kg] : {std::pair{-0.8, -0.6}, std::pair{-1.2, 0.5}, std::pair{0.3, -1.4}}) {
    MatrixXd A(2, 2), A1 = MatrixXd::Zero(2, 2), A2 = MatrixXd::Zero(2, 2);
    A << 0, 1, -2, -0.4;
    A1(1, 1) = kf;
    A2(1, 0) = kg;
    const dl::LinearDelaySystem s{A, {{A1, 2.0}, {A2, 3.0}}};
    const dl::ExactReport ex = dl::exact_delay_analysis(s);
    ASSERT_EQ(ex.outcome, dl::ExactOutcome::kDecided) << ex.note;
    EXPECT_DOUBLE_EQ(ex.base_delay, 1.0);
    ASSERT_FALSE(ex.stability_intervals.empty());
    RecordProperty("intervals", static_cast<int>(ex.stability_intervals.size()));
    for (std::size_t i = 0; i < std::min<std::size_t>(2, ex.stability_intervals.size()); ++i) {
      const dl::StabilityInterval& iv = ex.stability_intervals[i];
      if (!iv.upper || *iv.upper >= ex.delay_cap) continue;
      const double lo = iv.lower, hi = *iv.upper;
      const double d = 1e-4 * hi;
      if (lo > 0) {
        EXPECT_FALSE(loop_stable(lo - d, kf, kg)) << "below " << lo;
        EXPECT_TRUE(loop_stable(lo + d, kf, kg)) << "above " << lo;
      } else {
        EXPECT_TRUE(loop_stable(0.5 * hi, kf, kg));
      }
      EXPECT_TRUE(loop_stable(hi - d, kf, kg)) << "below " << hi;
      EXPECT_FALSE(loop_stable(hi + d, kf, kg)) << "above " << hi;
    }
  }
}

}  // namespace
