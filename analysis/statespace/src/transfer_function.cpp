#include "analysis/statespace/transfer_function.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <fmt/core.h>

#include "analysis/statespace/error.hpp"
#include "analysis/statespace/poles.hpp"

namespace delaylmi::analysis::statespace {
namespace {

// p ← p · (s² + a1 s + a0) or p · (s + a0), coefficients descending.
void multiply_quadratic(Eigen::VectorXd& p, double a1, double a0) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(p.size() + 2);
  q.head(p.size()) += p;
  q.segment(1, p.size()) += a1 * p;
  q.tail(p.size()) += a0 * p;
  p = std::move(q);
}
void multiply_linear(Eigen::VectorXd& p, double a0) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(p.size() + 1);
  q.head(p.size()) += p;
  q.tail(p.size()) += a0 * p;
  p = std::move(q);
}

// e_k(|λ|), k = 0..n: coefficients of Π (s + |λᵢ|).
Eigen::VectorXd elementary_of_moduli(const std::vector<std::complex<double>>& roots) {
  Eigen::VectorXd e = Eigen::VectorXd::Ones(1);
  for (const auto& r : roots) multiply_linear(e, std::abs(r));
  return e;
}

}  // namespace

Eigen::VectorXd poly_from_roots(const std::vector<std::complex<double>>& roots) {
  double scale = 1;
  for (const auto& r : roots) {
    if (!std::isfinite(r.real()) || !std::isfinite(r.imag())) {
      throw StateSpaceError(
          fmt::format("poly_from_roots: root {}{:+}i is not finite", r.real(), r.imag()));
    }
    scale = std::max(scale, std::abs(r));
  }
  const double tol = 1e-10 * scale;
  std::vector<std::complex<double>> upper, lower;
  Eigen::VectorXd p = Eigen::VectorXd::Ones(1);
  for (const auto& r : roots) {
    if (std::abs(r.imag()) <= tol) {
      multiply_linear(p, -r.real());
    } else if (r.imag() > 0) {
      upper.push_back(r);
    } else {
      lower.push_back(r);
    }
  }
  sort_poles(upper);
  std::vector<std::complex<double>> conj_lower;
  for (const auto& r : lower) conj_lower.push_back(std::conj(r));
  sort_poles(conj_lower);
  if (upper.size() != conj_lower.size()) {
    throw StateSpaceError(fmt::format(
        "poly_from_roots: {} roots with positive and {} with negative imaginary part; complex "
        "roots must be listed with their conjugates",
        upper.size(),
        lower.size()));
  }
  for (std::size_t i = 0; i < upper.size(); ++i) {
    if (!(std::abs(upper[i] - conj_lower[i]) <= tol)) {
      throw StateSpaceError(fmt::format(
          "poly_from_roots: root {}{:+}i has no conjugate partner (nearest candidate {}{:+}i)",
          upper[i].real(),
          upper[i].imag(),
          conj_lower[i].real(),
          -conj_lower[i].imag()));
    }
    // Average the pair so that the quadratic is exactly real.
    const std::complex<double> r = 0.5 * (upper[i] + conj_lower[i]);
    multiply_quadratic(p, -2 * r.real(), std::norm(r));
  }
  return p;
}

Eigen::VectorXd characteristic_polynomial(const Eigen::MatrixXd& A) {
  return poly_from_roots(eigenvalues(A));
}

std::vector<std::complex<double>> polynomial_roots(const Eigen::VectorXd& coefficients) {
  detail::require_finite(coefficients, "polynomial_roots", "coefficients");
  Eigen::Index first = 0;
  while (first < coefficients.size() && coefficients(first) == 0) ++first;
  const Eigen::Index degree = coefficients.size() - first - 1;
  if (degree <= 0) return {};
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(degree, degree);
  for (Eigen::Index j = 0; j < degree; ++j) {
    companion(0, j) = -coefficients(first + 1 + j) / coefficients(first);
  }
  companion.diagonal(-1).setOnes();
  return eigenvalues(companion);
}

