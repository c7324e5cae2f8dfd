// Issue 29, items 3–5: bad or oversized input is refused up front with the file, key and a size
// that works; plot data are temporary; the poles of an ill-conditioned closed loop are accurate
// and flagged. Exit codes and JSON keys, and the one phrase each fix is about.
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

const fs::path kData = DELAYLMI_TEST_DATA_DIR;

constexpr const char* kSmallModel = "A = [[0, 1], [-2, -3]]\nB = [[0], [1]]\nC = [[1, 0]]\n";

// The flexible arm with one assigned pair (two free gain parameters), and `extra` appended.
std::string flexarm_problem(const std::string& design, const std::string& extra = "") {
  return "name = \"t\"\n[plant]\nmodel = \"flexarm\"\n[design]\npoles = [[-5.0, 38.177]]\n" +
         design + extra;
}

class Regression29CliTest : public delaylmi::test::CliTest {
 protected:
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // Built by appending (GCC 12 warns falsely about '"'" + string' with -Wrestrict).
  static std::string quoted(const fs::path& p) {
    std::string q(1, '\'');
    q += p.string();
    q += '\'';
    return q;
  }
  std::string paper_with(const std::string& from, const std::string& to) const {
    std::string text = read(fs::path(DELAYLMI_TEST_DATA_DIR) / ".." / ".." / "problems" /
                            "teleoperation" / "data" / "paper.toml");
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  }
  std::string err() const { return read(dir_ / "stderr"); }
};

bool have_gnuplot() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

}  // namespace

// --- item 3: memory bounded -------------------------------------------------------------------

TEST_F(Regression29CliTest, TeleopSimulateTooLongIsRefusedWithWhatFits) {
  // Before: std::bad_alloc after allocating (exit 1).
  EXPECT_EQ(run("teleop simulate --duration 1e9 --quiet"), 2);
  EXPECT_THAT(err(), HasSubstr("duration <="));
  const fs::path f = write("step.toml", paper_with("step = 2e-4", "step = 1e-12"));
  EXPECT_EQ(run("teleop simulate " + quoted(f) + " --quiet"), 2);
  EXPECT_THAT(err(), HasSubstr("simulation.duration"));
}

TEST_F(Regression29CliTest, StatespaceSimulationSampleCountIsBounded) {
  // Before: 1e7 samples took 1.9 GB (exit 0); 1e18 ended in "vector::reserve" (exit 1).
  for (const char* t_final : {"1e5", "1e16"}) {
    const fs::path f = write(
        "sim.toml",
        std::string(kSmallModel) + "[simulate]\nt_final = " + t_final + "\nsample_time = 0.01\n");
    EXPECT_EQ(run("statespace " + quoted(f) + " --quiet"), 2) << t_final;
    EXPECT_THAT(err(), HasSubstr("sample_time >="));
  }
}

TEST_F(Regression29CliTest, ReceptanceCollocationNodesAreBounded) {
  // Before: std::bad_alloc (exit 1).
  const fs::path f =
      write("nodes.toml", flexarm_problem("Ms = 1.75\n", "[spectrum]\nnodes = 100000\n"));
  EXPECT_EQ(run("receptance " + quoted(f)), 2);
  EXPECT_THAT(err(), HasSubstr("spectrum.nodes"));
  EXPECT_THAT(err(), HasSubstr("nodes <="));
}

TEST_F(Regression29CliTest, PlotDataAreTemporaryUnlessKept) {
  // Before: out.svg.dat was written beside the picture.
  const fs::path f = write("m.toml", kSmallModel);
  const fs::path out = dir_ / "out" / "r.svg";
  fs::create_directories(out.parent_path());
  const int code = run("statespace " + quoted(f) + " --quiet --plot " + quoted(out));
  if (!have_gnuplot()) {
    EXPECT_EQ(code, 1);
  } else {
    ASSERT_EQ(code, 0) << err();
    EXPECT_TRUE(fs::exists(out));
  }
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path(), out) << "unasked file " << e.path();
  const fs::path keep = dir_ / "keep";
  (void)run("statespace " + quoted(f) + " --quiet --plot " + quoted(out) + " --plot-data " +
            quoted(keep));
  EXPECT_TRUE(fs::exists(keep / "response.dat"));
  EXPECT_TRUE(fs::exists(keep / "plot.gp"));
}

// --- item 4: inputs -------------------------------------------------------------------------

TEST_F(Regression29CliTest, StatespaceRejectsUnknownTablesAndKeys) {
  // Before: a misspelt [observer] was ignored (exit 0, no observer).
  const fs::path table =
      write("t.toml", std::string(kSmallModel) + "[obsrever]\npoles = [[-5, 0], [-6, 0]]\n");
  EXPECT_EQ(run("statespace " + quoted(table) + " --quiet"), 2);
  EXPECT_THAT(err(), HasSubstr("obsrever"));
  const fs::path key =
      write("k.toml", std::string(kSmallModel) + "[place]\npoles = [[-5, 0], [-6, 0]]\npole = 1\n");
  EXPECT_EQ(run("statespace " + quoted(key) + " --quiet"), 2);
  EXPECT_THAT(err(), HasSubstr("'pole'"));
}

