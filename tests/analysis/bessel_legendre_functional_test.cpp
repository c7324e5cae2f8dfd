// The segmented Bessel–Legendre functional (analysis/delay/bessel_legendre_functional.hpp): one
// segment is Seuret & Gouaisbaut's Theorem 1 written out directly; equal delays give the
// one-delay LMI with their matrices added.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <analysis/delay/bessel_legendre_functional.hpp>
#include <analysis/delay/bessel_legendre_hierarchy.hpp>
#include <lmi/expression.hpp>
#include <lmi/problem.hpp>

namespace {

namespace dl = delaylmi::analysis::delay;
using Eigen::Index;
using Eigen::MatrixXd;
using delaylmi::lmi::Expr;

// Theorem 1 of Seuret & Gouaisbaut (2015) for one delay h, written with the paper's matrices
// (independently of the functional's layout): ξ_N = [x; x(t−h); Ω_0/h; …], G_N(h), H_N, Γ_N.
delaylmi::lmi::Problem theorem1(const MatrixXd& A, const MatrixXd& Ad, double h, int N) {
  const Index n = A.rows();
  const Index cols = (N + 2) * n;
  const auto e = [&](Index i) {
    MatrixXd E = MatrixXd::Zero(n, cols);
    E.block(0, (i - 1) * n, n, n).setIdentity();
    return E;
  };
  const auto Gamma = [&](Index k) {
    MatrixXd G = e(1) - (k % 2 == 0 ? 1.0 : -1.0) * e(2);
    for (Index i = 0; i < k; ++i) {
      const double c = (2.0 * i + 1) * (1 - ((k + i) % 2 == 0 ? 1.0 : -1.0));
      if (c != 0) G -= c * e(i + 3);
    }
    return G;
  };
  const MatrixXd F0 = A * e(1) + Ad * e(2);
  MatrixXd G((N + 1) * n, cols), H((N + 1) * n, cols), Gam((N + 1) * n, cols);
  G.topRows(n) = e(1);
  H.topRows(n) = F0;
  for (Index k = 0; k < N; ++k) {
    G.middleRows((k + 1) * n, n) = h * e(k + 3);
    H.middleRows((k + 1) * n, n) = Gamma(k);
  }
  for (Index k = 0; k <= N; ++k) Gam.middleRows(k * n, n) = Gamma(k);
  delaylmi::lmi::Problem p;
  const auto P = p.symmetric((N + 1) * n, "P");
  const auto S = p.symmetric(n, "S");
  const auto R = p.symmetric(n, "R");
  const auto t = p.scalar("t");
  std::vector<Expr> rn;
  for (Index k = 0; k <= N; ++k) rn.push_back((2.0 * k + 1) * R.expr);
  const MatrixXd E1 = e(1), E2 = e(2);
  const Expr Phi = delaylmi::lmi::He(MatrixXd(G.transpose()) * P * H) +
                   (MatrixXd(E1.transpose()) * S * E1 - MatrixXd(E2.transpose()) * S * E2) +
                   (h * h) * (MatrixXd(F0.transpose()) * R * F0) -
                   MatrixXd(Gam.transpose()) * delaylmi::lmi::block_diagonal(rn) * Gam;
  const auto tI = [&](Index size) { return delaylmi::lmi::times_identity(t, size); };
  p.add("Phi", -Phi - tI(cols) >= 0.0);
  p.add("P_pos", P - tI((N + 1) * n) >= 0.0);
  p.add("S_pos", S - tI(n) >= 0.0);
  p.add("R_pos", R - tI(n) >= 0.0);
  p.add("normalisation", delaylmi::lmi::trace(P) + delaylmi::lmi::trace(S) +
                             delaylmi::lmi::trace(R) == 1.0);
  p.add("t_at_most_1", t.expr <= 1.0);
  p.maximize(t);
  return p;
}

double difference(const delaylmi::lmi::Problem& a, const delaylmi::lmi::Problem& b) {
  EXPECT_EQ(a.constraints().size(), b.constraints().size());
  double d = 0;
  for (std::size_t i = 0; i < a.constraints().size(); ++i) {
    const Expr& x = a.constraints()[i].expr;
    const Expr& y = b.constraints()[i].expr;
    EXPECT_EQ(a.constraints()[i].name, b.constraints()[i].name);
    EXPECT_EQ(x.rows(), y.rows());
    if (x.rows() != y.rows()) return HUGE_VAL;
    d = std::max(d, (x.constant() - y.constant()).cwiseAbs().maxCoeff());
    const Index cols = std::max(x.coefficients().cols(), y.coefficients().cols());
    MatrixXd cx = MatrixXd::Zero(x.coefficients().rows(), cols);
    MatrixXd cy = cx;
    cx.leftCols(x.coefficients().cols()) = MatrixXd(x.coefficients());
    cy.leftCols(y.coefficients().cols()) = MatrixXd(y.coefficients());
    d = std::max(d, (cx - cy).cwiseAbs().maxCoeff());
  }
  return d;
}

MatrixXd random_matrix(Index n, unsigned seed) {
  std::srand(seed);
  return MatrixXd::Random(n, n);
}

TEST(BesselLegendreFunctional, OneSegmentIsTheorem1) {
  for (const Index n : {1, 2, 3}) {
    const MatrixXd A = random_matrix(n, 7) - 2 * MatrixXd::Identity(n, n);
    const MatrixXd Ad = random_matrix(n, 11);
    for (int N = 0; N <= dl::kMaxLegendreOrder; ++N) {
      const double h = 0.37 + N;
      const dl::LinearDelaySystem s{A, {{Ad, 1.0}}};
      EXPECT_EQ(difference(dl::hierarchy_problem(s, h, N), theorem1(A, Ad, h, N)), 0.0)
          << "n = " << n << ", N = " << N;
    }
  }
}

TEST(BesselLegendreFunctional, EqualDelaysShareOneSegment) {
  const MatrixXd A = random_matrix(2, 3) - 2 * MatrixXd::Identity(2, 2);
  const MatrixXd A1 = random_matrix(2, 5), A2 = random_matrix(2, 9);
  const dl::LinearDelaySystem two{A, {{A1, 1.5}, {A2, 1.5}}};
  const dl::LinearDelaySystem one{A, {{A1 + A2, 1.0}}};
  for (int N = 0; N <= 3; ++N) {
    EXPECT_EQ(difference(dl::hierarchy_problem(two, 2.0, N), dl::hierarchy_problem(one, 3.0, N)),
              0.0);
  }
}

TEST(BesselLegendreFunctional, SegmentsAndOrders) {
  // Two segments [0, 1], [1, 3] with orders 2 and 1 for n = 2: ξ has 1 + 2 + 3 blocks, z 1 + 3.
  dl::SegmentedLayout L = dl::segmented_layout(2, {1.0, 3.0}, {2, 1}, dl::FunctionalState::kMeans);
  EXPECT_EQ(L.dim, 12);
  EXPECT_EQ(L.pdim, 8);
  EXPECT_EQ(L.delta, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(L.slot(0.0), 0);
  EXPECT_EQ(L.slot(3.0), 2);
  EXPECT_EQ(L.slot(2.0), -1);
  // F_{1,2} = E_0 − E_1 − 2·1·W_{1,1}·… : only the odd p = 1 term (2·3 W_{1,1}).
  const MatrixXd F12 = L.E[0] - L.E[1] - 6.0 * L.W[0][1];
  EXPECT_EQ((L.F[0][2] - F12).cwiseAbs().maxCoeff(), 0.0);
  dl::with_dynamics(L, L.E[0]);
  EXPECT_EQ((L.G.middleRows(6, 2) - L.F[1][0] / 2.0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_THROW((void)dl::segmented_layout(2, {3.0, 1.0}, {1, 1}, dl::FunctionalState::kMeans),
               std::invalid_argument);
  EXPECT_THROW((void)dl::segmented_layout(2, {1.0}, {9}, dl::FunctionalState::kMeans),
               std::invalid_argument);
  EXPECT_EQ(dl::segment_ends({2.0, 0.0, 1.0, 2.0 * (1 + 1e-14)}), (std::vector<double>{1.0, 2.0}));
}

}  // namespace
