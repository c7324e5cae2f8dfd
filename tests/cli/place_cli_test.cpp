// `delaylmi place FILE`: exit codes, JSON keys and the clear rejection of bad input. The
// numbers of the synthesis are tested in problems_tests (placement_test.cpp).
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;

// Test case 2 of the flexible arm with a short synthesis: from α*(k0) ≈ −1.44 (k0 unstable)
// until the first certified α ≥ 0.1 (about 9 iterations), no sharpening.
constexpr const char* kShortTc2 = R"(name = "tc2 short"
[plant]
model = "flexarm"
[feedback]
tau_f = 0.04
tau_g = 0.05
[design]
poles = [[-10.0, 20.0]]
Ms = 2.0
[placement]
method = "lmi"
orders = [1, 1]
sharpen = false
max_iterations = 30
alpha_goal = 0.1
[spectrum]
sigma = -60
)";

class PlaceCliTest : public delaylmi::test::CliTest {
 protected:
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
};

}  // namespace

TEST_F(PlaceCliTest, ShortSynthesisJsonHasTheDocumentedKeys) {
  const fs::path file = write("tc2.toml", kShortTc2);
  const fs::path json = dir_ / "out.json";
  ASSERT_EQ(run("place '" + file.string() + "' --json '" + json.string() + "'"), 0)
      << read(dir_ / "stderr");
  const nlohmann::json j = nlohmann::json::parse(read(json));
  for (const char* key : {"k0",
                          "k",
                          "kr",
                          "certified",
                          "certified_alpha",
                          "margin",
                          "rightmost_root",
                          "Ms",
                          "iterations",
                          "sdps",
                          "orders",
                          "stop_reason",
                          "history",
                          "assigned_residual"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["certified"].get<bool>());
  // The final certificate is proved (docs/lmi-placement.md §3.5), with a proved margin: a
  // lower bound of λmin(−Φ) and λmin(Ppos) at the point, so not above their computed values
  // (beyond rounding). It is not bounded by the solver's μ = −t*: where t* is not exactly
  // optimal, both LMIs can hold with more than μ.
  EXPECT_EQ(j["verdict"], "proved");
  EXPECT_TRUE(j["proved"].get<bool>());
  ASSERT_TRUE(j["proved_margin"].is_number()) << j["proved_margin"];
  const double proved_margin = j["proved_margin"].get<double>();
  EXPECT_GT(proved_margin, 0.0);
  EXPECT_LE(proved_margin, -j["max_eig_phi"].get<double>() * (1 + 1e-9));
  EXPECT_LE(proved_margin, j["min_eig_ppos"].get<double>() * (1 + 1e-9));
  EXPECT_TRUE(j["certified_stable"].get<bool>());
  EXPECT_TRUE(j["stable"].get<bool>());
  EXPECT_EQ(j["stop_reason"], "alpha_goal");
  EXPECT_GE(j["certified_alpha"].get<double>(), 0.1);
  EXPECT_LE(j["assigned_residual"].get<double>(), 1e-12);
  EXPECT_LT(j["start_alpha"].get<double>(), 0.0);
  EXPECT_LT(j["abscissa"].get<double>(), -j["certified_alpha"].get<double>());
  EXPECT_GT(j["margin"].get<double>(), 0.0);
  EXPECT_EQ(j["k"].size(), 4U);
  // The certified delay-scale interval (on by default) brackets c = 1, each end either
  // bisected against a failed scale or at the search's limit.
  const nlohmann::json& d = j["delay_scale"];
  ASSERT_TRUE(d.is_object()) << d.dump();
  EXPECT_TRUE(d["certified_at_one"].get<bool>());
  EXPECT_LE(d["lower"].get<double>(), 1.0);
  EXPECT_GE(d["upper"].get<double>(), 1.0);
  if (!d["upper_fail"].is_null()) {
    EXPECT_GT(d["upper_fail"].get<double>(), d["upper"].get<double>());
  }
  if (!d["lower_fail"].is_null()) {
    EXPECT_LT(d["lower_fail"].get<double>(), d["lower"].get<double>());
  }
  EXPECT_EQ(d["orders"], (nlohmann::json{1, 1}));
}

TEST_F(PlaceCliTest, BadPlacementKeysAreNamed) {
  std::string bad = kShortTc2;
  bad += "colour = 3\n";  // appended after [spectrum]: the key spectrum.colour
  const fs::path f1 = write("bad1.toml", bad);
  EXPECT_EQ(run("place '" + f1.string() + "'"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("spectrum.colour"), std::string::npos) << read(dir_ / "stderr");

  std::string orders = kShortTc2;
  orders.replace(orders.find("orders = [1, 1]"), 15, "orders = [1, 1.5]");
  const fs::path f2 = write("bad2.toml", orders);
  EXPECT_EQ(run("place '" + f2.string() + "'"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("placement.orders"), std::string::npos);

  std::string method = kShortTc2;
  method.replace(method.find("method = \"lmi\""), 14, "method = \"ga\"");
  const fs::path f3 = write("bad3.toml", method);
  EXPECT_EQ(run("place '" + f3.string() + "'"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("placement.method"), std::string::npos);

  const fs::path good = write("good.toml", kShortTc2);
  EXPECT_EQ(run("place '" + good.string() + "' --orders 1x1"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("--orders"), std::string::npos);
  EXPECT_EQ(run("place '" + good.string() + "' --solver mosek"), 2);
  EXPECT_EQ(run("place '" + (dir_ / "missing.toml").string() + "'"), 2);
}

// A [check] gain (the published robust gain of test case 2): its decay-rate search decides on
// the proof by default, and reports the largest α tested with a proved and with a numerically
// verified certificate; --verdict numeric decides on the latter.
TEST_F(PlaceCliTest, CheckGainReportsProvedAndNumericDecayRates) {
  const fs::path file =
      write("tc2.toml", std::string(kShortTc2) + "[check]\nk = [[-0.0641, -0.0049, 0.0056, -0.2473]]\n");
  for (const std::string verdict : {"proved", "numeric"}) {
    const fs::path json = dir_ / ("out_" + verdict + ".json");
    ASSERT_EQ(run("place '" + file.string() + "' --no-delay-scale --verdict " + verdict +
                  " --json '" + json.string() + "'"),
              0)
        << read(dir_ / "stderr");
    const nlohmann::json j = nlohmann::json::parse(read(json));
    ASSERT_EQ(j["checks"].size(), 1U);
    const nlohmann::json& c = j["checks"][0];
    EXPECT_EQ(c["verdict"], verdict);
    ASSERT_TRUE(c["alpha_proved"].is_number()) << c.dump();
    ASSERT_TRUE(c["alpha_numeric"].is_number()) << c.dump();
    EXPECT_LE(c["alpha_proved"].get<double>(), c["alpha_numeric"].get<double>());
    EXPECT_EQ(c["certified_alpha"], verdict == "proved" ? c["alpha_proved"] : c["alpha_numeric"]);
    EXPECT_GT(c["certified_alpha"].get<double>(), 2.5);  // 2.641 at the design orders (1,1)
    EXPECT_GT(c["sdps"].get<int>(), 2);
    if (verdict == "proved") {
      EXPECT_TRUE(c["proved"].get<bool>());
      EXPECT_GT(c["proved_margin"].get<double>(), 0.0);
    }
  }
  EXPECT_EQ(run("place '" + file.string() + "' --verdict exact"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("--verdict"), std::string::npos) << read(dir_ / "stderr");
}
