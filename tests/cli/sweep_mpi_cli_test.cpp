// `mpirun -np 3 delaylmi sweep`: rank 0 hands out the points, ranks 1 and 2 compute; the results
// file holds the same rows (to the bit, timings aside) as a sweep on one machine, and a rerun
// resumes. Runs where the program is built with MPI, outside the sanitizer build.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;

class SweepMpiCliTest : public delaylmi::test::CliTest {};

// The rows of a results file sorted by index, without the `seconds` column (the 3rd from last).
[[maybe_unused]] std::vector<std::string> rows_without_seconds(const std::string& text) {
  std::vector<std::string> rows;
  std::size_t pos = text.find('\n') + 1;  // after the header
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    std::string row = text.substr(pos, end - pos);
    pos = end + 1;
    // index,...,sdps,seconds,error: drop `seconds`, the second-last field outside quotes.
    std::vector<std::size_t> commas;
    bool quoted = false;
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (row[i] == '"') quoted = !quoted;
      if (row[i] == ',' && !quoted) commas.push_back(i);
    }
    const std::size_t before = commas[commas.size() - 2];
    row.erase(before, commas.back() - before);
    rows.push_back(row);
  }
  std::sort(rows.begin(), rows.end(), [](const std::string& a, const std::string& b) {
    return std::stoi(a) < std::stoi(b);
  });
  return rows;
}

}  // namespace

TEST_F(SweepMpiCliTest, ThreeRanksGiveTheRowsOfOneMachineAndResume) {
#ifndef DELAYLMI_TEST_MPIRUN
  GTEST_SKIP() << "delaylmi is built without MPI here, or with the sanitizers";
#else
  std::ifstream in(fs::path(DELAYLMI_TEST_DATA_DIR) / ".." / ".." / "problems" / "teleoperation" /
                   "data" / "sweep_gains.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = text.substr(0, text.find("[sweep]"));
  text += "[sweep]\ncommand = \"teleop doa\"\ndelay = 1.0\n[[sweep.axis]]\nkey = "
          "\"controller.K_m\"\nvalues = [0.3, 0.25, 0.2]\n[[sweep.axis]]\nkey = "
          "\"controller.alpha_m\"\nvalues = [2.0, 3.0]\n";
  const fs::path file = dir_ / "sweep.toml";
  std::ofstream(file) << text;
  const fs::path one = dir_ / "one.csv";
  const fs::path mpi = dir_ / "mpi.csv";
  ASSERT_EQ(run("sweep '" + file.string() + "' --jobs 1 --quiet --out '" + one.string() + "'"), 0)
      << read(dir_ / "stderr");
  const std::string mpirun = std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '") +
                             DELAYLMI_TEST_MPIRUN + "' --oversubscribe -np 3";
  // Two points first, then the rest: the second run resumes from the file.
  ASSERT_EQ(run_program(DELAYLMI_CLI_PATH,
                        "sweep '" + file.string() + "' --limit 2 --out '" + mpi.string() + "'",
                        mpirun),
            0)
      << read(dir_ / "stderr") << read(dir_ / "stdout");
  EXPECT_NE(read(dir_ / "stdout").find("3 MPI ranks"), std::string::npos) << read(dir_ / "stdout");
  ASSERT_EQ(run_program(DELAYLMI_CLI_PATH, "sweep '" + file.string() + "' --out '" + mpi.string() + "'",
                        mpirun),
            0)
      << read(dir_ / "stderr");
  EXPECT_NE(read(dir_ / "stdout").find("2 points were already in"), std::string::npos);
  const auto a = rows_without_seconds(read(one));
  const auto b = rows_without_seconds(read(mpi));
  ASSERT_EQ(a.size(), 6U);
  EXPECT_EQ(a, b);
#endif
}
