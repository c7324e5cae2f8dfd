// Solving LMIs: classical problems with independently computed answers (Lyapunov stability,
// decay rate vs the spectral abscissa, H∞ norm by the bounded-real lemma vs a frequency sweep,
// LQR by LMI vs the Hamiltonian Riccati solution), the compiled SDP vs the expressions,
// error paths and the external-solver cross-check.
#include <complex>
#include <filesystem>
#include <random>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <lmi/problem.hpp>
#include <lmi/solve.hpp>
#include <sdp/problem.hpp>

namespace delaylmi::lmi {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::HasSubstr;

MatrixXd random_matrix(Index r, Index c, std::mt19937& g) {
  std::normal_distribution<double> d;
  MatrixXd m(r, c);
  for (Index j = 0; j < c; ++j) {
    for (Index i = 0; i < r; ++i) m(i, j) = d(g);
  }
  return m;
}

double spectral_abscissa(const MatrixXd& A) {
  return Eigen::EigenSolver<MatrixXd>(A, false).eigenvalues().real().maxCoeff();
}

// A random n×n matrix with spectral abscissa exactly `abscissa`.
MatrixXd with_abscissa(Index n, double abscissa, std::mt19937& g) {
  const MatrixXd R = random_matrix(n, n, g);
  return R - (spectral_abscissa(R) - abscissa) * MatrixXd::Identity(n, n);
}

Result lyapunov(const MatrixXd& A) {
  Problem p;
  const auto P = p.symmetric(A.rows(), "P");
  p.add("P_positive", P > 0);
  p.add("lyapunov", He(P * A) < 0);
  return solve(p);
}

TEST(LmiSolveTest, LyapunovFeasibleExactlyForHurwitzA) {
  std::mt19937 g(7);
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    const Index n = 3 + trial % 3;
    const MatrixXd stable = with_abscissa(n, -0.2, g);
    const Result r = lyapunov(stable);
    ASSERT_EQ(r.status, Status::kFeasible) << r.message;
    // The certificate, recomputed here: P ≻ 0 and AᵀP + PA ≺ 0 at the returned point.
    EXPECT_GT(r.check("P_positive").min_eigenvalue, 0.0);
    EXPECT_GT(r.check("lyapunov").min_eigenvalue, 0.0);

    const MatrixXd unstable = with_abscissa(n, +0.2, g);
    const Result u = lyapunov(unstable);
    EXPECT_EQ(u.status, Status::kInfeasible) << u.message;
    EXPECT_FALSE(u.infeasibility_support.empty());
  }
}

TEST(LmiSolveTest, ReturnedValuesSatisfyTheLmisWhenRecomputed) {
  std::mt19937 g(3);
  const MatrixXd A = with_abscissa(4, -0.5, g);
  Problem p;
  const auto P = p.symmetric(4, "P");
  p.add("P_positive", P > 0);
  p.add("lyapunov", He(P * A) < 0);
  const Result r = solve(p);
  ASSERT_EQ(r.status, Status::kFeasible) << r.message;
  const MatrixXd Pv = r.value(P);
  const MatrixXd L = -(A.transpose() * Pv + Pv * A);
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<MatrixXd>(Pv).eigenvalues()(0), 1e-6 * (1 - 1e-3));
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<MatrixXd>(L).eigenvalues()(0), 1e-6 * (1 - 1e-3));
  EXPECT_NEAR(r.check("lyapunov").min_eigenvalue,
              Eigen::SelfAdjointEigenSolver<MatrixXd>(L).eigenvalues()(0),
              1e-12 * (1 + L.norm()));
}

