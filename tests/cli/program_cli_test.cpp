// The program as a whole: --version, and the one piece of process-wide state it sets, OpenBLAS's
// thread count (cli/blas_threads.cpp).
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sched.h>

#include "support/cli.hpp"

namespace delaylmi::test {
namespace {

using testing::HasSubstr;

class ProgramCliTest : public CliTest {
 protected:
  [[nodiscard]] std::string control1() const {
    return std::string(DELAYLMI_TEST_DATA_DIR) + "/sdplib/control1.dat-s";
  }
  [[nodiscard]] nlohmann::json json() const {
    return nlohmann::json::parse(read(dir_ / "out.json"));
  }
};

int cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof set, &set);
  return CPU_COUNT(&set);
}

TEST_F(ProgramCliTest, VersionNamesTheProgramAndItsDependencies) {
  ASSERT_EQ(run("--version"), 0);
  const std::string out = read(dir_ / "stdout");
  EXPECT_THAT(out, HasSubstr("delaylmi " DELAYLMI_VERSION));
  for (const char* name : {"Eigen", "OpenBLAS", "CHOLMOD", "Ipopt", "NLopt"}) {
    EXPECT_THAT(out, HasSubstr(name));
  }
}

// One OpenBLAS thread unless asked; N when asked; the environment's count for 0.
TEST_F(ProgramCliTest, BlasThreadsAreOneByDefaultAndWhatIsAsked) {
  ASSERT_EQ(
      run("sdp solve " + control1() + " --quiet --json out.json", "cd '" + dir_.string() + "' &&"),
      0);
  EXPECT_EQ(json().at("threads"), 1);
  ASSERT_EQ(run("sdp solve " + control1() + " --quiet --threads 0 --json out.json",
                "cd '" + dir_.string() + "' && OPENBLAS_NUM_THREADS=1"),
            0);
  EXPECT_EQ(json().at("threads"), 1) << "--threads 0 did not take the environment's count";
  if (cpus() >= 2) {
    ASSERT_EQ(run("sdp solve " + control1() + " --quiet --threads 2 --json out.json",
                  "cd '" + dir_.string() + "' &&"),
              0);
    EXPECT_EQ(json().at("threads"), 2);
  }
}

// More threads than CPUs is refused at once with the limit named (it used to hang).
TEST_F(ProgramCliTest, TooManyThreadsAreRefused) {
  EXPECT_EQ(run("sdp solve " + control1() + " --threads 700"), 2);
  EXPECT_THAT(read(dir_ / "stderr"), HasSubstr("--threads 700"));
  EXPECT_THAT(read(dir_ / "stderr"), HasSubstr("CPUs"));
  EXPECT_EQ(run("sdp solve " + control1() + " --threads -1"), 2);
}

}  // namespace
}  // namespace delaylmi::test
