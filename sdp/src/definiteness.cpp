// Rigorous bounds on λmin(F(x)), F(x) = C + Σ_k x_k F_k: floating point with a-priori rounding
// bounds, exact rational elimination as the fallback (sdp/include/sdp/definiteness.hpp).
//
// Notation: u = 2⁻⁵³ (unit roundoff), γ_k = k·u / (1 − k·u). Every bound below is an upper bound
// of the exact quantity it names; `inflated(v, k)` turns a non-negative value computed with at most
// k roundings into such an upper bound. No rounding mode is changed: all arithmetic is IEEE
// double, round to nearest, in the order written (no -ffast-math in this project).
#include "sdp/definiteness.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/core.h>
#include <gmpxx.h>

namespace delaylmi::sdp {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kUnit = std::numeric_limits<double>::epsilon() / 2;
constexpr double kEta = std::numeric_limits<double>::denorm_min();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this magnitude a product may underflow: the Cholesky proof refuses such factors.
constexpr double kTiny = 1e-140;

// An upper bound of the exact value of a non-negative quantity computed with ≤ k roundings:
// v(1+u)^k ≤ v(1 + γ_k), and 3(k+2)u covers γ_k and this multiplication's own rounding.
double inflated(double v, double k) { return v * (1 + 3 * (k + 2) * kUnit); }
double down(double v) { return std::nextafter(std::nextafter(v, -kInf), -kInf); }
double up(double v) { return std::nextafter(std::nextafter(v, kInf), kInf); }
double gamma_bound(double k) {
  const double ku = k * kUnit;
  return inflated(ku / (1 - ku), 3);
}

// fl(F(x)) as its symmetric part, with what its rounding error is bounded by.
struct FormedMatrix {
  MatrixXd value;      // fl((F + Fᵀ)/2)
  MatrixXd abs_terms;  // fl of ½ Σ |terms| of entry (i,j) and (j,i)
  double error_factor;  // |exact − value| ≤ error_factor · abs_terms + error_absolute, entrywise
  double error_absolute;
  bool finite = true;
};

FormedMatrix form(const MatrixXd& constant,
                  const Eigen::SparseMatrix<double>& coefficients,
                  const VectorXd& x) {
  const Index n = constant.rows();
  FormedMatrix f;
  MatrixXd a = constant;
  MatrixXd s = constant.cwiseAbs();
  std::vector<int> count(static_cast<std::size_t>(n * n), 1);
  for (Index k = 0; k < coefficients.outerSize(); ++k) {
    const double xk = k < x.size() ? x[k] : 0.0;
    if (xk == 0) continue;
    for (Eigen::SparseMatrix<double>::InnerIterator it(coefficients, k); it; ++it) {
      const double t = xk * it.value();
      a.data()[it.row()] += t;
      s.data()[it.row()] += std::abs(t);
      ++count[static_cast<std::size_t>(it.row())];
    }
  }
  const int most = count.empty() ? 1 : *std::max_element(count.begin(), count.end());
  f.value = (a + a.transpose()) / 2;
  f.abs_terms = (s + s.transpose()) / 2;
  f.finite = f.value.allFinite() && f.abs_terms.allFinite() && x.allFinite();
  // Entry (i,j) of the symmetric part sums ≤ 2·most halved terms (each a product: one rounding
  // more) and is halved once: ≤ 2·most + 4 roundings. An underflowing product adds ≤ η/2 each.
  const double g = gamma_bound(2.0 * most + 4);
  f.error_factor = inflated(g * (1 + g), 3);
  f.error_absolute = 2.0 * most * kEta;
  return f;
}

// ‖exact F − fl(F)‖₂ ≤ max row sum of the entrywise bound.
double formation_bound(const FormedMatrix& f) {
  const Index n = f.value.rows();
  double worst = 0;
  for (Index i = 0; i < n; ++i) worst = std::max(worst, f.abs_terms.row(i).sum());
  return inflated(f.error_factor * worst, n + 6) + up(static_cast<double>(n) * f.error_absolute);
}

// Cholesky of B = fl(A − c·I), written out so that the operations are those of Higham's Thm 10.3
// (every inner product in some order, one division, one square root). Returns the rigorous
// lower bound c − β on λmin(exact F) when it runs to completion with factors clear of underflow.
std::optional<double> shifted_cholesky_bound(const MatrixXd& A, double c, double beta_form) {
  const Index n = A.rows();
  MatrixXd L = A;  // lower triangle used
  double trace = 0;
  double max_diagonal = 0;
  for (Index i = 0; i < n; ++i) {
    L(i, i) = A(i, i) - c;
    trace += L(i, i);
    max_diagonal = std::max(max_diagonal, std::abs(L(i, i)));
  }
  if (!(max_diagonal < 1e140)) return std::nullopt;
  for (Index j = 0; j < n; ++j) {
    double d = L(j, j);
    for (Index k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0)) return std::nullopt;
    const double ljj = std::sqrt(d);
    if (ljj < kTiny) return std::nullopt;
    L(j, j) = ljj;
    for (Index i = j + 1; i < n; ++i) {
      double v = L(i, j);
      for (Index k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      const double lij = v / ljj;
      if (!std::isfinite(lij) || (lij != 0 && std::abs(lij) < kTiny) || (lij == 0 && v != 0))
        return std::nullopt;
      L(i, j) = lij;
    }
  }
  // L̂L̂ᵀ = B + ΔB with ‖ΔB‖₂ ≤ γ_{n+1}/(1 − γ_{n+1}) · tr(B); B differs from A − c·I by the
  // rounding of the diagonal shift (≤ u·|b_ii|), and A from the exact F by beta_form.
  const double g = gamma_bound(static_cast<double>(n) + 1);
  const double chol = inflated(inflated(g / (1 - g), 3) * inflated(trace, n + 2), 2);
  const double shift = inflated(kUnit * max_diagonal, 2);
  const double beta = inflated(beta_form + shift + chol, 4);
  return down(c - beta);
}

// The Rayleigh quotient of v bounded above: λmin(exact F) ≤ vᵀFv / vᵀv ≤ the returned value, and
// whether the threshold is refuted by it.
struct RayleighBound {
  double upper = kInf;
  bool refutes = false;
};

RayleighBound rayleigh_bound(const FormedMatrix& f, VectorXd v, double threshold, bool strict) {
  const Index n = v.size();
  for (Index i = 0; i < n; ++i) {
    if (std::abs(v[i]) < 1e-120) v[i] = 0;  // any v is a valid test direction
  }
  double q = 0;
  double q_abs = 0;
  double q_terms = 0;
  for (Index i = 0; i < n; ++i) {
    for (Index j = 0; j < n; ++j) {
      q += v[i] * (f.value(i, j) * v[j]);
      q_abs += std::abs(v[i]) * (std::abs(f.value(i, j)) * std::abs(v[j]));
      q_terms += std::abs(v[i]) * (f.abs_terms(i, j) * std::abs(v[j]));
    }
  }
  const double nn = static_cast<double>(n) * static_cast<double>(n);
  const double error = inflated(gamma_bound(nn + 2) * inflated(q_abs, nn + 4) +
                                    f.error_factor * inflated(q_terms, nn + 4) +
                                    2 * static_cast<double>(n) * f.error_absolute + 3 * nn * kEta,
                                4);
  const double q_up = up(q + error);
  double vv = 0;
  for (Index i = 0; i < n; ++i) vv += v[i] * v[i];
  if (!(vv > 0) || !std::isfinite(q_up)) return {};
  const double vv_low = vv * (1 - 3 * (static_cast<double>(n) + 4) * kUnit);
  const double vv_up = inflated(vv, n + 2);
  const double t_vv_low = threshold >= 0 ? down(threshold * vv_low) : down(threshold * vv_up);
  RayleighBound r;
  r.upper = q_up <= 0 ? up(q_up / vv_up) : up(q_up / vv_low);
  r.refutes = strict ? q_up <= t_vv_low : q_up < t_vv_low;
  return r;
}

// The entries of F(x) = C + Σ_k x_k F_k in rationals, column-major (finite data only).
std::vector<mpq_class> exact_entries(const MatrixXd& constant,
                                     const Eigen::SparseMatrix<double>& coefficients,
                                     const VectorXd& x) {
  std::vector<mpq_class> a(static_cast<std::size_t>(constant.size()));
  for (Index p = 0; p < constant.size(); ++p)
    a[static_cast<std::size_t>(p)] = mpq_class(constant.data()[p]);
  for (Index k = 0; k < coefficients.outerSize(); ++k) {
    const double xk = k < x.size() ? x[k] : 0.0;
    if (xk == 0) continue;
    const mpq_class xq(xk);
    for (Eigen::SparseMatrix<double>::InnerIterator it(coefficients, k); it; ++it)
      a[static_cast<std::size_t>(it.row())] += xq * mpq_class(it.value());
  }
  return a;
}

// Exact: F(x) − t·I in rationals, symmetric Gaussian elimination with positive pivots.
DefinitenessProof exact_decision(const MatrixXd& constant,
                                 const Eigen::SparseMatrix<double>& coefficients,
                                 const VectorXd& x,
                                 double threshold,
                                 bool strict) {
  const Index n = constant.rows();
  std::vector<mpq_class> a = exact_entries(constant, coefficients, x);
  auto at = [&](Index i, Index j) -> mpq_class& { return a[static_cast<std::size_t>(i + j * n)]; };
  const mpq_class t(threshold);
  std::vector<std::vector<mpq_class>> s(static_cast<std::size_t>(n),
                                        std::vector<mpq_class>(static_cast<std::size_t>(n)));
  for (Index i = 0; i < n; ++i) {
    for (Index j = 0; j < n; ++j) {
      mpq_class v = (at(i, j) + at(j, i)) / 2;
      if (i == j) v -= t;
      s[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = v;
    }
  }
  std::vector<std::size_t> active(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < active.size(); ++i) active[i] = i;
  DefinitenessProof out;
  out.method = ProofMethod::kExact;
  while (!active.empty()) {
    auto pivot =
        std::find_if(active.begin(), active.end(), [&](std::size_t i) { return sgn(s[i][i]) > 0; });
    if (pivot == active.end()) {
      const bool negative_diagonal = std::any_of(
          active.begin(), active.end(), [&](std::size_t i) { return sgn(s[i][i]) < 0; });
      bool nonzero = negative_diagonal;
      for (std::size_t i : active) {
        for (std::size_t j : active) nonzero = nonzero || sgn(s[i][j]) != 0;
      }
      if (nonzero) {  // a negative diagonal entry, or a zero one with a nonzero off-diagonal
        out.verdict = Verdict::kRefuted;
        out.upper_bound = threshold;
        out.reason = fmt::format(
            "exact elimination: F(x) − {:g}·I has a negative eigenvalue (order {})", threshold, n);
        return out;
      }
      // The rest is exactly zero: F(x) − t·I is PSD and singular, λmin(F(x)) = t.
      out.verdict = strict ? Verdict::kRefuted : Verdict::kProved;
      out.lower_bound = threshold;
      out.upper_bound = threshold;
      out.reason = fmt::format("exact elimination: λmin = {:g} exactly (order {}, rank {})",
                               threshold,
                               n,
                               n - static_cast<Index>(active.size()));
      return out;
    }
    const std::size_t p = *pivot;
    active.erase(pivot);
    for (std::size_t i : active) {
      if (sgn(s[i][p]) == 0) continue;
      const mpq_class f = s[i][p] / s[p][p];
      for (std::size_t j : active) s[i][j] -= f * s[p][j];
    }
  }
  out.verdict = Verdict::kProved;
  out.lower_bound = threshold;
  out.reason =
      fmt::format("exact elimination: F(x) − {:g}·I is positive definite (order {})", threshold, n);
  return out;
}

}  // namespace

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kProved:
      return "proved";
    case Verdict::kRefuted:
      return "refuted";
    case Verdict::kUndecided:
      break;
  }
  return "undecided";
}

