#include <cmath>

#include <fmt/format.h>

#include <analysis/delay/linear_delay_system.hpp>

namespace delaylmi::analysis::delay {

Eigen::MatrixXd LinearDelaySystem::zero_delay_matrix() const {
  Eigen::MatrixXd M = A;
  for (const DelayTerm& d : delays) M += d.matrix;
  return M;
}

std::vector<double> LinearDelaySystem::delays_at(double c) const {
  if (delays.size() == 1) return {c};
  std::vector<double> h;
  for (const DelayTerm& d : delays) h.push_back(c * d.nominal);
  return h;
}

void LinearDelaySystem::validate() const {
  if (A.rows() < 1 || A.rows() != A.cols()) {
    throw InvalidDelaySystem(
        fmt::format("A: {}×{}, expected a non-empty square matrix", A.rows(), A.cols()));
  }
  if (!A.allFinite()) throw InvalidDelaySystem("A: contains NaN or Inf");
  if (delays.empty()) throw InvalidDelaySystem("delays: expected at least one delayed term");
  const Eigen::Index n = A.rows();
  for (std::size_t i = 0; i < delays.size(); ++i) {
    const DelayTerm& d = delays[i];
    const std::string key = delays.size() == 1 ? "Ad" : fmt::format("delay[{}].matrix", i + 1);
    if (d.matrix.rows() != n || d.matrix.cols() != n) {
      throw InvalidDelaySystem(fmt::format(
          "{}: {}×{}, expected {}×{} (the size of A)", key, d.matrix.rows(), d.matrix.cols(), n, n));
    }
    if (!d.matrix.allFinite()) throw InvalidDelaySystem(key + ": contains NaN or Inf");
    if (!std::isfinite(d.nominal) || d.nominal < 0) {
      throw InvalidDelaySystem(fmt::format(
          "delay[{}].nominal = {}: expected a finite delay ≥ 0", i + 1, d.nominal));
    }
  }
}

}  // namespace delaylmi::analysis::delay
