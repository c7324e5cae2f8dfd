#include "commands/json_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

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
  // Overwritten in place and then cut to length, not truncated to zero on opening (O_TRUNC, as
  // std::ofstream does): ext4 flushes a file truncated to zero when it is closed (its
  // auto_da_alloc heuristic), ≈ 0.3–0.6 ms here — more than a small SDP takes to solve, and
  // paid on every run of a benchmark that rewrites one result file.
  const std::string text = j.dump(2) + '\n';
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0666);
  bool ok = fd >= 0;
  std::size_t done = 0;
  while (ok && done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  struct stat st {};
  if (ok && ::fstat(fd, &st) == 0 && st.st_size > static_cast<off_t>(text.size())) {
    ok = ::ftruncate(fd, static_cast<off_t>(text.size())) == 0;
  }
  if (fd >= 0 && ::close(fd) != 0) ok = false;
  if (!ok) {
    fmt::print(stderr, "error: --json {}: cannot write ({})\n", path, std::strerror(errno));
    throw CLI::RuntimeError(kExitFailure);
  }
}

}  // namespace delaylmi::cli