TransferFunction transfer_function(const StateSpace& sys, Eigen::Index input, Eigen::Index output) {
  sys.validate();
  if (input < 0 || input >= sys.inputs()) {
    throw StateSpaceError(
        fmt::format("transfer_function: input index {} out of range (the model has {} inputs)",
                    input,
                    sys.inputs()));
  }
  if (output < 0 || output >= sys.outputs()) {
    throw StateSpaceError(
        fmt::format("transfer_function: output index {} out of range (the model has {} outputs)",
                    output,
                    sys.outputs()));
  }
  const Eigen::Index n = sys.states();
  const Eigen::MatrixXd A1 = sys.A - sys.B.col(input) * sys.C.row(output);
  const double d = sys.D(output, input);
  const auto lambda0 = eigenvalues(sys.A);
  const auto lambda1 = eigenvalues(A1);
  TransferFunction tf;
  tf.denominator = poly_from_roots(lambda0);
  const Eigen::VectorXd p1 = poly_from_roots(lambda1);
  tf.numerator = p1 - tf.denominator + d * tf.denominator;
  tf.numerator(0) = d;  // the leading coefficients of both monic expansions cancel exactly
  if (!tf.denominator.allFinite() || !tf.numerator.allFinite()) {
    double largest = 0;
    for (const auto& l : lambda0) largest = std::max(largest, std::abs(l));
    throw StateSpaceError(fmt::format(
        "transfer_function: the polynomial coefficients of G(u{} -> y{}) overflow double "
        "precision (n = {} poles of modulus up to {:g}); rescale the model's units",
        input + 1,
        output + 1,
        n,
        largest));
  }

  // Round-off bound of each coefficient of the two eigenvalue expansions: a perturbation of
  // each eigenvalue by eps · ‖A‖ moves e_k by at most ‖A‖ e_{k−1}(|λ|) · eps per eigenvalue.
  const Eigen::VectorXd e0 = elementary_of_moduli(lambda0);
  const Eigen::VectorXd e1 = elementary_of_moduli(lambda1);
  const double a0 = sys.A.norm(), a1 = A1.norm();
  const double c = 64.0 * static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  for (Eigen::Index k = 1; k <= n; ++k) {
    const double bound =
        c * ((1 + std::abs(d)) * (a0 * e0(k - 1) + e0(k)) + a1 * e1(k - 1) + e1(k));
    if (std::abs(tf.numerator(k)) <= bound) {
      if (tf.numerator(k) != 0) ++tf.zeroed_coefficients;
      tf.numerator(k) = 0;
    }
  }
  return tf;
}

std::vector<std::complex<double>> transfer_zeros(const TransferFunction& tf) {
  Eigen::Index last = tf.numerator.size() - 1;
  Eigen::Index at_origin = 0;
  while (last >= 0 && tf.numerator(last) == 0) {
    --last;
    ++at_origin;
  }
  if (last < 0) return {};  // identically zero numerator: no zeros are defined
  // Leading exact zeros lower the degree (polynomial_roots drops them); trailing exact zeros
  // are zeros at s = 0.
  std::vector<std::complex<double>> zeros = polynomial_roots(tf.numerator.head(last + 1));
  for (Eigen::Index i = 0; i < at_origin; ++i) zeros.emplace_back(0.0, 0.0);
  sort_poles(zeros);
  return zeros;
}

Eigen::MatrixXd routh_array(const Eigen::VectorXd& coefficients) {
  detail::require_finite(coefficients, "routh_array", "coefficients");
  const Eigen::Index rows = coefficients.size();
  if (rows < 2 || !(coefficients(0) > 0)) {
    throw StateSpaceError(fmt::format(
        "routh_array: need a polynomial of degree ≥ 1 with a positive leading coefficient (got "
        "{} coefficients, leading {})",
        rows,
        rows > 0 ? coefficients(0) : 0.0));
  }
  const Eigen::Index cols = (rows + 1) / 2;
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(rows, cols + 1);
  for (Eigen::Index k = 0; k < rows; ++k) R(k % 2, k / 2) = coefficients(k);
  for (Eigen::Index i = 2; i < rows; ++i) {
    const double pivot = R(i - 1, 0);
    if (pivot == 0) {
      throw StateSpaceError(
          fmt::format("routh_array: first-column entry of row s^{} is exactly 0 (the epsilon and "
                      "auxiliary-polynomial special cases are not handled)",
                      rows - i));
    }
    for (Eigen::Index j = 0; j < cols; ++j) {
      R(i, j) = (pivot * R(i - 2, j + 1) - R(i - 2, 0) * R(i - 1, j + 1)) / pivot;
    }
  }
  return R.leftCols(cols);
}

Eigen::VectorXd routh_first_column(const Eigen::VectorXd& coefficients) {
  return routh_array(coefficients).col(0);
}

}  // namespace delaylmi::analysis::statespace
