// Start-up of the `delaylmi` process: what it maps before it does any work.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

using StartupCliTest = delaylmi::test::CliTest;

// Ipopt (with MUMPS, SCOTCH and a second BLAS) and NLopt are loaded by dlopen only when the
// receptance optimiser asks for them (analysis/nlp/src/ipopt_solver.cpp, nlopt_on_demand.cpp),
// and with the static CHOLMOD so is METIS, when CHOLMOD first asks for its ordering
// (external/metis_on_demand.cpp): an SDP solve whose analysis takes AMD maps none of them. The
// run-time linker's own trace (LD_DEBUG=libs) lists every library it looks up, dlopen included.
TEST_F(StartupCliTest, AnSdpSolveDoesNotLoadIpoptNloptOrMetis) {
  const std::string file = std::string(DELAYLMI_TEST_DATA_DIR) + "/sdplib/truss1.dat-s";
  ASSERT_EQ(run("sdp solve --quiet '" + file + "'", "LD_DEBUG=libs"), 0) << read(dir_ / "stderr");
  const std::string trace = read(dir_ / "stderr");
  ASSERT_NE(trace.find("find library="), std::string::npos)
      << "no run-time linker trace: LD_DEBUG not honoured?\n"
      << trace;
  EXPECT_EQ(trace.find("libipopt"), std::string::npos) << trace;
  EXPECT_EQ(trace.find("libdmumps"), std::string::npos) << trace;
  EXPECT_EQ(trace.find("libnlopt"), std::string::npos) << trace;
#ifdef DELAYLMI_METIS_ON_DEMAND
  EXPECT_EQ(trace.find("libmetis"), std::string::npos) << trace;
#endif
}

// Only the command named by the first argument is built (cli/main.cpp); --help, --version and
// unknown words get every command, so the top level still lists all six and rejects a typo.
TEST_F(StartupCliTest, TopLevelHelpListsEveryCommand) {
  ASSERT_EQ(run("--help"), 0) << read(dir_ / "stderr");
  const std::string help = read(dir_ / "stdout");
  for (const char* name : {"sdp", "reproduce", "receptance", "place", "statespace", "teleop"}) {
    EXPECT_NE(help.find(std::string("\n  ") + name + " "), std::string::npos)
        << name << "\n"
        << help;
  }
  EXPECT_EQ(run("sdpx solve"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("A subcommand is required"), std::string::npos)
      << read(dir_ / "stderr");
  EXPECT_EQ(run("--version"), 0);
  EXPECT_NE(read(dir_ / "stdout").find("delaylmi "), std::string::npos);
}

// The heap on huge pages (cli/heap_pages.cpp) is a memory policy only: the same problem gives
// bit-identical results with it switched off.
TEST_F(StartupCliTest, HugeHeapPagesDoNotChangeResults) {
  const std::string file = std::string(DELAYLMI_TEST_DATA_DIR) + "/sdplib/theta1.dat-s";
  auto solve = [&](const std::string& env) {
    const std::string out = (dir_ / "out.json").string();
    EXPECT_EQ(run("sdp solve --quiet '" + file + "' --json '" + out + "'", env), 0)
        << read(dir_ / "stderr");
    return nlohmann::json::parse(read(out));
  };
  const auto with = solve("");
  const auto without = solve("DELAYLMI_NO_HUGE_PAGES=1");
  for (const char* key : {"status", "iterations", "primal_objective", "dual_objective",
                          "relative_gap", "primal_infeasibility", "dual_infeasibility"}) {
    EXPECT_EQ(with.at(key), without.at(key)) << key;
  }
}

// OpenBLAS's worker threads start only when a solve asks for them (cli/blas_threads.cpp), and
// a thread count in the user's environment still rules. `process_threads` in the JSON is the
// process's own count (/proc/self/status) at the end of the solve; results agree throughout.
TEST_F(StartupCliTest, BlasWorkerThreadsStartOnlyWhenAskedFor) {
  const std::string file = std::string(DELAYLMI_TEST_DATA_DIR) + "/sdplib/theta1.dat-s";
  const std::string no_env = "env -u OPENBLAS_NUM_THREADS -u GOTO_NUM_THREADS -u OMP_NUM_THREADS";
  auto solve = [&](const std::string& env, const std::string& threads) {
    const std::string out = (dir_ / "out.json").string();
    EXPECT_EQ(run("sdp solve --quiet '" + file + "' " + threads + " --json '" + out + "'", env), 0)
        << read(dir_ / "stderr");
    return nlohmann::json::parse(read(out));
  };
  const auto one = solve(no_env, "");
  EXPECT_EQ(one.at("process_threads"), 1) << "a BLAS worker was started at load time";
  const auto empty = solve(no_env + " OPENBLAS_NUM_THREADS=", "");
  EXPECT_EQ(empty.at("process_threads"), 1) << "an empty OPENBLAS_NUM_THREADS started workers";
  const auto two = solve(no_env, "--threads 2");
  EXPECT_EQ(two.at("process_threads"), 2);
  const auto from_env = solve(no_env + " OPENBLAS_NUM_THREADS=2", "--threads 0");
  EXPECT_EQ(from_env.at("process_threads"), 2) << "the environment's thread count was overridden";
  const double p = one.at("primal_objective").get<double>();
  for (const auto* j : {&two, &from_env}) {
    EXPECT_EQ(j->at("status"), one.at("status"));
    EXPECT_NEAR(j->at("primal_objective").get<double>(), p, 1e-8 * std::abs(p));
  }
}

}  // namespace
