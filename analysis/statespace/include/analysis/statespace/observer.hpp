#pragma once
/// \file
/// Full-order observers by duality, and the separation-principle closed loop.
/// x̂' = A x̂ + B u + L (y − C x̂), estimation error e = x − x̂ with e' = (A − LC) e.

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "analysis/statespace/lqr.hpp"
#include "analysis/statespace/placement.hpp"

namespace delaylmi::analysis::statespace {

struct ObserverResult {
  Eigen::MatrixXd L;                              // n × p
  std::vector<std::complex<double>> error_poles;  // eig(A − LC), sorted
  std::vector<Eigenvalue> error_pole_detail;      // the same with condition numbers
  double max_pole_error = 0;                      // placement only (0 for LQ)
  double riccati_residual_rel = 0;                // LQ only (0 for placement)
};

/// L = place(Aᵀ, Cᵀ, poles)ᵀ. Errors as for `place`, about the pair (Aᵀ, Cᵀ) (observability).
ObserverResult place_observer(const Eigen::MatrixXd& A,
                              const Eigen::MatrixXd& C,
                              const std::vector<std::complex<double>>& poles);

/// L = lqr(Aᵀ, Cᵀ, Qo, Ro).Kᵀ (the stationary Kalman gain for noise intensities Qo, Ro).
ObserverResult lq_observer(const Eigen::MatrixXd& A,
                           const Eigen::MatrixXd& C,
                           const Eigen::MatrixXd& Qo,
                           const Eigen::MatrixXd& Ro);

/// Controller + observer in coordinates (x, e): [A − BK, BK; 0, A − LC] (2n × 2n). Its
/// eigenvalues are eig(A − BK) ∪ eig(A − LC) (separation principle).
Eigen::MatrixXd observer_closed_loop(const Eigen::MatrixXd& A,
                                     const Eigen::MatrixXd& B,
                                     const Eigen::MatrixXd& C,
                                     const Eigen::MatrixXd& K,
                                     const Eigen::MatrixXd& L);

}  // namespace delaylmi::analysis::statespace
