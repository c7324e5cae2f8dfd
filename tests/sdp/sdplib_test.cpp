// SDPLIB subset, the problems small enough for the sanitizer build of CI. The larger ones
// (control7, gpp500-1, mcp500-1, theta4, maxG11, maxG51, qpG11, thetaG11) are in
// tests/sdp_slow (ctest label "slow", not run by the test command) and in the peer benchmark.
#include "support/sdplib.hpp"

namespace delaylmi {
namespace {

class SdplibTest : public testing::TestWithParam<std::string> {};

TEST_P(SdplibTest, SolvedToKnownOptimumOrCertifiedInfeasible) {
  test::sdplib::check_problem(GetParam());
}

INSTANTIATE_TEST_SUITE_P(
    Subset, SdplibTest,
    testing::Values("arch0", "arch8", "control1", "control2", "control5", "gpp100", "gpp250-1",
                    "hinf1", "hinf4", "hinf12", "hinf15", "infd1", "infd2", "infp1", "infp2",
                    "mcp100", "mcp124-1", "mcp250-1", "qap5", "qap8", "qap10", "ss30", "theta1",
                    "theta2", "theta3", "truss1", "truss2", "truss4", "truss5", "truss8"),
    [](const testing::TestParamInfo<std::string>& param_info) {
      std::string s = param_info.param;
      for (char& c : s) {
        if (c == '-') c = '_';
      }
      return s;
    });

// The NT direction (Settings::direction = kNt) on a cross-section: every family whose
// problems it solves, both infeasible kinds, and a hard one (hinf4: certified only by the
// double-double end game, 12 of its 34 iterations). On the 33 bundled files up
// to qap10's size NT gets the same verdicts as HKM.
class SdplibNtTest : public testing::TestWithParam<std::string> {};

TEST_P(SdplibNtTest, SolvedToKnownOptimumOrCertifiedInfeasible) {
  sdp::Settings nt;
  nt.direction = sdp::Direction::kNt;
  test::sdplib::check_problem(GetParam(), nt);
}

INSTANTIATE_TEST_SUITE_P(Subset, SdplibNtTest,
                         testing::Values("control1", "control2", "hinf4", "infd1", "infp1",
                                         "mcp100", "qap5", "theta1", "truss1", "truss4"));

}  // namespace
}  // namespace delaylmi
