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

fs::path reliability(const std::string& name) {
  return fs::path(DELAYLMI_TEST_DATA_DIR) / "reliability" / name;
}

class SdpReliabilityCliTest : public delaylmi::test::CliTest {};

// Issue 29, item 1: nearly dependent rows (Gram pivot 1e-14) answered dual_infeasible with
// exit 0; the optimum is −1 − 0.5/1e-7, at --tol 1e-8 and 1e-6 alike.
TEST_F(SdpReliabilityCliTest, NearlyDependentRowsAreSolved) {
  for (const char* tol : {"1e-8", "1e-6"}) {
    ASSERT_EQ(run("sdp solve '" + reliability("near_dependent_1e-7.dat-s").string() +
                  "' --quiet --json - --tol " + tol),
              0)
        << read(dir_ / "stderr");
    const auto j = nlohmann::json::parse(read(dir_ / "stdout"));
    EXPECT_EQ(j["status"], "optimal") << j["message"];
    EXPECT_NEAR(j["primal_objective"].get<double>(), -5000001.0, 5000001.0 * 1e-5);
  }
}

// Item 2: tolerances outside (0, 1e-2] and time limits ≤ 0 or NaN exit 2 with the bounds
// printed readably (CLI11's ranges printed 309 digits); --tol 0.9 used to give
// primal_infeasible at iteration 0.
TEST_F(SdpReliabilityCliTest, SettingsOutOfRangeExitWithTwo) {
  const std::string file = "'" + reliability("tiny_feasible_opt2.dat-s").string() + "'";
  for (const char* bad : {"--tol 0.9", "--tol 10", "--tol 0", "--time-limit 0",
                          "--time-limit -1", "--time-limit nan", "--extended-max-work -1",
                          "--max-memory 12X"}) {
    EXPECT_EQ(run("sdp solve " + file + " " + bad), 2) << bad;
    const std::string err = read(dir_ / "stderr");
    EXPECT_LT(err.size(), 300u) << bad << ": " << err;
  }
  EXPECT_EQ(run("sdp solve " + file + " --tol 0.9"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("(0, 0.01]"), std::string::npos) << read(dir_ / "stderr");
  EXPECT_EQ(run("sdp solve " + file + " --tol 1e-2 --time-limit 100"), 0);
}

// Item 2: a run stopped by the time limit ends time_limit (exit 1), not max_iterations.
TEST_F(SdpReliabilityCliTest, TimeLimitIsItsOwnStatus) {
  EXPECT_EQ(run("sdp solve '" + reliability("stall_sparse_050.dat-s").string() +
                "' --quiet --json - --time-limit 1e-9"),
            1);
  EXPECT_EQ(nlohmann::json::parse(read(dir_ / "stdout"))["status"], "time_limit");
  EXPECT_NE(read(dir_ / "stderr").find("time_limit"), std::string::npos);
}

// Item 3: three dense blocks of order 50000 are refused at once (they used to allocate until
// the OOM killer struck, 87 s later), and so is a small problem over --max-memory.
TEST_F(SdpReliabilityCliTest, MemoryBeyondTheLimitIsRefused) {
  EXPECT_EQ(run("sdp solve '" + reliability("oom_3_dense_blocks_50000.dat-s").string() +
                "' --quiet --json -"),
            2);
  EXPECT_EQ(nlohmann::json::parse(read(dir_ / "stdout"))["status"], "out_of_memory");
  const std::string err = read(dir_ / "stderr");
  EXPECT_NE(err.find("out of memory"), std::string::npos) << err;
  EXPECT_NE(err.find("50000"), std::string::npos) << err;
  const std::string tiny = "'" + reliability("tiny_feasible_opt2.dat-s").string() + "'";
  EXPECT_EQ(run("sdp solve " + tiny + " --max-memory 1K"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("--max-memory"), std::string::npos);
  EXPECT_EQ(run("sdp solve " + tiny + " --max-memory 1G"), 0);
}

// Item 4: the JSON message names primal and dual as the status does (the file's convention).
TEST_F(SdpReliabilityCliTest, MessageUsesTheFilesConvention) {
  ASSERT_EQ(run("sdp solve '" + data("infd1.dat-s").string() + "' --quiet --json -"), 0);
  auto j = nlohmann::json::parse(read(dir_ / "stdout"));
  EXPECT_EQ(j["status"], "dual_infeasible");
  EXPECT_EQ(j["message"].get<std::string>().rfind("dual infeasible", 0), 0u) << j["message"];
  ASSERT_EQ(run("sdp solve '" + data("infp1.dat-s").string() + "' --quiet --json -"), 0);
  j = nlohmann::json::parse(read(dir_ / "stdout"));
  EXPECT_EQ(j["status"], "primal_infeasible");
  EXPECT_EQ(j["message"].get<std::string>().rfind("primal infeasible", 0), 0u) << j["message"];
}

}  // namespace
