// delaylmi: command-line front end. Parses, loads, calls one library function, prints.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "blas_threads.hpp"
#include "commands/commands.hpp"
#include "heap_pages.hpp"

int main(int argc, char** argv) {
  delaylmi::cli::restore_blas_environment();
  delaylmi::cli::prefer_huge_heap_pages();
  CLI::App app{
      "delaylmi: LMI/SDP stability analysis and controller design for time-delay robotic "
      "systems"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "delaylmi 0.1.0");
  delaylmi::cli::register_sdp(app);
  delaylmi::cli::register_reproduce(app);
  delaylmi::cli::register_receptance(app);
  delaylmi::cli::register_place(app);
  delaylmi::cli::register_statespace(app);
  delaylmi::cli::register_teleop(app);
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
