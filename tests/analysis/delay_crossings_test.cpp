// The exact crossing analysis of analysis/delay/crossings.hpp: closed forms, the published
// benchmarks, and a cross-check with the collocation spectrum of analysis/receptance.
#include <cmath>
#include <complex>
#include <limits>

#include <gtest/gtest.h>

#include <analysis/delay/crossings.hpp>
#include <analysis/receptance/spectrum.hpp>

namespace {

namespace dl = delaylmi::analysis::delay;
namespace rc = delaylmi::analysis::receptance;
using Eigen::MatrixXd;

dl::LinearDelaySystem system2(std::initializer_list<double> a, std::initializer_list<double> ad) {
  MatrixXd A(2, 2), Ad(2, 2);
  auto ia = a.begin(), id = ad.begin();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) A(i, j) = *ia++, Ad(i, j) = *id++;
  return {A, {{Ad, 1.0}}};
}

dl::LinearDelaySystem scalar(double a, double b) {  // ẋ = −a x − b x(t − h)
  return {MatrixXd::Constant(1, 1, -a), {{MatrixXd::Constant(1, 1, -b), 1.0}}};
}

TEST(DelayCrossings, ScalarClosedForm) {
  // b > |a|: h* = arccos(−a/b)/√(b² − a²), ω = √(b² − a²), destabilising.
  for (const auto& [a, b] : {std::pair{1.0, 2.0}, {0.0, 1.0}, {-0.5, 1.0}, {3.0, 3.5}}) {
    const dl::ExactReport r = dl::exact_delay_analysis(scalar(a, b));
    ASSERT_EQ(r.outcome, dl::ExactOutcome::kDecided) << r.note;
    ASSERT_TRUE(r.delay_margin) << a << " " << b;
    const double w = std::sqrt(b * b - a * a);
    EXPECT_NEAR(*r.delay_margin, std::acos(-a / b) / w, 1e-10) << a << " " << b;
    ASSERT_FALSE(r.crossings.empty());
    EXPECT_NEAR(r.crossings.front().omega, w, 1e-10);
    EXPECT_EQ(r.crossings.front().direction, dl::CrossingDirection::kDestabilising);
    EXPECT_FALSE(r.delay_independent);
  }
}

TEST(DelayCrossings, ScalarDelayIndependent) {
  const dl::ExactReport r = dl::exact_delay_analysis(scalar(2.0, 1.0));  // b < a
  EXPECT_TRUE(r.stable_at_zero);
  EXPECT_TRUE(r.crossings.empty());
  EXPECT_TRUE(r.delay_independent);
  EXPECT_FALSE(r.delay_margin);
  ASSERT_EQ(r.stability_intervals.size(), 1u);
  EXPECT_FALSE(r.stability_intervals[0].upper);
}

TEST(DelayCrossings, Benchmark1Margin) {
  const dl::ExactReport r = dl::exact_delay_analysis(system2({-2, 0, 0, -0.9}, {-1, 0, -1, -1}));
  ASSERT_TRUE(r.delay_margin);
  // Published as 6.1725: the digits are truncated (6.17258…).
  EXPECT_GE(*r.delay_margin, 6.1725);
  EXPECT_LT(*r.delay_margin, 6.1726);
  // Closed form of the factor s + 0.9 + e^{−sh}: arccos(−0.9)/√(1 − 0.81).
  EXPECT_NEAR(*r.delay_margin, std::acos(-0.9) / std::sqrt(0.19), 1e-10);
  EXPECT_EQ(r.unstable_at_zero, 0);
}

TEST(DelayCrossings, Benchmark2Interval) {
  const dl::ExactReport r = dl::exact_delay_analysis(system2({0, 1, -2, 0.1}, {0, 0, 1, 0}));
  EXPECT_EQ(r.unstable_at_zero, 2);
  EXPECT_FALSE(r.stable_at_zero);
  EXPECT_FALSE(r.delay_margin);
  ASSERT_EQ(r.stability_intervals.size(), 1u);
  EXPECT_NEAR(r.stability_intervals[0].lower, 0.10017, 5e-6);  // published, 5 decimals
  ASSERT_TRUE(r.stability_intervals[0].upper);
  EXPECT_GE(*r.stability_intervals[0].upper, 1.71785);  // printed truncated (1.7178582…)
  EXPECT_LT(*r.stability_intervals[0].upper, 1.71786);
  ASSERT_GE(r.crossings.size(), 2u);
  EXPECT_EQ(r.crossings[0].direction, dl::CrossingDirection::kStabilising);
  EXPECT_EQ(r.crossings[1].direction, dl::CrossingDirection::kDestabilising);
  for (const dl::Crossing& c : r.crossings) EXPECT_LT(c.residual, 1e-12);
}

// The rightmost root of a second-order loop by the collocation spectrum, leaving out roots
// within 1e-6 of s = 0 when `skip_zero` (a structural root of the embedding below).
double rightmost(const rc::SecondOrderSystem& s, const rc::Delays& d, const Eigen::VectorXd& k,
                 bool skip_zero) {
  rc::SpectrumSettings st;
  st.sigma = -3;
  st.argument_principle = false;  // only the rightmost root is needed
  const rc::Spectrum sp = rc::delayed_spectrum(s, d, k, st);
  double best = -std::numeric_limits<double>::infinity();
  for (const rc::Root& r : sp.roots) {
    if (skip_zero && std::abs(r.s) < 1e-6) continue;
    best = std::max(best, r.s.real());
  }
  return best;
}

