// The dense kernels of the interior-point iteration (ipm_products.hpp).
#include "ipm_products.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "double_double.hpp"

#ifdef EIGEN_USE_BLAS
// LAPACK (OpenBLAS): the inverse from a Cholesky factor (gfortran ABI: the length of `uplo`).
extern "C" void dpotri_(const char* uplo, const int* n, double* a, const int* lda, int* info,
                        std::size_t uplo_len);
#endif

namespace delaylmi::sdp::detail {

namespace {

/// Fills `s` with T's nonzero entries when there are at most T.size()/16 of them (then true);
/// stops scanning, and returns false, as soon as there are more.
bool sparse_columns(const Eigen::MatrixXd& T, SparseColumns& s) {
  const Index n = T.rows();
  const std::size_t limit = static_cast<std::size_t>(T.size()) / 16;
  s.start.assign(1, 0);
  s.row.clear();
  s.value.clear();
  for (Index j = 0; j < T.cols(); ++j) {
    const double* col = T.col(j).data();
    for (Index i = 0; i < n; ++i) {
      if (col[i] == 0) continue;
      if (s.row.size() == limit) return false;
      s.row.push_back(i);
      s.value.push_back(col[i]);
    }
    s.start.push_back(static_cast<Index>(s.row.size()));
  }
  return true;
}

/// TW := T W; with `sparse` (a workspace) and a block of order above kSparseProductMinSize, a
/// T with few nonzero entries forms it from them: (T W)(:, j) = Σ_k W(k, j) T(:, k), k
/// increasing. The dual direction dZ = Rd − A*(dy) and Rd keep the sparsity of C and the A_i
/// (maxcut, qpG: the graph's edges and the diagonal), so one of the two dense products of
/// sym(X T W) goes.
void product_TW(const Eigen::MatrixXd& T, const Eigen::MatrixXd& W, Eigen::MatrixXd& TW,
                SparseColumns* sparse) {
  const Index n = T.rows();
  if (sparse == nullptr || n <= kSparseProductMinSize || !sparse_columns(T, *sparse)) {
    TW.noalias() = T * W;
    return;
  }
  TW.resize(n, W.cols());
  const Index* start = sparse->start.data();
  const Index* row = sparse->row.data();
  const double* value = sparse->value.data();
  for (Index j = 0; j < W.cols(); ++j) {
    double* col = TW.col(j).data();
    const double* w = W.col(j).data();
    std::fill(col, col + n, 0.0);
    for (Index k = 0; k < n; ++k) {
      const double wk = w[k];
      for (Index e = start[k]; e < start[k + 1]; ++e) col[row[e]] += value[e] * wk;
    }
  }
}

/// out := sym(X TW) on the pattern of `op` (zero elsewhere):
/// (X TW)(r, c) = X(:, r)·TW(:, c) only where the pattern has an entry (2·nnz·n).
void sym_product_on_pattern(const Eigen::MatrixXd& X, const Eigen::MatrixXd& TW,
                            const OperatorPattern& op, Eigen::MatrixXd& out) {
  const Index n = X.rows();
  out.setZero(n, n);
  for (std::size_t e = 0; e < op.ur.size(); ++e) {
    const Index r = op.ur[e];
    const Index c = op.uc[e];
    const double f_rc = X.col(r).dot(TW.col(c));
    const double f_cr = r == c ? f_rc : X.col(c).dot(TW.col(r));
    out(r, c) = out(c, r) = 0.5 * (f_rc + f_cr);
  }
}

}  // namespace

double accurate_inner(const BlockMatrix& X, const BlockMatrix& Z) {
  DD sum;
  for (std::size_t k = 0; k < X.blocks.size(); ++k) {
    const double* x = X.blocks[k].data();
    const double* z = Z.blocks[k].data();
    const Index n = X.blocks[k].size();
    for (Index t = 0; t < n; ++t) sum += two_prod(x[t], z[t]);
  }
  return static_cast<double>(sum);
}

Eigen::MatrixXd sym(const Eigen::MatrixXd& M) { return 0.5 * (M + M.transpose()); }

void symmetrize(Eigen::MatrixXd& M) {
  for (Index j = 0; j < M.cols(); ++j) {
    for (Index i = j; i < M.rows(); ++i) {
      const double v = 0.5 * (M(i, j) + M(j, i));
      M(i, j) = v;
      M(j, i) = v;
    }
  }
}

bool inverse_from_factor(const Eigen::LLT<Eigen::MatrixXd>& llt, Eigen::MatrixXd& W) {
  const Index n = llt.matrixLLT().rows();
#ifdef EIGEN_USE_BLAS
  if (n > kSparseProductMinSize && n <= std::numeric_limits<int>::max()) {
    W = llt.matrixLLT();
    const int order = static_cast<int>(n);
    int info = 0;
    dpotri_("L", &order, W.data(), &order, &info, 1);
    if (info != 0) return false;
    W.triangularView<Eigen::StrictlyUpper>() = W.transpose();
    return W.allFinite();
  }
#endif
  W.setIdentity(n, n);
  llt.solveInPlace(W);
  symmetrize(W);
  return true;
}

void sym_product(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T, const Eigen::MatrixXd& W,
                 Eigen::MatrixXd& TW, Eigen::MatrixXd& XTW, Eigen::MatrixXd& out,
                 SparseColumns* sparse) {
  product_TW(T, W, TW, sparse);
  XTW.noalias() = X * TW;
  out = 0.5 * (XTW + XTW.transpose());
}

void sparse_sym_product(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                        const Eigen::MatrixXd& W, OperatorPattern& op, Eigen::MatrixXd& TW,
                        Eigen::MatrixXd& out) {
  const Index n = X.rows();
  const std::size_t nnz = op.fr.size();
  op.tv.resize(nnz);
  for (std::size_t e = 0; e < nnz; ++e) op.tv[e] = T(op.fr[e], op.fc[e]);
  TW.resize(n, n);
  const Index* fr = op.fr.data();
  const Index* fc = op.fc.data();
  const double* tv = op.tv.data();
  for (Index j = 0; j < n; ++j) {
    double* col = TW.col(j).data();
    const double* w = W.col(j).data();
    std::fill(col, col + n, 0.0);
    for (std::size_t e = 0; e < nnz; ++e) col[fr[e]] += tv[e] * w[fc[e]];
  }
  sym_product_on_pattern(X, TW, op, out);
}

void pattern_sym_product(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                         const Eigen::MatrixXd& W, const OperatorPattern& op,
                         Eigen::MatrixXd& TW, Eigen::MatrixXd& out, SparseColumns* sparse) {
  product_TW(T, W, TW, sparse);
  sym_product_on_pattern(X, TW, op, out);
}

double negative_part_of_min_eigenvalue(const BlockMatrix& V, const std::vector<BlockSpec>& spec) {
  double lmin = std::numeric_limits<double>::infinity();
  Eigen::LLT<Eigen::MatrixXd> llt;
  for (std::size_t k = 0; k < V.blocks.size(); ++k) {
    const Eigen::MatrixXd& B = V.blocks[k];
    if (spec[k].kind == BlockKind::kDiagonal) {
      lmin = std::min(lmin, B.minCoeff());
      continue;
    }
    llt.compute(B);
    if (B.allFinite() && llt.info() == Eigen::Success) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B, Eigen::EigenvaluesOnly);
    lmin = std::min(lmin, es.eigenvalues()(0));
  }
  return std::max(0.0, -lmin);
}

