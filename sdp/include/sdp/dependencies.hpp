#pragma once
// The libraries the solver is built with, for `delaylmi --version` and bug reports.
#include <string>
#include <utility>
#include <vector>

namespace delaylmi::sdp {

/// {name, version} of Eigen, the BLAS/LAPACK (OpenBLAS's configuration string) and CHOLMOD and GMP.
std::vector<std::pair<std::string, std::string>> dependency_versions();

}  // namespace delaylmi::sdp
