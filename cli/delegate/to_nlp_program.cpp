// The static `delaylmi`: `receptance` and `reproduce` (whose receptance rows compare the GA
// with NLopt and Ipopt) run in DELAYLMI_NLP_PROGRAM, found in the directory of this
// executable; every other command runs here (delegate.hpp). The command line is handed over
// unchanged, argv[0] included, so help texts and messages read the same.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "commands/commands.hpp"
#include "delegate.hpp"

#ifndef DELAYLMI_NLP_PROGRAM
#error "DELAYLMI_NLP_PROGRAM (the dynamically linked program's file name) is not defined"
#endif

namespace delaylmi::cli {

namespace {

bool may_open_nlp_libraries(std::string_view command) {
  return command == "receptance" || command == "reproduce";
}

// The directory of this executable, from /proc/self/exe; empty if unreadable.
std::string executable_directory() {
  std::string path(4096, '\0');
  const ssize_t n = ::readlink("/proc/self/exe", path.data(), path.size());
  if (n <= 0 || static_cast<std::size_t>(n) >= path.size()) return {};
  path.resize(static_cast<std::size_t>(n));
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string{} : path.substr(0, slash);
}

}  // namespace

std::optional<int> run_elsewhere(int argc, char** argv) {
  if (argc < 2 || !may_open_nlp_libraries(argv[1])) return std::nullopt;
  const std::string directory = executable_directory();
  const std::string program =
      (directory.empty() ? std::string{"."} : directory) + "/" + DELAYLMI_NLP_PROGRAM;
  std::fflush(nullptr);
  ::execv(program.c_str(), argv);
  const int error = errno;  // execv returns only on failure
  std::fprintf(stderr,
               "error: the %s command runs in %s (this executable is linked statically and "
               "cannot load NLopt or Ipopt), which could not be started: %s\n",
               argv[1], program.c_str(), std::strerror(error));
  return kExitFailure;
}

}  // namespace delaylmi::cli