const char* to_string(ProofMethod m) {
  switch (m) {
    case ProofMethod::kFloatingPoint:
      return "floating_point";
    case ProofMethod::kExact:
      return "exact";
    case ProofMethod::kNone:
      break;
  }
  return "none";
}

DefinitenessProof prove_eigenvalue_bound(const MatrixXd& constant,
                                         const Eigen::SparseMatrix<double>& coefficients,
                                         const VectorXd& x,
                                         double threshold,
                                         bool strict,
                                         const ProofOptions& options) {
  const Index n = constant.rows();
  DefinitenessProof out;
  if (constant.cols() != n || coefficients.rows() != n * n) {
    out.reason = fmt::format("not a square matrix function ({}×{}, {} coefficient rows)",
                             n,
                             constant.cols(),
                             coefficients.rows());
    return out;
  }
  if (!std::isfinite(threshold)) {
    out.reason = "the threshold is not finite";
    return out;
  }
  if (n == 0) {
    out.verdict = Verdict::kProved;
    out.reason = "empty matrix";
    return out;
  }
  const FormedMatrix f = form(constant, coefficients, x);
  if (!f.finite) {
    out.reason = "F(x) is not finite in double precision (overflow or non-finite data)";
    return out;
  }
  const double beta_form = formation_bound(f);
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(f.value);
  if (eig.info() != Eigen::Success) {
    out.reason = "the eigenvalue estimate failed";
    return out;
  }
  const double lambda = eig.eigenvalues()(0);
  // What the rounding bound will be near c = λ: the shift and factorisation terms grow with
  // tr(A − cI), the formation term is fixed.
  const double g = gamma_bound(static_cast<double>(n) + 1);
  const double trace_above = std::max(0.0, f.value.trace() - static_cast<double>(n) * lambda);
  const double rounding = 2 * (2 * g * trace_above + beta_form) + 4 * kUnit * std::abs(lambda);
  const double gap = lambda - threshold;
  if (gap > rounding) {
    for (const double c : {lambda - rounding, lambda - 4 * rounding, threshold + gap / 2}) {
      if (!(c > threshold)) continue;
      const std::optional<double> bound = shifted_cholesky_bound(f.value, c, beta_form);
      if (bound && (strict ? *bound > threshold : *bound >= threshold)) {
        out.verdict = Verdict::kProved;
        out.method = ProofMethod::kFloatingPoint;
        out.lower_bound = *bound;
        out.reason = fmt::format("Cholesky of F(x) − {:.6g}·I with all rounding errors bounded", c);
        return out;
      }
    }
  }
  if (gap < rounding) {
    const RayleighBound r = rayleigh_bound(f, eig.eigenvectors().col(0), threshold, strict);
    if (r.refutes) {
      out.verdict = Verdict::kRefuted;
      out.method = ProofMethod::kFloatingPoint;
      out.upper_bound = r.upper;
      out.reason = "the Rayleigh quotient of an eigenvector estimate, rounding errors bounded";
      return out;
    }
  }
  if (n <= options.exact_max_order)
    return exact_decision(constant, coefficients, x, threshold, strict);
  out.reason = fmt::format(
      "λmin ≈ {:.3g} is within the rounding bound {:.2g} of {:g}, and the order {} is above the "
      "exact method's limit {}",
      lambda,
      rounding,
      threshold,
      n,
      options.exact_max_order);
  return out;
}

DefinitenessProof prove_zero(const MatrixXd& constant,
                             const Eigen::SparseMatrix<double>& coefficients,
                             const VectorXd& x) {
  const Index size = constant.size();
  DefinitenessProof out;
  out.method = ProofMethod::kExact;
  if (!constant.allFinite() || !x.allFinite() || coefficients.rows() != size) {
    out.method = ProofMethod::kNone;
    out.reason = "non-finite data or inconsistent sizes";
    return out;
  }
  // Only finite data from here on: GMP aborts on a NaN or an infinity.
  const std::vector<mpq_class> a = exact_entries(constant, coefficients, x);
  for (Index p = 0; p < size; ++p) {
    if (sgn(a[static_cast<std::size_t>(p)]) != 0) {
      out.verdict = Verdict::kRefuted;
      out.reason = fmt::format("entry ({}, {}) is {:.3g}, not exactly 0",
                               p % constant.rows() + 1,
                               p / constant.rows() + 1,
                               a[static_cast<std::size_t>(p)].get_d());
      return out;
    }
  }
  out.verdict = Verdict::kProved;
  out.reason = "every entry is exactly 0";
  return out;
}

}  // namespace delaylmi::sdp
