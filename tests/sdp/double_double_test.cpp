// Double-double arithmetic of the end game's Newton system (sdp/src/double_double.hpp),
// against __float128 (113-bit significand) as the reference: every operation within a few
// units of 2⁻¹⁰⁶ of the exact result of its double-double operands.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "double_double.hpp"

namespace delaylmi {
namespace {

using sdp::detail::DD;
using Q = __float128;

Q to_q(const DD& x) { return static_cast<Q>(x.hi) + static_cast<Q>(x.lo); }
double rel(const DD& got, Q want) {
  const Q d = to_q(got) - want;
  return static_cast<double>((d < 0 ? -d : d) / (want < 0 ? -want : want));
}

// A random double-double: hi of random sign and magnitude 2^±20, lo a random fraction of
// ulp(hi) (a normalised pair: |lo| ≤ ulp(hi)/2).
DD random_dd(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> e(-20, 20);
  const double hi = std::ldexp(u(rng), e(rng));
  const double lo = 0.5 * u(rng) * (std::nextafter(std::abs(hi), INFINITY) - std::abs(hi));
  const double s = hi + lo;
  return {s, lo - (s - hi)};
}

TEST(DoubleDouble, ErrorFreeTransformationsAreExact) {
  // 1e16 + 1 is not a double; the pair keeps the 1.
  const DD s = DD(1e16) + DD(1.0);
  EXPECT_EQ(s.hi, 1e16);
  EXPECT_EQ(s.lo, 1.0);
  EXPECT_EQ(static_cast<double>(s - DD(1e16)), 1.0);
  // (1 + 2⁻³⁰)² = 1 + 2⁻²⁹ + 2⁻⁶⁰ exactly.
  const DD p = sdp::detail::two_prod(1 + std::ldexp(1.0, -30), 1 + std::ldexp(1.0, -30));
  EXPECT_EQ(p.hi, 1 + std::ldexp(1.0, -29));
  EXPECT_EQ(p.lo, std::ldexp(1.0, -60));
  // √2 to 106 bits: the double-double constant (hi, lo) of √2.
  const DD r = sqrt(DD(2.0));
  EXPECT_EQ(r.hi, 1.4142135623730951);
  EXPECT_NEAR(r.lo, -9.667293313452913e-17, 1e-31);
  EXPECT_TRUE(DD(1e-300) > 0);
  EXPECT_FALSE(DD(0.0) > 0);
  EXPECT_TRUE(DD(0.0) == 0);
  EXPECT_FALSE(DD(0.0, 1e-40) == 0);
}

TEST(DoubleDouble, OperationsAgreeWithQuadruplePrecision) {
  std::mt19937_64 rng(20261217);
  double worst_add = 0, worst_mul = 0, worst_div = 0, worst_sqrt = 0, worst_muld = 0;
  for (int t = 0; t < 20000; ++t) {
    const DD x = random_dd(rng);
    const DD y = random_dd(rng);
    const double d = random_dd(rng).hi;
    const Q qx = to_q(x), qy = to_q(y);
    // Sums without heavy cancellation (the error bound is relative to |x| + |y|).
    if ((x.hi > 0) == (y.hi > 0)) worst_add = std::max(worst_add, rel(x + y, qx + qy));
    worst_mul = std::max(worst_mul, rel(x * y, qx * qy));
    worst_muld = std::max(worst_muld, rel(x * d, qx * static_cast<Q>(d)));
    worst_div = std::max(worst_div, rel(x / y, qx / qy));
    const DD ax = x.hi < 0 ? -x : x;
    const Q qa = to_q(ax);
    // Reference √ by Newton's method in __float128 from the double root.
    Q q = static_cast<Q>(std::sqrt(ax.hi));
    for (int it = 0; it < 3; ++it) q = (q + qa / q) / 2;
    worst_sqrt = std::max(worst_sqrt, rel(sqrt(ax), q));
  }
  const double bound = 1e-30;  // ≈ 8 units of 2⁻¹⁰⁶
  EXPECT_LE(worst_add, bound);
  EXPECT_LE(worst_mul, bound);
  EXPECT_LE(worst_muld, bound);
  EXPECT_LE(worst_div, bound);
  EXPECT_LE(worst_sqrt, bound);
}

TEST(DoubleDouble, CancellationKeepsTheLowPart) {
  // (a + b) − a recovers b exactly when b is far below ulp(a): the case of the Newton
  // system's nearly cancelling sums.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(1, 2);
  for (int t = 0; t < 1000; ++t) {
    const double a = u(rng) * 1e8;
    const double b = u(rng) * 1e-12;
    const DD s = DD(a) + DD(b);
    EXPECT_EQ(static_cast<double>(s - DD(a)), b);
  }
}

}  // namespace
}  // namespace delaylmi
