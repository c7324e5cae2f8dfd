#pragma once
/// \file
/// A linear system with discrete delays, ẋ(t) = A x(t) + Σ_i A_i x(t − h_i), as the user gives
/// it: the matrices and, for each delay, a nominal value (the delays of the analyses are
/// h_i = c·nominal_i for the delay scale c; with one delay the nominal value is not used and
/// the scale is the delay, h = c).

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace delaylmi::analysis::delay {

/// Bad input to the linear-delay-system analyses: the message names the key and the rule.
class InvalidDelaySystem : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One delayed term A_i x(t − h_i).
struct DelayTerm {
  Eigen::MatrixXd matrix;  // A_i, n×n
  double nominal = 1;      // nominal_i ≥ 0 (h_i = c·nominal_i)
};

struct LinearDelaySystem {
  Eigen::MatrixXd A;             // n×n
  std::vector<DelayTerm> delays;  // at least one

  [[nodiscard]] Eigen::Index order() const { return A.rows(); }
  /// The delays at the scale c: {c} for one delay, {c·nominal_i} for several.
  [[nodiscard]] std::vector<double> delays_at(double c) const;
  /// A + Σ A_i: the system at zero delay.
  [[nodiscard]] Eigen::MatrixXd zero_delay_matrix() const;
  /// Throws InvalidDelaySystem naming the key ("A", "delay[2].matrix", ...): A square and
  /// non-empty, every A_i of A's size, every entry finite, every nominal finite and ≥ 0.
  void validate() const;
};

}  // namespace delaylmi::analysis::delay
