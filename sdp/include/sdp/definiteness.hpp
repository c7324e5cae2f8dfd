#pragma once
/// \file
/// Proofs about the smallest eigenvalue of a symmetric matrix given as an affine function of
/// double-precision data, F(x) = C + Σ_k x_k F_k, that rounding cannot fool: the statement is
/// about the exact real matrix built from these doubles, not about its floating-point value.
///
/// Two methods (sdp/src/definiteness.cpp):
///  - floating point: a Cholesky factorisation of fl(F(x)) − c·I in double precision that runs
///    to completion proves λmin(F(x)) ≥ c − β, with β an a-priori bound on every rounding error
///    (of forming F(x), of the shift, and of the factorisation: Higham, "Accuracy and Stability
///    of Numerical Algorithms", Thm 10.3, in the form of Rump, "Verification of positive
///    definiteness", BIT 46 (2006)); a refutation is an approximate eigenvector v whose Rayleigh
///    quotient vᵀF(x)v / vᵀv is bounded above rigorously by the same kind of bound;
///  - exact: F(x) − t·I formed in rational arithmetic (GMP) and decided by symmetric Gaussian
///    elimination (a PSD matrix has only non-negative pivots, and a zero pivot's row must vanish),
///    used when the floating-point method is undecided and the order is at most
///    ProofOptions::exact_max_order — it also decides singular PSD matrices and λmin = t exactly.
///
/// A non-symmetric F(x) is read as its quadratic form, i.e. its symmetric part (F + Fᵀ)/2.
#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace delaylmi::sdp {

enum class Verdict {
  kProved,     // the bound holds for the exact F(x)
  kRefuted,    // its negation holds for the exact F(x)
  kUndecided,  // neither could be shown (the reason says why)
};

enum class ProofMethod { kNone, kFloatingPoint, kExact };

/// "proved", "refuted", "undecided"; "none", "floating_point", "exact".
[[nodiscard]] const char* to_string(Verdict v);
[[nodiscard]] const char* to_string(ProofMethod m);

struct DefinitenessProof {
  Verdict verdict = Verdict::kUndecided;
  ProofMethod method = ProofMethod::kNone;
  /// Rigorous: λmin(F(x)) ≥ lower_bound (−∞ when nothing is known from below).
  double lower_bound = -std::numeric_limits<double>::infinity();
  /// Rigorous: λmin(F(x)) ≤ upper_bound (+∞ when nothing is known from above).
  double upper_bound = std::numeric_limits<double>::infinity();
  std::string reason;  // how it was decided, or why not
};

struct ProofOptions {
  /// Largest order for which the exact rational elimination is tried when the floating-point
  /// method is undecided (its cost grows like n³ times the length of the numbers).
  Eigen::Index exact_max_order = 40;
};

/// Decides λmin(F(x)) ≥ threshold (strict = false) or λmin(F(x)) > threshold (strict = true),
/// where F(x) = constant + Σ_k x_k F_k, constant n×n and column k of `coefficients` (n²×K,
/// K ≤ x.size()) the column-major vec of F_k. Non-finite data or x give kUndecided.
[[nodiscard]] DefinitenessProof prove_eigenvalue_bound(
    const Eigen::MatrixXd& constant,
    const Eigen::SparseMatrix<double>& coefficients,
    const Eigen::VectorXd& x,
    double threshold,
    bool strict,
    const ProofOptions& options = {});

/// Decides whether F(x) (any shape, rows×cols = constant's) is exactly zero, in rational
/// arithmetic: kProved (every entry is exactly 0) or kRefuted (the reason names an entry).
[[nodiscard]] DefinitenessProof prove_zero(const Eigen::MatrixXd& constant,
                                           const Eigen::SparseMatrix<double>& coefficients,
                                           const Eigen::VectorXd& x);

}  // namespace delaylmi::sdp
