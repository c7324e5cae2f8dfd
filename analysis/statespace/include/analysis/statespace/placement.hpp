#pragma once
/// \file
/// Pole placement for u = −K x: eig(A − B K) = the requested poles.
///
/// Single input (m = 1): the gain is unique. It is computed in controller-Hessenberg
/// coordinates (orthogonal Q with Qᵀb = β e₁, QᵀAQ = H upper Hessenberg), where Ackermann's
/// formula needs no inverse of the controllability matrix:
///   k_H = e_nᵀ p(H) / (β Π h_{i+1,i}),  K = k_H Qᵀ,
/// and e_nᵀ p(H) is the product of the row vector e_nᵀ with the factors (H − λI), conjugate
/// pairs as real quadratics. This avoids both the explicit characteristic polynomial and
/// ctrb⁻¹, the two steps where the textbook Ackermann formula loses digits (docs/statespace.md §1).
///
/// Several inputs (m > 1): Kautsky-Nichols-Van Dooren (1985), method 0: eigenvectors xⱼ are
/// chosen in the admissible subspaces Sⱼ = ker U₁ᵀ(A − λⱼI) (B = [U₀ U₁][Z; 0]) and refined
/// one at a time to be orthogonal to the others, which lowers cond(X); a conjugate pair keeps
/// conjugate vectors. K = Z⁻¹U₀ᵀ(A − XΛX⁻¹). A pole may repeat up to rank(B) times.
/// With m = n (B invertible) K = B⁻¹(A − T) for the real block-diagonal T holding the poles.

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "analysis/statespace/poles.hpp"

namespace delaylmi::analysis::statespace {

struct PlacementResult {
  Eigen::MatrixXd K;                              // m × n, u = −K x
  std::vector<std::complex<double>> requested;    // sorted
  std::vector<std::complex<double>> closed_loop;  // eig(A − BK), sorted
  std::vector<Eigenvalue> closed_loop_detail;     // the same with condition numbers
  double max_pole_error = 0;         // max |λ_req − λ_cl| / (1 + |λ_req|), matched
  double eigenvector_condition = 1;  // cond₂(X) (1 for the single-input method)
  std::string method;                // "hessenberg-ackermann", "knv0" or "direct (B square)"
  int sweeps = 0;                    // KNV sweeps run (0 for single input)
};

/// Places the poles of A − BK. Throws StateSpaceError when the shapes are wrong, a value is not
/// finite, the number of poles is not n, the poles are not closed under conjugation, a pole
/// occurs more than rank(B) times, B has dependent columns, or (A, B) is not controllable
/// (the message names the uncontrollable mode).
PlacementResult place(const Eigen::MatrixXd& A,
                      const Eigen::MatrixXd& B,
                      const std::vector<std::complex<double>>& poles);

}  // namespace delaylmi::analysis::statespace
