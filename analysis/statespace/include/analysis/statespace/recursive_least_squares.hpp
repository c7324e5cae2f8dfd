#pragma once
/// \file
/// Recursive least squares with forgetting factor ρ for y(k) = Θᵀ φ(k) (one column of Θ per
/// output, a covariance P shared by the outputs), and the one-step-ahead optimal control of a
/// discrete plant x(k+1) = F x(k) + G u(k).
///
/// Update (with the overall 1/ρ of the corrected covariance update, docs/statespace.md §4):
///   k = Pφ / (ρ + φᵀPφ),  Θ ← Θ + k (y − Θᵀφ)ᵀ,  P ← (P − k φᵀ P) / ρ.

#include <Eigen/Dense>

namespace delaylmi::analysis::statespace {

class RecursiveLeastSquares {
 public:
  /// Θ(0) = 0, P(0) = p0 · I. Throws StateSpaceError unless 0 < ρ ≤ 1, p0 > 0, sizes ≥ 1.
  RecursiveLeastSquares(Eigen::Index parameters, Eigen::Index outputs, double rho, double p0);

  /// One update with regressor φ (parameters) and measurement y (outputs).
  void update(const Eigen::VectorXd& phi, const Eigen::VectorXd& y);

  const Eigen::MatrixXd& theta() const { return theta_; }  // parameters × outputs
  const Eigen::MatrixXd& covariance() const { return P_; }
  double forgetting_factor() const { return rho_; }

 private:
  Eigen::MatrixXd theta_;
  Eigen::MatrixXd P_;
  double rho_;
};

/// Batch least squares Θ = argmin Σ ‖y(k) − Θᵀφ(k)‖² (rows of Phi are φ(k)ᵀ, rows of Y are
/// y(k)ᵀ), by a column-pivoting QR. Throws if Phi does not have full column rank.
Eigen::MatrixXd batch_least_squares(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Y);

/// One-step-ahead optimal control: u*(k) = −K x(k) minimising x(k+1)ᵀQx(k+1) + u(k)ᵀRu(k),
/// K = (GᵀQG + R)⁻¹ GᵀQF. Throws unless GᵀQG + R is positive definite.
Eigen::MatrixXd one_step_ahead_gain(const Eigen::MatrixXd& F,
                                    const Eigen::MatrixXd& G,
                                    const Eigen::MatrixXd& Q,
                                    const Eigen::MatrixXd& R);

}  // namespace delaylmi::analysis::statespace
