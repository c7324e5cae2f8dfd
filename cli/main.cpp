// delaylmi: command-line front end. Parses, loads, calls one library function, prints.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include <CLI/CLI.hpp>

#include "blas_threads.hpp"
#include "commands/commands.hpp"
#include "delegate/delegate.hpp"
#include "heap_pages.hpp"

namespace {

struct Command {
  std::string_view name;
  void (*add)(CLI::App&);
};

// In the order `delaylmi --help` lists them.
constexpr Command kCommands[] = {
    {"sdp", delaylmi::cli::register_sdp},
    {"reproduce", delaylmi::cli::register_reproduce},
    {"receptance", delaylmi::cli::register_receptance},
    {"place", delaylmi::cli::register_place},
    {"statespace", delaylmi::cli::register_statespace},
    {"teleop", delaylmi::cli::register_teleop},
};

// The whole command: parse, run, the exit code.
int run(int argc, char** argv) {
  delaylmi::cli::restore_blas_environment();
  // Before anything else: a command handed to the dynamically linked program (with the static
  // `delaylmi`, cli/delegate/) starts there afresh, the environment as the user gave it.
  if (const auto code = delaylmi::cli::run_elsewhere(argc, argv)) return *code;
  delaylmi::cli::prefer_huge_heap_pages();
  CLI::App app{
      "delaylmi: LMI/SDP stability analysis and controller design for time-delay robotic "
      "systems"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "delaylmi 0.1.0");
  // When the first argument names a command, only that command is built: CLI11 constructs
  // every option eagerly, and all six commands cost ≈ 0.9 M instructions, most of what a
  // process does before its work starts. Anything else (--help, --version, no argument, a
  // typo) gets every command, so the top-level help and its errors are the full interface's;
  // the command's own parse, help and errors are the same either way.
  const Command* named = nullptr;
  for (const Command& c : kCommands) {
    if (argc > 1 && c.name == argv[1]) named = &c;
  }
  for (const Command& c : kCommands) {
    if (named == nullptr || named == &c) c.add(app);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's own exit code
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version or the parse error
    return code == 0 ? 0 : delaylmi::cli::kExitInvalidInput;
  } catch (const CLI::Error& e) {  // a command's error with its own exit code
    std::fprintf(stderr, "error: %s\n", e.what());
    return e.get_exit_code() == 0 ? delaylmi::cli::kExitFailure : e.get_exit_code();
  } catch (const std::exception& e) {  // last resort: a message, never an abort
    std::fprintf(stderr, "error: %s\n", e.what());
    return delaylmi::cli::kExitFailure;
  }
  return 0;
}

}  // namespace

// The process ends without running the static destructors and exit handlers (OpenBLAS's
// gotoblas_quit unmapping its buffers; libgomp's, CLI11's and the iostreams' objects): once the
// C streams are flushed (std::cout writes through them), nothing of theirs is visible outside
// the process, and on the VMs this project runs on they took ≈ 0.1–0.25 ms of a small SDP's
// ≈ 4–6 ms (benchmarks/SDP_RESULTS.md, session 19). Every file a command writes is closed
// before run() returns. If flushing fails, the ordinary exit. Not under AddressSanitizer: its
// leak check runs at exit.
int main(int argc, char** argv) {
  const int code = run(argc, argv);
#if !defined(__SANITIZE_ADDRESS__)
  if (std::fflush(nullptr) == 0) std::_Exit(code);
#endif
  return code;
}
