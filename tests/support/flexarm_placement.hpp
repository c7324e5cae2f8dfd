#pragma once
// The flexible arm of the placement tests: the scaled modal model of the built-in data and the
// published gains of its test cases (problems/flexarm).
#include <vector>

#include <Eigen/Core>

#include "analysis/placement/bessel_legendre_analysis.hpp"
#include "problems/flexarm/flexarm.hpp"

namespace delaylmi::test {

/// The arm's scaled model (built once).
inline const analysis::placement::ScaledModel& flexarm_model() {
  static const analysis::placement::ScaledModel m = [] {
    const auto data = problems::flexarm::builtin_data();
    return analysis::placement::ScaledModel::build(problems::flexarm::model(data),
                                                   problems::flexarm::delays(data));
  }();
  return m;
}

/// The published gain of test case 1, 2, … (the zero gain for 0).
inline Eigen::VectorXd flexarm_gain(int test_case) {
  if (test_case == 0) return Eigen::VectorXd::Zero(4);
  const auto data = problems::flexarm::builtin_data();
  const std::vector<double>& k = data.test_case(test_case).k;
  return Eigen::Map<const Eigen::VectorXd>(k.data(), static_cast<Eigen::Index>(k.size()));
}

}  // namespace delaylmi::test
