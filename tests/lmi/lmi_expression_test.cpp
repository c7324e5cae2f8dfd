// Expressions: evaluating at random values matches the same algebra done on the values, and
// every validation rule throws lmi::InvalidModel with a message naming the place.
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unsupported/Eigen/KroneckerProduct>

#include <lmi/expression.hpp>
#include <lmi/problem.hpp>

namespace delaylmi::lmi {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::HasSubstr;

VectorXd random_point(Index n, unsigned seed) {
  std::mt19937 g(seed);
  std::normal_distribution<double> d;
  VectorXd y(n);
  for (Index i = 0; i < n; ++i) y[i] = d(g);
  return y;
}

MatrixXd random_matrix(Index r, Index c, unsigned seed) {
  std::mt19937 g(seed);
  std::normal_distribution<double> d;
  MatrixXd m(r, c);
  for (Index j = 0; j < c; ++j) {
    for (Index i = 0; i < r; ++i) m(i, j) = d(g);
  }
  return m;
}

constexpr double kTol = 1e-12;  // a few rounding errors on O(10) values

TEST(LmiExpressionTest, VariablesHaveTheirStructure) {
  Problem p;
  const auto P = p.symmetric(3, "P");
  const auto F = p.full(2, 3, "F");
  const auto D = p.diagonal(2, "D");
  const auto t = p.scalar("t");
  EXPECT_EQ(P.count, 6);
  EXPECT_EQ(F.count, 6);
  EXPECT_EQ(D.count, 2);
  EXPECT_EQ(t.count, 1);
  EXPECT_EQ(p.num_scalars(), 15);
  const VectorXd y = random_point(p.num_scalars(), 1);
  const MatrixXd Pv = P.expr.evaluate(y);
  EXPECT_TRUE(Pv.isApprox(Pv.transpose(), 0.0));
  const MatrixXd Dv = D.expr.evaluate(y);
  EXPECT_EQ(Dv(0, 1), 0.0);
  EXPECT_EQ(Dv(1, 0), 0.0);
  EXPECT_EQ(F.expr.evaluate(y).rows(), 2);
  EXPECT_EQ(t.expr.evaluate(y)(0, 0), y[14]);
}

TEST(LmiExpressionTest, AlgebraMatchesAlgebraOnValues) {
  Problem p;
  const auto P = p.symmetric(3, "P");
  const auto Y = p.full(3, 2, "Y");
  const auto s = p.scalar("s");
  const MatrixXd A = random_matrix(3, 3, 2);
  const MatrixXd B = random_matrix(2, 3, 3);
  const MatrixXd K = random_matrix(2, 2, 4);
  for (unsigned seed = 10; seed < 15; ++seed) {
    const VectorXd y = random_point(p.num_scalars(), seed);
    const MatrixXd Pv = P.expr.evaluate(y);
    const MatrixXd Yv = Y.expr.evaluate(y);
    const double sv = s.expr.evaluate(y)(0, 0);
    EXPECT_LE((He(P * A).evaluate(y) - (Pv * A + A.transpose() * Pv)).norm(), kTol);
    EXPECT_LE((((B * P) * A - 2.0 * (B * P)).evaluate(y) - (B * Pv * A - 2 * B * Pv)).norm(),
              1e-11);
    EXPECT_LE((Y.expr.transpose().evaluate(y) - Yv.transpose()).norm(), kTol);
    EXPECT_LE((kron(K, Y.expr).evaluate(y) - Eigen::kroneckerProduct(K, Yv).eval()).norm(), kTol)
        << "kron(K, Y)";
    EXPECT_LE((kron(Y.expr, K).evaluate(y) - Eigen::kroneckerProduct(Yv, K).eval()).norm(), kTol)
        << "kron(Y, K)";
    EXPECT_NEAR(trace(P).evaluate(y)(0, 0), Pv.trace(), kTol);
    EXPECT_LE((times_identity(s, 3).evaluate(y) - sv * MatrixXd::Identity(3, 3)).norm(), kTol);
    EXPECT_LE((P.expr.block(1, 0, 2, 3).evaluate(y) - Pv.block(1, 0, 2, 3)).norm(), kTol);
    EXPECT_NEAR(P.expr(2, 1).evaluate(y)(0, 0), Pv(2, 1), kTol);

    // [[P, Y], [*, K]] with the symmetric completion.
    const Expr M = block_matrix({{P, Y}, {star, Expr(K)}});
    MatrixXd Mv(5, 5);
    Mv << Pv, Yv, Yv.transpose(), K;
    EXPECT_LE((M.evaluate(y) - Mv).norm(), kTol);
    // The same from the upper triangle, as papers tabulate it.
    const Expr U = symmetric_block_matrix({3, 2}, {{1, 1, P}, {1, 2, Y}, {2, 2, Expr(K)}});
    EXPECT_LE((U.evaluate(y) - Mv).norm(), kTol);
    // Inferred zero and identity blocks.
    const Expr Z = block_matrix({{P, Y}, {star, ident}});
    MatrixXd Zv(5, 5);
    Zv << Pv, Yv, Yv.transpose(), MatrixXd::Identity(2, 2);
    EXPECT_LE((Z.evaluate(y) - Zv).norm(), kTol);
    EXPECT_LE(
        (block_matrix({{P, zero}, {zero, P}}).evaluate(y).bottomRightCorner(3, 3) - Pv).norm(),
        kTol);
    EXPECT_EQ(block_matrix({{P, zero}, {zero, P}}).evaluate(y).topRightCorner(3, 3).norm(), 0.0);
    EXPECT_LE((block_diagonal({P, Expr(K)}).evaluate(y).bottomRightCorner(2, 2) - K).norm(), kTol);
    EXPECT_LE((vcat({Y, Expr(K)}).evaluate(y).bottomRows(2) - K).norm(), kTol);
  }
}

TEST(LmiExpressionTest, SizeMismatchNamesTheBlockAndBothSizes) {
  Problem p;
  const auto P = p.symmetric(3, "P");
  const auto Q = p.symmetric(2, "Q");
  try {
    (void)block_matrix({{P, Expr(MatrixXd::Zero(3, 2))}, {star, Expr(MatrixXd::Zero(3, 3))}});
    FAIL() << "expected InvalidModel";
  } catch (const InvalidModel& e) {
    EXPECT_THAT(e.what(), HasSubstr("block (2,2)"));
  }
  EXPECT_THROW((void)(P + Q), InvalidModel);
  try {
    (void)(P + Q);
  } catch (const InvalidModel& e) {
    EXPECT_THAT(e.what(), HasSubstr("3×3"));
    EXPECT_THAT(e.what(), HasSubstr("2×2"));
  }
  EXPECT_THROW((void)(MatrixXd::Zero(2, 2) * P), InvalidModel);
  try {
    (void)symmetric_block_matrix({3, 2}, {{1, 2, P}});
    FAIL() << "expected InvalidModel";
  } catch (const InvalidModel& e) {
    EXPECT_THAT(e.what(), HasSubstr("block (1,2)"));
  }
  EXPECT_THROW((void)symmetric_block_matrix({3, 2}, {{2, 1, Q}}), InvalidModel);
  EXPECT_THROW((void)block_matrix({{zero, zero}, {zero, P}}), InvalidModel);  // row 1 size unknown
  EXPECT_THROW((void)He(p.full(2, 3, "F")), InvalidModel);
}

TEST(LmiExpressionTest, NonSymmetricMatrixInequalityIsAnError) {
  Problem p;
  const auto F = p.full(2, 2, "F");
  try {
    p.add("F_positive", F > 0);
    FAIL() << "expected InvalidModel";
  } catch (const InvalidModel& e) {
    EXPECT_THAT(e.what(), HasSubstr("F_positive"));
    EXPECT_THAT(e.what(), HasSubstr("not symmetric"));
  }
  MatrixXd N(2, 2);
  N << 1, 2, 3, 4;
  const auto P = p.symmetric(2, "P");
  try {
    p.add("shifted", P - Expr(N) >= 0);
    FAIL() << "expected InvalidModel";
  } catch (const InvalidModel& e) {
    EXPECT_THAT(e.what(), HasSubstr("(1,2)"));
  }
  EXPECT_NO_THROW(p.add("He_F", He(F) >= 0));  // symmetric by construction
  EXPECT_THROW(p.add("rect", p.full(2, 3, "G") >= 0.0), InvalidModel);
  EXPECT_THROW(p.add("He_F", P >= 0), InvalidModel);  // duplicate name
}

TEST(LmiExpressionTest, BadDataIsRejected) {
  MatrixXd A = MatrixXd::Identity(2, 2);
  A(1, 0) = std::numeric_limits<double>::quiet_NaN();
  Problem p;
  const auto P = p.symmetric(2, "P");
  EXPECT_THROW((void)(A * P), InvalidModel);
  EXPECT_THROW((void)Expr(A), InvalidModel);
  Problem other;
  const auto Q = other.symmetric(2, "Q");
  EXPECT_THROW((void)(P + Q), InvalidModel);
  EXPECT_THROW(p.add("foreign", Q >= 0), InvalidModel);
  EXPECT_THROW(p.symmetric(2, "P"), InvalidModel);
  EXPECT_THROW(p.symmetric(0, "E"), InvalidModel);
  EXPECT_THROW(p.set_strict_epsilon(-1), InvalidModel);
  EXPECT_THROW(p.minimize(P), InvalidModel);
}

}  // namespace
}  // namespace delaylmi::lmi

