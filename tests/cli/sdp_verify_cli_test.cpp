// `delaylmi sdp solve --verify`: the rigorous bounds in the JSON (docs/sdp-solver.md §8).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

nlohmann::json solve_verified(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / "delaylmi_sdp_verify_cli";
  fs::create_directories(dir);
  const fs::path out = dir / (name + ".json");
  const std::string cmd = std::string(DELAYLMI_CLI_PATH) + " sdp solve " +
                          (fs::path(DELAYLMI_TEST_DATA_DIR) / "sdplib" / name).string() +
                          " --quiet --verify --json " + out.string() + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << cmd;
  std::ifstream in(out);
  return nlohmann::json::parse(in);
}

TEST(SdpVerifyCliTest, BothBoundsBracketTheOptimumOfTheta1) {
  const auto j = solve_verified("theta1.dat-s");
  for (const char* key : {"rigorous_lower", "rigorous_upper", "rigorous_lower_status",
                          "rigorous_upper_status", "rigorous_lower_reason",
                          "rigorous_upper_reason", "infeasibility_proof", "verify_seconds"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  ASSERT_TRUE(j["rigorous_lower"].is_number());
  ASSERT_TRUE(j["rigorous_upper"].is_number());
  const double lo = j["rigorous_lower"].get<double>();
  const double hi = j["rigorous_upper"].get<double>();
  EXPECT_LE(lo, 23.0);  // theta1's optimum is 23 (SDPA convention)
  EXPECT_GE(hi, 23.0);
  EXPECT_LE(hi - lo, 23.0 * 1e-6);
  EXPECT_EQ(j["rigorous_lower_status"], "finite");
  EXPECT_EQ(j["infeasibility_proof"], "not_claimed");
  EXPECT_GE(j["verify_seconds"].get<double>(), 0.0);
}

TEST(SdpVerifyCliTest, AnInfiniteSideIsNullWithItsReason) {
  // qap5 has no interior on the equality (SDPA-D) side: rigorous_lower is null.
  const auto j = solve_verified("qap5.dat-s");
  EXPECT_TRUE(j["rigorous_lower"].is_null());
  EXPECT_EQ(j["rigorous_lower_status"], "no_interior_equality_form");
  ASSERT_TRUE(j["rigorous_upper"].is_number());
  EXPECT_GE(j["rigorous_upper"].get<double>(), -436.0 - 1e-3);
}

TEST(SdpVerifyCliTest, InfeasibleProblemsAreProvedInfeasible) {
  for (const char* name : {"infp1.dat-s", "infd1.dat-s"}) {
    const auto j = solve_verified(name);
    EXPECT_EQ(j["infeasibility_proof"], "proved") << name;
    EXPECT_TRUE(j["rigorous_lower"].is_null());
    EXPECT_TRUE(j["rigorous_upper"].is_null());
  }
}

}  // namespace