// Largest α with AᵀP + PA + 2αP ≺ 0, P ⪰ I feasible, by bisection: equals −(spectral abscissa).
TEST(LmiSolveTest, DecayRateBisectionMatchesSpectralAbscissa) {
  std::mt19937 g(11);
  for (int trial = 0; trial < 2; ++trial) {
    const MatrixXd A = with_abscissa(4, -0.3 - 0.4 * trial, g);
    const double truth = -spectral_abscissa(A);
    double lo = 0;
    double hi = 2 * truth + 1;
    for (int it = 0; it < 18; ++it) {
      const double alpha = 0.5 * (lo + hi);
      Problem p;
      const auto P = p.symmetric(4, "P");
      p.add("P_normalised", P >= MatrixXd(MatrixXd::Identity(4, 4)));
      p.add("decay", He(P * A) + 2 * alpha * P < 0);
      const Result r = solve(p);
      // Near the boundary the margin is tiny and neither verdict can be certified; the solver
      // also stalls on some phase-one problems well beyond it (a known weakness of sdp/, see
      // the issue-2 note). A careful user counts anything but "feasible" as not feasible, so
      // the bound can only err low, which the final comparison would catch. A verdict that
      // is made must be right.
      if (r.status == Status::kFeasible) {
        EXPECT_LT(alpha, truth) << r.message;
      }
      if (r.status == Status::kInfeasible) {
        EXPECT_GT(alpha, truth * (1 - 1e-3)) << r.message;
      }
      (r.status == Status::kFeasible ? lo : hi) = alpha;
    }
    // ε = 1e-6 on the strict LMI costs a little of α when P is large near the boundary.
    EXPECT_NEAR(lo, truth, 2e-3 * truth) << "trial " << trial;
    EXPECT_LE(lo, truth * (1 + 1e-9));  // never certifies more than the truth
  }
}

// max_ω σmax(C (jωI − A)⁻¹ B + D): dense log grid, then golden-section refinement.
double hinf_by_sweep(const MatrixXd& A, const MatrixXd& B, const MatrixXd& C, const MatrixXd& D) {
  using Cd = std::complex<double>;
  const Index n = A.rows();
  auto sigma = [&](double w) {
    Eigen::MatrixXcd M = Cd(0, w) * Eigen::MatrixXcd::Identity(n, n) - A.cast<Cd>();
    const Eigen::MatrixXcd G = C.cast<Cd>() * M.partialPivLu().solve(B.cast<Cd>()) + D.cast<Cd>();
    return Eigen::JacobiSVD<Eigen::MatrixXcd>(G).singularValues()(0);
  };
  double best_w = 0;
  double best = sigma(0);
  const int N = 4000;
  for (int i = 0; i <= N; ++i) {
    const double w = std::pow(10.0, -3 + 6.0 * i / N);
    const double s = sigma(w);
    if (s > best) {
      best = s;
      best_w = w;
    }
  }
  double a = best_w / 1.01;
  double b = best_w * 1.01;
  const double phi = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 80; ++it) {
    const double c = b - phi * (b - a);
    const double d = a + phi * (b - a);
    (sigma(c) > sigma(d) ? b : a) = (sigma(c) > sigma(d) ? d : c);
  }
  return std::max(best, sigma(0.5 * (a + b)));
}

TEST(LmiSolveTest, BoundedRealLemmaGivesTheHinfNorm) {
  std::mt19937 g(5);
  for (int trial = 0; trial < 4; ++trial) {
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    const Index n = 3 + trial;
    const Index nu = 1 + trial % 2;
    const Index ny = 2;
    const MatrixXd A = with_abscissa(n, -0.3, g);
    const MatrixXd B = random_matrix(n, nu, g);
    const MatrixXd C = random_matrix(ny, n, g);
    const MatrixXd D = 0.1 * random_matrix(ny, nu, g);
    Problem p;
    const auto P = p.symmetric(n, "P");
    const auto gamma = p.scalar("gamma");
    p.add("P_psd", P >= 0);
    // [[AᵀP + PA, PB, Cᵀ], [*, −γI, Dᵀ], [*, *, −γI]] ⪯ 0
    p.add("bounded_real",
          symmetric_block_matrix({n, nu, ny},
                                 {{1, 1, He(P * A)},
                                  {1, 2, P * B},
                                  {1, 3, Expr(MatrixXd(C.transpose()))},
                                  {2, 2, -times_identity(gamma, nu)},
                                  {2, 3, Expr(MatrixXd(D.transpose()))},
                                  {3, 3, -times_identity(gamma, ny)}}) <= 0);
    p.minimize(gamma);
    const Result r = solve(p);
    ASSERT_EQ(r.status, Status::kOptimal) << r.message;
    const double truth = hinf_by_sweep(A, B, C, D);
    EXPECT_NEAR(*r.objective, truth, 1e-5 * truth);
    EXPECT_EQ(r.size.used_scalar_variables, n * (n + 1) / 2 + 1);
  }
}

