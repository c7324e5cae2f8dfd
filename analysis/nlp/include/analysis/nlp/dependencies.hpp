#pragma once
// The optimisation libraries the receptance designs are built with, for `delaylmi --version`.
#include <string>
#include <utility>
#include <vector>

namespace delaylmi::analysis::nlp {

/// {name, version} of Ipopt and NLopt.
std::vector<std::pair<std::string, std::string>> dependency_versions();

}  // namespace delaylmi::analysis::nlp
