// `delaylmi sweep`: exit codes, the results file and its resumption, JSON keys (not the wording).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

namespace {

// The numbers of the data lines of a gnuplot data file (comments skipped); an empty line
// (a block's end) is an empty row.
std::vector<std::vector<double>> data_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '#') continue;
    std::istringstream words(line);
    std::vector<double> row;
    std::string w;
    while (words >> w) row.push_back(w == "NaN" ? std::nan("") : std::stod(w));
    rows.push_back(row);
  }
  return rows;
}

std::string doa_sweep(const std::string& table) {
  std::ifstream in(fs::path(DELAYLMI_TEST_DATA_DIR) / ".." / ".." / "problems" / "teleoperation" /
                   "data" / "sweep_gains.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.substr(0, text.find("[sweep]")) + "[sweep]\ncommand = \"teleop doa\"\ndelay = 1.0\n" +
         table;
}

}  // namespace

TEST_F(SweepCliTest, PlotsTheMapOfEveryPointOfTheResumedFile) {
  const fs::path file = dir_ / "map.toml";
  std::ofstream(file) << doa_sweep(
      "mark = [[0.3, 3.0]]\n[[sweep.axis]]\nkeys = [\"controller.K_m\", \"controller.K_s\"]\n"
      "values = [-0.3, 0.3]\n[[sweep.axis]]\nkey = \"controller.alpha_m\"\nvalues = [2.0, 3.0]\n");
  const fs::path csv = dir_ / "map.csv";
  const fs::path json = dir_ / "map.json";
  const fs::path png = dir_ / "map.png";
  const fs::path data = dir_ / "plot-data";
  ASSERT_EQ(run("sweep '" + file.string() + "' --jobs 2 --limit 3 --out '" + csv.string() + "'"), 0)
      << read(dir_ / "stderr");
  const int code = run("sweep '" + file.string() + "' --jobs 2 --out '" + csv.string() + "' --json '" +
                       json.string() + "' --plot '" + png.string() + "' --plot-data '" +
                       data.string() + "'");
  const bool gnuplot = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
  ASSERT_EQ(code, gnuplot ? 0 : 1) << read(dir_ / "stderr");
  if (gnuplot) {
    EXPECT_GT(fs::file_size(png), 0U);
  }
  const nlohmann::json j = nlohmann::json::parse(read(json));
  ASSERT_EQ(j["computed"], 1);  // point 3 now, points 0–2 from the file: all four on the map
  ASSERT_EQ(j["points"].size(), 4U);
  // map.dat: one block per K (x), one line per alpha (y): x y x_low x_high y_low y_high value.
  const auto rows = data_rows(read(data / "map.dat"));
  ASSERT_EQ(rows.size(), 6U);
  EXPECT_TRUE(rows[2].empty());
  EXPECT_TRUE(rows[5].empty());
  const std::vector<std::vector<double>> cells = {{-0.3, 2.0, -0.6, 0.0, 1.5, 2.5},
                                                  {-0.3, 3.0, -0.6, 0.0, 2.5, 3.5},
                                                  {0.3, 2.0, 0.0, 0.6, 1.5, 2.5},
                                                  {0.3, 3.0, 0.0, 0.6, 2.5, 3.5}};
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& row = rows[k < 2 ? k : k + 1];
    ASSERT_EQ(row.size(), 7U) << k;
    for (std::size_t c = 0; c < 6; ++c) EXPECT_NEAR(row[c], cells[k][c], 1e-15) << k << ' ' << c;
    const nlohmann::json& v = j["points"][k]["delta_max"];
    if (k < 2) {  // K = −0.3: invalid data, no value
      EXPECT_EQ(j["points"][k]["status"], "invalid_input");
      EXPECT_TRUE(std::isnan(row[6]));
    } else {
      ASSERT_TRUE(v.is_number()) << k;
      EXPECT_EQ(row[6], v.get<double>()) << k;  // 17 digits: the same double
    }
  }
  // The points without a value are drawn apart; the mark is where the file puts it.
  const auto missing = data_rows(read(data / "missing.dat"));
  ASSERT_EQ(missing.size(), 2U);  // the two invalid points, as cells
  EXPECT_EQ(missing[0][0], -0.3);
  EXPECT_EQ(missing[1][1], 3.0);
  const auto marks = data_rows(read(data / "marks.dat"));
  ASSERT_EQ(marks.size(), 1U);
  EXPECT_EQ(marks[0], (std::vector<double>{0.3, 3.0}));
  EXPECT_NE(read(data / "plot.gp").find("'controller.K_m = controller.K_s'"), std::string::npos);
}

TEST_F(SweepCliTest, PlotsALineOverOneAxisAndRefusesThreeAxes) {
  const fs::path one = dir_ / "one.toml";
  std::ofstream(one) << doa_sweep("[[sweep.axis]]\nkey = \"controller.K_m\"\nvalues = [-0.3, 0.3]\n");
  const fs::path data = dir_ / "line-data";
  const int code = run("sweep '" + one.string() + "' --quiet --plot '" + (dir_ / "line.svg").string() +
                       "' --plot-data '" + data.string() + "'");
  EXPECT_EQ(code, std::system("command -v gnuplot > /dev/null 2>&1") == 0 ? 0 : 1);
  const auto rows = data_rows(read(data / "line.dat"));
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0][0], -0.3);
  EXPECT_TRUE(std::isnan(rows[0][1]));
  EXPECT_GT(rows[1][1], 0.0);
  // Three axes: refused before any point runs (no results file).
  const fs::path three = dir_ / "three.toml";
  std::ofstream(three) << doa_sweep(
      "[[sweep.axis]]\nkey = \"controller.K_m\"\nvalues = [0.3]\n[[sweep.axis]]\nkey = "
      "\"controller.K_s\"\nvalues = [0.3]\n[[sweep.axis]]\nkey = \"controller.alpha_m\"\nvalues = [3.0]\n");
  EXPECT_EQ(run("sweep '" + three.string() + "' --plot '" + (dir_ / "x.png").string() + "' --out '" +
                (dir_ / "three.csv").string() + "'"),
            2);
  EXPECT_NE(read(dir_ / "stderr").find("3 axes"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "three.csv"));
}