// Stabilising solution of AᵀP + PA − PBR⁻¹BᵀP + Q = 0 from the stable invariant subspace of the
// Hamiltonian (independent of the LMI code).
MatrixXd riccati_by_hamiltonian(const MatrixXd& A,
                                const MatrixXd& B,
                                const MatrixXd& Q,
                                const MatrixXd& R) {
  const Index n = A.rows();
  MatrixXd H(2 * n, 2 * n);
  H << A, -B * R.inverse() * B.transpose(), -Q, -A.transpose();
  Eigen::ComplexEigenSolver<MatrixXd> es(H);
  Eigen::MatrixXcd U(2 * n, n);
  Index k = 0;
  for (Index i = 0; i < 2 * n; ++i) {
    if (es.eigenvalues()(i).real() < 0) U.col(k++) = es.eigenvectors().col(i);
  }
  EXPECT_EQ(k, n);
  const Eigen::MatrixXcd P = U.bottomRows(n) * U.topRows(n).inverse();
  return P.real();
}

TEST(LmiSolveTest, LqrByLmiEqualsRiccatiSolution) {
  std::mt19937 g(9);
  for (int trial = 0; trial < 4; ++trial) {
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    const Index n = 3 + trial % 2;
    const Index m = 1 + trial % 2;
    const MatrixXd A = random_matrix(n, n, g);  // possibly unstable; (A, B) controllable a.s.
    const MatrixXd B = random_matrix(n, m, g);
    const MatrixXd Lq = random_matrix(n, n, g);
    const MatrixXd Q = Lq * Lq.transpose() + MatrixXd::Identity(n, n);
    const MatrixXd R = MatrixXd::Identity(m, m) * (1.0 + trial);
    // max trace P  s.t.  [[AᵀP + PA + Q, PB], [BᵀP, R]] ⪰ 0: the maximal solution of the
    // Riccati inequality is the stabilising ARE solution.
    Problem p;
    const auto P = p.symmetric(n, "P");
    p.add("riccati", block_matrix({{He(P * A) + Expr(Q), P * B}, {star, Expr(R)}}) >= 0);
    p.maximize(trace(P));
    const Result r = solve(p);
    ASSERT_EQ(r.status, Status::kOptimal) << r.message;
    const MatrixXd Pare = riccati_by_hamiltonian(A, B, Q, R);
    EXPECT_LE((r.value(P) - Pare).norm(), 1e-5 * Pare.norm());
  }
}

TEST(LmiSolveTest, CompiledProblemReproducesEveryConstraint) {
  std::mt19937 g(2);
  Problem p;
  const auto P = p.symmetric(3, "P");
  const auto Y = p.full(3, 2, "Y");
  const auto t = p.scalar("t");
  const auto unused = p.diagonal(2, "unused");
  (void)unused;
  const MatrixXd A = random_matrix(3, 3, g);
  p.add("big", block_matrix({{-He(P * A) - times_identity(t, 3), Y}, {star, ident}}) >= 0);
  p.add("P_strict", P > 0);
  p.add("t_bound", t <= 1.0);
  p.add("trace_one", trace(P) == 1.0);
  p.add("P_strict_again", P > 0);  // an exact duplicate
  p.add("constant_ok", Expr(MatrixXd::Identity(2, 2)) >= 0);
  const CompiledProblem c = compile(p);
  EXPECT_EQ(c.unused_variables, std::vector<std::string>{"unused"});
  EXPECT_EQ(c.size.used_scalar_variables, 6 + 6 + 1);
  EXPECT_EQ(c.placement[4].kind, Placement::Kind::kDuplicate);
  EXPECT_EQ(c.placement[5].kind, Placement::Kind::kConstant);
  EXPECT_EQ(c.size.lmi_blocks, 2);
  EXPECT_EQ(c.size.lp_rows, 1 + 2);
  EXPECT_EQ(c.size.block_summary(), "5×1, 3×1, 3 LP rows");
  // C − Σ y_k A_k equals each constraint's E(y) − ε·I at random points.
  std::normal_distribution<double> d;
  for (int rep = 0; rep < 3; ++rep) {
    VectorXd y(c.sdp.num_constraints());
    for (Index i = 0; i < y.size(); ++i) y[i] = d(g);
    const VectorXd full = c.expand(y);
    const sdp::BlockMatrix Z0 = sdp::to_dense(c.sdp.C, c.sdp.blocks);
    const sdp::BlockMatrix Ay = sdp::apply_At(c.sdp, y);
    for (std::size_t ci = 0; ci < p.constraints().size(); ++ci) {
      const Placement& pl = c.placement[ci];
      const Constraint& con = p.constraints()[ci];
      if (pl.kind == Placement::Kind::kBlock) {
        const MatrixXd S = Z0.blocks[pl.block] - Ay.blocks[pl.block];
        const MatrixXd E = con.expr.evaluate(full) -
                           con.margin * MatrixXd::Identity(con.expr.rows(), con.expr.rows());
        EXPECT_LE((S - E).norm(), 1e-12 * (1 + E.norm())) << con.name;
      } else if (pl.kind == Placement::Kind::kLpRows) {
        const VectorXd S = Z0.blocks[pl.block].col(0) - Ay.blocks[pl.block].col(0);
        const double e = con.expr.evaluate(full)(0, 0);
        if (con.relation == Relation::kPsd) {
          EXPECT_NEAR(S[pl.first_row], e - con.margin, 1e-12) << con.name;
        } else {
          EXPECT_NEAR(S[pl.first_row], e, 1e-12) << con.name;
          EXPECT_NEAR(S[pl.first_row + 1], -e, 1e-12) << con.name;
        }
      }
    }
  }
  p.maximize(t);
  const Result r = solve(p);
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  EXPECT_NEAR(r.value(P).trace(), 1.0, 1e-7);
  EXPECT_EQ(r.value(unused), MatrixXd::Zero(2, 2));
}

