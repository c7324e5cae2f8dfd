#include "commands/json_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <system_error>

#include <fmt/core.h>

#include "commands/commands.hpp"

namespace delaylmi::cli {

CLI::Option* add_json_option(CLI::App* cmd, std::string& path, const std::string& what) {
  return cmd->add_option("--json", path, "Write " + what + " as JSON to this file ('-': stdout)")
      ->check(CLI::Validator(
          [](std::string& p) -> std::string {
            if (p.empty() || p == "-") return {};
            std::error_code ec;
            const bool existed = std::filesystem::exists(p, ec);
            if (existed && std::filesystem::is_directory(p, ec)) return "is a directory";
            {
              std::ofstream probe(p, std::ios::app);
              if (!probe) {
                return fmt::format("cannot open {} for writing ({})", p, std::strerror(errno));
              }
            }
            if (!existed) std::filesystem::remove(p, ec);
            return {};
          },
          "PATH", "writable"));
}

void write_json(const std::string& path, const nlohmann::json& j) {
  if (path.empty()) return;
  if (path == "-") {
    std::cout << j.dump(2) << '\n' << std::flush;
    return;
  }
  std::ofstream out(path);
  if (out) out << j.dump(2) << '\n';
  if (!out) {
    fmt::print(stderr, "error: --json {}: cannot write\n", path);
    throw CLI::RuntimeError(kExitFailure);
  }
}

}  // namespace delaylmi::cli
