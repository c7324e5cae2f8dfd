// `delaylmi delay FILE`: exit codes and JSON keys (not the wording).
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;

class DelayCliTest : public delaylmi::test::CliTest {
 protected:
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  nlohmann::json json(const std::string& name) const {
    return nlohmann::json::parse(read(dir_ / name));
  }
};

const fs::path kData = fs::path(DELAYLMI_TEST_DATA_DIR) / ".." / ".." / "problems" /
                       "delay_system" / "data";

TEST_F(DelayCliTest, Benchmark1) {
  const fs::path out = dir_ / "out.json";
  ASSERT_EQ(run("delay '" + (kData / "seuret2015_example1.toml").string() +
                "' --orders 0,1 --json '" + out.string() + "'"),
            0)
      << read(dir_ / "stderr");
  const nlohmann::json j = json("out.json");
  EXPECT_NEAR(j.at("delay_margin").get<double>(), 6.1725, 1e-4);  // printed truncated
  EXPECT_FALSE(j.at("delay_independent").get<bool>());
  EXPECT_FALSE(j.at("delay_independent_lmi").at("feasible").get<bool>());
  ASSERT_FALSE(j.at("crossings").empty());
  EXPECT_EQ(j.at("crossings")[0].at("direction"), "destabilising");
  EXPECT_TRUE(j.at("crossings")[0].contains("omega"));
  ASSERT_EQ(j.at("stability_intervals").size(), 1u);
  const nlohmann::json& h = j.at("hierarchy");
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].at("order"), 0);
  EXPECT_NEAR(h[0].at("max_delay").get<double>(), 4.472, 1e-3);
  EXPECT_NEAR(h[1].at("max_delay").get<double>(), 6.059, 1e-3);
  for (const auto& row : h) {
    EXPECT_TRUE(row.at("proved").get<bool>());
    EXPECT_GT(row.at("sdps").get<int>(), 0);
    EXPECT_GT(row.at("scalars").get<int>(), 0);
    EXPECT_TRUE(row.at("certificate").contains("proved_margin"));
    EXPECT_FALSE(row.at("outside_exact").get<bool>());
  }
  // The table has one row per order.
  EXPECT_NE(read(dir_ / "stdout").find("6.1725"), std::string::npos);
}

TEST_F(DelayCliTest, ColdSearchNeedsMoreSdpsForTheSameBounds) {
  const auto command = [&](const char* json_name, const char* extra) {
    std::string c = "delay '";
    c.append((kData / "seuret2015_example1.toml").string());
    c.append("' --orders 1,2,3 --quiet --json '");
    c.append((dir_ / json_name).string());
    c.append("' ");
    c.append(extra);
    return c;
  };
  ASSERT_EQ(run(command("warm.json", "")), 0) << read(dir_ / "stderr");
  ASSERT_EQ(run(command("cold.json", "--cold")), 0) << read(dir_ / "stderr");
  const nlohmann::json warm = json("warm.json"), cold = json("cold.json");
  EXPECT_TRUE(warm.at("search").at("warm_start").get<bool>());
  EXPECT_FALSE(cold.at("search").at("warm_start").get<bool>());
  int warm_sdps = 0, cold_sdps = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double w = warm.at("hierarchy")[i].at("max_delay").get<double>();
    const double c = cold.at("hierarchy")[i].at("max_delay").get<double>();
    EXPECT_NEAR(w, c, 2e-4 * c);
    warm_sdps += warm.at("hierarchy")[i].at("sdps").get<int>();
    cold_sdps += cold.at("hierarchy")[i].at("sdps").get<int>();
  }
  EXPECT_LT(warm_sdps, cold_sdps);
}

TEST_F(DelayCliTest, DelayIndependent) {
  const fs::path f = write("indep.toml",
                           "[system]\nA = [[-2.0, 0.0], [0.0, -3.0]]\nAd = [[0.5, 0.0], [0.0, 1.0]]\n"
                           "[analysis]\norders = [0]\nstart_delay = 1.0\n");
  ASSERT_EQ(run("delay '" + f.string() + "' --json - --quiet"), 0) << read(dir_ / "stderr");
  const nlohmann::json j = nlohmann::json::parse(read(dir_ / "stdout"));
  EXPECT_TRUE(j.at("delay_margin").is_null());
  EXPECT_TRUE(j.at("delay_independent").get<bool>());
  EXPECT_TRUE(j.at("crossings").empty());
  EXPECT_TRUE(j.at("delay_independent_lmi").at("proved").get<bool>());
  // The LMI certifies up to the search's cap.
  EXPECT_TRUE(j.at("hierarchy")[0].at("upper").at("at_limit").get<bool>());
}