TEST(LmiSolveTest, InfeasibleProblemNamesTheConflictingConstraints) {
  Problem p;
  const auto P = p.symmetric(2, "P");
  const auto Q = p.symmetric(2, "Q");
  p.add("Q_free", Q >= 0);
  p.add("P_at_least_one", P >= 1.0);
  p.add("P_at_most_half", P <= 0.5);
  const Result r = solve(p);
  ASSERT_EQ(r.status, Status::kInfeasible) << r.message;
  EXPECT_THAT(r.infeasibility_support,
              testing::UnorderedElementsAre("P_at_least_one", "P_at_most_half"));
  EXPECT_THAT(r.message, HasSubstr("P_at_least_one"));

  Problem k;
  const auto s = k.scalar("s");
  k.add("s_pos", s >= 0);
  k.add("impossible", Expr(MatrixXd(-MatrixXd::Identity(2, 2))) >= 0);
  const Result rk = solve(k);
  EXPECT_EQ(rk.status, Status::kInfeasible);
  EXPECT_THAT(rk.message, HasSubstr("impossible"));
}

TEST(LmiSolveTest, UnboundedObjectiveIsReported) {
  Problem p;
  const auto s = p.scalar("s");
  p.add("s_pos", s >= 0);
  p.maximize(s);
  const Result r = solve(p);
  EXPECT_EQ(r.status, Status::kUnbounded) << r.message;
}

// The same problem through csdp and sdpa (installed by the test command; skipped if absent).
class ExternalSolverTest : public testing::TestWithParam<Backend> {};

TEST_P(ExternalSolverTest, SameOptimumAsTheInHouseSolver) {
  const Backend backend = GetParam();
  std::mt19937 g(21);
  const Index n = 4;
  const MatrixXd A = with_abscissa(n, -0.4, g);
  const MatrixXd B = random_matrix(n, 1, g);
  const MatrixXd C = random_matrix(2, n, g);
  Problem p;
  const auto P = p.symmetric(n, "P");
  const auto gamma = p.scalar("gamma");
  p.add("P_psd", P >= 0);
  p.add("bounded_real",
        block_matrix({{He(P * A), P * B, Expr(MatrixXd(C.transpose()))},
                      {star, -gamma, Expr(MatrixXd::Zero(1, 2))},
                      {star, star, -times_identity(gamma, 2)}}) <= 0);
  p.minimize(gamma);
  const Result ours = solve(p);
  ASSERT_EQ(ours.status, Status::kOptimal) << ours.message;
  SolveOptions o;
  o.backend = backend;
  // One file per backend and process: ctest runs the csdp and sdpa instances at the same time,
  // and with one shared name one removed the file the other was about to check.
  const std::filesystem::path exported =
      std::filesystem::temp_directory_path() /
      ("delaylmi_lmi_brl_" + to_string(backend) + "_" + std::to_string(::getpid()) + ".dat-s");
  o.export_path = exported;
  const Result theirs = solve(p, o);
  if (theirs.status == Status::kBackendUnavailable) {
    GTEST_SKIP() << to_string(backend) << " is not installed: " << theirs.message;
  }
  EXPECT_TRUE(std::filesystem::exists(exported));
  std::filesystem::remove(exported);
  ASSERT_EQ(theirs.status, Status::kOptimal) << theirs.message;
  EXPECT_NEAR(*theirs.objective, *ours.objective, 1e-6 * (1 + std::abs(*ours.objective)));

  // An infeasible problem: csdp's certificate is re-checked; sdpa's verdict is not certified.
  Problem q;
  const auto X = q.symmetric(2, "X");
  q.add("X_big", X >= 1.0);
  q.add("X_small", X <= 0.5);
  const Result inf = solve(q, o);
  if (backend == Backend::kCsdp) {
    EXPECT_EQ(inf.status, Status::kInfeasible) << inf.message;
  } else {
    EXPECT_NE(inf.status, Status::kFeasible) << inf.message;
  }
  std::filesystem::remove(exported);
}

