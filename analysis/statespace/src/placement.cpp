#include "analysis/statespace/placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <fmt/core.h>

#include "analysis/statespace/error.hpp"
#include "analysis/statespace/poles.hpp"
#include "analysis/statespace/state_space.hpp"
#include "analysis/statespace/structure.hpp"

namespace delaylmi::analysis::statespace {
namespace {

using Complex = std::complex<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kMaxSweeps = 50;

std::string format_pole(Complex p) { return fmt::format("{}{:+}i", p.real(), p.imag()); }

// Greedy matching of two sorted lists: max |a − b| / (1 + |a|).
double max_matched_error(const std::vector<Complex>& requested, std::vector<Complex> got) {
  double worst = 0;
  for (const auto& r : requested) {
    auto best = std::min_element(got.begin(), got.end(), [&](Complex a, Complex b) {
      return std::abs(a - r) < std::abs(b - r);
    });
    worst = std::max(worst, std::abs(*best - r) / (1 + std::abs(r)));
    got.erase(best);
  }
  return worst;
}

// Real poles and the upper member of each conjugate pair, conjugates checked.
struct PoleSet {
  std::vector<double> real;
  std::vector<Complex> pairs;  // Im > 0
};

PoleSet split_poles(const std::vector<Complex>& poles) {
  double scale = 1;
  for (const auto& p : poles) {
    if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) {
      throw StateSpaceError(fmt::format("place: pole {} is not finite", format_pole(p)));
    }
    scale = std::max(scale, std::abs(p));
  }
  const double tol = 1e-10 * scale;
  PoleSet s;
  std::vector<Complex> lower;
  for (const auto& p : poles) {
    if (std::abs(p.imag()) <= tol) {
      s.real.push_back(p.real());
    } else if (p.imag() > 0) {
      s.pairs.push_back(p);
    } else {
      lower.push_back(std::conj(p));
    }
  }
  sort_poles(s.pairs);
  sort_poles(lower);
  bool ok = s.pairs.size() == lower.size();
  for (std::size_t i = 0; ok && i < lower.size(); ++i) ok = std::abs(s.pairs[i] - lower[i]) <= tol;
  if (!ok) {
    throw StateSpaceError(
        "place: the poles are not closed under conjugation (list each complex pole together "
        "with its conjugate)");
  }
  return s;
}

void check_multiplicity(const std::vector<Complex>& poles, Eigen::Index rank_b) {
  double scale = 1;
  for (const auto& p : poles) scale = std::max(scale, std::abs(p));
  for (std::size_t i = 0; i < poles.size(); ++i) {
    Eigen::Index count = 0;
    for (const auto& q : poles) count += std::abs(q - poles[i]) <= 1e-10 * scale ? 1 : 0;
    if (count > rank_b) {
      throw StateSpaceError(fmt::format(
          "place: pole {} is requested {} times but rank(B) = {}; a pole may repeat at most "
          "rank(B) times (perturb the repeated poles slightly, e.g. by 1e-3 relative)",
          format_pole(poles[i]),
          count,
          rank_b));
    }
  }
}

void check_controllable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const auto modes = uncontrollable_modes(A, B);
  if (!modes.empty()) {
    throw StateSpaceError(
        fmt::format("place: the pair (A, B) is not controllable: mode {} fails the PBH rank test "
                    "rank[A - lambda I, B] = n; its pole cannot be moved",
                    format_pole(modes.front())));
  }
}

// Single input, controller-Hessenberg form (see the header).
Eigen::MatrixXd place_single_input(const Eigen::MatrixXd& A,
                                   const Eigen::VectorXd& b,
                                   const PoleSet& poles) {
  const Eigen::Index n = A.rows();
  Eigen::VectorXd essential(n > 1 ? n - 1 : 0);
  double tau = 0, beta = 0;
  b.makeHouseholder(essential, tau, beta);
  Eigen::MatrixXd H0 = Eigen::MatrixXd::Identity(n, n);
  if (n > 1) {
    Eigen::VectorXd v(n);
    v << 1, essential;
    H0 -= tau * v * v.transpose();
  }
  Eigen::MatrixXd Q = H0;
  Eigen::MatrixXd H = H0 * A * H0;
  if (n > 2) {
    const Eigen::HessenbergDecomposition<Eigen::MatrixXd> hd(H);
    const Eigen::MatrixXd Q2 = hd.matrixQ();
    H = hd.matrixH();
    Q = H0 * Q2;
  }
  // Qᵀb = β e₁ and H = QᵀAQ upper Hessenberg. k_H = e_nᵀ p(H) / (β Π h_{i+1,i}); the divisions
  // are interleaved with the factors to keep the running row vector well scaled.
  Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
  r(n - 1) = 1;
  std::vector<double> divisors{beta};
  for (Eigen::Index i = 0; i + 1 < n; ++i) divisors.push_back(H(i + 1, i));
  std::size_t next_divisor = 0;
  auto divide = [&] {
    if (next_divisor < divisors.size()) r /= divisors[next_divisor++];
  };
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (const double p : poles.real) {
    r = r * (H - p * I);
    divide();
  }
  for (const Complex& p : poles.pairs) {
    const Eigen::RowVectorXd rH = r * H;
    r = rH * H - 2 * p.real() * rH + std::norm(p) * r;
    divide();
    divide();
  }
  while (next_divisor < divisors.size()) divide();
  return r * Q.transpose();
}