namespace delaylmi::lmi {
namespace {

// Eigen's lazy expressions (products, transposes, blocks, sums) enter the layer as the matrices
// they stand for, without wrapping them in MatrixXd: the bounded-real lemma as a user writes it.
TEST(LmiExpressionTest, EigenExpressionsAreConstants) {
  Problem p;
  const auto P = p.symmetric(3, "P");
  const MatrixXd A = random_matrix(3, 3, 21);
  const MatrixXd B = random_matrix(3, 2, 22);
  const MatrixXd C = random_matrix(2, 3, 23);
  const Expr lyap = A.transpose() * P + P * A + C.transpose() * C;
  const Expr cross = P * B + C.transpose() * B.topRows(2);
  const Expr M = block_matrix({{lyap, cross}, {star, B.transpose() * B - 2.0 * MatrixXd::Identity(2, 2)}});
  const VectorXd y = random_point(p.num_scalars(), 24);
  const MatrixXd Pv = p.value(P, y);
  MatrixXd expected(5, 5);
  expected.topLeftCorner(3, 3) = A.transpose() * Pv + Pv * A + C.transpose() * C;
  expected.topRightCorner(3, 2) = Pv * B + C.transpose() * B.topRows(2);
  expected.bottomLeftCorner(2, 3) = expected.topRightCorner(3, 2).transpose();
  expected.bottomRightCorner(2, 2) = B.transpose() * B - 2.0 * MatrixXd::Identity(2, 2);
  EXPECT_LT((M.evaluate(y) - expected).cwiseAbs().maxCoeff(), kTol);
  // A constant product on its own, compared and added as an Expr.
  const Expr sum = Expr(A * B) + (A * B).transpose().transpose();
  EXPECT_LT((sum.evaluate(y) - 2 * A * B).cwiseAbs().maxCoeff(), kTol);
}

}  // namespace
}  // namespace delaylmi::lmi
