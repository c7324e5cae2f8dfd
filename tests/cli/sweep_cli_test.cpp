// `delaylmi sweep`: exit codes, the results file and its resumption, JSON keys (not the wording).
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;

class SweepCliTest : public delaylmi::test::CliTest {
 protected:
  // The paper case with a [sweep] table of δmax at 1 s over two K_m values.
  fs::path write_sweep(const std::string& values) const {
    std::ifstream in(fs::path(DELAYLMI_TEST_DATA_DIR) / ".." / ".." / "problems" /
                     "teleoperation" / "data" / "sweep_gains.toml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text = text.substr(0, text.find("[sweep]"));
    text += "[sweep]\ncommand = \"teleop doa\"\ndelay = 1.0\n[[sweep.axis]]\nkey = "
            "\"controller.K_m\"\nvalues = " + values + "\n";
    const fs::path p = dir_ / "sweep.toml";
    std::ofstream(p) << text;
    return p;
  }
};

}  // namespace

TEST_F(SweepCliTest, WritesEveryPointAndResumes) {
  const fs::path file = write_sweep("[0.3, -1.0, 0.25]");
  const fs::path csv = dir_ / "out.csv";
  const fs::path json = dir_ / "out.json";
  ASSERT_EQ(run("sweep '" + file.string() + "' --jobs 2 --limit 2 --out '" + csv.string() + "'"), 0)
      << read(dir_ / "stderr");
  ASSERT_EQ(run("sweep '" + file.string() + "' --jobs 2 --out '" + csv.string() + "' --json '" +
                json.string() + "'"),
            0)
      << read(dir_ / "stderr");
  EXPECT_NE(read(dir_ / "stdout").find("2 points were already in"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(read(json));
  EXPECT_EQ(j["command"], "teleop doa");
  EXPECT_EQ(j["total_points"], 3);
  EXPECT_EQ(j["computed"], 1);
  EXPECT_EQ(j["skipped"], 2);
  ASSERT_EQ(j["points"].size(), 3U);
  for (const char* key : {"index", "controller.K_m", "status", "certificate", "delta_max",
                          "delta_max_proved", "omega_bar", "sdps", "seconds", "error"}) {
    EXPECT_TRUE(j["points"][0].contains(key)) << key;
  }
  EXPECT_EQ(j["points"][0]["status"], "ok");
  EXPECT_EQ(j["points"][1]["status"], "invalid_input");  // K_m = −1: one bad point
  EXPECT_EQ(j["points"][1]["delta_max"], nullptr);
  EXPECT_EQ(j["points"][2]["status"], "ok");
}

TEST_F(SweepCliTest, BadInputExitsTwoAndLeavesTheResultsFileAlone) {
  const fs::path bad = write_sweep("{ linspace = [0.1, 0.2] }");
  EXPECT_EQ(run("sweep '" + bad.string() + "'"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("linspace"), std::string::npos);
  EXPECT_EQ(run("sweep '" + (dir_ / "missing.toml").string() + "'"), 2);
  const fs::path file = write_sweep("[0.3]");
  const fs::path other = dir_ / "other.csv";
  std::ofstream(other) << "not,a,sweep\n";
  EXPECT_EQ(run("sweep '" + file.string() + "' --out '" + other.string() + "'"), 2);
  EXPECT_EQ(read(other), "not,a,sweep\n");
  EXPECT_EQ(run("sweep '" + file.string() + "' --jobs 0"), 2);
}