// KNV method 0 for m > 1 (see the header).
Eigen::MatrixXd place_multi_input(const Eigen::MatrixXd& A,
                                  const Eigen::MatrixXd& B,
                                  const std::vector<Complex>& poles,
                                  double& condition,
                                  int& sweeps) {
  const Eigen::Index n = A.rows(), m = B.cols();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(B);
  const Eigen::MatrixXd U = qr.householderQ();
  const Eigen::MatrixXd Z = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
  const Eigen::MatrixXcd U0 = U.leftCols(m).cast<Complex>();
  const Eigen::MatrixXcd U1 = U.rightCols(n - m).cast<Complex>();
  const Eigen::MatrixXcd Ac = A.cast<Complex>();

  // Order: real poles, then conjugate pairs as (p, conj p) adjacent.
  std::vector<Complex> order;
  std::vector<int> partner;  // index of the conjugate, −1 for real poles
  const PoleSet set = split_poles(poles);
  for (const double p : set.real) {
    order.emplace_back(p, 0.0);
    partner.push_back(-1);
  }
  for (const Complex& p : set.pairs) {
    const int i = static_cast<int>(order.size());
    order.push_back(p);
    order.push_back(std::conj(p));
    partner.push_back(i + 1);
    partner.push_back(i);
  }
  // Admissible subspaces Sⱼ = ker U₁ᴴ(A − λⱼ I), orthonormal bases (n × m).
  std::vector<Eigen::MatrixXcd> S(order.size());
  for (std::size_t j = 0; j < order.size(); ++j) {
    if (n == m) {
      S[j] = Eigen::MatrixXcd::Identity(n, n);
      continue;
    }
    Eigen::MatrixXcd M = U1.adjoint() * (Ac - order[j] * Eigen::MatrixXcd::Identity(n, n));
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M, Eigen::ComputeFullV);
    S[j] = svd.matrixV().rightCols(m);
  }
  // Initial vectors: the k-th repetition of a pole takes the k-th basis vector of its Sⱼ.
  Eigen::MatrixXcd X(n, n);
  double scale = 1;
  for (const auto& p : order) scale = std::max(scale, std::abs(p));
  for (std::size_t j = 0; j < order.size(); ++j) {
    if (partner[j] >= 0 && static_cast<std::size_t>(partner[j]) < j) {
      X.col(static_cast<Eigen::Index>(j)) = X.col(partner[j]).conjugate();
      continue;
    }
    Eigen::Index repeat = 0;
    for (std::size_t i = 0; i < j; ++i)
      repeat += std::abs(order[i] - order[j]) <= 1e-10 * scale ? 1 : 0;
    X.col(static_cast<Eigen::Index>(j)) = S[j].col(repeat % m);
  }
  auto cond = [](const Eigen::MatrixXcd& M) {
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M);
    const auto& s = svd.singularValues();
    return s(s.size() - 1) > 0 ? s(0) / s(s.size() - 1) : std::numeric_limits<double>::infinity();
  };
  double previous = cond(X);
  sweeps = 0;
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    ++sweeps;
    for (std::size_t j = 0; j < order.size(); ++j) {
      if (partner[j] >= 0 && static_cast<std::size_t>(partner[j]) < j) continue;
      const auto jj = static_cast<Eigen::Index>(j);
      // q ⟂ every other column (the partner of a complex pole is excluded: it follows xⱼ).
      Eigen::MatrixXcd others(n, n - 1);
      Eigen::Index c = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        if (i != jj) others.col(c++) = X.col(i);
      }
      if (partner[j] >= 0) {
        Eigen::MatrixXcd reduced(n, n - 2);
        Eigen::Index d = 0;
        for (Eigen::Index i = 0; i < n; ++i) {
          if (i != jj && i != partner[j]) reduced.col(d++) = X.col(i);
        }
        others = reduced;
      }
      const Eigen::HouseholderQR<Eigen::MatrixXcd> oq(others);
      const Eigen::MatrixXcd Qf = oq.householderQ();
      const Eigen::VectorXcd q = Qf.col(n - 1);
      Eigen::VectorXcd x = S[j] * (S[j].adjoint() * q);
      const double norm = x.norm();
      if (!(norm > 1e-12)) continue;  // q ⟂ Sⱼ: keep the current vector
      X.col(jj) = x / norm;
      if (partner[j] >= 0) X.col(partner[j]) = X.col(jj).conjugate();
    }
    const double now = cond(X);
    if (!(now < previous * (1 - 1e-6))) {
      previous = std::min(now, previous);
      break;
    }
    previous = now;
  }
  condition = previous;
  if (!std::isfinite(condition) || condition > 1 / (1e3 * kEps)) {
    throw StateSpaceError(fmt::format(
        "place: the eigenvector matrix is numerically singular (cond = {:.3g}); the requested "
        "poles cannot be assigned robustly (perturb repeated poles)",
        condition));
  }
  Eigen::VectorXcd lambda(n);
  for (std::size_t j = 0; j < order.size(); ++j) lambda(static_cast<Eigen::Index>(j)) = order[j];
  // A − BK = XΛX⁻¹  ⇒  K = Z⁻¹U₀ᵀ(A − XΛX⁻¹).
  const Eigen::MatrixXcd XL = X * lambda.asDiagonal();
  const Eigen::MatrixXcd F = X.transpose().partialPivLu().solve(XL.transpose()).transpose();
  const Eigen::MatrixXd target = F.real();
  const Eigen::MatrixXd rhs = U.leftCols(m).transpose() * (A - target);
  return Z.triangularView<Eigen::Upper>().solve(rhs);
}

}  // namespace

