// The two-link flexible arm of Araújo et al., Appl. Sci. 11 (2021) 9907: the published-vs-
// computed table of docs/receptance.md §7, re-derived here.
#include <algorithm>
#include <complex>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/receptance/assignment.hpp"
#include "analysis/receptance/loop_gain.hpp"
#include "analysis/receptance/robust_design.hpp"
#include "analysis/receptance/spectrum.hpp"
#include "problems/flexarm/flexarm.hpp"

namespace {

using namespace delaylmi::analysis::receptance;
namespace flexarm = delaylmi::problems::flexarm;
using cd = std::complex<double>;

struct Arm {
  flexarm::FlexArmData data = flexarm::builtin_data();
  SecondOrderSystem system = flexarm::model(data);
  Delays delays = flexarm::delays(data);
  Receptance receptance{system};
};

const Arm& arm() {
  static const Arm a;
  return a;
}

Eigen::VectorXd vec(std::vector<double> v) {
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// Every expected root has a computed root within tol, and the counts agree.
void expect_roots(const Spectrum& s, const std::vector<cd>& expected, double tol) {
  ASSERT_TRUE(s.count_verified()) << s.note;
  EXPECT_EQ(s.count(), static_cast<int>(expected.size()));
  for (const cd e : expected) {
    double best = 1e300;
    for (const auto& r : s.roots) best = std::min(best, std::abs(r.s - e));
    EXPECT_LE(best, tol) << "expected root " << e;
  }
}

std::vector<cd> pair(double re, double im) { return {cd(re, im), cd(re, -im)}; }
std::vector<cd> join(std::initializer_list<std::vector<cd>> parts) {
  std::vector<cd> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

Robustness robust_of(const Eigen::VectorXd& k, double ms) {
  const LoopGainGrid grid(arm().receptance, arm().delays, FrequencyGrid{.step = 0.01});
  return robustness(grid, k, ms);
}

// The values of docs/receptance.md §7 carry 3–4 decimals; tolerances are half a unit of the
// last printed digit unless stated otherwise.
TEST(FlexArmPaperTest, OpenLoopPoles) {
  const auto p = open_loop_poles(arm().system);
  ASSERT_EQ(p.size(), 4U);
  const std::vector<cd> expected = join({pair(-1.1971, 7.1146), pair(-1.0377, 38.1980)});
  for (const cd e : expected) {
    EXPECT_TRUE(std::any_of(p.begin(), p.end(), [&](cd q) { return std::abs(q - e) <= 1e-4; }))
        << e;
  }
}

TEST(FlexArmPaperTest, K0OfBothTestCases) {
  const auto a1 = assign(arm().receptance, arm().delays, arm().data.test_case(1).poles);
  const auto a2 = assign(arm().receptance, arm().delays, arm().data.test_case(2).poles);
  const Eigen::Vector4d k1(-0.134626, -0.012877, 0.005940, -0.042218);
  const Eigen::Vector4d k2(-0.088379, 0.011413, -0.001103, -0.009852);
  EXPECT_LE((a1.k0 - k1).cwiseAbs().maxCoeff(), 5e-7);
  EXPECT_LE((a2.k0 - k2).cwiseAbs().maxCoeff(), 5e-7);
  // Against the paper's printed 4 decimals: ±1 unit (g0(1) of TC1 is 0.005940 vs 0.0060).
  EXPECT_LE((a1.k0 - vec(arm().data.test_case(1).k0)).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LE((a2.k0 - vec(arm().data.test_case(2).k0)).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_EQ(a1.V.cols(), 2);
  EXPECT_LE(a1.residual, 1e-12);
}

TEST(FlexArmPaperTest, TestCase1WithK0IsStableButNotRobust) {
  const auto& tc = arm().data.test_case(1);
  const auto a = assign(arm().receptance, arm().delays, tc.poles);
  const Spectrum s = delayed_spectrum(arm().system, arm().delays, a.k0, {.check_nodes = 120});
  expect_roots(s, join({{cd(-1.985, 0)}, pair(-2.468, 36.186), pair(-5.000, 38.177)}), 1e-3);
  ASSERT_TRUE(s.check_difference.has_value());
  EXPECT_LE(*s.check_difference, 1e-9);  // N = 60 and N = 120 agree (docs/receptance.md §4)
  EXPECT_TRUE(s.stable());
  const Robustness r = robust_of(a.k0, tc.ms);
  EXPECT_NEAR(r.ms, 4.70, 5e-3);
  EXPECT_EQ(r.winding, 0);
  EXPECT_FALSE(r.crossings_ok);
  const auto leftmost = std::min_element(
      r.crossings.begin(), r.crossings.end(), [](const Crossing& x, const Crossing& y) {
        return x.re_L < y.re_L;
      });
  EXPECT_NEAR(leftmost->re_L, -0.771, 5e-4);
  EXPECT_NEAR(r.crossing_limit, -0.4286, 5e-5);
  EXPECT_FALSE(r.robust(tc.ms));
}

TEST(FlexArmPaperTest, TestCase1PublishedGain) {
  const auto& tc = arm().data.test_case(1);
  const Eigen::VectorXd k = vec(tc.k);
  const Spectrum s = delayed_spectrum(arm().system, arm().delays, k);
  expect_roots(s, join({pair(-13.648, 11.464), pair(-4.999, 38.204), {cd(-12.819, 0)}}), 1e-3);
  const Robustness r = robust_of(k, tc.ms);
  EXPECT_NEAR(r.ms, 1.7491, 5e-5);
  EXPECT_TRUE(r.crossings_ok);
  EXPECT_EQ(r.winding, 0);
}

TEST(FlexArmPaperTest, TestCase2WithK0IsUnstable) {
  const auto& tc = arm().data.test_case(2);
  const auto a = assign(arm().receptance, arm().delays, tc.poles);
  const Spectrum s = delayed_spectrum(arm().system, arm().delays, a.k0);
  expect_roots(s, join({pair(1.383, 45.873), {cd(-3.516, 0)}, pair(-10, 20)}), 1e-3);
  EXPECT_FALSE(s.stable());
  const Robustness r = robust_of(a.k0, tc.ms);
  EXPECT_EQ(r.winding, 2);  // two roots in the RHP
}

TEST(FlexArmPaperTest, TestCase2PublishedGainCompletedFromAssignment) {
  const auto& tc = arm().data.test_case(2);
  const auto a = assign(arm().receptance, arm().delays, tc.poles);
  // g from G [f; g] = y with the published f (the OCR garbled g).
  const Eigen::Vector2d f(tc.k[0], tc.k[1]);
  const Eigen::MatrixXd& G = a.system.G;
  const Eigen::Vector2d g = G.rightCols(2).lu().solve(a.system.y - G.leftCols(2) * f);
  EXPECT_NEAR(g(0), 0.0056, 5e-5);
  EXPECT_NEAR(g(1), -0.2473, 5e-5);
  Eigen::Vector4d k;
  k << f, g;
  const Spectrum s = delayed_spectrum(arm().system, arm().delays, k);
  expect_roots(s, join({pair(-3.933, 40.488), {cd(-9.323, 0)}, pair(-10, 20)}), 2e-3);
  EXPECT_TRUE(s.stable());
  EXPECT_NEAR(robust_of(k, tc.ms).ms, 1.9991, 5e-4);  // g rounded to 4 decimals
}

TEST(FlexArmPaperTest, DelayNeglectingFullDesignDestabilises) {
  const auto a = assign(arm().receptance, Delays{0, 0}, arm().data.delay_neglecting_poles);
  EXPECT_EQ(a.V.cols(), 0);
  const Eigen::Vector4d expected(-0.1439, -0.0021, -1.7065, 0.2561);
  EXPECT_LE((a.k0 - expected).cwiseAbs().maxCoeff(), 5e-5);
  const Spectrum s = delayed_spectrum(arm().system, arm().delays, a.k0);
  EXPECT_EQ(s.count(), 4);
  EXPECT_TRUE(s.count_verified());
  EXPECT_NEAR(s.roots[0].s.real(), 4.360, 5e-4);
  EXPECT_NEAR(std::abs(s.roots[0].s.imag()), 41.148, 5e-4);
  EXPECT_FALSE(s.stable());
}

// Each optimiser reaches the target Ms with a closed loop that the spectrum (not only Nyquist)
// shows stable. Smaller settings than the paper's keep the sanitizer build fast: a coarser
// optimiser grid (the report grid is that of docs/receptance.md §3) and a smaller GA/NLopt budget.
class FlexArmDesignTest : public testing::TestWithParam<std::tuple<OptimizerKind, int>> {};

TEST_P(FlexArmDesignTest, ReachesTargetMsWithStableSpectrum) {
  const auto [kind, number] = GetParam();
  const auto& tc = arm().data.test_case(number);
  const auto a = assign(arm().receptance, arm().delays, tc.poles);
  DesignSettings s;
  s.target_ms = tc.ms;
  s.seed = 1;
  s.grid = FrequencyGrid{.step = 0.1, .linear_max = 300, .log_max = 1e4, .log_points = 200};
  s.ga.population = 40;
  s.nlopt_global_evaluations = 3000;
  s.ipopt_starts = 4;
  const Design d = design_robust_gain(arm().receptance, arm().delays, a, kind, s);
  EXPECT_TRUE(d.target_met) << to_string(kind) << ": " << d.outcome.message;
  EXPECT_NEAR(d.robustness.ms, tc.ms, 1e-4 * tc.ms);
  EXPECT_TRUE(d.robustness.crossings_ok);
  EXPECT_EQ(d.robustness.winding, 0);
  const Spectrum sp = delayed_spectrum(arm().system, arm().delays, d.k);
  EXPECT_TRUE(sp.stable()) << sp.note;
  // The assigned poles stay put.
  for (const cd p : a.system.poles) {
    EXPECT_LE(
        std::abs(1.0 - (assignment_row(arm().receptance, arm().delays, p) * d.k.cast<cd>())(0)),
        1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(AllOptimizers,
                         FlexArmDesignTest,
                         testing::Combine(testing::Values(OptimizerKind::kGeneticAlgorithm,
                                                          OptimizerKind::kIpopt,
                                                          OptimizerKind::kNlopt),
                                          testing::Values(1, 2)));

// Design mode: Ms ≤ target with the smallest ‖k‖; no paper-mode design may have a smaller gain.
TEST(FlexArmPaperTest, DesignModeGivesTheSmallestGainMeetingTheBound) {
  const auto& tc = arm().data.test_case(1);
  const auto a = assign(arm().receptance, arm().delays, tc.poles);
  DesignSettings s;
  s.target_ms = tc.ms;
  s.grid = FrequencyGrid{.step = 0.1, .linear_max = 300, .log_max = 1e4, .log_points = 200};
  s.ipopt_starts = 4;
  s.objective = DesignObjective::kMinGainNorm;
  const Design d = design_robust_gain(arm().receptance, arm().delays, a, OptimizerKind::kIpopt, s);
  EXPECT_TRUE(d.target_met) << d.outcome.message;
  EXPECT_LE(d.robustness.ms, tc.ms * (1 + 1e-4));
  EXPECT_TRUE(delayed_spectrum(arm().system, arm().delays, d.k).stable());
  s.objective = DesignObjective::kMatchMs;
  s.ga.population = 40;
  const Design paper =
      design_robust_gain(arm().receptance, arm().delays, a, OptimizerKind::kGeneticAlgorithm, s);
  ASSERT_TRUE(paper.target_met);
  EXPECT_LE(d.k.norm(), paper.k.norm() * (1 + 1e-6));
}

TEST(FlexArmPaperTest, GaIsDeterministicForASeed) {
  const auto& tc = arm().data.test_case(1);
  const auto a = assign(arm().receptance, arm().delays, tc.poles);
  DesignSettings s;
  s.target_ms = tc.ms;
  s.grid = FrequencyGrid{.step = 0.2, .linear_max = 300, .log_max = 1e4, .log_points = 100};
  s.ga.population = 20;
  s.ga.generations = 5;
  s.seed = 7;
  const LoopGainGrid grid(arm().receptance, arm().delays, s.grid);
  const RobustDesignProblem problem(grid, a, s);
  const auto ga = make_optimizer(OptimizerKind::kGeneticAlgorithm);
  const auto r1 = ga->minimize(problem);
  const auto r2 = ga->minimize(problem);
  EXPECT_EQ(r1.kr, r2.kr);
  EXPECT_EQ(r1.evaluations, r2.evaluations);
  s.seed = 8;
  const RobustDesignProblem other(grid, a, s);
  EXPECT_NE(ga->minimize(other).kr, r1.kr);
}

}  // namespace
