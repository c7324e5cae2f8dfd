#include "analysis/nlp/dependencies.hpp"

#include <IpoptConfig.h>
#include <fmt/core.h>
#include <nlopt.h>

namespace delaylmi::analysis::nlp {

std::vector<std::pair<std::string, std::string>> dependency_versions() {
  int major = 0;
  int minor = 0;
  int bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  return {{"Ipopt", IPOPT_VERSION}, {"NLopt", fmt::format("{}.{}.{}", major, minor, bugfix)}};
}

}  // namespace delaylmi::analysis::nlp