PlacementResult place(const Eigen::MatrixXd& A,
                      const Eigen::MatrixXd& B,
                      const std::vector<std::complex<double>>& poles) {
  detail::require_square(A, "place", "A");
  detail::require_finite(A, "place", "A");
  const Eigen::Index n = A.rows();
  if (B.rows() != n || B.cols() == 0) {
    throw StateSpaceError(
        fmt::format("place: B is {}x{}, expected {} rows (as A) and at least one column",
                    B.rows(),
                    B.cols(),
                    n));
  }
  detail::require_finite(B, "place", "B");
  if (static_cast<Eigen::Index>(poles.size()) != n) {
    throw StateSpaceError(
        fmt::format("place: {} poles requested for a system with {} states", poles.size(), n));
  }
  const PoleSet set = split_poles(poles);
  const RankReport rb = numerical_rank(B);
  if (rb.rank < B.cols()) {
    throw StateSpaceError(fmt::format(
        "place: B has {} columns but rank {}; remove the dependent inputs", B.cols(), rb.rank));
  }
  check_multiplicity(poles, rb.rank);
  check_controllable(A, B);

  PlacementResult r;
  r.requested = poles;
  sort_poles(r.requested);
  if (B.cols() == 1) {
    r.K = place_single_input(A, B.col(0), set);
    r.method = "hessenberg-ackermann";
  } else if (B.cols() == n) {
    // B invertible: A − BK can be any matrix; take the real block-diagonal one with the poles
    // (2×2 blocks [re im; −im re]), which is normal, so cond(X) = 1.
    Eigen::MatrixXd target = Eigen::MatrixXd::Zero(n, n);
    Eigen::Index k = 0;
    for (const double p : set.real) {
      target(k, k) = p;
      ++k;
    }
    for (const Complex& p : set.pairs) {
      target.block<2, 2>(k, k) << p.real(), p.imag(), -p.imag(), p.real();
      k += 2;
    }
    r.K = B.partialPivLu().solve(A - target);
    r.method = "direct (B square)";
  } else {
    r.K = place_multi_input(A, B, poles, r.eigenvector_condition, r.sweeps);
    r.method = "knv0";
  }
  r.closed_loop_detail = eigenvalues_with_condition(A - B * r.K);
  r.closed_loop = values(r.closed_loop_detail);
  r.max_pole_error = max_matched_error(r.requested, r.closed_loop);
  return r;
}

}  // namespace delaylmi::analysis::statespace