std::vector<OperatorPattern> operator_patterns(const Problem& p) {
  // Only symmetric blocks of order ≥ 16 can take the sparse path. Their distinct upper-triangle
  // positions, in (row, col) order: found with a marker array of n² bytes per block while all
  // of them together stay within kMarkerBytes (no sort of every entry), else by sort + unique.
  constexpr std::size_t kMarkerBytes = std::size_t{16} << 20;
  const std::size_t nb = p.blocks.size();
  std::vector<std::vector<std::pair<Index, Index>>> upper(nb);
  std::vector<std::vector<unsigned char>> marker(nb);
  auto candidate = [&](std::size_t k) {
    return p.blocks[k].kind != BlockKind::kDiagonal && p.blocks[k].size >= 16;
  };
  std::size_t marker_bytes = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const auto n = static_cast<std::size_t>(p.blocks[k].size);
    if (candidate(k) && marker_bytes + n * n <= kMarkerBytes) {
      marker[k].assign(n * n, 0);
      marker_bytes += n * n;
    }
  }
  for (const auto& A : p.A) {
    for (const auto& part : A.parts) {
      const auto k = static_cast<std::size_t>(part.block);
      if (!candidate(k)) continue;
      const Index n = p.blocks[k].size;
      auto& mark = marker[k];
      for (std::size_t t = 0; t < part.value.size(); ++t) {
        const Index r = std::min(part.row[t], part.col[t]);
        const Index c = std::max(part.row[t], part.col[t]);
        if (!mark.empty()) {
          unsigned char& seen = mark[static_cast<std::size_t>(r + c * n)];
          if (seen != 0) continue;
          seen = 1;
        }
        upper[k].emplace_back(r, c);
      }
    }
  }
  std::vector<OperatorPattern> patterns(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    if (!candidate(k)) continue;
    auto& u = upper[k];
    std::sort(u.begin(), u.end());
    u.erase(std::unique(u.begin(), u.end()), u.end());
    const auto n = static_cast<double>(p.blocks[k].size);
    const double full = 2.0 * static_cast<double>(u.size());
    if (!(full <= n * n / 16)) continue;
    OperatorPattern& op = patterns[k];
    op.sparse = true;
    for (const auto& [r, c] : u) {
      op.ur.push_back(r);
      op.uc.push_back(c);
      op.fr.push_back(r);
      op.fc.push_back(c);
      if (r != c) {
        op.fr.push_back(c);
        op.fc.push_back(r);
      }
    }
  }
  return patterns;
}

}  // namespace delaylmi::sdp::detail