TEST(DelayCrossings, Benchmark2AgreesWithSpectrum) {
  // ẋ1 = x2, ẋ2 = −2x1 + 0.1x2 + x1(t − h) is q̈ − 0.1q̇ + 2q = g q(t − h) with g = 1.
  const dl::ExactReport r = dl::exact_delay_analysis(system2({0, 1, -2, 0.1}, {0, 0, 1, 0}));
  ASSERT_EQ(r.stability_intervals.size(), 1u);
  const double lo = r.stability_intervals[0].lower, hi = *r.stability_intervals[0].upper;
  rc::SecondOrderSystem s{MatrixXd::Ones(1, 1), MatrixXd::Constant(1, 1, -0.1),
                          MatrixXd::Constant(1, 1, 2.0), Eigen::VectorXd::Ones(1)};
  const Eigen::VectorXd k = (Eigen::VectorXd(2) << 0.0, 1.0).finished();
  for (const auto& [h, stable] : {std::pair{0.98 * lo, false}, {1.02 * lo, true},
                                  {0.99 * hi, true}, {1.01 * hi, false}}) {
    const double re = rightmost(s, rc::Delays{0.0, h}, k, false);
    EXPECT_EQ(re < 0, stable) << "h = " << h << ": rightmost real part " << re;
  }
}

TEST(DelayCrossings, Benchmark1AgreesWithSpectrum) {
  // The factor s + 0.9 + e^{−sh} of benchmark 1 times s: q̈ + 0.9q̇ = −q̇(t − h) (f = −1), whose
  // roots are those of the factor and s = 0. The other factor, s + 2 + e^{−sh}, is stable for
  // every delay (1 < 2).
  const dl::ExactReport r = dl::exact_delay_analysis(system2({-2, 0, 0, -0.9}, {-1, 0, -1, -1}));
  const double hm = *r.delay_margin;
  rc::SecondOrderSystem s{MatrixXd::Ones(1, 1), MatrixXd::Constant(1, 1, 0.9), MatrixXd::Zero(1, 1),
                          Eigen::VectorXd::Ones(1)};
  const Eigen::VectorXd k = (Eigen::VectorXd(2) << -1.0, 0.0).finished();
  EXPECT_LT(rightmost(s, rc::Delays{0.99 * hm, 0.0}, k, true), 0);
  EXPECT_GT(rightmost(s, rc::Delays{1.01 * hm, 0.0}, k, true), 0);
  const dl::ExactReport other = dl::exact_delay_analysis(scalar(2.0, 1.0));
  EXPECT_TRUE(other.delay_independent);
}

TEST(DelayCrossings, InvalidInput) {
  dl::LinearDelaySystem s = system2({-2, 0, 0, -0.9}, {-1, 0, -1, -1});
  s.A = MatrixXd::Zero(2, 3);
  EXPECT_THROW((void)dl::exact_delay_analysis(s), dl::InvalidDelaySystem);
  s = system2({-2, 0, 0, -0.9}, {-1, 0, -1, -1});
  s.delays[0].matrix = MatrixXd::Zero(3, 3);
  EXPECT_THROW((void)dl::exact_delay_analysis(s), dl::InvalidDelaySystem);
  s = system2({-2, 0, 0, -0.9}, {-1, 0, -1, -1});
  s.A(0, 1) = std::nan("");
  EXPECT_THROW((void)dl::exact_delay_analysis(s), dl::InvalidDelaySystem);
  s = system2({-2, 0, 0, -0.9}, {-1, 0, -1, -1});
  // A second delay with a zero matrix: the same margin along the ray h = (c, 2c).
  s.delays.push_back({MatrixXd::Zero(2, 2), 2.0});
  const dl::ExactReport zero_term = dl::exact_delay_analysis(s);
  ASSERT_EQ(zero_term.outcome, dl::ExactOutcome::kDecided) << zero_term.note;
  ASSERT_TRUE(zero_term.delay_margin.has_value());
  EXPECT_NEAR(*zero_term.delay_margin, 6.17258, 1e-5);
  // Incommensurate nominal delays (1 and √2): not analysed, and no margin is claimed.
  s.delays[1] = {0.1 * MatrixXd::Identity(2, 2), std::sqrt(2.0)};
  const dl::ExactReport several = dl::exact_delay_analysis(s);
  EXPECT_EQ(several.outcome, dl::ExactOutcome::kIncommensurateDelays);
  EXPECT_FALSE(several.delay_margin.has_value());
  EXPECT_FALSE(several.delay_independent);
  EXPECT_TRUE(several.stability_intervals.empty());
  // Commensurate, but the pencil is over the limit: not analysed either.
  s.delays[1].nominal = 11.0;
  dl::ExactSettings small;
  small.max_pencil_order = 64;
  EXPECT_EQ(dl::exact_delay_analysis(s, small).outcome, dl::ExactOutcome::kPencilTooLarge);
}

TEST(DelayCrossings, ZeroRootAtAllDelays) {
  // det(A + Ad) = 0: s = 0 is a root for every h.
  const dl::ExactReport r = dl::exact_delay_analysis(scalar(1.0, -1.0));
  EXPECT_EQ(r.outcome, dl::ExactOutcome::kZeroRootAtAllDelays);
  EXPECT_FALSE(r.stable_at_zero);
}

}  // namespace
