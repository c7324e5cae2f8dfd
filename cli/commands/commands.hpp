#pragma once
/// \file
/// Sub-command registration. Each command lives in cli/commands/<command>.cpp and adds itself
/// to the app; its callback throws CLI::RuntimeError(exit_code) to report failure.

#include <CLI/CLI.hpp>

namespace delaylmi::cli {

/// Exit codes shared by every command.
enum ExitCode : int {
  kExitOk = 0,            // solved, or certified infeasible
  kExitFailure = 1,       // the method ran but did not reach a certified answer
  kExitInvalidInput = 2,  // bad file, bad option, bad data
};

void register_sdp(CLI::App& app);
void register_reproduce(CLI::App& app);
void register_receptance(CLI::App& app);
void register_statespace(CLI::App& app);
void register_teleop(CLI::App& app);
void register_place(CLI::App& app);
void register_sweep(CLI::App& app);
void register_delay(CLI::App& app);
void add_teleop_simulate(CLI::App& teleop);

}  // namespace delaylmi::cli
