// This executable runs every command itself (delegate.hpp).
#include "delegate.hpp"

namespace delaylmi::cli {

std::optional<int> run_elsewhere(int /*argc*/, char** /*argv*/) { return std::nullopt; }

}  // namespace delaylmi::cli
