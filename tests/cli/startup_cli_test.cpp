// Start-up of the `delaylmi` process: what it maps before it does any work.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

using StartupCliTest = delaylmi::test::CliTest;

// Ipopt (with MUMPS, SCOTCH and a second BLAS) is loaded by dlopen only when the receptance
// optimiser asks for it (analysis/nlp/src/ipopt_solver.cpp): an SDP solve never maps it. The
// run-time linker's own trace (LD_DEBUG=libs) lists every library it looks up, dlopen included.
TEST_F(StartupCliTest, AnSdpSolveDoesNotLoadIpopt) {
  const std::string file = std::string(DELAYLMI_TEST_DATA_DIR) + "/sdplib/truss1.dat-s";
  ASSERT_EQ(run("sdp solve --quiet '" + file + "'", "LD_DEBUG=libs"), 0) << read(dir_ / "stderr");
  const std::string trace = read(dir_ / "stderr");
  ASSERT_NE(trace.find("find library="), std::string::npos)
      << "no run-time linker trace: LD_DEBUG not honoured?\n"
      << trace;
  EXPECT_EQ(trace.find("libipopt"), std::string::npos) << trace;
  EXPECT_EQ(trace.find("libdmumps"), std::string::npos) << trace;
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

}  // namespace
