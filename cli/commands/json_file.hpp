#pragma once
/// \file
/// `--json PATH` of every command: one option (checked when parsed) and one writer.
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace delaylmi::cli {

/// Adds `--json PATH` to `cmd` ('-': stdout). The path is checked when the command line is
/// parsed — an existing file can be opened for writing, a new one's directory lets us create
/// it (checked without creating the file) — so a bad path is an invalid-input error (exit 2)
/// before any work, not a loss at the end.
CLI::Option* add_json_option(CLI::App* cmd, std::string& path, const std::string& what);

/// Writes `j` (indented): nothing for an empty path, stdout for "-", else the file. If the file
/// cannot be written after all, prints "error: --json PATH: cannot write" and throws
/// CLI::RuntimeError(kExitFailure).
void write_json(const std::string& path, const nlohmann::json& j);

}  // namespace delaylmi::cli
