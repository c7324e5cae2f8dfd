#pragma once
// Rounding-error-bounded kernels for the rigorous optimal-value bounds (rigorous_bounds.cpp):
// enclosures of inner products of the exact data, and proved lower bounds on the smallest
// eigenvalue of a dense symmetric matrix known up to a perturbation of bounded spectral norm.
//
// Notation: u = 2⁻⁵³, η = 2⁻¹⁰⁷⁴ (underflow), γ_k = k·u / (1 − k·u) (Higham, "Accuracy and
// Stability of Numerical Algorithms", §3.1). No rounding mode is changed: every bound is an
// a-priori bound of round-to-nearest arithmetic, inflated so that its own rounding is covered.
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <sdp/problem.hpp>

namespace delaylmi::sdp::rigorous {

constexpr double kUnit = std::numeric_limits<double>::epsilon() / 2;
constexpr double kEta = std::numeric_limits<double>::denorm_min();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Two ulps down / up: covers the rounding of the one operation that produced v.
inline double down(double v) { return std::nextafter(std::nextafter(v, -kInf), -kInf); }
inline double up(double v) { return std::nextafter(std::nextafter(v, kInf), kInf); }
/// An upper bound of the exact value of a non-negative quantity computed with ≤ k roundings.
inline double inflated(double v, double k) { return v * (1 + 3 * (k + 2) * kUnit); }
/// An upper bound of γ_k.
inline double gamma_bound(double k) {
  const double ku = k * kUnit;
  return inflated(ku / (1 - ku), 3);
}

/// The exact value lies in [mid − radius, mid + radius].
struct Enclosure {
  double mid = 0;
  double radius = 0;
  [[nodiscard]] double lower() const { return down(mid - radius); }
  [[nodiscard]] double upper() const { return up(mid + radius); }
  [[nodiscard]] bool finite() const { return std::isfinite(mid) && std::isfinite(radius); }
};

/// Σ a_k·b_k accumulated by Ogita, Rump and Oishi's Dot2 ("Accurate sum and dot product",
/// SIAM J. Sci. Comput. 26 (2005), Alg. 5.3: error-free products and sums), enclosed by their
/// Prop. 5.5: |res − Σ a_k b_k| ≤ u·|Σ a_k b_k| + γ_k²·Σ|a_k b_k| (plus underflow).
/// The file is compiled with -ffp-contract=off: the error-free transformations need it.
class Dot2 {
 public:
  void add(double a, double b);
  [[nodiscard]] Enclosure result() const;
  [[nodiscard]] double abs_sum() const { return abs_; }

 private:
  double p_ = 0;
  double s_ = 0;
  double abs_ = 0;
  double k_ = 0;
};

/// a − b, and the rounding of the subtraction.
[[nodiscard]] Enclosure minus(const Enclosure& a, const Enclosure& b);
/// <S, X> = Σ_blocks Σ_entries w·s·x (w = 2 off the diagonal of a symmetric block).
[[nodiscard]] Enclosure inner_enclosure(const SparseSymMatrix& S, const BlockMatrix& X,
                                        const std::vector<BlockSpec>& spec);
/// aᵀb.
[[nodiscard]] Enclosure dot_enclosure(const Eigen::VectorXd& a, const Eigen::VectorXd& b);
/// An upper bound of ‖S‖_F (both triangles counted) of the exact data.
[[nodiscard]] double frobenius_upper(const SparseSymMatrix& S);
/// An upper bound of the 2-norm of a vector whose entries are enclosed.
[[nodiscard]] double norm_upper(const std::vector<Enclosure>& v);
/// An upper bound of ‖M‖_F for a dense non-negative (or any) matrix.
[[nodiscard]] double frobenius_upper(const Eigen::MatrixXd& M);

/// λmin(M + E) ≥ bound for every symmetric E with ‖E‖₂ ≤ error, M dense symmetric (lower
/// triangle read), from a blocked Cholesky of fl(M − c·I) that runs to completion and Rump's
/// criterion ("Verification of positive definiteness", BIT 46 (2006)): the computed factor L̂
/// satisfies L̂L̂ᵀ = fl(M − cI) + ΔB, ‖ΔB‖₂ ≤ γ_{n+1}/(1 − γ_{n+1}) · tr(fl(M − cI)) (Higham
/// Thm 10.3, for any order of the inner products; no fast matrix multiplication).
struct EigenBound {
  bool proved = false;
  double bound = -kInf;     // rigorous when proved
  double estimate = kInf;   // floating-point λmin(M) when it was computed (for messages)
};

/// Tries to prove λmin(M + E) ≥ threshold with one factorisation (the shift chosen from the
/// a-priori rounding bound), then from an eigenvalue estimate.
[[nodiscard]] EigenBound prove_at_least(const Eigen::MatrixXd& M, double error, double threshold);
/// Proves M + E ⪰ 0 for every E with |E| ≤ radius entrywise through the congruence D(M + E)D,
/// D = diag of powers of two that bring the diagonal near 1 (exact in double): the criterion's
/// rounding term γ_{n+1}·tr then no longer follows the largest diagonal entries.
[[nodiscard]] bool prove_psd_scaled(const Eigen::MatrixXd& M, const Eigen::MatrixXd& radius);
/// The largest lower bound it can prove on λmin(M + E), shifts below an eigenvalue estimate.
[[nodiscard]] EigenBound best_lower_bound(const Eigen::MatrixXd& M, double error);

}  // namespace delaylmi::sdp::rigorous