INSTANTIATE_TEST_SUITE_P(Backends,
                         ExternalSolverTest,
                         testing::Values(Backend::kCsdp, Backend::kSdpa),
                         [](const auto& param_info) { return to_string(param_info.param); });

}  // namespace
}  // namespace delaylmi::lmi

namespace delaylmi::lmi {
namespace {

// A Lyapunov certificate of a stable A is proved, not only numerically verified: every
// constraint's λmin bound holds for the exact matrices built from the returned point.
TEST(LmiProofTest, StrictlyFeasibleLyapunovCertificatesAreProved) {
  std::mt19937 g(17);
  const MatrixXd A = with_abscissa(4, -0.5, g);
  const Result r = lyapunov(A);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.proved());
  EXPECT_STREQ(r.evidence(), "proved");
  for (const ConstraintCheck& c : r.checks) {
    EXPECT_EQ(c.proof, sdp::Verdict::kProved) << c.name << ": " << c.proof_note;
    EXPECT_LE(c.proved_lower_bound, c.min_eigenvalue);
    EXPECT_GT(c.proved_lower_bound, c.margin);
  }
  EXPECT_GT(r.proved_slack(), 0);
}

// A point the numerical check accepts (λmin = −2⁻⁴⁰ ≈ −9e-13, within its tolerance) is refuted by
// the proof; an exactly singular PSD point is proved for ⪰ 0 and refuted for ≻ 0.
TEST(LmiProofTest, TheProofRefutesWhatTheToleranceAccepts) {
  Problem p;
  const auto P = p.symmetric(2, "P");
  p.add("psd", P >= 0);
  p.set_strict_epsilon(0);
  p.add("pd", P > 0);
  // P = [[1, 1], [1, 1 + d]] with y = (P11, P21, P22) in the layer's order.
  for (const double d : {-std::ldexp(1.0, -40), 0.0}) {
    MatrixXd value(2, 2);
    value << 1, 1, 1, 1 + d;
    VectorXd y = VectorXd::Zero(p.num_scalars());
    // Find y by evaluating the variable's expression on unit vectors (its own layout).
    for (Index k = 0; k < p.num_scalars(); ++k) {
      VectorXd e = VectorXd::Zero(p.num_scalars());
      e[k] = 1;
      const MatrixXd basis = p.value(P, e);
      for (Index i = 0; i < 2; ++i) {
        for (Index j = 0; j <= i; ++j) {
          if (basis(i, j) == 1) y[k] = value(i, j);
        }
      }
    }
    ASSERT_EQ(p.value(P, y), value);
    const std::vector<ConstraintCheck> checks = check_constraints(p, y, 1e-7);
    ASSERT_EQ(checks.size(), 2u);
    EXPECT_TRUE(checks[0].satisfied) << "the numerical check accepts λmin = " << d / 2;
    if (d < 0) {
      EXPECT_EQ(checks[0].proof, sdp::Verdict::kRefuted) << checks[0].proof_note;
    } else {
      EXPECT_EQ(checks[0].proof, sdp::Verdict::kProved) << checks[0].proof_note;
    }
    EXPECT_EQ(checks[1].proof, sdp::Verdict::kRefuted) << checks[1].proof_note;
  }
}

}  // namespace
}  // namespace delaylmi::lmi
