#pragma once
/// \file
/// A GoogleTest fixture for running the `delaylmi` program (DELAYLMI_CLI_PATH) in a scratch
/// directory: exit code from run(), stdout/stderr kept in files, read() to inspect them.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

namespace delaylmi::test {

class CliTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("delaylmi_cli_" + std::to_string(::getpid()) + "_" +
            testing::UnitTest::GetInstance()->current_test_info()->test_suite_name() + "_" +
            testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  // Runs the CLI with `args`, returns its exit code; stdout and stderr go to files in dir_.
  // `env` ("NAME=value ...") is put before the command.
  [[nodiscard]] int run(const std::string& args, const std::string& env = "") const {
    return run_program(DELAYLMI_CLI_PATH, args, env);
  }

  // The same for another executable.
  [[nodiscard]] int run_program(const std::string& program, const std::string& args,
                                const std::string& env = "") const {
    const std::string cmd = env + " '" + program + "' " + args + " > '" +
                            (dir_ / "stdout").string() + "' 2> '" + (dir_ / "stderr").string() +
                            "'";
    const int status = std::system(cmd.c_str());  // NOLINT(cert-env33-c): test harness
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  [[nodiscard]] std::string read(const std::filesystem::path& p) const {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  std::filesystem::path dir_;
};

}  // namespace delaylmi::test
