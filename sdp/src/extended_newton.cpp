#include "extended_newton.hpp"
#include "extended_newton_kernels.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <type_traits>

// The kernels below (the bodies of factor() and solve()) are compiled twice on x86-64 with GCC
// or Clang: for baseline x86-64, and — chosen at run time when the CPU has them — with AVX2
// and FMA. In the baseline build every double-double product's std::fma is a call into libm
// and nothing is vectorised; with FMA it is one instruction, and the column loops (stored as
// separate high and low arrays) run four entries at a time. Both give the same numbers: fma is
// exactly rounded either way, this file is compiled with -ffp-contract=off (sdp/CMakeLists.txt)
// and vectorising these element-wise loops reorders no operation.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define DELAYLMI_EXTENDED_FMA_CLONE 1
#include <cpuid.h>
#endif

namespace delaylmi::sdp::detail {
namespace {

using Part = ExtendedNewton::Part;

/// <A, V> over A's upper-triangle entries (a part), V a symmetric block read on both
/// triangles (so that <A, V> = <A, sym(V)>) or a diagonal block's column.
inline DD inner(const Part& q, const DDMat& V) {
  DD s;
  if (V.cols == 1) {
    for (std::size_t t = 0; t < q.value.size(); ++t) s += V.get(q.row[t], 0) * q.value[t];
    return s;
  }
  for (std::size_t t = 0; t < q.value.size(); ++t) {
    const Index r = q.row[t], c = q.col[t];
    s += (r == c ? V.get(r, c) : V.get(r, c) + V.get(c, r)) * q.value[t];
  }
  return s;
}

/// inner(q[w], V) for w < kChains consecutive parts, their sums interleaved: each a chain of
/// dependent double-double additions (the same operations in the same order as inner()),
/// which the processor then overlaps.
constexpr std::size_t kChains = 4;
inline void inner_interleaved(const Part* q, const DDMat& V, DD* out) {
  const bool diag = V.cols == 1;
  auto term = [&](const Part& part, std::size_t t) {
    const Index r = part.row[t], c = part.col[t];
    const DD v = diag ? V.get(r, 0) : (r == c ? V.get(r, c) : V.get(r, c) + V.get(c, r));
    return v * part.value[t];
  };
  // Four named sums (kept in registers) over the entries all four parts have, then the rest.
  static_assert(kChains == 4);
  const std::size_t common = std::min(std::min(q[0].value.size(), q[1].value.size()),
                                      std::min(q[2].value.size(), q[3].value.size()));
  DD s0, s1, s2, s3;
  for (std::size_t t = 0; t < common; ++t) {
    s0 += term(q[0], t);
    s1 += term(q[1], t);
    s2 += term(q[2], t);
    s3 += term(q[3], t);
  }
  for (std::size_t t = common; t < q[0].value.size(); ++t) s0 += term(q[0], t);
  for (std::size_t t = common; t < q[1].value.size(); ++t) s1 += term(q[1], t);
  for (std::size_t t = common; t < q[2].value.size(); ++t) s2 += term(q[2], t);
  for (std::size_t t = common; t < q[3].value.size(); ++t) s3 += term(q[3], t);
  out[0] = s0;
  out[1] = s1;
  out[2] = s2;
  out[3] = s3;
}

/// The same for a double matrix V (exact products).
inline DD inner(const Part& q, const Eigen::MatrixXd& V) {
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

/// Columns per panel of the blocked Cholesky factorisation: a trailing column takes the
/// panel's updates while it is in cache, accumulated unnormalised (sub_panel) and renormalised
/// once per panel.
constexpr std::size_t kPanel = 32;

/// M_ij = <A_i, L A_j R> (lower triangle) and its Cholesky factor into (Mh, Ml).
inline bool factor_body(const Problem& prob, const std::vector<std::vector<Part>>& all_parts,
                        const BlockMatrix& Lm, const BlockMatrix& Rm, std::vector<double>& Mh,
                        std::vector<double>& Ml) {
  const auto m = static_cast<std::size_t>(prob.num_constraints());
  Mh.assign(m * m, 0.0);
  Ml.assign(m * m, 0.0);
  auto add_M = [&](std::size_t i, std::size_t j, const DD& v) {
    const DD s = DD(Mh[i + j * m], Ml[i + j * m]) + v;
    Mh[i + j * m] = s.hi;
    Ml[i + j * m] = s.lo;
  };
  DDMat U, P;  // U: A_j R on the rows of A_j's support, stored transposed (n × |K|)
  Eigen::MatrixXd Rt;
  std::vector<const double*> Lcols;  // add_panel's columns of L and factors of U
  std::vector<DD> Ufs;
  for (std::size_t k = 0; k < prob.blocks.size(); ++k) {
    const Eigen::MatrixXd& L = Lm.blocks[k];
    const Eigen::MatrixXd& R = Rm.blocks[k];
    const Index n = L.rows();
    const auto& parts = all_parts[k];
    if (L.cols() != 1) Rt = R.transpose();  // R's rows as contiguous columns
    // M_ij += <A_i, L A_j R> for i ≥ j (the parts are in constraint order).
    for (std::size_t pj = 0; pj < parts.size(); ++pj) {
      const Part& qj = parts[pj];
      const auto j = static_cast<std::size_t>(qj.constraint);
      if (L.cols() == 1) {
        P.reset(n, 1);
        for (std::size_t t = 0; t < qj.value.size(); ++t) {
          const Index r = qj.row[t];
          P.set(r, 0, two_prod(L(r, 0), qj.value[t]) * R(r, 0));
        }
      } else {
        // U = A_j R on the rows K of A_j's support, then P = L[:, K] U.
        const auto& K = qj.support;
        const auto nk = static_cast<Index>(K.size());
        U.reset(n, nk);
        auto slot = [&](Index r) {
          return static_cast<Index>(std::lower_bound(K.begin(), K.end(), r) - K.begin());
        };
        for (std::size_t t = 0; t < qj.value.size(); ++t) {
          const Index r = qj.row[t], c = qj.col[t];
          const double a = qj.value[t];
          const Index sr = slot(r), sc = slot(c);
          add_exact_products(n, a, &Rt(0, c), &U.hi[U.at(0, sr)], &U.lo[U.at(0, sr)]);
          if (r != c) {
            add_exact_products(n, a, &Rt(0, r), &U.hi[U.at(0, sc)], &U.lo[U.at(0, sc)]);
          }
        }
        P.reset(n, n);
        Lcols.resize(K.size());
        Ufs.resize(K.size());
        for (Index col = 0; col < n; ++col) {
          std::size_t count = 0;  // the terms U(col, s) ≠ 0, in order
          for (Index s = 0; s < nk; ++s) {
            const DD u = U.get(col, s);
            if (u == 0) continue;
            Ufs[count] = u;
            Lcols[count] = &L(0, K[static_cast<std::size_t>(s)]);
            ++count;
          }
          add_panel(n, count, Lcols.data(), Ufs.data(), &P.hi[P.at(0, col)],
                    &P.lo[P.at(0, col)]);
        }
      }
      std::size_t pi = pj;
      for (; pi + kChains <= parts.size(); pi += kChains) {
        DD sums[kChains];
        inner_interleaved(&parts[pi], P, sums);
        for (std::size_t w = 0; w < kChains; ++w) {
          add_M(static_cast<std::size_t>(parts[pi + w].constraint), j, sums[w]);
        }
      }
      for (; pi < parts.size(); ++pi) {
        add_M(static_cast<std::size_t>(parts[pi].constraint), j, inner(parts[pi], P));
      }
    }
  }
  // Cholesky factor, lower triangle in place, by panels of columns: within a panel each
  // column first takes the updates of the panel's columns before it (left-looking), then is
  // scaled; then every trailing column takes the whole panel's updates (right-looking).
  // Every entry receives its updates in column order either way.
  auto get = [&](std::size_t i, std::size_t j) { return DD(Mh[i + j * m], Ml[i + j * m]); };
  const double* xh[kPanel];
  const double* xl[kPanel];
  DD fs[kPanel];
  // The columns j ∈ [j0, j1) of the current panel with M_cj ≠ 0 into xh, xl, fs (rows ≥ c).
  auto gather = [&](std::size_t c, std::size_t j0, std::size_t j1) {
    std::size_t count = 0;
    for (std::size_t j = j0; j < j1; ++j) {
      const DD f = get(c, j);
      if (f == 0) continue;
      xh[count] = &Mh[c + j * m];
      xl[count] = &Ml[c + j * m];
      fs[count++] = f;
    }
    return count;
  };
  for (std::size_t j0 = 0; j0 < m; j0 += kPanel) {
    const std::size_t j1 = std::min(m, j0 + kPanel);
    for (std::size_t j = j0; j < j1; ++j) {
      const std::size_t count = gather(j, j0, j);
      sub_panel(static_cast<Index>(m - j), count, xh, xl, fs, &Mh[j + j * m], &Ml[j + j * m]);
      DD d = get(j, j);
      if (!(d > 0)) return false;
      d = sqrt(d);
      Mh[j + j * m] = d.hi;
      Ml[j + j * m] = d.lo;
      for (std::size_t i = j + 1; i < m; ++i) {
        const DD v = get(i, j) / d;
        Mh[i + j * m] = v.hi;
        Ml[i + j * m] = v.lo;
      }
    }
    for (std::size_t c = j1; c < m; ++c) {  // the panel's updates of column c (rows ≥ c)
      const std::size_t count = gather(c, j0, j1);
      sub_panel(static_cast<Index>(m - c), count, xh, xl, fs, &Mh[c + c * m], &Ml[c + c * m]);
    }
  }
  return true;
}

/// The body of ExtendedNewton::solve() (see there), with the factor (Ch, Cl).
inline void solve_body(const Problem& prob, const std::vector<std::vector<Part>>& all_parts,
                       const std::vector<double>& Ch, const std::vector<double>& Cl,
                       const BlockMatrix& Lm, const BlockMatrix& Rm, const BlockMatrix& Wm,
                       const BlockMatrix& Xm, const BlockMatrix& Rdm, const BlockMatrix* second,
                       double target, Eigen::VectorXd& dy_out, BlockMatrix& dX_out,
                       BlockMatrix& dZ_out) {
  const std::size_t nb = prob.blocks.size();
  const auto m = static_cast<std::size_t>(prob.num_constraints());
  std::vector<double> yh(m), yl(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) yh[i] = prob.b[static_cast<Index>(i)];
  auto add_y = [&](std::size_t i, const DD& v) {
    const DD s = DD(yh[i], yl[i]) + v;
    yh[i] = s.hi;
    yl[i] = s.lo;
  };
  DDMat S, tmp, P;
  // Right-hand side b − target·A(W) + A(sym(L Rd R)) + A(second).
  for (std::size_t k = 0; k < nb; ++k) {
    const Eigen::MatrixXd& Rd = Rdm.blocks[k];
    S.reset(Rd.rows(), Rd.cols());
    for (Index j = 0; j < Rd.cols(); ++j) {
      for (Index i = 0; i < Rd.rows(); ++i) S.hi[S.at(i, j)] = Rd(i, j);
    }
    lsr(Lm.blocks[k], S, Rm.blocks[k], tmp, P);
    for (const Part& q : all_parts[k]) {
      DD s = inner(q, P) - inner(q, Wm.blocks[k]) * target;
      if (second != nullptr) s += inner(q, second->blocks[k]);
      add_y(static_cast<std::size_t>(q.constraint), s);
    }
  }
  // Forward substitution by columns (each entry takes its updates in the order of a row-wise
  // substitution, unnormalised until it is divided by its pivot), then backward by columns of
  // the factor (the rows of its transpose: sub_dot over contiguous entries).
  for (std::size_t k = 0; k < m; ++k) {
    const DD v = two_sum(yh[k], yl[k]) / DD(Ch[k + k * m], Cl[k + k * m]);
    yh[k] = v.hi;
    yl[k] = v.lo;
    if (k + 1 < m) {
      sub_scaled_unnormalised(static_cast<Index>(m - k - 1), &Ch[k + 1 + k * m],
                              &Cl[k + 1 + k * m], v, &yh[k + 1], &yl[k + 1]);
    }
  }
  for (std::size_t i = m; i-- > 0;) {
    const auto rest = static_cast<Index>(m - i - 1);
    const DD s = sub_dot(DD(yh[i], yl[i]), rest, &Ch[i + 1 + i * m], &Cl[i + 1 + i * m],
                         &yh[i + 1], &yl[i + 1]);
    const DD v = s / DD(Ch[i + i * m], Cl[i + i * m]);
    yh[i] = v.hi;
    yl[i] = v.lo;
  }
  // dZ = Rd − A*(dy), dX = target·W − X − sym(L dZ R) − second, rounded to double.
  dy_out.resize(static_cast<Index>(m));
  for (std::size_t i = 0; i < m; ++i) {
    dy_out[static_cast<Index>(i)] = static_cast<double>(DD(yh[i], yl[i]));
  }
  dX_out = zeros(prob.blocks);
  dZ_out = zeros(prob.blocks);
  DDMat& dZ = S;
  for (std::size_t k = 0; k < nb; ++k) {
    const Eigen::MatrixXd& Rd = Rdm.blocks[k];
    dZ.reset(Rd.rows(), Rd.cols());
    for (Index j = 0; j < Rd.cols(); ++j) {
      for (Index i = 0; i < Rd.rows(); ++i) dZ.hi[dZ.at(i, j)] = Rd(i, j);
    }
    const bool diag = Rd.cols() == 1;
    for (const Part& q : all_parts[k]) {
      const auto ci = static_cast<std::size_t>(q.constraint);
      const DD yi(yh[ci], yl[ci]);
      for (std::size_t t = 0; t < q.value.size(); ++t) {
        const Index r = q.row[t], c = q.col[t];
        const DD a = yi * q.value[t];
        if (diag) {
          dZ.add(r, 0, -a);
        } else {
          dZ.add(r, c, -a);
          if (r != c) dZ.add(c, r, -a);
        }
      }
    }
    lsr(Lm.blocks[k], dZ, Rm.blocks[k], tmp, P);
    auto& dXo = dX_out.blocks[k];
    auto& dZo = dZ_out.blocks[k];
    const auto& W = Wm.blocks[k];
    const auto& X = Xm.blocks[k];
    for (Index j = 0; j < dZ.cols; ++j) {
      for (Index i = 0; i < dZ.rows; ++i) {
        const DD sym_lsr = diag ? P.get(i, j) : (P.get(i, j) + P.get(j, i)) * 0.5;
        DD v = two_prod(target, W(i, j)) - DD(X(i, j)) - sym_lsr;
        if (second != nullptr) v -= DD(second->blocks[k](i, j));
        dXo(i, j) = static_cast<double>(v);
        dZo(i, j) = static_cast<double>(dZ.get(i, j));
      }
    }
  }
}

#ifdef DELAYLMI_EXTENDED_FMA_CLONE
// The AVX2+FMA copies: `flatten` inlines every call of the bodies (the double-double
// operations, std::fma) so that all of it is compiled for the target.
[[gnu::target("avx2,fma"), gnu::flatten]] bool factor_fma(
    const Problem& prob, const std::vector<std::vector<Part>>& parts, const BlockMatrix& L,
    const BlockMatrix& R, std::vector<double>& Mh, std::vector<double>& Ml) {
  return factor_body(prob, parts, L, R, Mh, Ml);
}
[[gnu::target("avx2,fma"), gnu::flatten]] void solve_fma(
    const Problem& prob, const std::vector<std::vector<Part>>& parts,
    const std::vector<double>& Ch, const std::vector<double>& Cl, const BlockMatrix& L,
    const BlockMatrix& R, const BlockMatrix& W, const BlockMatrix& X, const BlockMatrix& Rd,
    const BlockMatrix* second, double target, Eigen::VectorXd& dy, BlockMatrix& dX,
    BlockMatrix& dZ) {
  solve_body(prob, parts, Ch, Cl, L, R, W, X, Rd, second, target, dy, dX, dZ);
}
/// AVX2 and FMA usable: the CPU has them (CPUID) and the OS saves the AVX registers (XGETBV,
/// XCR0 bits 1 and 2) — what __builtin_cpu_supports("avx2"/"fma") checks, without that builtin:
/// it links libgcc's CPU-model constructor, which runs at every process start whether or not
/// the end game ever does (≈ 0.1 ms on the virtual machines here, where CPUID traps).
bool cpu_has_fma() {
  static const bool has = [] {
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (__get_cpuid(1, &a, &b, &c, &d) == 0) return false;
    if ((c & bit_FMA) == 0 || (c & bit_AVX) == 0 || (c & bit_OSXSAVE) == 0) return false;
    unsigned xcr0 = 0, xcr0_high = 0;
    __asm__("xgetbv" : "=a"(xcr0), "=d"(xcr0_high) : "c"(0));
    if ((xcr0 & 0x6U) != 0x6U) return false;
    if (__get_cpuid_count(7, 0, &a, &b, &c, &d) == 0) return false;
    return (b & bit_AVX2) != 0;
  }();
  return has;
}
#endif

}  // namespace

bool ExtendedNewton::fma_kernels_available() {
#ifdef DELAYLMI_EXTENDED_FMA_CLONE
  return cpu_has_fma();
#else
  return false;
#endif
}

ExtendedNewton::ExtendedNewton(const Problem& p, Kernels kernels)
    : p_(p),
      m_(p.num_constraints()),
      parts_(p.blocks.size()),
      fma_(kernels == Kernels::kAuto && fma_kernels_available()) {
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

bool ExtendedNewton::factor(const BlockMatrix& L, const BlockMatrix& R) {
#ifdef DELAYLMI_EXTENDED_FMA_CLONE
  const bool ok = fma_ ? factor_fma(p_, parts_, L, R, chol_hi_, chol_lo_)
                       : factor_body(p_, parts_, L, R, chol_hi_, chol_lo_);
#else
  const bool ok = factor_body(p_, parts_, L, R, chol_hi_, chol_lo_);
#endif
  if (!ok) {  // no factor: solve() must not be called (see the header)
    chol_hi_.clear();
    chol_lo_.clear();
  }
  return ok;
}

void ExtendedNewton::solve(const BlockMatrix& L, const BlockMatrix& R, const BlockMatrix& W,
                           const BlockMatrix& X, const BlockMatrix& Rd,
                           const BlockMatrix* second, double target, Eigen::VectorXd& dy,
                           BlockMatrix& dX, BlockMatrix& dZ) const {
#ifdef DELAYLMI_EXTENDED_FMA_CLONE
  if (fma_) {
    solve_fma(p_, parts_, chol_hi_, chol_lo_, L, R, W, X, Rd, second, target, dy, dX, dZ);
    return;
  }
#endif
  solve_body(p_, parts_, chol_hi_, chol_lo_, L, R, W, X, Rd, second, target, dy, dX, dZ);
}

}  // namespace delaylmi::sdp::detail
