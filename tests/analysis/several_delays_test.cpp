// The hierarchy for several delays h_i = c·nominal_i (analysis/delay/bessel_legendre_hierarchy.hpp):
// equal delays are one delay with the matrices added, a system stable for all delays is
// certified up to the cap, and a two-delay system's certified scale never exceeds the exact
// one found from the delayed spectrum along the ray (analysis/receptance/spectrum.hpp).
#include <string>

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
  const dl::DelaySystemReport r = dl::analyse_delay_system(s, {});
  EXPECT_EQ(r.exact.outcome, dl::ExactOutcome::kSeveralDelays);
  EXPECT_FALSE(r.rows.empty());
}

}  // namespace
