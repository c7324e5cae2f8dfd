#pragma once
/// \file
/// Continuous-time LQR through the algebraic Riccati equation
///   AᵀP + PA − PBR⁻¹BᵀP + Q = 0,   K = R⁻¹BᵀP,   u = −Kx,
/// solved by the Schur method on the Hamiltonian (Laub 1979):
///   H = [A, −BR⁻¹Bᵀ; −Q, −Aᵀ],  H U = U T  (complex Schur form, reordered so the n stable
/// eigenvalues come first),  P = U₂₁ U₁₁⁻¹.
/// The complex Schur form is reordered by adjacent Givens swaps (as LAPACK ztrexc).

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "analysis/statespace/poles.hpp"

namespace delaylmi::analysis::statespace {

struct LqrResult {
  Eigen::MatrixXd K;                              // m × n
  Eigen::MatrixXd P;                              // n × n, symmetric, stabilising solution
  std::vector<std::complex<double>> closed_loop;  // eig(A − BK), sorted
  std::vector<Eigenvalue> closed_loop_detail;     // the same with condition numbers
  /// ‖AᵀP + PA − PBR⁻¹BᵀP + Q‖_F / (‖AᵀP‖_F + ‖PA‖_F + ‖PBR⁻¹BᵀP‖_F + ‖Q‖_F), recomputed.
  double riccati_residual_rel = 0;
  double u11_condition = 1;  // cond₂(U₁₁): how well P is determined
};

/// Solves the CARE and returns the LQR gain. Throws StateSpaceError when shapes are wrong or
/// data are not finite, Q is not symmetric positive semidefinite, R is not symmetric positive
/// definite, (A, B) is not stabilisable (names the mode), or the Hamiltonian has eigenvalues on
/// the imaginary axis (an undetectable mode of (Q, A) on the axis: no stabilising solution).
LqrResult lqr(const Eigen::MatrixXd& A,
              const Eigen::MatrixXd& B,
              const Eigen::MatrixXd& Q,
              const Eigen::MatrixXd& R);

}  // namespace delaylmi::analysis::statespace
