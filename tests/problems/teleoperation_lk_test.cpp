// The Lyapunov-Krasovskii analysis of the paper's teleoperation case against the reference
// values of docs/teleoperation.md (§3, §6, §8.1). Inertia bounds come from the arm
// models (problems/teleoperation), as in the CLI.
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <analysis/delay/teleoperation_lk.hpp>
#include <problems/teleoperation/lmi_data.hpp>
#include <problems/teleoperation/teleoperation_problem.hpp>

namespace delaylmi {
namespace {

namespace dl = analysis::delay;
namespace tp = problems::teleoperation;
using Eigen::MatrixXd;

const dl::TeleoperationLmiData& paper() {
  static const dl::TeleoperationLmiData d = tp::lmi_data(tp::paper_teleoperation()).data;
  return d;
}

dl::LkOptions options(dl::Lemma lemma = dl::Lemma::kImproved, double eps = 0) {
  dl::LkOptions o;
  o.lemma = lemma;
  o.strictness.epsilon = eps;
  return o;
}

dl::MaxDelayResult bound(const dl::LkOptions& o, double tol = 1e-4) {
  dl::BisectionSettings b;
  b.tolerance = tol;
  return dl::max_delay(paper(), o, b);
}

// Every LMI of a feasible verdict holds at the returned point, recomputed by the LMI layer.
void expect_certificate(const dl::DelayTest& t) {
  ASSERT_TRUE(t.feasible) << t.message;
  ASSERT_TRUE(t.verified_margin.has_value());
  EXPECT_GT(*t.verified_margin, 0.0);
  ASSERT_FALSE(t.checks.empty());
  for (const auto& c : t.checks) EXPECT_TRUE(c.satisfied) << c.name << " λmin " << c.min_eigenvalue;
}

TEST(TeleoperationLkTest, ProblemSizeIsTheDocumented) {
  const dl::DelayTest t = dl::test_delay(paper(), 1.0, options());
  EXPECT_EQ(t.scalar_variables, 83 + 1);  // docs/teleoperation.md §2 (+ the margin t)
  EXPECT_EQ(t.blocks, "18×16, 8×2, 7×4, 4×2, 2×5, 1 LP rows");
  // The baseline has one Y (47 + 1 scalars); its α = 0 and α = 1 LMIs coincide (Φ(0) = Φ(1)),
  // so the compiler keeps 8 of the 16.
  const dl::DelayTest b = dl::test_delay(paper(), 1.0, options(dl::Lemma::kClassical));
  EXPECT_EQ(b.scalar_variables, 47 + 1);
  EXPECT_EQ(b.blocks, "18×8, 8×1, 7×4, 2×5, 1 LP rows");
}

TEST(TeleoperationLkTest, MarginAtOneSecondMatchesTheReference) {
  // §8.1: t* = 2.256e-6 at d2 = 1.0 (two independent solvers agree to 8e-4); we hold 2e-3.
  const dl::DelayTest t = dl::test_delay(paper(), 1.0, options());
  expect_certificate(t);
  EXPECT_NEAR(*t.verified_margin, 2.256e-6, 2e-3 * 2.256e-6);
  EXPECT_NEAR(*t.margin, *t.verified_margin, 1e-3 * *t.verified_margin);
  // At 1.3997 s: csdp 9.9877e-7, cvxopt 9.9847e-7.
  const dl::DelayTest u = dl::test_delay(paper(), 1.3997, options());
  expect_certificate(u);
  EXPECT_NEAR(*u.verified_margin, 9.986e-7, 2e-3 * 9.986e-7);
}

TEST(TeleoperationLkTest, MaxDelayTotalConventionIsFourSecondsForBothLemmas) {
  const dl::MaxDelayResult a = bound(options(dl::Lemma::kImproved));
  ASSERT_TRUE(a.found) << a.message;
  EXPECT_NEAR(a.max_delay, 4.00, 0.004);  // §8.1: 3.997-4.000 (cvxopt 4.0003, csdp 3.9971)
  expect_certificate(a.at_bound);
  EXPECT_FALSE(a.above_bound.feasible);
  EXPECT_LE(a.infeasible_above - a.max_delay, 1e-4);
  const dl::MaxDelayResult b = bound(options(dl::Lemma::kClassical));
  ASSERT_TRUE(b.found) << b.message;
  EXPECT_NEAR(b.max_delay, 4.00, 0.004);
  EXPECT_NEAR(a.max_delay, b.max_delay, 0.004);  // the lemma cannot matter here (§6.1)
}

TEST(TeleoperationLkTest, PerChannelConventionHalvesTheBound) {
  dl::LkOptions o = options();
  o.convention = dl::DelayConvention::kPerChannel;
  const dl::MaxDelayResult r = bound(o, 1e-3);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_NEAR(r.max_delay, 1.998, 0.004);  // §8.1: 1.9981
}

TEST(TeleoperationLkTest, PaperModeGivesTheBaselinesPublishedBoundForBothLemmas) {
  // §6.2, §8.1: ε = 1e-6 puts the boundary at 1.3990 ± 0.0010 s for either lemma.
  for (const dl::Lemma lemma : {dl::Lemma::kImproved, dl::Lemma::kClassical}) {
    SCOPED_TRACE(dl::to_string(lemma));
    const dl::MaxDelayResult r = bound(options(lemma, 1e-6));
    ASSERT_TRUE(r.found) << r.message;
    EXPECT_NEAR(r.max_delay, 1.3990, 0.0010);
    EXPECT_GE(*r.at_bound.verified_margin, 1e-6);
  }
}

TEST(TeleoperationLkTest, EpsilonSensitivityTable) {
  const std::vector<std::pair<double, double>> table = {{1e-5, 0.5120},
                                                        {9e-7, 1.4579},
                                                        {8.8e-7, 1.4708},
                                                        {1e-7, 2.8956},
                                                        {1e-8, 3.8109},
                                                        {1e-9, 3.9830}};
  for (const auto& [eps, expected] : table) {
    SCOPED_TRACE(testing::Message() << "epsilon " << eps);
    const dl::MaxDelayResult r = bound(options(dl::Lemma::kImproved, eps), 1e-3);
    ASSERT_TRUE(r.found) << r.message;
    EXPECT_NEAR(r.max_delay, expected, 0.005);  // the tolerance
  }
}

TEST(TeleoperationLkTest, WithoutLmi9TheBoundIsTwentySeconds) {
  dl::LkOptions o = options();
  o.include_lmi9 = false;
  const dl::MaxDelayResult r = bound(o, 1e-2);
  ASSERT_TRUE(r.found) << r.message;
  // §8.1: 19.99 (19.9929 with a bisection tolerance of 1e-3). Near it the margin t* is ≈ 1e-10,
  // below the dual residual's rounding floor at these y (≈ 6e-10): whether the returned point
  // verifies is decided by rounding. Measured (`test_delay` one by one): t* ≈ 2.5e-10 at
  // 19.86 s yet not verified, verified at 19.88–19.98 s, 19.92 s verified or not depending on
  // the iterate the solver's stall rules keep; 20.16 s is infeasible by 4.7e-4. So only the
  // bracket is a test; the bisection has reported 19.98 and 19.895.
  EXPECT_GE(r.max_delay, 19.85);
  EXPECT_LE(r.max_delay, 20.01);
}

TEST(TeleoperationLkTest, DeltaMaxAtThePublishedDelay) {
  // §8.1: δmax(1.3997) = 1.749483 for both lemmas at ε = 0 (cvxopt, repeatable to 1e-5).
  for (const dl::Lemma lemma : {dl::Lemma::kImproved, dl::Lemma::kClassical}) {
    SCOPED_TRACE(dl::to_string(lemma));
    const dl::DoaResult r = dl::domain_of_attraction(paper(), 1.3997, options(lemma));
    ASSERT_TRUE(r.certified) << r.message;
    EXPECT_NEAR(r.delta_max, 1.7495, 1e-4);
    double sum = 0;
    for (const double c : r.contributions) sum += c;
    EXPECT_NEAR(sum, r.omega_bar, 1e-9 * (1 + r.omega_bar));
  }
  // The consistent Γδ with ϱ•2 gives a smaller estimate.
  dl::LkOptions o = options();
  o.include_rho2 = true;
  const dl::DoaResult c = dl::domain_of_attraction(paper(), 1.3997, o);
  ASSERT_TRUE(c.certified) << c.message;
  EXPECT_NEAR(c.delta_max, 1.0 / std::sqrt(c.omega_bar + paper().rho_m2 + paper().rho_s2), 1e-12);
  EXPECT_LT(c.delta_max, 1.0);
}

TEST(TeleoperationLkTest, ThreeJointArmBuildsAndSolves) {
  dl::TeleoperationLmiData d;
  const MatrixXd I = MatrixXd::Identity(3, 3);
  d.alpha_m = d.alpha_s = 3 * I;
  d.K_m = d.K_s = 0.3 * I;
  d.saturation = Eigen::Vector3d(3, 3, 3);
  d.rho_m1 = 0.02;  // a smaller bound, as for a longer arm
  d.rho_s1 = 0.015;
  d.mu1 = 0.01;
  d.mu2 = 0.99;
  const dl::DelayTest t = dl::test_delay(d, 0.5, options());
  EXPECT_EQ(t.blocks.rfind("27×32", 0), 0u) << t.blocks;  // 2^3 vertices × 2 rates × 2 α
  expect_certificate(t);
}

TEST(TeleoperationLkTest, BadDataIsRejectedNamingTheField) {
  dl::TeleoperationLmiData d = paper();
  d.mu1 = 0.5;
  d.mu2 = 0.1;
  EXPECT_THAT([&] { (void)dl::test_delay(d, 1.0, options()); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("mu")));
  d = paper();
  d.K_m(0, 1) = 0.1;
  EXPECT_THAT([&] { (void)dl::test_delay(d, 1.0, options()); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("K_m")));
  d = paper();
  d.rho_s1 = -1;
  EXPECT_THAT([&] { (void)dl::test_delay(d, 1.0, options()); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("rho_s1")));
  EXPECT_THROW((void)dl::test_delay(paper(), -1.0, options()), std::invalid_argument);
  EXPECT_THROW((void)dl::test_delay(paper(), std::nan(""), options()), std::invalid_argument);
}

}  // namespace
}  // namespace delaylmi

