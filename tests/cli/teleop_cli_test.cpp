// `delaylmi teleop max-delay|doa`: exit codes and JSON keys (not the wording).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;

class TeleopCliTest : public delaylmi::test::CliTest {};

}  // namespace

TEST_F(TeleopCliTest, MaxDelayJsonHasTheDocumentedKeys) {
  const fs::path json = dir_ / "md.json";
  // A coarse tolerance keeps the bisection short; the numbers are tested in problems_tests.
  ASSERT_EQ(
      run("teleop max-delay --lemma classical --tol 0.05 --quiet --json '" + json.string() + "'"),
      0)
      << read(dir_ / "stderr");
  const nlohmann::json j = nlohmann::json::parse(read(json));
  for (const char* key : {"max_delay",
                          "margin_at_bound",
                          "lemma",
                          "convention",
                          "iterations",
                          "solve_seconds",
                          "infeasible_above",
                          "epsilon",
                          "paper_mode",
                          "certificate",
                          "steps"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["lemma"], "classical");
  EXPECT_EQ(j["convention"], "total");
  EXPECT_GT(j["max_delay"].get<double>(), 3.9);
  EXPECT_LT(j["max_delay"].get<double>(), 4.1);
  EXPECT_GT(j["margin_at_bound"].get<double>(), 0.0);
}

TEST_F(TeleopCliTest, BothSearchesBracketTheSameBound) {
  double bound[2] = {0, 0};
  const char* methods[2] = {"bisection", "power-law"};
  for (int i = 0; i < 2; ++i) {
    const fs::path json = dir_ / (std::string(methods[i]) + ".json");
    ASSERT_EQ(run(std::string("teleop max-delay --tol 0.01 --quiet --search ") + methods[i] +
                  " --json '" + json.string() + "'"),
              0)
        << read(dir_ / "stderr");
    const nlohmann::json j = nlohmann::json::parse(read(json));
    EXPECT_EQ(j["search"], methods[i]);
    EXPECT_TRUE(j["proved"].get<bool>());
    EXPECT_LE(j["infeasible_above"].get<double>() - j["max_delay"].get<double>(), 0.01);
    bound[i] = j["max_delay"].get<double>();
  }
  // Both brackets hold the same bound, so their lower ends are within one tolerance.
  EXPECT_NEAR(bound[0], bound[1], 0.01);
  EXPECT_EQ(run("teleop max-delay --search secant --quiet"), 2);  // CLI11's usage error code
}

TEST_F(TeleopCliTest, PaperModeIsLabelledAnArtifact) {
  const fs::path json = dir_ / "pm.json";
  ASSERT_EQ(run("teleop max-delay --paper-mode --lemma classical --tol 0.01 --json '" +
                json.string() + "'"),
            0)
      << read(dir_ / "stderr");
  const nlohmann::json j = nlohmann::json::parse(read(json));
  EXPECT_TRUE(j["paper_mode"].get<bool>());
  EXPECT_TRUE(j.contains("artifact"));
  EXPECT_NE(read(dir_ / "stdout").find("artifact"), std::string::npos);
}

TEST_F(TeleopCliTest, DoaJsonAndReport) {
  const fs::path json = dir_ / "doa.json";
  const fs::path md = dir_ / "report" / "doa.md";
  ASSERT_EQ(run("teleop doa --delay 1.3997 --quiet --json '" + json.string() + "' --report '" +
                md.string() + "'"),
            0)
      << read(dir_ / "stderr");
  const nlohmann::json j = nlohmann::json::parse(read(json));
  for (const char* key : {"delta_max", "omega_bar", "omega", "contributions", "certified"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_NEAR(j["delta_max"].get<double>(), 1.7495, 1e-3);
  EXPECT_EQ(j["omega"].size(), 5u);
  const std::string report = read(md);
  EXPECT_NE(report.find("Published vs computed"), std::string::npos);
  EXPECT_NE(report.find("Inertia bounds"), std::string::npos);
}

TEST_F(TeleopCliTest, BadInputExitsWithCode2) {
  const fs::path bad = dir_ / "bad.toml";
  {
    std::ofstream f(bad);
    f << "[master]\nm1 = -1.0\nm2 = 0.6\nl1 = 0.38\nl2 = 0.38\n";
  }
  EXPECT_EQ(run("teleop max-delay '" + bad.string() + "'"), 2);
  EXPECT_EQ(run("teleop max-delay '" + (dir_ / "missing.toml").string() + "'"), 2);
  EXPECT_EQ(run("teleop doa --delay -1"), 2);
  EXPECT_EQ(run("teleop max-delay --lemma nonsense"), 2);
  EXPECT_EQ(run("teleop max-delay --paper-mode --epsilon 1e-3"), 2);
}