TEST_F(Regression29CliTest, DirectoryGivenAsFileIsNamed) {
  // Before: "missing key 'A'", "missing table [master]", "[plant] / [receptance]".
  const fs::path d = dir_ / "a_directory.toml";
  fs::create_directories(d);
  for (const std::string command :
       {"statespace", "teleop max-delay", "teleop doa", "receptance", "place"}) {
    EXPECT_EQ(run(command + " " + quoted(d)), 2) << command;
    EXPECT_THAT(err(), HasSubstr("directory")) << command;
  }
}

TEST_F(Regression29CliTest, StatespaceHugeEntryNamesFileAndKey) {
  // Before: "polynomial_roots: coefficients entry (1,1) = -nan is not finite".
  const fs::path f =
      write("huge.toml", "A = [[0, 1e308], [-2, -3]]\nB = [[0], [1]]\nC = [[1, 0]]\n");
  EXPECT_EQ(run("statespace " + quoted(f) + " --quiet"), 2);
  EXPECT_THAT(err(), HasSubstr("huge.toml"));
  EXPECT_THAT(err(), HasSubstr("'A'"));
  EXPECT_THAT(err(), testing::Not(HasSubstr("nan")));
}

TEST_F(Regression29CliTest, TeleopRejectsAMassThatOverflowsTheInertiaBounds) {
  // Before: exit 0, "max delay = 4.567 s" certified for m1 = 1e308.
  const fs::path f = write("m1.toml", paper_with("m1 = 3.9473", "m1 = 1e308"));
  EXPECT_EQ(run("teleop max-delay " + quoted(f) + " --quiet"), 2);
  EXPECT_THAT(err(), HasSubstr("m1"));
}

TEST_F(Regression29CliTest, MsIsOptionalWhereUnusedAndMissingWhereNeeded) {
  // Np = 2N: k is determined, nothing uses Ms. Before: "design.Ms: expected a number" (exit 2).
  const fs::path full = write(
      "full.toml",
      "name = \"t\"\n[plant]\nmodel = \"flexarm\"\n[design]\npoles = [[-5.0, 38.177], [-3, 20]]\n"
      "[spectrum]\nsigma = -60\n");
  EXPECT_EQ(run("receptance " + quoted(full) + " --json " + quoted(dir_ / "r.json")), 0) << err();
  EXPECT_TRUE(nlohmann::json::parse(read(dir_ / "r.json")).contains("k"));
  // Free parameters: the robust design needs Ms, and says it is missing.
  const fs::path free = write("free.toml", flexarm_problem(""));
  EXPECT_EQ(run("receptance " + quoted(free)), 2);
  EXPECT_THAT(err(), HasSubstr("design.Ms: missing"));
  EXPECT_EQ(run("place " + quoted(free) + " --ms-constraint"), 2);
  EXPECT_THAT(err(), HasSubstr("design.Ms: missing"));
}

TEST_F(Regression29CliTest, PlaceRejectsZeroDelayBeforeTheSynthesis) {
  // Before: the synthesis ran and printed its table, then "delay-scale search needs a positive
  // delay" (exit 2).
  const fs::path f =
      write("tau0.toml", flexarm_problem("Ms = 1.75\n", "[feedback]\ntau_f = 0\ntau_g = 0\n"));
  EXPECT_EQ(run("place " + quoted(f)), 2);
  EXPECT_THAT(err(), HasSubstr("--no-delay-scale"));
  EXPECT_EQ(read(dir_ / "stdout"), "");
}

// --- item 5: closed-loop poles ------------------------------------------------------------------

TEST_F(Regression29CliTest, IllConditionedClosedLoopPolesAreAccurateAndFlagged) {
  // Before: eig(A − BK) wrong by up to 6.9e3 relative, nothing said about conditioning.
  const fs::path model = kData / "reliability" / "chain20_closed_loop_poles.toml";
  const fs::path json = dir_ / "out.json";
  ASSERT_EQ(run("statespace " + quoted(model) + " --quiet --json " + quoted(json)), 0) << err();
  const nlohmann::json p = nlohmann::json::parse(read(json))["place"];
  ASSERT_EQ(p["closed_loop_poles"].size(), 20U);
  for (int i = 0; i < 20; ++i) {
    const double want = -20.0 + i;  // sorted ascending
    const auto& got = p["closed_loop_poles"][i];
    // The balanced solver's error here is ≈ 5e-3 relative (condition numbers up to 5e13).
    EXPECT_LE(std::abs(std::complex<double>(got[0].get<double>(), got[1].get<double>()) - want),
              5e-2 * std::abs(want))
        << i;
  }
  EXPECT_LE(p["max_pole_error"].get<double>(), 5e-2);
  EXPECT_TRUE(p["closed_loop_ill_conditioned"].get<bool>());
  ASSERT_EQ(p["closed_loop_condition"].size(), 20U);
  EXPECT_GT(p["closed_loop_condition"][5].get<double>(), 1e10);
  EXPECT_EQ(p["closed_loop_error_bound"].size(), 20U);
}
