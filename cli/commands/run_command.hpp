#pragma once
/// \file
/// The one way a command runs its work: the error handling, the exit code and the `--json`
/// output shared by every command's callback.
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "commands/commands.hpp"

namespace delaylmi::cli {

/// A command's work: returns its exit code (ExitCode) and fills `json` with the `--json`
/// document (left null: nothing is written, e.g. when the input was rejected).
using CommandWork = std::function<int(nlohmann::json& json)>;

/// Runs `work` for the command `name` ("place FILE", "teleop doa", ...):
///  - std::invalid_argument (bad input, rejected before any work): "error: WHAT", exit 2;
///  - std::bad_alloc: "error: NAME: out of memory", exit `out_of_memory_exit`;
///  - another std::exception: "error: NAME: WHAT", exit 1.
/// When `work` returns, its JSON is written to `json_path` (json_file.hpp's write_json: nothing
/// for an empty path, stdout for "-"), whatever the exit code. A non-zero exit code is thrown as
/// CLI::RuntimeError(code), which main() returns.
void run_command(const std::string& name,
                 const std::string& json_path,
                 const CommandWork& work,
                 int out_of_memory_exit = kExitFailure);

}  // namespace delaylmi::cli
