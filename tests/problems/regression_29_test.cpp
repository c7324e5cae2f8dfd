// Issue 29, item 4 (teleoperation data): the analyses do not need the simulation's initial
// state, overflowing arm data and oversized simulations are refused before any work.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <problems/teleoperation/lmi_data.hpp>
#include <problems/teleoperation/simulation.hpp>
#include <problems/teleoperation/teleoperation_problem.hpp>

namespace {

namespace tp = delaylmi::problems::teleoperation;
using testing::HasSubstr;

constexpr const char* kThreeLinks = R"(
[master]
masses = [1.5, 0.8, 0.4]
lengths = [0.4, 0.3, 0.25]
[slave]
masses = [1.0, 0.5, 0.3]
lengths = [0.4, 0.3, 0.25]
[controller]
alpha_m = 3
alpha_s = 3
K_m = 0.3
K_s = 0.3
saturation = [3, 3, 2]
[delay]
mu = [0.0, 0.5]
convention = "per-channel"
)";

std::string error_of(const std::string& text) {
  try {
    (void)tp::parse_teleoperation(text, "x.toml");
  } catch (const tp::TeleoperationDataError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Regression29Test, ThreeLinksWithoutInitialStateLoadForTheAnalysis) {
  // Before: "simulation.qm0: has 0 entries, expected 3" from the loader.
  const tp::TeleoperationProblem p = tp::parse_teleoperation(kThreeLinks, "three.toml");
  const tp::LmiDataWithBounds d = tp::lmi_data(p);
  EXPECT_GT(d.master.rho1, 0);
  try {
    (void)tp::simulate(p);
    ADD_FAILURE() << "simulate ran without qm0";
  } catch (const tp::TeleoperationDataError& e) {
    EXPECT_THAT(e.what(), HasSubstr("qm0: missing"));
  }
}

TEST(Regression29Test, OverflowingMassIsRejected) {
  std::string text = kThreeLinks;
  text.replace(text.find("1.5"), 3, "1e308");
  EXPECT_THAT(error_of(text), HasSubstr("master.masses"));
}

TEST(Regression29Test, OversizedSimulationIsRefusedByValidate) {
  tp::SimulationSettings s;
  s.qm0 = s.qs0 = s.dqm0 = s.dqs0 = Eigen::VectorXd::Zero(2);
  EXPECT_NO_THROW(s.validate(2));
  s.duration_seconds = 1e9;  // before: std::bad_alloc in simulate()
  try {
    s.validate(2);
    ADD_FAILURE() << "no error";
  } catch (const tp::TeleoperationDataError& e) {
    EXPECT_THAT(e.what(), HasSubstr("duration <="));
  }
  s.duration_seconds = 40;
  s.step_seconds = 1e-12;
  EXPECT_THROW(s.validate(2), tp::TeleoperationDataError);
}
