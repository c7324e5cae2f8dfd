// The layout of the segmented Bessel–Legendre functional, block by block as
// analysis/delay/bessel_legendre_functional.hpp writes it.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include <analysis/delay/bessel_legendre_functional.hpp>

namespace delaylmi::analysis::delay {

using Eigen::Index;
using Eigen::MatrixXd;

namespace {

constexpr int kMaxOrder = 8;

// n × dim selector of block `block` (blocks of size n).
MatrixXd selector(Index n, Index block, Index dim) {
  MatrixXd S = MatrixXd::Zero(n, dim);
  S.block(0, block * n, n, n).setIdentity();
  return S;
}

bool same_delay(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(a, b); }

}  // namespace

Index SegmentedLayout::slot(double h) const {
  if (!(h > 0)) return 0;
  for (Index j = 0; j < m; ++j) {
    if (same_delay(ends[static_cast<std::size_t>(j)], h)) return j + 1;
  }
  return -1;
}

double SegmentedLayout::state_scale(Index j) const {
  return state == FunctionalState::kIntegrals ? delta[static_cast<std::size_t>(j)] : 1.0;
}

std::vector<double> segment_ends(std::vector<double> delays) {
  std::vector<double> eta;
  std::sort(delays.begin(), delays.end());
  for (const double h : delays) {
    if (!(h > 0)) continue;
    if (eta.empty() || !same_delay(eta.back(), h)) eta.push_back(h);
  }
  return eta;
}

SegmentedLayout segmented_layout(Index n, const std::vector<double>& ends,
                                 const std::vector<int>& orders, FunctionalState state) {
  if (n < 1) throw std::invalid_argument(fmt::format("Bessel–Legendre functional: n = {}", n));
  if (ends.size() != orders.size()) {
    throw std::invalid_argument(fmt::format(
        "Bessel–Legendre functional: {} segment ends but {} orders", ends.size(), orders.size()));
  }
  for (std::size_t j = 0; j < ends.size(); ++j) {
    const double prev = j == 0 ? 0.0 : ends[j - 1];
    if (!std::isfinite(ends[j]) || !(ends[j] > prev)) {
      throw std::invalid_argument(fmt::format(
          "Bessel–Legendre functional: segment end η_{} = {}: expected finite and > η_{} = {}",
          j + 1, ends[j], j, prev));
    }
    if (orders[j] < 0 || orders[j] > kMaxOrder) {
      throw std::invalid_argument(fmt::format(
          "Bessel–Legendre functional: order N_{} = {}: expected 0..{}", j + 1, orders[j],
          kMaxOrder));
    }
  }
  SegmentedLayout L;
  L.state = state;
  L.n = n;
  L.m = static_cast<Index>(ends.size());
  L.ends = ends;
  L.order = orders;
  Index sum_orders = 0;
  for (Index j = 0; j < L.m; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    L.delta.push_back(ends[ju] - (j == 0 ? 0.0 : ends[ju - 1]));
    sum_orders += orders[ju];
  }
  L.dim = n * (1 + L.m + sum_orders);
  L.pdim = n * (1 + sum_orders);
  // ξ = [x; x(t − η_1); …; x(t − η_m); w_{1,·}; …; w_{m,·}] and z = [x; (s_j w_{j,·})_j].
  for (Index j = 0; j <= L.m; ++j) L.E.push_back(selector(n, j, L.dim));
  L.Ux = selector(n, 0, L.pdim);
  Index xi_block = 1 + L.m;
  Index z_block = 1;
  for (Index j = 0; j < L.m; ++j) {
    L.W.emplace_back();
    L.U.emplace_back();
    for (int i = 0; i < L.order[static_cast<std::size_t>(j)]; ++i) {
      L.W.back().push_back(selector(n, xi_block++, L.dim));
      L.U.back().push_back(selector(n, z_block++, L.pdim));
    }
  }
  // (F): F_{j,i} = E_{j−1} − (−1)^i E_j − Σ_{p<i} (2p+1)(1 − (−1)^{i+p}) W_{j,p}, the factor
  // being 2 for i − p odd and 0 otherwise (ℒ_i(1) = 1, ℒ_i(0) = (−1)^i, ℒ_i' = Σ … ℒ_p).
  for (Index j = 0; j < L.m; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    const auto& Wj = L.W[ju];
    L.F.emplace_back();
    for (int i = 0; i <= L.order[ju]; ++i) {
      MatrixXd Fi = L.E[ju] - (i % 2 == 0 ? 1.0 : -1.0) * L.E[ju + 1];
      for (int p = i - 1; p >= 0; p -= 2) Fi -= 2.0 * (2 * p + 1) * Wj[static_cast<std::size_t>(p)];
      L.F.back().push_back(Fi);
    }
  }
  // z = H ξ: H = [E_0; s_j W_{j,i}].
  L.H = MatrixXd::Zero(L.pdim, L.dim);
  L.H.topRows(n) = L.E[0];
  Index row = n;
  for (Index j = 0; j < L.m; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    for (int i = 0; i < L.order[ju]; ++i) {
      const MatrixXd& Wji = L.W[ju][static_cast<std::size_t>(i)];
      L.H.middleRows(row, n) = state == FunctionalState::kIntegrals ? MatrixXd(L.delta[ju] * Wji)
                                                                    : Wji;
      row += n;
    }
  }
  return L;
}

MatrixXd block_diagonal(const std::vector<MatrixXd>& blocks) {
  Index size = 0;
  for (const MatrixXd& b : blocks) size += b.rows();
  MatrixXd D = MatrixXd::Zero(size, size);
  Index at = 0;
  for (const MatrixXd& b : blocks) {
    D.block(at, at, b.rows(), b.cols()) = b;
    at += b.rows();
  }
  return D;
}

void with_dynamics(SegmentedLayout& L, const MatrixXd& Abar) {
  if (Abar.rows() != L.n || Abar.cols() != L.dim) {
    throw std::invalid_argument(fmt::format(
        "Bessel–Legendre functional: Ā is {}×{}, expected {}×{}", Abar.rows(), Abar.cols(), L.n,
        L.dim));
  }
  L.Abar = Abar;
  // ż = G ξ: G = [Ā; (s_j/δ_j) F_{j,i}] (δ_j ẇ_{j,i} = F_{j,i} ξ).
  L.G = MatrixXd::Zero(L.pdim, L.dim);
  L.G.topRows(L.n) = Abar;
  Index row = L.n;
  for (Index j = 0; j < L.m; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    for (int i = 0; i < L.order[ju]; ++i) {
      const MatrixXd& Fji = L.F[ju][static_cast<std::size_t>(i)];
      L.G.middleRows(row, L.n) =
          L.state == FunctionalState::kIntegrals ? Fji : MatrixXd(Fji / L.delta[ju]);
      row += L.n;
    }
  }
}

}  // namespace delaylmi::analysis::delay