namespace delaylmi {
namespace {

// The proved verdict: clearly inside the bound every strict LMI is proved positive definite for
// the exact matrices at the returned point, with a proved margin no larger than the verified one;
// just above the bound nothing is proved; the bound found on the proved verdict is the one found
// on the numerical verdict (to the bisection tolerance) and its certificate is proved.
TEST(TeleoperationProofTest, CertificatesAreProvedInsideAndAtTheBound) {
  const dl::DelayTest inside = dl::test_delay(paper(), 2.0, options());
  ASSERT_TRUE(inside.proved_feasible) << inside.message;
  ASSERT_TRUE(inside.proved_margin.has_value());
  EXPECT_GT(*inside.proved_margin, 0.0);
  EXPECT_LE(*inside.proved_margin, *inside.verified_margin * (1 + 1e-12));
  const dl::DelayTest above = dl::test_delay(paper(), 4.1, options());
  EXPECT_FALSE(above.proved_feasible);
  EXPECT_FALSE(above.feasible);

  const dl::MaxDelayResult proved = bound(options());
  ASSERT_TRUE(proved.found) << proved.message;
  EXPECT_TRUE(proved.at_bound.proved_feasible);
  ASSERT_TRUE(proved.max_delay_proved.has_value());
  EXPECT_EQ(*proved.max_delay_proved, proved.max_delay);
  dl::LkOptions numeric = options();
  numeric.decide_on = dl::Evidence::kNumeric;
  const dl::MaxDelayResult checked = bound(numeric);
  EXPECT_NEAR(checked.max_delay, proved.max_delay, 2e-4);
}

// δmax from a proved point: a rigorous lower bound a hair below the computed δmax.
TEST(TeleoperationProofTest, DeltaMaxHasAProvedLowerBound) {
  const dl::DoaResult r = dl::domain_of_attraction(paper(), 1.3997, options());
  ASSERT_TRUE(r.proved) << r.message;
  ASSERT_TRUE(r.delta_max_proved.has_value());
  EXPECT_LE(*r.delta_max_proved, r.delta_max);
  EXPECT_GT(*r.delta_max_proved, r.delta_max * (1 - 1e-12));
}

}  // namespace
}  // namespace delaylmi
