// `delaylmi sdp solve`: exit codes and JSON keys (not the wording).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd = std::string(DELAYLMI_CLI_PATH) + " " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

fs::path data(const std::string& name) {
  return fs::path(DELAYLMI_TEST_DATA_DIR) / "sdplib" / name;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / "delaylmi_sdp_cli";
  fs::create_directories(dir);
  return dir / name;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(SdpCliTest, SolvesAndWritesTheDocumentedJsonKeys) {
  const auto out = scratch("theta1.json");
  ASSERT_EQ(run("sdp solve " + data("theta1.dat-s").string() + " --json " + out.string()), 0);
  const auto j = read_json(out);
  for (const char* key : {"status", "primal_objective", "dual_objective", "relative_gap",
                          "primal_infeasibility", "dual_infeasibility", "iterations",
                          "solve_seconds"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["status"], "optimal");
  // theta1's optimum is 23 in the file's (SDPA) sign convention.
  EXPECT_NEAR(j["primal_objective"].get<double>(), 23.0, 23.0 * 1e-7);
  EXPECT_NEAR(j["dual_objective"].get<double>(), 23.0, 23.0 * 1e-7);
  // ⟨X, Z⟩ relative, part of the optimality test: DIMACS err6, below the default tolerance.
  ASSERT_TRUE(j.contains("relative_complementarity"));
  const double xz = j["relative_complementarity"].get<double>();
  EXPECT_GT(xz, 0.0);
  EXPECT_LE(xz, 1e-8);
  EXPECT_DOUBLE_EQ(xz, std::abs(j["dimacs"][5].get<double>()));
}

TEST(SdpCliTest, DirectionOptionSelectsTheNewtonDirection) {
  const auto hkm = scratch("theta1_hkm.json");
  const auto nt = scratch("theta1_nt.json");
  ASSERT_EQ(run("sdp solve " + data("theta1.dat-s").string() + " --quiet --json " + hkm.string()),
            0);
  ASSERT_EQ(run("sdp solve " + data("theta1.dat-s").string() + " --quiet --direction nt --json " +
                nt.string()),
            0);
  const auto jh = read_json(hkm);
  const auto jn = read_json(nt);
  EXPECT_EQ(jh["direction"], "hkm");
  EXPECT_EQ(jn["direction"], "nt");
  EXPECT_EQ(jn["status"], "optimal");
  EXPECT_NEAR(jn["primal_objective"].get<double>(), 23.0, 23.0 * 1e-7);
  // A different direction gives different iterates (the option is not ignored).
  EXPECT_NE(jn["primal_objective"].get<double>(), jh["primal_objective"].get<double>());
  EXPECT_EQ(run("sdp solve " + data("theta1.dat-s").string() + " --direction xy"), 2);
}

TEST(SdpCliTest, ExtendedMaxWorkControlsTheDoubleDoubleEndGame) {
  // hinf1 stalls at a relative gap of 1e-6 with the Newton system in double; the double-double
  // end game (default budget) certifies it. Budget 0: the old honest failure (exit 1).
  const auto on = scratch("hinf1_on.json");
  const auto off = scratch("hinf1_off.json");
  const std::string file = data("hinf1.dat-s").string();
  ASSERT_EQ(run("sdp solve " + file + " --quiet --json " + on.string()), 0);
  ASSERT_EQ(run("sdp solve " + file + " --quiet --extended-max-work 0 --json " + off.string()), 1);
  const auto jon = read_json(on);
  const auto joff = read_json(off);
  EXPECT_EQ(jon["status"], "optimal");
  EXPECT_GT(jon["extended_iterations"].get<int>(), 0);
  EXPECT_NEAR(jon["primal_objective"].get<double>(), 2.0326, 5e-5 * 2.0326);
  EXPECT_EQ(joff["status"], "numerical_problems");
  EXPECT_EQ(joff["extended_iterations"].get<int>(), 0);
  EXPECT_EQ(joff["extended_work"].get<double>(), 0.0);  // never considered
  // A budget below the estimate (≈ 4.6e3 operations for hinf1): considered, not taken.
  const double work = jon["extended_work"].get<double>();
  EXPECT_GT(work, 0.0);
  const auto low = scratch("hinf1_low.json");
  ASSERT_EQ(run("sdp solve " + file + " --quiet --extended-max-work " +
                std::to_string(0.5 * work) + " --json " + low.string()),
            1);
  const auto jlow = read_json(low);
  EXPECT_EQ(jlow["status"], "numerical_problems");
  EXPECT_EQ(jlow["extended_iterations"].get<int>(), 0);
  EXPECT_EQ(jlow["extended_work"].get<double>(), work);
  EXPECT_EQ(run("sdp solve " + file + " --extended-max-work -1"), 2);
}

TEST(SdpCliTest, CertifiedInfeasibleIsSuccessInTheFileConvention) {
  const auto out = scratch("infp1.json");
  ASSERT_EQ(run("sdp solve " + data("infp1.dat-s").string() + " --quiet --json " + out.string()),
            0);
  EXPECT_EQ(read_json(out)["status"], "primal_infeasible");
  const auto out2 = scratch("infd1.json");
  ASSERT_EQ(run("sdp solve " + data("infd1.dat-s").string() + " --quiet --json " + out2.string()),
            0);
  EXPECT_EQ(read_json(out2)["status"], "dual_infeasible");
}

TEST(SdpCliTest, IterationLimitIsAFailure) {
  const auto out = scratch("limit.json");
  EXPECT_EQ(run("sdp solve " + data("theta1.dat-s").string() + " --max-iter 2 --json " +
                out.string()),
            1);
  EXPECT_EQ(read_json(out)["status"], "max_iterations");
}

TEST(SdpCliTest, BadInputExitsWithTwo) {
  const auto bad = scratch("bad.dat-s");
  {
    std::ofstream f(bad);
    f << "2\n1\n2\n1.0 nan\n0 1 1 1 1.0\n";
  }
  EXPECT_EQ(run("sdp solve " + bad.string()), 2);
  EXPECT_EQ(run("sdp solve " + scratch("missing.dat-s").string()), 2);
  EXPECT_EQ(run("sdp solve " + data("theta1.dat-s").string() + " --tol -1"), 2);
  EXPECT_EQ(run("sdp solve"), 2);
}

class SdpQuietCliTest : public delaylmi::test::CliTest {};

// --quiet prints nothing for a solved or certified problem, and for an unsolved one only the
// error on stderr: the status and the reason (before, the exit code 1 was all a quiet run
// said).
TEST_F(SdpQuietCliTest, QuietNamesOnlyAFailure) {
  ASSERT_EQ(run("sdp solve '" + data("truss1.dat-s").string() + "' --quiet"), 0);
  EXPECT_EQ(read(dir_ / "stdout"), "");
  EXPECT_EQ(read(dir_ / "stderr"), "");
  ASSERT_EQ(run("sdp solve '" + data("infp1.dat-s").string() + "' --quiet"), 0);
  EXPECT_EQ(read(dir_ / "stdout"), "");
  EXPECT_EQ(read(dir_ / "stderr"), "");
  const fs::path json = dir_ / "limit.json";
  ASSERT_EQ(run("sdp solve '" + data("theta1.dat-s").string() + "' --quiet --max-iter 2 --json '" +
                json.string() + "'"),
            1);
  EXPECT_EQ(read(dir_ / "stdout"), "");
  const std::string err = read(dir_ / "stderr");
  EXPECT_NE(err.find("theta1.dat-s"), std::string::npos) << err;
  EXPECT_NE(err.find("max_iterations"), std::string::npos) << err;
  EXPECT_EQ(read_json(json)["status"], "max_iterations");
  // With --json -, stdout holds the JSON alone.
  ASSERT_EQ(run("sdp solve '" + data("theta1.dat-s").string() + "' --quiet --max-iter 2 --json -"),
            1);
  EXPECT_EQ(nlohmann::json::parse(read(dir_ / "stdout"))["status"], "max_iterations");
  EXPECT_NE(read(dir_ / "stderr").find("max_iterations"), std::string::npos);
}

}  // namespace
