// The flexible-arm data: the built-in default agrees with problems/flexarm/data/flexarm.toml,
// the model matrices (docs/receptance.md §7) match reference values, and bad files give clear
// errors.
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "analysis/receptance/invalid_input.hpp"
#include "problems/flexarm/flexarm.hpp"
#include "problems/flexarm/receptance_problem.hpp"

namespace {

namespace flexarm = delaylmi::problems::flexarm;
using delaylmi::analysis::receptance::InvalidInput;

TEST(FlexArmDataTest, BuiltinAgreesWithDataFile) {
  const auto a = flexarm::builtin_data();
  const auto b = flexarm::load_data(flexarm::data_file());
  ASSERT_EQ(a.parameters.size(), b.parameters.size());
  for (const auto& [name, p] : a.parameters) {
    ASSERT_EQ(b.parameters.count(name), 1U) << name;
    const auto& q = b.parameters.at(name);
    EXPECT_EQ(p.value, q.value) << name;
    EXPECT_EQ(p.printed, q.printed) << name;
    EXPECT_EQ(p.unit, q.unit) << name;
    EXPECT_EQ(p.recovered, q.recovered) << name;
  }
  EXPECT_EQ(a.tau_f.value, b.tau_f.value);
  EXPECT_EQ(a.tau_g.value, b.tau_g.value);
  EXPECT_EQ(a.open_loop_poles, b.open_loop_poles);
  EXPECT_EQ(a.delay_neglecting_poles, b.delay_neglecting_poles);
  for (int n = 1; n <= 2; ++n) {
    const auto& x = a.test_case(n);
    const auto& y = b.test_case(n);
    EXPECT_EQ(x.poles, y.poles);
    EXPECT_EQ(x.ms, y.ms);
    EXPECT_EQ(x.k0, y.k0);
    EXPECT_EQ(x.k0_printed, y.k0_printed);
    EXPECT_EQ(x.k, y.k);
    EXPECT_EQ(x.k_printed, y.k_printed);
    EXPECT_EQ(x.k_recovered, y.k_recovered);
    EXPECT_EQ(x.roots_k0, y.roots_k0);
    EXPECT_EQ(x.roots_k, y.roots_k);
    EXPECT_EQ(x.modes_k, y.modes_k);
  }
  EXPECT_THROW((void)a.test_case(3), InvalidInput);
}

TEST(FlexArmDataTest, ModelMatricesMatchReference) {
  const auto s = flexarm::model(flexarm::builtin_data());
  // Reference values to 6 significant digits.
  EXPECT_NEAR(s.M(0, 0), 4.73920e-3, 5e-9);
  EXPECT_NEAR(s.M(0, 1), 2.76675e-4, 5e-10);
  EXPECT_EQ(s.M(0, 1), s.M(1, 0));
  EXPECT_NEAR(s.M(1, 1), 1.68000e-4, 5e-10);
  EXPECT_NEAR(s.K(0, 0), 0.4456997, 5e-8);
  EXPECT_NEAR(s.K(0, 1), -0.1772, 1e-15);
  EXPECT_NEAR(s.K(1, 1), 0.19316577, 5e-9);
  EXPECT_EQ(s.C(1, 1), 3.0e-4);
  EXPECT_EQ(s.B, Eigen::Vector2d(1, 0));
  EXPECT_NO_THROW(s.validate());
}

TEST(FlexArmDataTest, BadDataFileNamesTheKey) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("delaylmi_flexarm_bad_" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream out(path);
    out << "[parameters]\nks = { value = \"x\", printed = \"0.1772\" }\n";
  }
  try {
    (void)flexarm::load_data(path);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("parameters.ks.value"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(ReceptanceProblemTest, ParsesPlantDelaysDesign) {
  const auto p = flexarm::parse_receptance_problem(R"(
name = "tiny"
[plant]
M = [[1, 0], [0, 2]]
C = [[0.1, 0], [0, 0.1]]
K = [[3, -1], [-1, 2]]
B = [1, 0]
[feedback]
tau_f = 0.01
tau_g = 0.02
[design]
poles = [[-2, 3], [-4, 0]]
Ms = 1.8
optimizer = "nlopt"
objective = "design"
seed = 5
)",
                                                   "tiny.toml",
                                                   ".");
  EXPECT_EQ(p.name, "tiny");
  ASSERT_TRUE(p.plant.has_value());
  EXPECT_EQ(p.plant->M(1, 1), 2);
  EXPECT_EQ(p.delays.tau_g, 0.02);
  ASSERT_EQ(p.poles.size(), 2U);
  EXPECT_EQ(p.poles[1], std::complex<double>(-4, 0));
  EXPECT_EQ(p.design.target_ms, 1.8);
  EXPECT_EQ(p.optimizer, delaylmi::analysis::receptance::OptimizerKind::kNlopt);
  EXPECT_EQ(p.design.objective, delaylmi::analysis::receptance::DesignObjective::kMinGainNorm);
  EXPECT_EQ(p.design.seed, 5U);
}

// Each bad input names its key.
TEST(ReceptanceProblemTest, BadInputNamesTheKey) {
  const auto expect_error = [](const std::string& text, const std::string& needle) {
    try {
      (void)flexarm::parse_receptance_problem(text, "bad.toml", ".");
      ADD_FAILURE() << "expected InvalidInput mentioning " << needle;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const std::string design = "[design]\npoles = [[-5, 38.177]]\nMs = 1.75\n";
  expect_error(
      "[plant]\nM = [[1, 0], [0.5, 1]]\nC = [[0,0],[0,0]]\nK = [[1,0],[0,1]]\nB = [1, "
      "0]\n[feedback]\ntau_f = 0\ntau_g = 0\n" +
          design,
      "M is not symmetric");
  expect_error(
      "[plant]\nM = [[1, 0], [0, 0]]\nC = [[0,0],[0,0]]\nK = [[1,0],[0,1]]\nB = [1, "
      "0]\n[feedback]\ntau_f = 0\ntau_g = 0\n" +
          design,
      "M is not positive definite");
  expect_error(
      "[plant]\nM = [[1, 0], [0, 1]]\nC = [[0,0],[0,0]]\nK = [[1,2],[0,1]]\nB = [1, "
      "0]\n[feedback]\ntau_f = 0\ntau_g = 0\n" +
          design,
      "K is not symmetric");
  expect_error("[plant]\nmodel = \"flexarm\"\n[feedback]\ntau_f = -0.1\n" + design, "tau_f = -0.1");
  expect_error("[plant]\nmodel = \"flexarm\"\n[design]\npoles = [[-5, 38.177]]\nMs = 0.5\n",
               "Ms = 0.5");
  expect_error("[plant]\nmodel = \"flexarm\"\n[design]\npoles = [[-5]]\nMs = 2\n",
               "design.poles[0]");
  expect_error("[plant]\nmodel = \"robot\"\n" + design, "plant.model");
  expect_error("[plant]\nmodel = \"flexarm\"\n" + design + "optimizer = \"cmaes\"\n",
               "design.optimizer");
  expect_error("[plant]\nmodel = \"flexarm\"\n" + design + "colour = 3\n", "design.colour");
  expect_error("[plant\n", "bad.toml:1");
}

TEST(ReceptanceProblemTest, MalformedReceptanceTables) {
  const std::string dir = DELAYLMI_TEST_DATA_DIR "/receptance";
  const auto expect_error = [&](const std::string& file, const std::string& needle) {
    try {
      (void)flexarm::read_receptance_csv(dir + "/" + file);
      ADD_FAILURE() << file << ": expected InvalidInput";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("bad_number.csv", ":4: column 3");
  expect_error("bad_columns.csv", ":3: 4 columns");
  expect_error("bad_order.csv", ":4: omega = 1 does not increase");
  expect_error("missing.csv", "cannot open");
  const auto m = flexarm::read_receptance_csv(dir + "/tiny.csv");
  EXPECT_EQ(m.omega.size(), 3);
  EXPECT_EQ(m.r.cols(), 2);
  EXPECT_EQ(m.r(1, 1), std::complex<double>(0.5, -0.25));
}

}  // namespace