TEST_F(DelayCliTest, BadInputIsExit2) {
  const std::string a = "[system]\nA = [[-2.0, 0.0], [0.0, -0.9]]\n";
  EXPECT_EQ(run("delay '" + write("a.toml", a + "Ad = [[1.0]]\n").string() + "'"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("system.Ad"), std::string::npos);
  EXPECT_EQ(run("delay '" + write("b.toml", a + "Ad = [[0.0, 0.0], [0.0, 0.0]]\nfoo = 1\n").string() +
                "'"),
            2);
  EXPECT_EQ(run("delay '" + write("c.toml", a +
                                               "[[system.delay]]\nmatrix = [[0.0, 0.0], [0.0, 0.0]]\n"
                                               "nominal = -1.0\n")
                               .string() +
                "'"),
            2);
  EXPECT_NE(read(dir_ / "stderr").find("system.delay[1].nominal"), std::string::npos);
  EXPECT_EQ(run("delay '" + (dir_ / "missing.toml").string() + "'"), 2);
  EXPECT_EQ(run("delay '" + (kData / "seuret2015_example1.toml").string() + "' --orders 9"), 2);
}

TEST_F(DelayCliTest, TwoDelaysScaleTogether) {
  // x' = A x + A1 x(t − c) + A2 x(t − 2c) (the second-order loop of
  // tests/analysis/several_delays_test.cpp): bounds are scales c.
  const fs::path f = write("two.toml",
                           "[system]\nA = [[0.0, 1.0], [-1.0, -1.0]]\n"
                           "[[system.delay]]\nmatrix = [[0.0, 0.0], [0.0, -1.5]]\nnominal = 1.0\n"
                           "[[system.delay]]\nmatrix = [[0.0, 0.0], [-0.5, 0.0]]\nnominal = 2.0\n"
                           "[analysis]\norders = [1]\nstart_delay = 0.05\n");
  ASSERT_EQ(run("delay '" + f.string() + "' --json -"), 0) << read(dir_ / "stderr");
  const std::string out = read(dir_ / "stdout");
  EXPECT_NE(out.find("certified scale c"), std::string::npos) << out;
  const nlohmann::json j = nlohmann::json::parse(out.substr(out.find("{\n")));
  EXPECT_TRUE(j.at("delay_scale").get<bool>());
  // Commensurate delays (1 : 2): the exact margin of the scale, 1.66037 (the delayed spectrum's,
  // tests/analysis/several_delays_test.cpp).
  EXPECT_EQ(j.at("exact_outcome"), "decided");
  EXPECT_NEAR(j.at("delay_margin").get<double>(), 1.66037, 1e-5);
  EXPECT_EQ(j.at("base_delay").get<double>(), 1.0);
  EXPECT_EQ(j.at("multiples"), nlohmann::json::parse("[1, 2]"));
  EXPECT_FALSE(j.at("delay_independent").get<bool>());
  const nlohmann::json& row = j.at("hierarchy")[0];
  const double c = row.at("max_delay").get<double>();
  EXPECT_GT(c, 0.05);
  EXPECT_LT(c, 1.66037);
  EXPECT_FALSE(row.at("outside_exact").get<bool>());
  EXPECT_DOUBLE_EQ(row.at("delays_at_bound")[1].get<double>(), 2 * c);
}

TEST_F(DelayCliTest, Benchmark2Interval) {
  const fs::path out = dir_ / "out.json";
  ASSERT_EQ(run("delay '" + (kData / "seuret2015_example2.toml").string() +
                "' --orders 2 --json '" + out.string() + "'"),
            0)
      << read(dir_ / "stderr");
  const nlohmann::json j = json("out.json");
  EXPECT_TRUE(j.at("delay_margin").is_null());
  EXPECT_FALSE(j.at("stable_at_zero").get<bool>());
  const nlohmann::json& iv = j.at("stability_intervals")[0];
  EXPECT_NEAR(iv.at("lower").get<double>(), 0.10017, 5e-6);
  EXPECT_NEAR(iv.at("upper").get<double>(), 1.71785, 1e-5);  // printed truncated
  const nlohmann::json& row = j.at("hierarchy")[0];
  EXPECT_GE(row.at("lower").at("certified").get<double>(), iv.at("lower").get<double>());
  EXPECT_LE(row.at("upper").at("certified").get<double>(), iv.at("upper").get<double>());
}

TEST_F(DelayCliTest, TimeVaryingRow) {
  const std::string file = "'" + (kData / "seuret2015_example1.toml").string() + "'";
  ASSERT_EQ(run("delay " + file + " --orders 1 --rate 0,0.5 --json -"), 0)
      << read(dir_ / "stderr");
  const std::string out = read(dir_ / "stdout");
  const nlohmann::json j = nlohmann::json::parse(out.substr(out.find("{\n")));
  const nlohmann::json& tv = j.at("time_varying");
  ASSERT_TRUE(tv.is_object());
  EXPECT_EQ(tv.at("rate_max").get<double>(), 0.5);
  EXPECT_EQ(tv.at("h_min").get<double>(), 0.0);
  EXPECT_TRUE(tv.at("proved").get<bool>());
  EXPECT_FALSE(tv.at("outside_exact").get<bool>());
  // A time-varying delay is harder than the constant one of the same order (6.059).
  const double h = tv.at("max_delay").get<double>();
  EXPECT_GT(h, 1.0);
  EXPECT_LT(h, j.at("hierarchy")[0].at("max_delay").get<double>());
  EXPECT_NE(out.find("TV"), std::string::npos);
  // Without the options there is no time-varying row.
  ASSERT_EQ(run("delay " + file + " --orders 0 --json -"), 0) << read(dir_ / "stderr");
  const std::string plain = read(dir_ / "stdout");
  EXPECT_TRUE(nlohmann::json::parse(plain.substr(plain.find("{\n"))).at("time_varying").is_null());
  // Bad rate bounds, a range that starts above the search's start delay, several delays.
  EXPECT_EQ(run("delay " + file + " --rate 0.6,0.5 --quiet"), 2);
  EXPECT_EQ(run("delay " + file + " --rate nan --quiet"), 2);
  EXPECT_EQ(run("delay " + file + " --h-min 2 --quiet"), 2);
  const fs::path two = write("two.toml",
                             "[system]\nA = [[-2.0, 0.0], [0.0, -2.0]]\n"
                             "[[system.delay]]\nmatrix = [[-0.5, 0.0], [0.0, -0.5]]\n"
                             "nominal = 1.0\n[[system.delay]]\n"
                             "matrix = [[-0.5, 0.0], [0.0, -0.5]]\nnominal = 2.0\n");
  EXPECT_EQ(run("delay '" + two.string() + "' --time-varying --quiet"), 2);
}

TEST_F(DelayCliTest, IntervalAndSolverOptions) {
  const std::string file = "'" + (kData / "seuret2015_example1.toml").string() + "'";
  // --interval searches the lower end of a system stable at h = 0: down to the search's limit.
  ASSERT_EQ(run("delay " + file + " --orders 0 --interval --json -"), 0) << read(dir_ / "stderr");
  std::string out = read(dir_ / "stdout");
  nlohmann::json j = nlohmann::json::parse(out.substr(out.find("{\n")));
  const nlohmann::json& row = j.at("hierarchy")[0];
  ASSERT_TRUE(row.at("interval").is_array());
  EXPECT_TRUE(row.at("lower").at("at_limit").get<bool>());
  EXPECT_NEAR(row.at("interval")[1].get<double>(), 4.472, 1e-3);
  EXPECT_EQ(j.at("solver"), "delaylmi");
  // Without it, the interval starts at 0.
  ASSERT_EQ(run("delay " + file + " --orders 0 --json -"), 0) << read(dir_ / "stderr");
  out = read(dir_ / "stdout");
  j = nlohmann::json::parse(out.substr(out.find("{\n")));
  EXPECT_EQ(j.at("hierarchy")[0].at("interval")[0].get<double>(), 0.0);
  // The same bound through csdp (installed by scripts/setup.sh), to the search's tolerance.
  ASSERT_EQ(run("delay " + file + " --orders 0 --solver csdp --json -"), 0)
      << read(dir_ / "stderr");
  out = read(dir_ / "stdout");
  j = nlohmann::json::parse(out.substr(out.find("{\n")));
  EXPECT_EQ(j.at("solver"), "csdp");
  EXPECT_NEAR(j.at("hierarchy")[0].at("max_delay").get<double>(), 4.472, 2e-3);
  EXPECT_EQ(run("delay " + file + " --solver mosek --quiet"), 2);
}

}  // namespace
