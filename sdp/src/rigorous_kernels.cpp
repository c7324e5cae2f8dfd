// Rounding-error-bounded inner products and Cholesky-based eigenvalue bounds
// (sdp/src/rigorous_kernels.hpp).
#include "rigorous_kernels.hpp"

#include <algorithm>
#include <optional>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace delaylmi::sdp::rigorous {

namespace {

// Below this magnitude a product may underflow: a factor with such entries proves nothing.
constexpr double kTiny = 1e-140;

}  // namespace

void Dot2::add(double a, double b) {
  const double h = a * b;
  const double r = std::fma(a, b, -h);  // h + r = a·b exactly (no underflow)
  const double x = p_ + h;              // two-sum: x + q = p + h exactly
  const double z = x - p_;
  const double q = (p_ - (x - z)) + (h - z);
  p_ = x;
  s_ += q + r;
  abs_ += std::abs(h);
  k_ += 1;
}

Enclosure Dot2::result() const {
  Enclosure e;
  e.mid = p_ + s_;
  const double g = gamma_bound(k_ + 1);
  // u·|exact| ≤ u·(|res| + radius): the radius r solves r = u|res| + u·r + γ²A, inflated.
  const double r = kUnit * std::abs(e.mid) + inflated(g * g * 1.01 * inflated(abs_, k_ + 1), 3);
  e.radius = up(inflated(r * (1 + 4 * kUnit), 3) + up(4 * (k_ + 1) * kEta));
  return e;
}

Enclosure minus(const Enclosure& a, const Enclosure& b) {
  Enclosure c;
  c.mid = a.mid - b.mid;
  c.radius = up(up(a.radius + b.radius) + kUnit * std::abs(c.mid));
  return c;
}

Enclosure inner_enclosure(const SparseSymMatrix& S, const BlockMatrix& X,
                          const std::vector<BlockSpec>& spec) {
  Dot2 d;
  for (const auto& p : S.parts) {
    const auto& Xb = X.blocks[static_cast<std::size_t>(p.block)];
    const bool diagonal = spec[static_cast<std::size_t>(p.block)].kind == BlockKind::kDiagonal;
    for (std::size_t e = 0; e < p.value.size(); ++e) {
      const double x = diagonal ? Xb(p.row[e], 0) : Xb(p.row[e], p.col[e]);
      const double w = (diagonal || p.row[e] == p.col[e]) ? 1.0 : 2.0;  // exact scaling
      d.add(w * p.value[e], x);
    }
  }
  return d.result();
}

Enclosure dot_enclosure(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Dot2 d;
  for (Eigen::Index i = 0; i < a.size(); ++i) d.add(a[i], b[i]);
  return d.result();
}

double frobenius_upper(const SparseSymMatrix& S) {
  double s = 0;
  double k = 0;
  for (const auto& p : S.parts) {
    for (std::size_t e = 0; e < p.value.size(); ++e) {
      const double w = p.row[e] == p.col[e] ? 1.0 : 2.0;
      s += w * (p.value[e] * p.value[e]);
    }
    k += static_cast<double>(p.value.size());
  }
  return up(std::sqrt(up(inflated(s, k + 2) + k * kEta)));
}

double norm_upper(const std::vector<Enclosure>& v) {
  double s = 0;
  for (const Enclosure& e : v) {
    const double m = up(std::abs(e.mid) + e.radius);
    s += m * m;
  }
  const double k = static_cast<double>(v.size());
  return up(std::sqrt(up(inflated(s, k + 2) + k * kEta)));
}

double frobenius_upper(const Eigen::MatrixXd& M) {
  double s = 0;
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    for (Eigen::Index i = 0; i < M.rows(); ++i) s += M(i, j) * M(i, j);
  }
  const double k = static_cast<double>(M.size());
  return up(std::sqrt(up(inflated(s, k + 2) + k * kEta)));
}

