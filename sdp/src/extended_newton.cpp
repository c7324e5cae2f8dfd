#include "extended_newton.hpp"

#include <algorithm>
#include <cstddef>

namespace delaylmi::sdp::detail {
namespace {

/// Dense column-major double-double matrix (diagonal blocks: one column).
struct DDMat {
  Index rows = 0, cols = 0;
  std::vector<DD> v;
  DDMat() = default;
  DDMat(Index r, Index c) : rows(r), cols(c), v(static_cast<std::size_t>(r * c)) {}
  DD& operator()(Index i, Index j) { return v[static_cast<std::size_t>(i + j * rows)]; }
  [[nodiscard]] const DD& operator()(Index i, Index j) const {
    return v[static_cast<std::size_t>(i + j * rows)];
  }
};

/// out := L S R for a symmetric block (L, R double; S given by s(i, j)), unsymmetrised;
/// l·s·r for a diagonal block. tmp: workspace.
template <class Entry>
void lsr(const Eigen::MatrixXd& L, Entry s, const Eigen::MatrixXd& R, DDMat& tmp, DDMat& out) {
  const Index n = L.rows();
  out = DDMat(n, L.cols());
  if (L.cols() == 1) {
    for (Index i = 0; i < n; ++i) out(i, 0) = s(i, 0) * L(i, 0) * R(i, 0);
    return;
  }
  tmp = DDMat(n, n);  // S R
  for (Index j = 0; j < n; ++j) {
    for (Index k = 0; k < n; ++k) {
      const double r = R(k, j);
      if (r == 0) continue;
      for (Index i = 0; i < n; ++i) tmp(i, j) += s(i, k) * r;
    }
  }
  for (Index j = 0; j < n; ++j) {  // L (S R)
    for (Index k = 0; k < n; ++k) {
      const DD t = tmp(k, j);
      if (t == 0) continue;
      for (Index i = 0; i < n; ++i) out(i, j) += t * L(i, k);
    }
  }
}

/// <A, V> over A's upper-triangle entries (a part), V a symmetric block read on both
/// triangles (so that <A, V> = <A, sym(V)>) or a diagonal block's column.
template <class Part>
DD inner(const Part& q, const DDMat& V) {
  DD s;
  if (V.cols == 1) {
    for (std::size_t t = 0; t < q.value.size(); ++t) s += V(q.row[t], 0) * q.value[t];
    return s;
  }
  for (std::size_t t = 0; t < q.value.size(); ++t) {
    const Index r = q.row[t], c = q.col[t];
    s += (r == c ? V(r, c) : V(r, c) + V(c, r)) * q.value[t];
  }
  return s;
}

/// The same for a double matrix V (exact products).
template <class Part>
DD inner(const Part& q, const Eigen::MatrixXd& V) {
  DD s;
  const bool diag = V.cols() == 1;
  for (std::size_t t = 0; t < q.value.size(); ++t) {
    const Index r = q.row[t], c = q.col[t];
    if (diag || r == c) {
      s += two_prod(q.value[t], V(r, diag ? 0 : c));
    } else {
      s += two_prod(q.value[t], V(r, c)) + two_prod(q.value[t], V(c, r));
    }
  }
  return s;
}

}  // namespace

ExtendedNewton::ExtendedNewton(const Problem& p)
    : p_(p), m_(p.num_constraints()), parts_(p.blocks.size()) {
  for (Index i = 0; i < m_; ++i) {
    for (const auto& part : p.A[static_cast<std::size_t>(i)].parts) {
      Part q;
      q.constraint = i;
      for (std::size_t t = 0; t < part.value.size(); ++t) {
        q.row.push_back(std::min(part.row[t], part.col[t]));
        q.col.push_back(std::max(part.row[t], part.col[t]));
        q.value.push_back(part.value[t]);
        q.support.push_back(part.row[t]);
        q.support.push_back(part.col[t]);
      }
      std::sort(q.support.begin(), q.support.end());
      q.support.erase(std::unique(q.support.begin(), q.support.end()), q.support.end());
      parts_[static_cast<std::size_t>(part.block)].push_back(std::move(q));
    }
  }
  const double m = static_cast<double>(m_);
  work_ = m * m * m / 3;
  for (std::size_t k = 0; k < parts_.size(); ++k) {
    const double n = static_cast<double>(p.blocks[k].size);
    double nnz = 0;
    for (const Part& q : parts_[k]) {
      const auto e = static_cast<double>(q.value.size());
      nnz += e;
      work_ += p.blocks[k].kind == BlockKind::kDiagonal
                   ? e
                   : 2 * e * n + static_cast<double>(q.support.size()) * n * n;
    }
    work_ += static_cast<double>(parts_[k].size()) * nnz / 2;
    if (p.blocks[k].kind != BlockKind::kDiagonal) work_ += 4 * n * n * n;
  }
}

bool ExtendedNewton::factor(const BlockMatrix& Lm, const BlockMatrix& Rm) {
  const auto m = static_cast<std::size_t>(m_);
  std::vector<DD> M(m * m);  // lower triangle used
  DDMat U, P;
  for (std::size_t k = 0; k < p_.blocks.size(); ++k) {
    const Eigen::MatrixXd& L = Lm.blocks[k];
    const Eigen::MatrixXd& R = Rm.blocks[k];
    const Index n = L.rows();
    const auto& parts = parts_[k];
    // M_ij += <A_i, L A_j R> for i ≥ j (the parts are in constraint order).
    for (std::size_t pj = 0; pj < parts.size(); ++pj) {
      const Part& qj = parts[pj];
      const auto j = static_cast<std::size_t>(qj.constraint);
      if (L.cols() == 1) {
        P = DDMat(n, 1);
        for (std::size_t t = 0; t < qj.value.size(); ++t) {
          const Index r = qj.row[t];
          P(r, 0) = two_prod(L(r, 0), qj.value[t]) * R(r, 0);
        }
      } else {
        // U = A_j R on the rows K of A_j's support, then P = L[:, K] U.
        const auto& K = qj.support;
        const auto nk = static_cast<Index>(K.size());
        U = DDMat(nk, n);
        auto slot = [&](Index r) {
          return static_cast<Index>(std::lower_bound(K.begin(), K.end(), r) - K.begin());
        };
        for (std::size_t t = 0; t < qj.value.size(); ++t) {
          const Index r = qj.row[t], c = qj.col[t];
          const double a = qj.value[t];
          const Index sr = slot(r), sc = slot(c);
          for (Index col = 0; col < n; ++col) U(sr, col) += two_prod(a, R(c, col));
          if (r != c) {
            for (Index col = 0; col < n; ++col) U(sc, col) += two_prod(a, R(r, col));
          }
        }
        P = DDMat(n, n);
        for (Index col = 0; col < n; ++col) {
          for (Index s = 0; s < nk; ++s) {
            const DD u = U(s, col);
            const Index kk = K[static_cast<std::size_t>(s)];
            for (Index row = 0; row < n; ++row) P(row, col) += u * L(row, kk);
          }
        }
      }
      for (std::size_t pi = pj; pi < parts.size(); ++pi) {
        M[static_cast<std::size_t>(parts[pi].constraint) + j * m] += inner(parts[pi], P);
      }
    }
  }
  // Cholesky factor, lower triangle in place (right-looking, by columns).
  for (std::size_t j = 0; j < m; ++j) {
    DD d = M[j + j * m];
    if (!(d > 0)) return false;
    d = sqrt(d);
    M[j + j * m] = d;
    for (std::size_t i = j + 1; i < m; ++i) M[i + j * m] /= d;
    for (std::size_t c = j + 1; c < m; ++c) {
      const DD f = M[c + j * m];
      if (f == 0) continue;
      for (std::size_t i = c; i < m; ++i) M[i + c * m] -= M[i + j * m] * f;
    }
  }
  chol_ = std::move(M);
  return true;
}

void ExtendedNewton::solve(const BlockMatrix& Lm, const BlockMatrix& Rm, const BlockMatrix& Wm,
                           const BlockMatrix& Xm, const BlockMatrix& Rdm,
                           const BlockMatrix* second, double target, Eigen::VectorXd& dy_out,
                           BlockMatrix& dX_out, BlockMatrix& dZ_out) const {
  const std::size_t nb = p_.blocks.size();
  const auto m = static_cast<std::size_t>(m_);
  std::vector<DD> dy(m);
  for (std::size_t i = 0; i < m; ++i) dy[i] = DD(p_.b[static_cast<Index>(i)]);
  DDMat tmp, P;
  // Right-hand side b − target·A(W) + A(sym(L Rd R)) + A(second).
  for (std::size_t k = 0; k < nb; ++k) {
    const Eigen::MatrixXd& Rd = Rdm.blocks[k];
    lsr(Lm.blocks[k], [&](Index i, Index j) { return DD(Rd(i, j)); }, Rm.blocks[k], tmp, P);
    for (const Part& q : parts_[k]) {
      DD s = inner(q, P) - inner(q, Wm.blocks[k]) * target;
      if (second != nullptr) s += inner(q, second->blocks[k]);
      dy[static_cast<std::size_t>(q.constraint)] += s;
    }
  }
  const std::vector<DD>& C = chol_;
  for (std::size_t i = 0; i < m; ++i) {
    DD s = dy[i];
    for (std::size_t k = 0; k < i; ++k) s -= C[i + k * m] * dy[k];
    dy[i] = s / C[i + i * m];
  }
  for (std::size_t i = m; i-- > 0;) {
    DD s = dy[i];
    for (std::size_t k = i + 1; k < m; ++k) s -= C[k + i * m] * dy[k];
    dy[i] = s / C[i + i * m];
  }
  // dZ = Rd − A*(dy), dX = target·W − X − sym(L dZ R) − second, rounded to double.
  dy_out.resize(m_);
  for (std::size_t i = 0; i < m; ++i) dy_out[static_cast<Index>(i)] = static_cast<double>(dy[i]);
  dX_out = zeros(p_.blocks);
  dZ_out = zeros(p_.blocks);
  DDMat dZ;
  for (std::size_t k = 0; k < nb; ++k) {
    const Eigen::MatrixXd& Rd = Rdm.blocks[k];
    dZ = DDMat(Rd.rows(), Rd.cols());
    for (Index j = 0; j < Rd.cols(); ++j) {
      for (Index i = 0; i < Rd.rows(); ++i) dZ(i, j) = DD(Rd(i, j));
    }
    const bool diag = Rd.cols() == 1;
    for (const Part& q : parts_[k]) {
      const DD yi = dy[static_cast<std::size_t>(q.constraint)];
      for (std::size_t t = 0; t < q.value.size(); ++t) {
        const Index r = q.row[t], c = q.col[t];
        const DD a = yi * q.value[t];
        if (diag) {
          dZ(r, 0) -= a;
        } else {
          dZ(r, c) -= a;
          if (r != c) dZ(c, r) -= a;
        }
      }
    }
    lsr(Lm.blocks[k], [&](Index i, Index j) { return dZ(i, j); }, Rm.blocks[k], tmp, P);
    auto& dXo = dX_out.blocks[k];
    auto& dZo = dZ_out.blocks[k];
    const auto& W = Wm.blocks[k];
    const auto& X = Xm.blocks[k];
    for (Index j = 0; j < dZ.cols; ++j) {
      for (Index i = 0; i < dZ.rows; ++i) {
        const DD sym_lsr = diag ? P(i, j) : (P(i, j) + P(j, i)) * 0.5;
        DD v = two_prod(target, W(i, j)) - DD(X(i, j)) - sym_lsr;
        if (second != nullptr) v -= DD(second->blocks[k](i, j));
        dXo(i, j) = static_cast<double>(v);
        dZo(i, j) = static_cast<double>(dZ(i, j));
      }
    }
  }
}

}  // namespace delaylmi::sdp::detail
