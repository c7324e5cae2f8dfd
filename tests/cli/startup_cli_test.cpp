// Start-up of the `delaylmi` process: what it maps before it does any work.
#include <elf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

using StartupCliTest = delaylmi::test::CliTest;

#ifdef DELAYLMI_STATIC_PROGRAM
// The program header types of an x86-64 ELF executable (PT_INTERP: it names a run-time linker;
// PT_DYNAMIC: it has dynamic linking information); empty if `path` is not one.
std::vector<Elf64_Word> program_header_types(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  Elf64_Ehdr header{};
  if (!in.read(reinterpret_cast<char*>(&header), sizeof header) ||
      std::string(reinterpret_cast<const char*>(header.e_ident), SELFMAG) != ELFMAG ||
      header.e_ident[EI_CLASS] != ELFCLASS64 || header.e_phentsize != sizeof(Elf64_Phdr)) {
    return {};
  }
  std::vector<Elf64_Word> types;
  for (int i = 0; i < header.e_phnum; ++i) {
    Elf64_Phdr ph{};
    in.seekg(static_cast<std::streamoff>(header.e_phoff + i * sizeof ph));
    if (!in.read(reinterpret_cast<char*>(&ph), sizeof ph)) return {};
    types.push_back(ph.p_type);
  }
  return types;
}

bool has(const std::vector<Elf64_Word>& types, Elf64_Word type) {
  return std::find(types.begin(), types.end(), type) != types.end();
}
#endif

// Ipopt (with MUMPS, SCOTCH and a second BLAS) and NLopt are loaded by dlopen only when the
// receptance optimiser asks for them (analysis/nlp/src/ipopt_solver.cpp, nlopt_on_demand.cpp),
// and with the static CHOLMOD so is METIS, when CHOLMOD first asks for its ordering
// (external/metis_on_demand.cpp): an SDP solve whose analysis takes AMD maps none of them. The
// run-time linker's own trace (LD_DEBUG=libs) lists every library it looks up, dlopen included.
// With the static `delaylmi` (cli/CMakeLists.txt), that executable has no run-time linker at
// all (no PT_INTERP, no PT_DYNAMIC: it maps no library), and the trace is its dynamic twin's.
TEST_F(StartupCliTest, AnSdpSolveDoesNotLoadIpoptNloptOrMetis) {
  std::string dynamic_program = DELAYLMI_CLI_PATH;
#ifdef DELAYLMI_STATIC_PROGRAM
  const auto types = program_header_types(DELAYLMI_CLI_PATH);
  ASSERT_FALSE(types.empty()) << DELAYLMI_CLI_PATH << " is not an x86-64 ELF executable";
  EXPECT_FALSE(has(types, PT_INTERP)) << "the static delaylmi names a run-time linker";
  EXPECT_FALSE(has(types, PT_DYNAMIC)) << "the static delaylmi has dynamic linking information";
  dynamic_program = DELAYLMI_NLP_PROGRAM_PATH;
  EXPECT_TRUE(has(program_header_types(dynamic_program), PT_INTERP)) << dynamic_program;
#endif
  const std::string file = std::string(DELAYLMI_TEST_DATA_DIR) + "/sdplib/truss1.dat-s";
  ASSERT_EQ(run_program(dynamic_program, "sdp solve --quiet '" + file + "'", "LD_DEBUG=libs"), 0)
      << read(dir_ / "stderr");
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

#ifdef DELAYLMI_STATIC_PROGRAM
// The static `delaylmi` hands `receptance` and `reproduce` to delaylmi-nlp beside it
// (cli/delegate/to_nlp_program.cpp), argv[0] included: the usage line names the program the
// user ran. Without the twin, those two commands fail with a message naming it, and every other
// command still runs.
TEST_F(StartupCliTest, NloptAndIpoptCommandsRunInTheDynamicTwin) {
  ASSERT_EQ(run("receptance --help"), 0) << read(dir_ / "stderr");
  EXPECT_NE(read(dir_ / "stdout").find(std::string("Usage: ") + DELAYLMI_CLI_PATH + " receptance"),
            std::string::npos)
      << read(dir_ / "stdout");

  const std::filesystem::path lone = dir_ / "lone";
  std::filesystem::create_directories(lone);
  std::filesystem::copy_file(DELAYLMI_CLI_PATH, lone / "delaylmi");
  std::filesystem::permissions(lone / "delaylmi", std::filesystem::perms::owner_all);
  const std::string lone_program = (lone / "delaylmi").string();
  const auto lone_run = [&](const std::string& args) { return run_program(lone_program, args); };
  EXPECT_EQ(lone_run("receptance --help"), 1);
  const std::string error = read(dir_ / "stderr");
  EXPECT_NE(error.find((lone / "delaylmi-nlp").string()), std::string::npos) << error;
  EXPECT_NE(error.find("could not be started"), std::string::npos) << error;
  EXPECT_EQ(lone_run("reproduce --help"), 1);
  const std::string file = std::string(DELAYLMI_TEST_DATA_DIR) + "/sdplib/truss1.dat-s";
  EXPECT_EQ(lone_run("sdp solve --quiet '" + file + "'"), 0) << read(dir_ / "stderr");
}
#endif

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