namespace {

// Rump's criterion at the shift c: the rigorous lower bound c − β on λmin(M + E), or nothing
// when the factorisation of fl(M − cI) breaks down or comes near underflow/overflow.
std::optional<double> shifted_bound(const Eigen::MatrixXd& M, double error, double c) {
  const Eigen::Index n = M.rows();
  Eigen::MatrixXd B = M;
  double trace = 0;
  double max_diagonal = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    B(i, i) = M(i, i) - c;
    trace += B(i, i);
    max_diagonal = std::max(max_diagonal, std::abs(B(i, i)));
  }
  if (!(max_diagonal < 1e140) || !(trace > 0)) return std::nullopt;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(B);
  if (llt.info() != Eigen::Success) return std::nullopt;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!(B(j, j) >= kTiny)) return std::nullopt;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double l = B(i, j);
      if (!std::isfinite(l) || (l != 0 && std::abs(l) < kTiny)) return std::nullopt;
    }
  }
  // β: the factorisation (γ_{n+1}/(1 − γ_{n+1}) · tr), the rounding of the shift on the diagonal
  // (≤ u·|b_ii| each), and the perturbation E of the matrix itself.
  const double g = gamma_bound(static_cast<double>(n) + 1);
  const double chol = inflated(inflated(g / (1 - g), 3) * inflated(trace, n + 2), 2);
  const double shift = inflated(kUnit * max_diagonal, 2);
  const double beta = inflated(error + shift + chol, 4);
  return down(c - beta);
}

double estimate_lambda_min(const Eigen::MatrixXd& M) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return eig.eigenvalues()(0);
}

// The rounding bound β the criterion will charge near the shift c (before factorising).
double expected_beta(const Eigen::MatrixXd& M, double error, double c) {
  const double n = static_cast<double>(M.rows());
  const double trace = std::max(0.0, M.trace() - n * c);
  const double g = gamma_bound(n + 1);
  return 2 * (g * trace + error) + 4 * kUnit * (M.diagonal().cwiseAbs().maxCoeff() + std::abs(c));
}

}  // namespace

EigenBound prove_at_least(const Eigen::MatrixXd& M, double error, double threshold) {
  EigenBound out;
  if (M.rows() == 0) {
    out.proved = true;
    out.bound = kInf;
    return out;
  }
  if (!M.allFinite() || !std::isfinite(error) || !std::isfinite(threshold)) return out;
  // One factorisation at a shift just above the threshold plus the rounding it will cost.
  const double c0 = threshold + 2 * expected_beta(M, error, threshold);
  if (const auto b = shifted_bound(M, error, c0); b && *b >= threshold) {
    out.proved = true;
    out.bound = *b;
    return out;
  }
  // Otherwise below an eigenvalue estimate, if that leaves room above the threshold.
  out.estimate = estimate_lambda_min(M);
  if (!std::isfinite(out.estimate)) return out;
  const double beta = expected_beta(M, error, out.estimate);
  for (const double c : {out.estimate - beta, threshold + (out.estimate - threshold) / 2}) {
    if (!(c > threshold)) continue;
    if (const auto b = shifted_bound(M, error, c); b && *b >= threshold) {
      out.proved = true;
      out.bound = *b;
      return out;
    }
  }
  return out;
}

bool prove_psd_scaled(const Eigen::MatrixXd& M, const Eigen::MatrixXd& radius) {
  const Eigen::Index n = M.rows();
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(M(i, i) > 0) || !std::isfinite(M(i, i))) return false;
    int e = 0;
    std::frexp(M(i, i), &e);
    d[i] = std::ldexp(1.0, -e / 2);  // a power of two: every product below is exact
  }
  Eigen::MatrixXd S(n, n);
  Eigen::MatrixXd R(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      S(i, j) = d[i] * M(i, j) * d[j];
      R(i, j) = d[i] * radius(i, j) * d[j];
      // Exactness needs the scaled numbers clear of the subnormal range.
      if ((M(i, j) != 0 && !(std::abs(S(i, j)) > 1e-290)) ||
          (radius(i, j) != 0 && !(R(i, j) > 1e-290)))
        return false;
    }
  }
  return prove_at_least(S, frobenius_upper(R), 0.0).proved;
}

EigenBound best_lower_bound(const Eigen::MatrixXd& M, double error) {
  EigenBound out;
  if (M.rows() == 0) {
    out.proved = true;
    out.bound = kInf;
    return out;
  }
  if (!M.allFinite() || !std::isfinite(error)) return out;
  out.estimate = estimate_lambda_min(M);
  if (!std::isfinite(out.estimate)) return out;
  const double beta = expected_beta(M, error, out.estimate);
  for (const double factor : {1.0, 4.0, 64.0, 4096.0}) {
    const double c = out.estimate - factor * beta - factor * kUnit * std::abs(out.estimate);
    if (const auto b = shifted_bound(M, error, c)) {
      out.proved = true;
      out.bound = *b;
      return out;
    }
  }
  return out;
}

}  // namespace delaylmi::sdp::rigorous
