// `--json PATH` of every command: an unwritable path is an invalid-input error found when the
// command line is parsed (before any work; it used to abort the program after the work),
// a new path is not left behind by the check, '-' writes the JSON to stdout, and an existing
// longer file is replaced whole (the writer overwrites in place and cuts to length).
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace delaylmi {
namespace {

namespace fs = std::filesystem;

class JsonOptionCliTest : public test::CliTest {};

TEST_F(JsonOptionCliTest, UnwritablePathIsRejectedBeforeAnyWorkByEveryCommand) {
  const std::string bad = (dir_ / "no_such_dir" / "out.json").string();
  const std::string missing = (dir_ / "missing.toml").string();
  const std::string sdp = std::string(DELAYLMI_TEST_DATA_DIR) + "/sdplib/theta1.dat-s";
  for (const std::string& cmd :
       {"sdp solve '" + sdp + "'", std::string("reproduce --only sdplib"),
        "statespace '" + missing + "'", "receptance '" + missing + "'", "place '" + missing + "'",
        std::string("teleop max-delay"), std::string("teleop doa"),
        std::string("teleop simulate")}) {
    SCOPED_TRACE(cmd);
    EXPECT_EQ(run(cmd + " --json '" + bad + "'"), 2);
    const std::string err = read(dir_ / "stderr");
    EXPECT_NE(err.find("--json"), std::string::npos) << err;
    EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
    EXPECT_EQ(read(dir_ / "stdout").find("theta1"), std::string::npos);  // nothing was run
  }
  EXPECT_EQ(run("sdp solve '" + sdp + "' --json '" + dir_.string() + "'"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("is a directory"), std::string::npos);
}

TEST_F(JsonOptionCliTest, CheckLeavesNoFileBehindAndDashWritesToStdout) {
  const std::string sdp = std::string(DELAYLMI_TEST_DATA_DIR) + "/sdplib/theta1.dat-s";
  const fs::path out = dir_ / "new.json";
  // Bad input after the check passed: exit 2, and the probe did not create new.json.
  EXPECT_EQ(run("sdp solve '" + (dir_ / "missing.dat-s").string() + "' --json '" +
                out.string() + "'"),
            2);
  EXPECT_FALSE(fs::exists(out));
  ASSERT_EQ(run("sdp solve '" + sdp + "' --quiet --json -"), 0);
  const auto j = nlohmann::json::parse(read(dir_ / "stdout"));
  EXPECT_EQ(j["status"], "optimal");
}

TEST_F(JsonOptionCliTest, ExistingFileIsReplacedWholeNotOnlyItsStart) {
  const std::string sdp = std::string(DELAYLMI_TEST_DATA_DIR) + "/sdplib/theta1.dat-s";
  const fs::path out = dir_ / "old.json";
  {
    std::ofstream old(out);
    old << std::string(100000, 'x');  // longer than the result: a left-over tail breaks parsing
  }
  ASSERT_EQ(run("sdp solve '" + sdp + "' --quiet --json '" + out.string() + "'"), 0);
  const std::string text = read(out);
  EXPECT_EQ(text.find("xxxx"), std::string::npos);
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(fs::file_size(out), text.size());
  // And a second, shorter or equal, rewrite of the same file parses too.
  ASSERT_EQ(run("sdp solve '" + sdp + "' --quiet --json '" + out.string() + "'"), 0);
  EXPECT_EQ(nlohmann::json::parse(read(out))["iterations"], j["iterations"]);
}

}  // namespace
}  // namespace delaylmi
