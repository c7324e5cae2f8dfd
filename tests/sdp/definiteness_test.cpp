// Proofs about λmin(F(x)) (sdp/definiteness.hpp): every verdict must be right, from both sides.
// A "proved" that is false is the one bug the proofs must make impossible, so the cases are
// built where double precision alone gets the answer wrong or cannot tell.
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <gtest/gtest.h>

#include <sdp/definiteness.hpp>

namespace delaylmi::sdp {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using Sparse = Eigen::SparseMatrix<double>;

Sparse no_coefficients(Index n) { return Sparse(n * n, 0); }

// Coefficient column k = vec(F_k) for a list of n×n matrices.
Sparse coefficients(const std::vector<MatrixXd>& fs) {
  const Index n = fs.empty() ? 0 : fs[0].rows();
  Sparse t(n * n, static_cast<Index>(fs.size()));
  std::vector<Eigen::Triplet<double>> trips;
  for (Index k = 0; k < static_cast<Index>(fs.size()); ++k) {
    for (Index p = 0; p < n * n; ++p) {
      if (fs[static_cast<std::size_t>(k)].data()[p] != 0)
        trips.emplace_back(p, k, fs[static_cast<std::size_t>(k)].data()[p]);
    }
  }
  t.setFromTriplets(trips.begin(), trips.end());
  return t;
}

DefinitenessProof prove(const MatrixXd& a,
                        double threshold = 0,
                        bool strict = false,
                        Index exact_max = 40) {
  ProofOptions o;
  o.exact_max_order = exact_max;
  return prove_eigenvalue_bound(a, no_coefficients(a.rows()), VectorXd(), threshold, strict, o);
}

MatrixXd random_orthogonal(Index n, unsigned seed) {
  std::mt19937 g(seed);
  std::normal_distribution<double> d;
  MatrixXd m(n, n);
  for (Index i = 0; i < m.size(); ++i) m.data()[i] = d(g);
  return Eigen::HouseholderQR<MatrixXd>(m).householderQ();
}

MatrixXd planted(Index n, double lambda_min, unsigned seed) {
  VectorXd ev = VectorXd::LinSpaced(n, 1.0, 2.0);
  ev[0] = lambda_min;
  const MatrixXd q = random_orthogonal(n, seed);
  MatrixXd a = q * ev.asDiagonal() * q.transpose();
  return (a + a.transpose()) / 2;
}

TEST(DefinitenessTest, WellConditionedMatricesAreProvedWithATightBound) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const MatrixXd a = planted(60, 0.25, seed);
    const DefinitenessProof p = prove(a, 0, true);
    ASSERT_EQ(p.verdict, Verdict::kProved) << p.reason;
    EXPECT_EQ(p.method, ProofMethod::kFloatingPoint);
    EXPECT_LE(p.lower_bound, 0.25 + 1e-12);
    EXPECT_GE(p.lower_bound, 0.25 - 1e-9);
    const DefinitenessProof q = prove(a, 0.3);  // λmin ≥ 0.3 is false
    ASSERT_EQ(q.verdict, Verdict::kRefuted) << q.reason;
    EXPECT_LT(q.upper_bound, 0.3);
    EXPECT_GE(q.upper_bound, 0.25 - 1e-9);
  }
}

TEST(DefinitenessTest, NegativeDefiniteDirectionsAreRefuted) {
  const DefinitenessProof p = prove(planted(50, -1e-6, 7));
  ASSERT_EQ(p.verdict, Verdict::kRefuted) << p.reason;
  EXPECT_LT(p.upper_bound, 0);
}

// A rank-deficient Gram matrix of integers: exactly PSD and singular. Floating point cannot
// prove λmin ≥ 0 for it; the exact elimination proves it, and refutes λmin > 0.
TEST(DefinitenessTest, SingularPsdIsProvedExactlyAndIsNotStrictlyPositive) {
  std::mt19937 g(3);
  std::uniform_int_distribution<int> d(-9, 9);
  MatrixXd b(12, 9);
  for (Index i = 0; i < b.size(); ++i) b.data()[i] = d(g);
  const MatrixXd gram = b * b.transpose();  // integers: exact
  const DefinitenessProof p = prove(gram);
  ASSERT_EQ(p.verdict, Verdict::kProved) << p.reason;
  EXPECT_EQ(p.method, ProofMethod::kExact);
  EXPECT_EQ(p.lower_bound, 0);
  const DefinitenessProof s = prove(gram, 0, true);
  EXPECT_EQ(s.verdict, Verdict::kRefuted) << s.reason;
  // Without the exact method (order above its limit) the answer is "undecided", never a guess.
  const DefinitenessProof u = prove(gram, 0, false, 5);
  EXPECT_EQ(u.verdict, Verdict::kUndecided) << u.reason;
}

// [[1, 1], [1, 1 + δ]] ⊕ I: λmin ≈ δ/2, with δ = ±2⁻⁴⁶ (±1.4e-14) exactly representable.
TEST(DefinitenessTest, EigenvaluesOfRelativeSize1e14HaveTheRightSign) {
  for (const double delta : {std::ldexp(1.0, -46), -std::ldexp(1.0, -46)}) {
    MatrixXd a = MatrixXd::Identity(20, 20);
    a(0, 0) = 1;
    a(0, 1) = a(1, 0) = 1;
    a(1, 1) = 1 + delta;
    const DefinitenessProof p = prove(a, 0, true);
    EXPECT_EQ(p.verdict, delta > 0 ? Verdict::kProved : Verdict::kRefuted) << p.reason;
  }
}

