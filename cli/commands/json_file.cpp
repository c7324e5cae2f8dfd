#include "commands/json_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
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
            // An existing file: opened for appending (which changes nothing). A new one: its
            // directory must let us create it — checked without creating the file (a probe
            // file created and removed again costs ≈ 0.1 ms, a tenth of a small solve).
            if (existed) {
              const int fd = ::open(p.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
              if (fd < 0) {
                return fmt::format("cannot open {} for writing ({})", p, std::strerror(errno));
              }
              ::close(fd);
              return {};
            }
            std::string dir = std::filesystem::path(p).parent_path().string();
            if (dir.empty()) dir = ".";
            if (::faccessat(AT_FDCWD, dir.c_str(), W_OK | X_OK, AT_EACCESS) != 0) {
              return fmt::format("cannot open {} for writing ({})", p, std::strerror(errno));
            }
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
