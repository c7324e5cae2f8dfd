#pragma once
// Double-double arithmetic for the extended-precision Newton system of the end game
// (extended_newton.hpp).

#include <cmath>

namespace delaylmi::sdp::detail {

/// Double-double number hi + lo (|lo| ≤ ulp(hi)/2): ≈ 106 significant bits from pairs of
/// doubles and error-free transformations (Dekker 1971; Knuth's two-sum; the product's error
/// by one fused multiply-add). Only what the Newton system needs: +, −, ×, ÷, √, comparisons
/// with 0, conversions. Relies on IEEE double arithmetic without value-changing optimisations
/// (no -ffast-math): the project builds without it.
struct DoubleDouble {
  double hi = 0, lo = 0;
  constexpr DoubleDouble() = default;
  constexpr DoubleDouble(double h) : hi(h) {}  // NOLINT: implicit, like a numeric promotion
  constexpr DoubleDouble(double h, double l) : hi(h), lo(l) {}
  explicit operator double() const { return hi + lo; }
};
using DD = DoubleDouble;

inline DD quick_two_sum(double a, double b) {  // |a| ≥ |b|
  const double s = a + b;
  return {s, b - (s - a)};
}
inline DD two_sum(double a, double b) {
  const double s = a + b;
  const double bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}
inline DD operator+(const DD& x, const DD& y) {
  DD s = two_sum(x.hi, y.hi);
  const DD t = two_sum(x.lo, y.lo);
  s.lo += t.hi;
  s = quick_two_sum(s.hi, s.lo);
  s.lo += t.lo;
  return quick_two_sum(s.hi, s.lo);
}
inline DD operator-(const DD& x) { return {-x.hi, -x.lo}; }
inline DD operator-(const DD& x, const DD& y) { return x + (-y); }
inline DD operator*(const DD& x, const DD& y) {
  const double p = x.hi * y.hi;
  double e = std::fma(x.hi, y.hi, -p);
  e += x.hi * y.lo + x.lo * y.hi;
  return quick_two_sum(p, e);
}
/// x·d for a double d (one product fewer than DD × DD).
inline DD operator*(const DD& x, double d) {
  const double p = x.hi * d;
  double e = std::fma(x.hi, d, -p);
  e += x.lo * d;
  return quick_two_sum(p, e);
}
/// The exact product of two doubles.
inline DD two_prod(double a, double b) {
  const double p = a * b;
  return {p, std::fma(a, b, -p)};
}
inline DD operator/(const DD& x, const DD& y) {
  const double q1 = x.hi / y.hi;
  DD r = x - DD(q1) * y;
  const double q2 = r.hi / y.hi;
  r = r - DD(q2) * y;
  const double q3 = r.hi / y.hi;
  return quick_two_sum(q1, q2) + DD(q3);
}
inline DD& operator+=(DD& x, const DD& y) { return x = x + y; }
inline DD& operator-=(DD& x, const DD& y) { return x = x - y; }
inline DD& operator/=(DD& x, const DD& y) { return x = x / y; }
inline bool operator>(const DD& x, double d) { return x.hi > d || (x.hi == d && x.lo > 0); }
inline bool operator==(const DD& x, double d) { return x.hi == d && x.lo == 0; }
/// √x for x > 0: the double square root refined by one Newton step in double-double.
inline DD sqrt(const DD& x) {
  const DD r(std::sqrt(x.hi));
  return r + (x - r * r) / (DD(2.0) * r);
}

}  // namespace delaylmi::sdp::detail
