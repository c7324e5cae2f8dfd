#include "sdp/dependencies.hpp"

#include <Eigen/Core>
#include <cholmod.h>
#include <fmt/core.h>
#include <gmp.h>

extern "C" char* openblas_get_config(void);  // OpenBLAS (cblas.h)

namespace delaylmi::sdp {

std::vector<std::pair<std::string, std::string>> dependency_versions() {
  return {
      {"Eigen",
       fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"BLAS/LAPACK", openblas_get_config()},
      {"CHOLMOD",
       fmt::format("{}.{}.{}", CHOLMOD_MAIN_VERSION, CHOLMOD_SUB_VERSION, CHOLMOD_SUBSUB_VERSION)},
  };
}

}  // namespace delaylmi::sdp
