// delaylmi: command-line front end. Parses, loads, calls one library function, prints.
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <analysis/nlp/dependencies.hpp>
#include <sdp/dependencies.hpp>

#include "blas_threads.hpp"
#include "commands/commands.hpp"

namespace {

// `delaylmi --version`: the program's version, then the libraries it is built with.
std::string version_text() {
  std::string text = "delaylmi " DELAYLMI_VERSION;
  auto add = [&text](const auto& list) {
    for (const auto& [name, version] : list) text += fmt::format("\n  {}: {}", name, version);
  };
  add(delaylmi::sdp::dependency_versions());
  add(delaylmi::analysis::nlp::dependency_versions());
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  delaylmi::cli::use_default_blas_threads();
  CLI::App app{"delaylmi: LMI/SDP stability analysis and controller design for time-delay systems"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text());
  // In the order `delaylmi --help` lists them.
  delaylmi::cli::register_sdp(app);
  delaylmi::cli::register_reproduce(app);
  delaylmi::cli::register_receptance(app);
  delaylmi::cli::register_place(app);
  delaylmi::cli::register_statespace(app);
  delaylmi::cli::register_teleop(app);
  delaylmi::cli::register_sweep(app);
  delaylmi::cli::register_delay(app);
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
