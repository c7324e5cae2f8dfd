#pragma once
// Which executable runs a command. With the fully static `delaylmi` (cli/CMakeLists.txt), the
// commands that may open NLopt or Ipopt — shared libraries, which a static process cannot
// load — run in `delaylmi-nlp` beside it, the same program linked dynamically.
#include <optional>

namespace delaylmi::cli {

/// When another executable runs this command line, replaces this process by it (exec) and
/// returns only if that failed, with the exit code (after a message on stderr); std::nullopt
/// when this process runs the command itself.
std::optional<int> run_elsewhere(int argc, char** argv);

}  // namespace delaylmi::cli
