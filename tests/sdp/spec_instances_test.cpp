// Near-degenerate feasibility SDPs of the kind the analysis modules produce, exported by
// independent reference implementations (tests/data/specs/README.md). The status must be right,
// never a false one.
#include <gtest/gtest.h>

#include <filesystem>

#include <sdp/sdpa_io.hpp>
#include <sdp/solver.hpp>

#include "support/certify.hpp"

namespace delaylmi {
namespace {

std::filesystem::path spec_file(const char* name) {
  return std::filesystem::path(DELAYLMI_TEST_DATA_DIR) / "specs" / name;
}

TEST(SpecInstancesTest, DelayLmiWithStrictnessMarginIsFeasible) {
  // 16-vertex LK delay LMI (teleoperation), c = 0: a feasibility problem, optimum 0.
  const sdp::Problem p = sdp::read_sdpa(spec_file("delay_lmi_h1.dat-s"));
  const sdp::Result r = sdp::solve(p);
  ASSERT_EQ(r.status, sdp::Status::kOptimal) << r.info.message;
  const auto c = test::certify::optimality(p, *r.solution);
  EXPECT_LE(c.primal_infeasibility_rel, 1e-8);
  EXPECT_LE(c.dual_infeasibility_rel, 1e-8);
  // The LMI itself, F(x) = Z ⪰ 0, holds at the returned point.
  EXPECT_GE(c.min_eig_Z, 0.0);
  EXPECT_NEAR(sdp::to_sdpa_convention(r).primal_objective, 0.0, 1e-8);
}

TEST(SpecInstancesTest, BesselLegendreAnalysisMargin) {
  // min t, μ = −t; CSDP 0.128264, cvxopt 0.128253 (they agree to about 1e-4 relative).
  const sdp::Problem p = sdp::read_sdpa(spec_file("tc2_analysis_21.dat-s"));
  const sdp::Result r = sdp::solve(p);
  ASSERT_EQ(r.status, sdp::Status::kOptimal) << r.info.message;
  const double mu = -sdp::to_sdpa_convention(r).primal_objective;
  EXPECT_NEAR(mu, 0.12826, 2e-5);
  const auto c = test::certify::optimality(p, *r.solution);
  EXPECT_GE(c.min_eig_Z, 0.0);
}

TEST(SpecInstancesTest, StepBWithMsRowsKeepsIteratingWhileMuFalls) {
  // The first step-B SDP of `delaylmi place place_tc1.toml --ms-constraint` (see
  // tests/data/placement/README.md). Both objectives shrink towards 0 with μ, so the relative
  // gap stays ≈ 1 for ten iterations while the method converges; a stall rule on the gap
  // alone stopped it at iteration 20 with gap 0.97. csdp 6.2: −7.3320e-4 / −7.3375e-4.
  // Whether double alone certifies it depends on the build's last bits (the release build
  // stalls at gap 1.7e-8 and the double-double end game certifies it; the
  // sanitizer build converges in double): optimal either way.
  const sdp::Problem p = sdp::read_sdpa(std::filesystem::path(DELAYLMI_TEST_DATA_DIR) /
                                        "placement" / "stepB_ms_tc1.dat-s");
  const sdp::Result r = sdp::solve(p);
  SCOPED_TRACE(r.info.message);
  ASSERT_EQ(r.status, sdp::Status::kOptimal);
  EXPECT_GT(r.info.iterations, 20);
  EXPECT_LE(r.info.gap_rel, 1e-6);
  EXPECT_LE(r.info.primal_infeasibility, 1e-7);
  EXPECT_LE(r.info.dual_infeasibility, 1e-7);
  EXPECT_NEAR(sdp::to_sdpa_convention(r).primal_objective, -7.332e-4, 1e-6);
  const auto c = test::certify::optimality(p, *r.solution);
  EXPECT_LE(c.gap_rel, 1e-8);
  EXPECT_LE(c.primal_infeasibility_rel, 1e-8);
  EXPECT_LE(c.dual_infeasibility_rel, 1e-8);

  // Without the double-double end game: optimal or the double method's honest stall.
  sdp::Settings plain;
  plain.extended_max_work = 0;
  const sdp::Result d = sdp::solve(p, plain);
  EXPECT_TRUE(d.status == sdp::Status::kOptimal ||
              d.status == sdp::Status::kNumericalProblems);
  EXPECT_EQ(d.info.extended_iterations, 0);
  EXPECT_LE(d.info.gap_rel, 1e-6);
}

}  // namespace
}  // namespace delaylmi
