#pragma once
/// \file
/// The double-double kernels of the extended Newton system (extended_newton.cpp): a dense
/// double-double matrix, the unnormalised accumulations after Ogita, Rump and Oishi, the panel
/// updates of the Cholesky factorisation, the dot products and L S R. Included only by
/// extended_newton.cpp, which is compiled with -ffp-contract=off and compiles these kernels
/// twice (baseline x86-64 and AVX2+FMA): they are inline, in an unnamed namespace, so that
/// each clone inlines its own copy.

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <vector>

#include <sdp/problem.hpp>

#include "double_double.hpp"

namespace delaylmi::sdp::detail {

namespace {

/// Dense column-major double-double matrix as two arrays (high and low parts); diagonal
/// blocks: one column.
struct DDMat {
  Index rows = 0, cols = 0;
  std::vector<double> hi, lo;
  void reset(Index r, Index c) {
    rows = r;
    cols = c;
    const auto size = static_cast<std::size_t>(r * c);
    hi.assign(size, 0.0);
    lo.assign(size, 0.0);
  }
  [[nodiscard]] std::size_t at(Index i, Index j) const {
    return static_cast<std::size_t>(i + j * rows);
  }
  [[nodiscard]] DD get(Index i, Index j) const { return {hi[at(i, j)], lo[at(i, j)]}; }
  void set(Index i, Index j, const DD& v) {
    hi[at(i, j)] = v.hi;
    lo[at(i, j)] = v.lo;
  }
  void add(Index i, Index j, const DD& v) { set(i, j, get(i, j) + v); }
};

/// y[i] += a·x[i] exactly rounded to double-double (a, x double), n entries.
inline void add_exact_products(Index n, double a, const double* __restrict x,
                               double* __restrict yh, double* __restrict yl) {
  for (Index i = 0; i < n; ++i) {
    const DD r = DD(yh[i], yl[i]) + two_prod(a, x[i]);
    yh[i] = r.hi;
    yl[i] = r.lo;
  }
}

/// (h, l) −= x·f for x = xh + xl, f = fh + fl, with h + l an unnormalised double-double
/// accumulator: the high part by an error-free subtraction (two-sum), its error and the
/// product's error (one FMA, plus the cross terms) added to l, without renormalising — the
/// accumulation of Ogita, Rump and Oishi's Dot2 (2005) with double-double terms. Each call
/// adds a rounding error of at most ≈ 2u·|error terms| ≈ 2u²·(|h| + |x·f|) to l (u = 2⁻⁵³):
/// the same order as a renormalised double-double subtraction, at less than half its
/// operations. two_sum(h, l) (not quick_two_sum: after cancellation |l| may exceed |h|)
/// gives the normalised value. Written once for T = double and T = V4 (four lanes).
template <class T>
inline void sub_product_unnormalised(T& h, T& l, const T& xh, const T& xl, const T& fh,
                                     const T& fl);
/// (h, l) += x·f for a double-double x and a double f, the same way (also the product of a
/// double and a double-double: the two factors' roles are symmetric).
template <class T>
inline void add_product_unnormalised(T& h, T& l, const T& xh, const T& xl, const T& f);

/// Four doubles as one value of GCC's/Clang's vector extension: +, −, × element-wise (one
/// AVX instruction in the AVX2+FMA build, two SSE2 ones in the baseline build); the FMA
/// element by element with std::fma (one vfmadd instruction in the AVX2+FMA build). Passed by
/// reference only (no 32-byte vector in any call's ABI). load/splat also for T = double, so
/// that a kernel's term is written once for both.
using V4 = double __attribute__((vector_size(32)));
inline void fma4(const V4& a, const V4& b, const V4& c, V4& out) {
  for (int k = 0; k < 4; ++k) out[k] = std::fma(a[k], b[k], c[k]);
}
inline void fma4(double a, double b, double c, double& out) { out = std::fma(a, b, c); }
inline void load(const double* p, V4& v) { std::memcpy(&v, p, sizeof v); }
inline void load(const double* p, double& v) { v = *p; }
inline void store4(double* p, const V4& v) { std::memcpy(p, &v, sizeof v); }
inline void splat(double d, V4& v) { v = V4{d, d, d, d}; }
inline void splat(double d, double& v) { v = d; }
/// (h, l) := two_sum(h, l), lane by lane.
inline void normalise4(V4& h, V4& l) {
  const V4 s = h + l;
  const V4 bb = s - h;
  l = (h - (s - bb)) + (l - bb);
  h = s;
}

template <class T>
inline void sub_product_unnormalised(T& h, T& l, const T& xh, const T& xl, const T& fh,
                                     const T& fl) {
  const T p = xh * fh;
  T e{};
  fma4(xh, fh, -p, e);
  fma4(xh, fl, e, e);
  fma4(xl, fh, e, e);
  const T s = h - p;
  const T bb = s - h;
  l += ((h - (s - bb)) - (p + bb)) - e;
  h = s;
}
template <class T>
inline void add_product_unnormalised(T& h, T& l, const T& xh, const T& xl, const T& f) {
  const T p = xh * f;
  T e{};
  fma4(xh, f, -p, e);
  fma4(xl, f, e, e);
  const T s = h + p;
  const T bb = s - h;
  l += ((h - (s - bb)) + (p - bb)) + e;
  h = s;
}

/// y[i] := y[i] + Σ_t term_t[i] for i < n (t = 0 … count − 1 in this order), y normalised on
/// entry and on exit: eight entries at a time in registers (two V4 accumulators, unnormalised)
/// while the terms are read, then the rest one by one. term(t, i, h, l) adds term t at entry
/// i (and the next three for T = V4) into (h, l) by sub_/add_product_unnormalised — the
/// kernels below differ only in it.
template <class Term>
inline void accumulate_columns(Index n, std::size_t count, const Term& term,
                               double* __restrict yh, double* __restrict yl) {
  if (count == 0) return;
  Index i = 0;
  for (; i + 8 <= n; i += 8) {
    V4 h0{}, h1{}, l0{}, l1{};
    load(yh + i, h0);
    load(yh + i + 4, h1);
    load(yl + i, l0);
    load(yl + i + 4, l1);
    for (std::size_t t = 0; t < count; ++t) {
      term(t, i, h0, l0);
      term(t, i + 4, h1, l1);
    }
    normalise4(h0, l0);
    normalise4(h1, l1);
    store4(yh + i, h0);
    store4(yh + i + 4, h1);
    store4(yl + i, l0);
    store4(yl + i + 4, l1);
  }
  for (; i < n; ++i) {
    double h = yh[i], l = yl[i];
    for (std::size_t t = 0; t < count; ++t) term(t, i, h, l);
    const DD r = two_sum(h, l);
    yh[i] = r.hi;
    yl[i] = r.lo;
  }
}

/// y[i] −= Σ_t x_t[i]·f_t (x_t, f_t double-double), n entries: the updates of a column by a
/// panel of the Cholesky factor, renormalised once at the end.
inline void sub_panel(Index n, std::size_t count, const double* const* xh,
                      const double* const* xl, const DD* f, double* __restrict yh,
                      double* __restrict yl) {
  accumulate_columns(
      n, count,
      [&](std::size_t t, Index i, auto& h, auto& l) {
        std::remove_reference_t<decltype(h)> a{}, b{}, fh{}, fl{};
        splat(f[t].hi, fh);
        splat(f[t].lo, fl);
        load(xh[t] + i, a);
        load(xl[t] + i, b);
        sub_product_unnormalised(h, l, a, b, fh, fl);
      },
      yh, yl);
}

/// y[i] += Σ_t x_t[i]·f_t (x_t double, f_t double-double), n entries: the columns of
/// P = L[:, K] U and of L (S R) in lsr().
inline void add_panel(Index n, std::size_t count, const double* const* x, const DD* f,
                      double* __restrict yh, double* __restrict yl) {
  accumulate_columns(
      n, count,
      [&](std::size_t t, Index i, auto& h, auto& l) {
        std::remove_reference_t<decltype(h)> a{}, fh{}, fl{};
        splat(f[t].hi, fh);
        splat(f[t].lo, fl);
        load(x[t] + i, a);
        add_product_unnormalised(h, l, fh, fl, a);
      },
      yh, yl);
}

/// y[i] += Σ_t x_t[i]·f_t (x_t double-double, f_t double), n entries: the columns of S R in
/// lsr().
inline void add_panel(Index n, std::size_t count, const double* const* xh,
                      const double* const* xl, const double* f, double* __restrict yh,
                      double* __restrict yl) {
  accumulate_columns(
      n, count,
      [&](std::size_t t, Index i, auto& h, auto& l) {
        std::remove_reference_t<decltype(h)> a{}, b{}, ft{};
        splat(f[t], ft);
        load(xh[t] + i, a);
        load(xl[t] + i, b);
        add_product_unnormalised(h, l, a, b, ft);
      },
      yh, yl);
}

/// y − Σ_i x[i]·z[i] (x, z double-double, n entries), the sum in eight interleaved
/// unnormalised accumulators (y in the first lane), combined in lane order at the end.
inline DD sub_dot(DD y, Index n, const double* __restrict xh, const double* __restrict xl,
                  const double* __restrict zh, const double* __restrict zl) {
  V4 h0{y.hi, 0, 0, 0}, l0{y.lo, 0, 0, 0}, h1{}, l1{}, a{}, b{}, c{}, d{};
  Index i = 0;
  for (; i + 8 <= n; i += 8) {
    load(xh + i, a);
    load(xl + i, b);
    load(zh + i, c);
    load(zl + i, d);
    sub_product_unnormalised(h0, l0, a, b, c, d);
    load(xh + i + 4, a);
    load(xl + i + 4, b);
    load(zh + i + 4, c);
    load(zl + i + 4, d);
    sub_product_unnormalised(h1, l1, a, b, c, d);
  }
  double h = h0[0], l = l0[0];
  for (; i < n; ++i) sub_product_unnormalised(h, l, xh[i], xl[i], zh[i], zl[i]);
  DD s = two_sum(h, l);
  for (int w = 1; w < 4; ++w) s += two_sum(h0[w], l0[w]);
  for (int w = 0; w < 4; ++w) s += two_sum(h1[w], l1[w]);
  return s;
}

/// y[i] −= x[i]·f for i < n (x, f double-double), y unnormalised (the forward substitution).
inline void sub_scaled_unnormalised(Index n, const double* __restrict xh,
                                    const double* __restrict xl, const DD& f,
                                    double* __restrict yh, double* __restrict yl) {
  V4 fh{}, fl{}, a{}, b{}, h{}, l{};
  splat(f.hi, fh);
  splat(f.lo, fl);
  Index i = 0;
  for (; i + 4 <= n; i += 4) {
    load(xh + i, a);
    load(xl + i, b);
    load(yh + i, h);
    load(yl + i, l);
    sub_product_unnormalised(h, l, a, b, fh, fl);
    store4(yh + i, h);
    store4(yl + i, l);
  }
  for (; i < n; ++i) sub_product_unnormalised(yh[i], yl[i], xh[i], xl[i], f.hi, f.lo);
}

/// out := L S R for a symmetric block (L, R double), unsymmetrised; l·s·r for a diagonal
/// block. tmp: workspace.
inline void lsr(const Eigen::MatrixXd& L, const DDMat& S, const Eigen::MatrixXd& R, DDMat& tmp,
                DDMat& out) {
  const Index n = L.rows();
  out.reset(n, L.cols());
  if (L.cols() == 1) {
    for (Index i = 0; i < n; ++i) out.set(i, 0, S.get(i, 0) * L(i, 0) * R(i, 0));
    return;
  }
  // Columns of S R and of L (S R) as sums of columns, by add_panel in chunks of kTerms
  // nonzero terms (each chunk renormalised at its end).
  constexpr std::size_t kTerms = 32;
  const double* xh[kTerms];
  const double* xl[kTerms];
  double fd[kTerms];
  DD fdd[kTerms];
  tmp.reset(n, n);  // S R
  for (Index j = 0; j < n; ++j) {
    double* yh = &tmp.hi[tmp.at(0, j)];
    double* yl = &tmp.lo[tmp.at(0, j)];
    std::size_t count = 0;
    for (Index k = 0; k < n; ++k) {
      const double r = R(k, j);
      if (r == 0) continue;
      xh[count] = &S.hi[S.at(0, k)];
      xl[count] = &S.lo[S.at(0, k)];
      fd[count] = r;
      if (++count == kTerms) {
        add_panel(n, count, xh, xl, fd, yh, yl);
        count = 0;
      }
    }
    add_panel(n, count, xh, xl, fd, yh, yl);
  }
  for (Index j = 0; j < n; ++j) {  // L (S R)
    double* yh = &out.hi[out.at(0, j)];
    double* yl = &out.lo[out.at(0, j)];
    std::size_t count = 0;
    for (Index k = 0; k < n; ++k) {
      const DD t = tmp.get(k, j);
      if (t == 0) continue;
      xh[count] = &L(0, k);
      fdd[count] = t;
      if (++count == kTerms) {
        add_panel(n, count, xh, fdd, yh, yl);
        count = 0;
      }
    }
    add_panel(n, count, xh, fdd, yh, yl);
  }
}

}  // namespace
}  // namespace delaylmi::sdp::detail
