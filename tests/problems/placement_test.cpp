// The analysis LMI of docs/lmi-placement.md (§2–§3.7) on the two-link flexible arm
// (problems/flexarm: M, C, K, B, τf = 0.04 s, τg = 0.05 s and the published gains of test cases
// 1 and 2, Araújo et al., Appl. Sci. 11 (2021) 9907). Reference figures: docs/lmi-placement.md §3.6
// and §6.1 (cvxopt; CSDP agrees to about 1e-4 relative). § below are that page's.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <tuple>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "support/flexarm_placement.hpp"
#include "analysis/placement/bessel_legendre_analysis.hpp"
#include "analysis/placement/synthesis.hpp"
#include "analysis/receptance/assignment.hpp"
#include "analysis/receptance/loop_gain.hpp"
#include "analysis/receptance/spectrum.hpp"
#include "problems/flexarm/flexarm.hpp"
#include "sdp/sdpa_io.hpp"
#include "sdp/solver.hpp"

namespace delaylmi {
namespace {

namespace pl = analysis::placement;
using Eigen::VectorXd;

const pl::ScaledModel& arm() { return test::flexarm_model(); }
VectorXd gain(int test_case) { return test::flexarm_gain(test_case); }

pl::AnalysisReport run(int test_case, int n1, int n2, double alpha = 0) {
  pl::AnalysisOptions o;
  o.orders = {n1, n2};
  o.alpha = alpha;
  return pl::analyse(arm(), gain(test_case), o);
}

TEST(PlacementTest, ScaledModelMatchesReference) {
  // §2: T = max(τf, τg) = 0.05 s, hf = 0.8, hg = 1, T²ω₂² = 3.65 (reference value, 3 digits).
  const auto& m = arm();
  EXPECT_DOUBLE_EQ(m.T, 0.05);
  EXPECT_NEAR(m.hf, 0.8, 1e-15);
  EXPECT_NEAR(m.hg, 1.0, 1e-15);
  EXPECT_NEAR(m.T * m.T * m.omega(1) * m.omega(1), 3.65, 5e-3);
}

// §6.1, μ at α = 0 (3 significant digits, 4 for TC1/TC2 at (2,1)); tolerance
// 2e-4 absolute covers the printed rounding and the 1e-4 relative cvxopt/CSDP spread.
constexpr double kMarginTolerance = 2e-4;

struct Row {
  int test_case;
  int n1, n2;
  double mu;
  bool certified;
};

TEST(PlacementTest, MarginsOfTheReferenceTable) {
  const Row rows[] = {
      {0, 0, 0, 1.90e-2, true},
      {0, 1, 1, 3.52e-2, true},
      {0, 2, 1, 4.68e-2, true},
      {1, 0, 0, -8.5e-2, false},
      {1, 1, 1, 6.80e-2, true},
      {1, 2, 1, 1.022e-1, true},
      {2, 0, 0, -3.2e-2, false},
      {2, 1, 1, 9.28e-2, true},
      {2, 2, 1, 1.283e-1, true},
  };
  for (const Row& row : rows) {
    SCOPED_TRACE(testing::Message()
                 << "test case " << row.test_case << " order (" << row.n1 << "," << row.n2 << ")");
    const pl::AnalysisReport r = run(row.test_case, row.n1, row.n2);
    ASSERT_EQ(r.status, lmi::Status::kOptimal) << r.message;
    ASSERT_TRUE(r.margin.has_value());
    EXPECT_NEAR(*r.margin, row.mu, kMarginTolerance);
    // The certificate (§3.5) is rebuilt from P, S_j, R_j: it agrees with the sign of μ.
    EXPECT_EQ(r.certified(), row.certified);
    if (row.certified) {
      EXPECT_LE(r.certificate.max_eig_phi, -0.9 * *r.margin);
      EXPECT_GE(r.certificate.min_eig_ppos, 0.9 * *r.margin);
    } else {
      EXPECT_GT(r.certificate.max_eig_phi, 0.0);  // Jensen fails on TC1 and TC2 (§6.1)
    }
  }
}

TEST(PlacementTest, SizesOfTheReferenceTable) {
  // §3.6: LMI blocks [20, 12, 4×4] at (1,1) and [24, 16, 4×4] at (2,1).
  const pl::AnalysisReport r11 = run(2, 1, 1);
  EXPECT_EQ(r11.segments, 2);
  EXPECT_EQ(r11.xi_dim, 20);
  EXPECT_EQ(r11.ppos_dim, 12);
  const pl::AnalysisReport r21 = run(2, 2, 1);
  EXPECT_EQ(r21.xi_dim, 24);
  EXPECT_EQ(r21.ppos_dim, 16);
  EXPECT_EQ(r21.S.size(), 2U);
  EXPECT_EQ(r21.R.size(), 2U);
}

TEST(PlacementTest, DecayRatesOfTheReferenceTable) {
  // §6.1 "certified α" at (2,1): k = 0 1.037, TC1 4.737, TC2 3.835 (bisection to 0.01 1/s; the
  // tolerance 0.02 is that step plus the rounding of the table). True: 1.038, 4.999, 3.933.
  const std::pair<int, double> rows[] = {{0, 1.037}, {1, 4.737}, {2, 3.835}};
  for (const auto& [tc, alpha] : rows) {
    SCOPED_TRACE(testing::Message() << "test case " << tc);
    const pl::DecayRateReport d = pl::max_certified_decay_rate(arm(), gain(tc));
    ASSERT_TRUE(d.alpha.has_value());
    ASSERT_TRUE(d.upper.has_value());
    EXPECT_NEAR(*d.alpha, alpha, 0.02);
    EXPECT_LE(*d.upper - *d.alpha, 0.01);
    EXPECT_TRUE(d.at_alpha.certified());
    EXPECT_DOUBLE_EQ(d.at_alpha.alpha, *d.alpha);
  }
}

TEST(PlacementTest, ExportedTc2AnalysisMatchesReferenceInstance) {
  // tests/data/specs/tc2_analysis_21.dat-s is the reference TC2 / (2,1) instance (§3.6): the same
  // SDP, so the optimum of our export equals the file's (compared as values, not files).
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() /
      ("delaylmi_placement_tc2_analysis_21_" + std::to_string(::getpid()) + ".dat-s");
  pl::AnalysisOptions o;
  o.solve.export_path = out;
  const pl::AnalysisReport r = pl::analyse(arm(), gain(2), o);
  ASSERT_TRUE(r.margin.has_value());
  const sdp::Problem mine = sdp::read_sdpa(out);
  std::filesystem::remove(out);
  const sdp::Problem spec = sdp::read_sdpa(std::filesystem::path(DELAYLMI_TEST_DATA_DIR) / "specs" /
                                           "tc2_analysis_21.dat-s");
  // Structure: 177 scalars, LMI blocks [24, 16, 4, 4, 4, 4] and the linear rows (§3.4, §3.6).
  EXPECT_EQ(mine.num_constraints(), spec.num_constraints());
  const auto shape = [](const sdp::Problem& q) {
    std::vector<Eigen::Index> sym;
    Eigen::Index diag = 0;
    for (const auto& blk : q.blocks) {
      if (blk.kind == sdp::BlockKind::kDiagonal) {
        diag += blk.size;
      } else {
        sym.push_back(blk.size);
      }
    }
    std::sort(sym.begin(), sym.end());
    return std::make_pair(sym, diag);
  };
  EXPECT_EQ(shape(mine), shape(spec));
  const sdp::Result a = sdp::solve(mine);
  const sdp::Result b = sdp::solve(spec);
  ASSERT_EQ(a.status, sdp::Status::kOptimal) << a.info.message;
  ASSERT_EQ(b.status, sdp::Status::kOptimal) << b.info.message;
  const double mu_mine = -sdp::to_sdpa_convention(a).primal_objective;
  const double mu_spec = -sdp::to_sdpa_convention(b).primal_objective;
  EXPECT_NEAR(mu_mine, mu_spec, 1e-6);  // both at the solver's 1e-8 gap
  EXPECT_NEAR(*r.margin, mu_spec, 1e-6);
  EXPECT_NEAR(mu_spec, 0.12826, 2e-5);  // CSDP 0.128264, cvxopt 0.128253
}

TEST(PlacementTest, DelayScaleIntervalsOfTheReferenceTable) {
  // §6.1 at (2,1), bisection to 2e-3: TC1 [0.1591, 1.9440] (true (0.1574, 1.9965)); TC2
  // [≤0.05, 1.6221] (true (0, 1.6234)). Tolerance 5e-3: the bisection step plus the
  // solver-dependent edge of the certificate. The certified interval must lie inside the true
  // one (the certificate is sufficient).
  const auto data = problems::flexarm::builtin_data();
  const auto plant = problems::flexarm::model(data);
  const auto delays = problems::flexarm::delays(data);
  const pl::DelayScaleReport tc1 = pl::certified_delay_scale(plant, delays, gain(1));
  ASSERT_TRUE(tc1.certified_at_one);
  ASSERT_TRUE(tc1.lower && tc1.upper && tc1.lower_fail && tc1.upper_fail);
  EXPECT_NEAR(*tc1.lower, 0.1591, 5e-3);
  EXPECT_NEAR(*tc1.upper, 1.9440, 5e-3);
  EXPECT_GT(*tc1.lower, 0.1574);
  EXPECT_LT(*tc1.upper, 1.9965);
  EXPECT_LE(*tc1.lower - *tc1.lower_fail, 2e-3);
  const pl::DelayScaleReport tc2 = pl::certified_delay_scale(plant, delays, gain(2));
  ASSERT_TRUE(tc2.certified_at_one);
  ASSERT_TRUE(tc2.lower && tc2.upper && tc2.upper_fail);
  EXPECT_LE(*tc2.lower, 0.05);
  EXPECT_NEAR(*tc2.upper, 1.6221, 5e-3);
  EXPECT_LT(*tc2.upper, 1.6234);
}

analysis::receptance::Assignment assignment(int test_case) {
  const auto data = problems::flexarm::builtin_data();
  const analysis::receptance::Receptance rec(problems::flexarm::model(data));
  return analysis::receptance::assign(rec, problems::flexarm::delays(data),
                                      data.test_case(test_case).poles);
}

TEST(PlacementSynthesisTest, FinslerFormAgreesWithDirectFormForFixedGain) {
  // §4.1: for fixed k, Finsler's lemma is lossless in feasibility (the margins differ: t acts on
  // the larger ξ_d). Both forms certify k = 0 and TC2 at (1,1); both fail on TC1 with Jensen
  // (the structural obstruction of §1).
  const std::tuple<int, int, int, bool> rows[] = {
      {0, 1, 1, true}, {2, 1, 1, true}, {1, 0, 0, false}};
  for (const auto& [tc, n1, n2, certified] : rows) {
    SCOPED_TRACE(testing::Message() << "test case " << tc << " (" << n1 << "," << n2 << ")");
    pl::AnalysisOptions o;
    o.orders = {n1, n2};
    const pl::AnalysisReport direct = pl::analyse(arm(), gain(tc), o);
    const pl::FinslerReport fin = pl::finsler_analyse(arm(), gain(tc), o);
    ASSERT_TRUE(direct.margin && fin.analysis.margin);
    EXPECT_EQ(direct.certified(), certified);
    EXPECT_EQ(fin.analysis.certified(), certified);
    EXPECT_EQ(*fin.analysis.margin > 0, certified);
    EXPECT_EQ(fin.analysis.xi_dim, direct.xi_dim + 4);  // dim_d = dim + n (§4.1)
    EXPECT_EQ(fin.Y.rows(), direct.xi_dim + 4);
    EXPECT_EQ(fin.Y.cols(), 4);
  }
}

TEST(PlacementSynthesisTest, TestCase2FromUnstableK0) {
  // §6: TC2 (assign −10 ± 20j), k0 unstable (1.383 ± 45.873j); (1,1) synthesis reaches a
  // certified α = 3.942 (spectrum −3.949). Tolerance: the method is local and our SDP solver is
  // not cvxopt, so 0.1 1/s on α; the assigned pair must stay to 1e-12.
  const auto a = assignment(2);
  pl::SynthesisOptions o;
  o.orders = pl::LegendreOrders{1, 1};
  o.sharpen_orders.reset();
  const pl::SynthesisReport r = pl::synthesise(arm(), a.k0, a.V, o);
  std::cout << "TC2: alpha " << r.alpha << " start " << r.start_alpha.value_or(-99) << " iterations "
            << r.iterations << " sdps " << r.sdps << " seconds " << r.seconds << " stop "
            << pl::to_string(r.stop_reason) << " k " << r.k.transpose() << "\n";
  ASSERT_TRUE(r.certified);
  ASSERT_TRUE(r.start_alpha.has_value());
  EXPECT_NEAR(*r.start_alpha, -1.438, 0.02);
  EXPECT_GE(r.alpha, 3.942 - 0.1);  // the spectrum check below bounds it from above
  EXPECT_LE((a.system.G * r.k - a.system.y).norm(), 1e-12);
  const auto data = problems::flexarm::builtin_data();
  const auto spec = analysis::receptance::delayed_spectrum(problems::flexarm::model(data),
                                                            problems::flexarm::delays(data), r.k);
  ASSERT_TRUE(spec.count_verified()) << spec.note;
  EXPECT_LT(spec.abscissa(), -r.alpha);  // the certificate is a lower bound on the decay rate
}

TEST(PlacementSynthesisTest, TestCase1AtTheRecommendedOrder) {
  // §6: TC1 (assign −5 ± 38.177j), k0 stable (abscissa −1.985); the rule of §4.3 picks (2,1)
  // because (1,1) certifies only α*(k0) = 0.80. Reference: certified α 4.621 at (2,1); every
  // unassigned root left of the assigned pair (α cannot exceed 5). Tolerance 0.15 1/s below.
  const auto a = assignment(1);
  pl::SynthesisOptions o;
  o.sharpen_orders.reset();
  const pl::SynthesisReport r = pl::synthesise(arm(), a.k0, a.V, o);
  std::cout << "TC1: alpha " << r.alpha << " start " << r.start_alpha.value_or(-99) << " iterations "
            << r.iterations << " sdps " << r.sdps << " seconds " << r.seconds << " stop "
            << pl::to_string(r.stop_reason) << " rule " << r.orders_rule << " k " << r.k.transpose() << "\n";
  ASSERT_TRUE(r.certified);
  EXPECT_EQ(r.orders.n1, 2);
  EXPECT_EQ(r.orders.n2, 1);
  // Lower side only: above the reference value is allowed (the spectrum bounds α from above).
  EXPECT_GE(r.alpha, 4.621 - 0.15);
  EXPECT_LT(r.alpha, 5.0);
  EXPECT_LE((a.system.G * r.k - a.system.y).norm(), 1e-12);
  const auto data = problems::flexarm::builtin_data();
  const auto spec = analysis::receptance::delayed_spectrum(problems::flexarm::model(data),
                                                            problems::flexarm::delays(data), r.k);
  ASSERT_TRUE(spec.count_verified()) << spec.note;
  EXPECT_LT(spec.abscissa(), -r.alpha);
}

TEST(PlacementSynthesisTest, BadInputIsRejectedWithTheReason) {
  const auto a = assignment(2);
  const auto expect_error = [&](const Eigen::VectorXd& k0, const Eigen::MatrixXd& V,
                                const pl::SynthesisOptions& o, const std::string& needle) {
    try {
      (void)pl::synthesise(arm(), k0, V, o);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const pl::SynthesisOptions ok;
  expect_error(a.k0, Eigen::MatrixXd::Zero(3, 2), ok, "V is 3");
  Eigen::MatrixXd Vnan = a.V;
  Vnan(0, 0) = std::nan("");
  expect_error(a.k0, Vnan, ok, "NaN");
  Eigen::VectorXd k0nan = a.k0;
  k0nan(1) = std::numeric_limits<double>::infinity();
  expect_error(k0nan, a.V, ok, "k(1)");
  pl::SynthesisOptions bad = ok;
  bad.tol_alpha = 0;
  expect_error(a.k0, a.V, bad, "tol_alpha");
  bad = ok;
  bad.ms = pl::MsConstraint{.target = 0.5, .rows = Eigen::MatrixXcd::Zero(3, 4)};
  expect_error(a.k0, a.V, bad, "Ms target");
  bad.ms->target = 2;
  bad.ms->rows = Eigen::MatrixXcd::Zero(3, 3);
  expect_error(a.k0, a.V, bad, "Ms rows");
}

// TC1 at (2,1) without sharpening, with Ms ≤ 1.75 on the default grid (k0: Ms 4.70).
struct Tc1Ms {
  problems::flexarm::FlexArmData data = problems::flexarm::builtin_data();
  analysis::receptance::Receptance rec{problems::flexarm::model(data)};
  analysis::receptance::Delays delays = problems::flexarm::delays(data);
  analysis::receptance::Assignment a = assignment(1);
  analysis::receptance::LoopGainGrid grid{rec, delays, analysis::receptance::FrequencyGrid{}};
  pl::SynthesisOptions options(int max_iterations) const {
    pl::SynthesisOptions o;
    o.orders = pl::LegendreOrders{2, 1};
    o.sharpen_orders.reset();
    o.max_iterations = max_iterations;
    o.ms = pl::MsConstraint{.target = 1.75, .rows = grid.rows()};
    return o;
  }
};

TEST(PlacementSynthesisTest, MsConstraintNeverLetsTheDistanceFallBelowTheTarget) {
  // With the Ms rows on, every accepted iterate keeps min|1 + L| on the grid ≥ min(1/Ms,
  // previous) (the acceptance rule of synthesis.hpp), and the certificate still holds. TC1's
  // k0 has Ms 4.70 > 1.75, so the rule is "never worse than the current distance"; α still
  // rises (measured: 1.96 → 4.74 in 11 iterations).
  const Tc1Ms t;
  const auto& a = t.a;
  const auto& grid = t.grid;
  pl::SynthesisOptions o = t.options(4);
  o.ms->phase_iterations = 0;  // the rows only (the Ms phase has its own test)
  const pl::SynthesisReport r = pl::synthesise(arm(), a.k0, a.V, o);
  ASSERT_TRUE(r.certified);
  ASSERT_FALSE(r.history.empty());
  EXPECT_FALSE(r.ms_phase_alpha.has_value());
  double previous = grid.one_plus_L(a.k0).cwiseAbs().minCoeff();
  for (const auto& h : r.history) {
    ASSERT_TRUE(h.min_distance.has_value());
    EXPECT_GE(*h.min_distance, std::min(1 / 1.75, previous) - 2e-6) << "iteration " << h.iteration;
    EXPECT_NEAR(*h.min_distance, grid.one_plus_L(a.gain(h.kr)).cwiseAbs().minCoeff(), 1e-12);
    previous = *h.min_distance;
  }
  EXPECT_GT(r.alpha, *r.start_alpha);
}

TEST(PlacementSynthesisTest, MsPhaseMeetsTheTargetOnTestCase1) {
  // TC1 with Ms ≤ 1.75 (k0: Ms 4.70): the α search keeps the distance to −1 but cannot raise
  // it; the Ms phase (synthesis.hpp) lowers α by 5 %, maximises the linearised distance in a
  // trust region, then raises α again. Measured (full run, `delaylmi place place_tc1.toml
  // --ms-constraint`): one phase iteration, Ms 1.7353, certified α 4.7489 at (2,1) — the
  // paper's robust gain: Ms 1.749, certified α 4.734. Here with a shorter α search.
  const Tc1Ms t;
  const auto& a = t.a;
  const auto& grid = t.grid;
  const pl::SynthesisReport r = pl::synthesise(arm(), a.k0, a.V, t.options(8));
  std::cout << "TC1 Ms phase: alpha " << r.alpha << " alpha_fix " << r.ms_phase_alpha.value_or(-99)
            << " stop " << (r.ms_phase_stop ? pl::to_string(*r.ms_phase_stop) : "not run")
            << " iterations " << r.iterations << " sdps " << r.sdps
            << " seconds " << r.seconds << "\n";
  ASSERT_TRUE(r.certified);
  ASSERT_TRUE(r.ms_phase_alpha.has_value());
  EXPECT_EQ(r.ms_phase_stop, pl::MsPhaseStop::kTargetMet);
  const double distance = grid.one_plus_L(r.k).cwiseAbs().minCoeff();
  EXPECT_GE(distance, 1 / 1.75);
  EXPECT_GE(r.alpha, *r.ms_phase_alpha);
  EXPECT_GE(r.alpha, 4.0);
  EXPECT_LE((a.system.G * r.k - a.system.y).norm(), 1e-12);
  // Every phase iteration ran at α_fix and only ever increased the distance.
  double previous = 0;
  for (const auto& h : r.history) {
    if (!h.ms_phase) continue;
    EXPECT_EQ(h.alpha, *r.ms_phase_alpha);
    ASSERT_TRUE(h.min_distance.has_value());
    EXPECT_GE(*h.min_distance, previous);
    previous = *h.min_distance;
  }
  const auto spec = analysis::receptance::delayed_spectrum(problems::flexarm::model(t.data),
                                                            t.delays, r.k);
  ASSERT_TRUE(spec.count_verified()) << spec.note;
  EXPECT_LT(spec.abscissa(), -r.alpha);
}

}  // namespace
}  // namespace delaylmi
