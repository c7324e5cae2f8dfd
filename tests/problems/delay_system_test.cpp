// problems/delay_system: the file format (every rule names its key), the built-in copies of the
// benchmark files, and the published rows.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <analysis/delay/delay_system_analysis.hpp>
#include <problems/delay_system/benchmark_rows.hpp>
#include <problems/delay_system/delay_system_problem.hpp>

namespace {

namespace ds = delaylmi::problems::delay_system;
namespace dl = delaylmi::analysis::delay;

constexpr const char* kSystem = R"(
[system]
A  = [[-2.0, 0.0], [0.0, -0.9]]
Ad = [[-1.0, 0.0], [-1.0, -1.0]]
)";

// The message of the DelaySystemDataError that parsing `text` throws ("" if none).
std::string error_of(const std::string& text) {
  try {
    (void)ds::parse_delay_system(text, "test.toml");
  } catch (const ds::DelaySystemDataError& e) {
    return e.what();
  }
  return "";
}

TEST(DelaySystemFile, ParsesOneDelay) {
  const ds::DelaySystemProblem p =
      ds::parse_delay_system(std::string(kSystem) + "[analysis]\norders = [0, 2]\n", "t.toml");
  EXPECT_EQ(p.system.order(), 2);
  ASSERT_EQ(p.system.delays.size(), 1u);
  EXPECT_EQ(p.system.delays[0].matrix(1, 0), -1.0);
  EXPECT_EQ(p.orders, (std::vector<int>{0, 2}));
}

TEST(DelaySystemFile, ParsesDelayTables) {
  const ds::DelaySystemProblem p = ds::parse_delay_system(R"(
[system]
A = [[-2.0]]
[[system.delay]]
matrix = [[-0.5]]
nominal = 1.0
[[system.delay]]
matrix = [[0.3]]
nominal = 2.5
)", "t.toml");
  ASSERT_EQ(p.system.delays.size(), 2u);
  EXPECT_EQ(p.system.delays[1].nominal, 2.5);
  // Several delays are analysed as scales c of h_i = c·nominal_i: |−0.5| + |0.3| < 2, stable
  // for all delays, so the hierarchy runs into the cap and the delay-independent LMI holds.
  dl::DelaySystemOptions o;
  o.orders = {0};
  o.search.max_delay = 20;
  const dl::DelaySystemReport r = dl::analyse_delay_system(p.system, o);
  EXPECT_EQ(r.exact.outcome, dl::ExactOutcome::kDecided);  // nominal 1 and 2.5: τ = 0.5
  EXPECT_TRUE(r.exact.delay_independent) << r.exact.note;
  ASSERT_TRUE(r.delay_independent_lmi.has_value());
  EXPECT_TRUE(r.delay_independent_lmi->proved_feasible);
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_TRUE(r.rows[0].bound.upper.at_limit);
}

TEST(DelaySystemFile, RejectsBadInput) {
  const std::string a = "[system]\nA = [[-2.0, 0.0], [0.0, -0.9]]\n";
  const std::pair<std::string, std::string> cases[] = {
      {std::string(kSystem) + "[analysis]\nordres = [1]\n", "analysis.ordres"},
      {std::string(kSystem) + "[extra]\n", "extra"},
      {"[system]\nA = [[1.0, 2.0]]\nAd = [[1.0]]\n", "system.A"},
      {a + "Ad = [[1.0]]\n", "system.Ad"},
      {a + "Ad = [[1.0, nan], [0.0, 1.0]]\n", "system.Ad"},
      {a + "Ad = [[1.0, inf], [0.0, 1.0]]\n", "system.Ad"},
      {a, "Ad"},
      {a + "Ad = [[0.0, 0.0], [0.0, 0.0]]\n[[system.delay]]\nmatrix = [[0.0, 0.0], [0.0, 0.0]]\n"
           "nominal = 1.0\n",
       "not both"},
      {a + "[[system.delay]]\nmatrix = [[0.0, 0.0], [0.0, 0.0]]\nnominal = -1.0\n",
       "system.delay[1].nominal"},
      {a + "[[system.delay]]\nmatrix = [[0.0, 0.0], [0.0, 0.0]]\nnominal = 1.0\nsize = 2\n",
       "system.delay[1].size"},
      {std::string(kSystem) + "[analysis]\norders = [0, 9]\n", "analysis.orders"},
      {std::string(kSystem) + "[analysis]\norders = [1.5]\n", "analysis.orders"},
      {std::string(kSystem) + "[analysis]\norders = [1, 1]\n", "analysis.orders"},
      {std::string(kSystem) + "[analysis]\nstart_delay = -1.0\n", "analysis.start_delay"},
      {std::string(kSystem) + "[published]\nmax_delay = { M0 = \"1.0\" }\n", "published.max_delay.M0"},
      {"[system\n", "test.toml"},
  };
  for (const auto& [text, key] : cases) {
    const std::string msg = error_of(text);
    EXPECT_NE(msg.find(key), std::string::npos) << "expected '" << key << "' in: " << msg
                                                << "\nfor:\n" << text;
  }
}

TEST(DelaySystemFile, BuiltInCopiesEqualTheFiles) {
  for (const std::string& name : ds::benchmark_names()) {
    std::ifstream in(ds::benchmark_data_file(name), std::ios::binary);
    ASSERT_TRUE(in) << ds::benchmark_data_file(name);
    std::ostringstream s;
    s << in.rdbuf();
    EXPECT_EQ(s.str(), ds::embedded_benchmark_toml(name)) << name;
    const ds::DelaySystemProblem p = ds::benchmark_problem(name);
    EXPECT_FALSE(p.reference.empty());
  }
  EXPECT_THROW((void)ds::embedded_benchmark_toml("nope"), ds::DelaySystemDataError);
}

TEST(DelaySystemFile, PublishedRowsAreReproduced) {
  const std::vector<ds::BenchmarkRow> rows = ds::delay_benchmark_rows();
  ASSERT_EQ(rows.size(), 5u);  // margin, N = 0, N = 1; interval lower and upper
  for (const ds::BenchmarkRow& r : rows) {
    EXPECT_EQ(r.status, ds::RowStatus::kOk)
        << r.system << " " << r.quantity << ": published " << r.published << ", computed "
        << r.computed << " (" << r.note << ")";
  }
}

}  // namespace