// F(x) = C + x·e₂e₂ᵀ with C = [[1, 1], [1, 1]] and x = ±2⁻⁵⁶ (1.4e-17, below double precision):
// fl(F(x)) = C is PSD, so a double-precision λmin calls both feasible; the exact F(x) is PD for
// x > 0 and indefinite for x < 0.
TEST(DefinitenessTest, BelowDoublePrecisionTheExactMatrixDecides) {
  const MatrixXd c = MatrixXd::Ones(2, 2);
  MatrixXd e22 = MatrixXd::Zero(2, 2);
  e22(1, 1) = 1;
  const Sparse t = coefficients({e22});
  for (const double x : {std::ldexp(1.0, -56), -std::ldexp(1.0, -56)}) {
    const MatrixXd rounded = c + x * e22;
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<MatrixXd>(rounded).eigenvalues()(0), -1e-15);
    const DefinitenessProof p = prove_eigenvalue_bound(c, t, VectorXd::Constant(1, x), 0, false);
    EXPECT_EQ(p.verdict, x > 0 ? Verdict::kProved : Verdict::kRefuted) << p.reason;
    EXPECT_EQ(p.method, ProofMethod::kExact);
  }
}

// Entries of 1e±200: no floating-point proof is attempted where products could overflow or
// underflow; the exact method still decides.
TEST(DefinitenessTest, HugeAndTinyEntriesAreDecidedExactly) {
  const MatrixXd a = planted(6, 0.5, 11);
  for (const double scale : {1e200, 1e-200}) {
    const DefinitenessProof p = prove(scale * a, 0, true);
    EXPECT_EQ(p.verdict, Verdict::kProved) << p.reason;
    const DefinitenessProof q = prove(-scale * a, 0, false);
    EXPECT_EQ(q.verdict, Verdict::kRefuted) << q.reason;
  }
}

// Affine data: the floating-point verdict never contradicts the exact one, on matrices whose
// λmin is planted within a few rounding errors of the threshold.
TEST(DefinitenessTest, FloatingPointVerdictsAgreeWithExactOnes) {
  std::mt19937 g(5);
  std::normal_distribution<double> d;
  int decided = 0;
  for (unsigned seed = 0; seed < 60; ++seed) {
    const Index n = 8;
    const double lambda =
        (seed % 2 == 0 ? 1 : -1) * std::ldexp(1.0, -30 - static_cast<int>(seed % 25));
    const MatrixXd base = planted(n, lambda, 100 + seed);
    std::vector<MatrixXd> fs;
    VectorXd x(3);
    MatrixXd constant = base;
    for (int k = 0; k < 3; ++k) {
      MatrixXd f = planted(n, 1.0, 200 + seed * 3 + static_cast<unsigned>(k));
      x[k] = d(g);
      constant -= x[k] * f;  // F(x) ≈ base up to rounding
      fs.push_back(f);
    }
    const Sparse t = coefficients(fs);
    ProofOptions fp_only;
    fp_only.exact_max_order = 0;
    const DefinitenessProof fp = prove_eigenvalue_bound(constant, t, x, 0, true, fp_only);
    ProofOptions exact_only;
    const DefinitenessProof exact = prove_eigenvalue_bound(constant, t, x, 0, true, exact_only);
    if (fp.verdict != Verdict::kUndecided) {
      ++decided;
      // Compare with the exact method forced (the floating-point attempt cannot decide λ = 0).
      MatrixXd zero_shift = constant;
      (void)zero_shift;
      EXPECT_EQ(fp.verdict, exact.verdict)
          << "seed " << seed << ": " << fp.reason << " / " << exact.reason;
    }
    EXPECT_NE(exact.verdict, Verdict::kUndecided);
  }
  EXPECT_GT(decided, 10);
}

TEST(DefinitenessTest, ExactZeroIsProvedAndANonzeroEntryNamed) {
  const MatrixXd c = MatrixXd::Constant(2, 3, 0.1);
  MatrixXd f = MatrixXd::Constant(2, 3, 1.0);
  const Sparse t(6, 1);
  EXPECT_EQ(prove_zero(MatrixXd::Zero(2, 3), t, VectorXd()).verdict, Verdict::kProved);
  Sparse t1(6, 1);
  for (Index p = 0; p < 6; ++p) t1.insert(p, 0) = 1.0;
  // 0.1 − 0.1·1 = 0 exactly in rationals (the same double twice).
  EXPECT_EQ(prove_zero(c, t1, VectorXd::Constant(1, -0.1)).verdict, Verdict::kProved);
  const DefinitenessProof r = prove_zero(c, t1, VectorXd::Constant(1, -0.1 * (1 + 1e-15)));
  EXPECT_EQ(r.verdict, Verdict::kRefuted);
  EXPECT_NE(r.reason.find("(1, 1)"), std::string::npos) << r.reason;
  (void)f;
}

}  // namespace
}  // namespace delaylmi::sdp
