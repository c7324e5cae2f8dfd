// Rigorous optimal-value bounds (sdp/rigorous_bounds.hpp): they bracket planted optima, they are
// infinite on the side without an interior, they never exclude the optimum for a wrong
// approximate solution, and infeasibility certificates are proved.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include <sdp/rigorous_bounds.hpp>
#include <sdp/sdpa_io.hpp>
#include <sdp/solver.hpp>

namespace {

using delaylmi::sdp::BlockKind;
using delaylmi::sdp::BlockMatrix;
using delaylmi::sdp::BoundStatus;
using delaylmi::sdp::InfeasibilityProof;
using delaylmi::sdp::Problem;
using delaylmi::sdp::SparseSymMatrix;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();

void finish(Problem& p) {
  p.C.canonicalize(SparseSymMatrix::Duplicates::kSum, "C");
  for (auto& A : p.A) A.canonicalize(SparseSymMatrix::Duplicates::kSum, "A");
  p.validate();
}

// min <C,X> s.t. tr(X) = 1, X ⪰ 0 with λmin(C) = 1 exactly (C = [2 1; 1 2] ⊕ 5 ⊕ 3): p* = 1.
Problem trace_problem() {
  Problem p;
  p.blocks = {{BlockKind::kSymmetric, 4}};
  p.C.add(0, 0, 0, 2);
  p.C.add(0, 1, 1, 2);
  p.C.add(0, 0, 1, 1);
  p.C.add(0, 2, 2, 5);
  p.C.add(0, 3, 3, 3);
  p.A.resize(1);
  for (int k = 0; k < 4; ++k) p.A[0].add(0, k, k, 1);
  p.b = VectorXd::Ones(1);
  finish(p);
  return p;
}

// A planted pair with strict complementarity: X* = diag(1, 2, 0) ⊕ (1, 0), Z* = diag(0, 0, 3)
// ⊕ (0, 2), y* = (1, −1, 2); C = Z* + Σ y*_i A_i, b = A(X*), p* = <C, X*> = bᵀy* (integers).
Problem planted_problem(double* optimum) {
  Problem p;
  p.blocks = {{BlockKind::kSymmetric, 3}, {BlockKind::kDiagonal, 2}};
  p.A.resize(3);
  p.A[0].add(0, 0, 0, 1);
  p.A[0].add(0, 0, 1, 1);
  p.A[0].add(1, 0, 0, 1);
  p.A[1].add(0, 1, 1, 1);
  p.A[1].add(0, 1, 2, -1);
  p.A[1].add(1, 1, 1, 1);
  p.A[2].add(0, 0, 0, 1);
  p.A[2].add(0, 1, 1, 1);
  p.A[2].add(0, 2, 2, 1);
  p.A[2].add(0, 0, 2, 2);
  const VectorXd y = (VectorXd(3) << 1, -1, 2).finished();
  // Z* + Σ y_i A_i, entry by entry.
  p.C.add(0, 2, 2, 3);
  p.C.add(1, 1, 1, 2);
  for (int i = 0; i < 3; ++i) {
    for (const auto& part : p.A[static_cast<std::size_t>(i)].parts) {
      for (std::size_t e = 0; e < part.value.size(); ++e)
        p.C.add(part.block, part.row[e], part.col[e], y[i] * part.value[e]);
    }
  }
  for (auto& A : p.A) A.canonicalize(SparseSymMatrix::Duplicates::kSum, "A");
  p.b = VectorXd::Zero(3);
  BlockMatrix X = delaylmi::sdp::zeros(p.blocks);
  X.blocks[0](0, 0) = 1;
  X.blocks[0](1, 1) = 2;
  X.blocks[1](0, 0) = 1;
  p.b = delaylmi::sdp::apply_A(p, X);
  finish(p);
  *optimum = p.b.dot(y);
  return p;
}

TEST(RigorousBoundsTest, BracketTheOptimumOfPlantedProblemsTightly) {
  double planted = 0;
  const Problem planted_p = planted_problem(&planted);
  for (const auto& [p, optimum] : {std::pair{trace_problem(), 1.0}, std::pair{planted_p, planted}}) {
    const auto result = delaylmi::sdp::solve(p);
    ASSERT_EQ(result.status, delaylmi::sdp::Status::kOptimal);
    const auto b = delaylmi::sdp::verify_bounds(p, result);
    EXPECT_EQ(b.lower_status, BoundStatus::kFinite) << b.lower_reason;
    EXPECT_EQ(b.upper_status, BoundStatus::kFinite) << b.upper_reason;
    EXPECT_LE(b.lower, optimum);
    EXPECT_GE(b.upper, optimum);
    EXPECT_LE(b.upper - b.lower, 1e-6 * std::max(1.0, std::abs(optimum)));
    EXPECT_EQ(b.infeasibility, InfeasibilityProof::kNotClaimed);
  }
}

TEST(RigorousBoundsTest, ExactOptimalPointsGiveTheOptimumOnBothSides) {
  // ỹ = 1: Z = C − I is singular PSD, so the lower side needs the trace bound tr(X) ≤ 1 from
  // the constraint; X̃ = the optimal X is singular, so the upper side has no interior.
  const Problem p = trace_problem();
  const auto low = delaylmi::sdp::bound_from_y(p, VectorXd::Ones(1));
  ASSERT_EQ(low.lower_status, BoundStatus::kFinite) << low.lower_reason;
  EXPECT_LE(low.lower, 1.0);
  EXPECT_GE(low.lower, 1.0 - 1e-12);
  // An interior X̃ near the optimum: (1−4ε)·e e ᵀ/2 (e = (1,−1,0,0)) + ε·I.
  BlockMatrix X = delaylmi::sdp::zeros(p.blocks);
  const double eps = 1e-7;
  X.blocks[0] << 0.5 - 2 * eps + eps, -(0.5 - 2 * eps), 0, 0, -(0.5 - 2 * eps),
      0.5 - 2 * eps + eps, 0, 0, 0, 0, eps, 0, 0, 0, 0, eps;
  const auto high = delaylmi::sdp::bound_from_x(p, X);
  ASSERT_EQ(high.upper_status, BoundStatus::kFinite) << high.upper_reason;
  EXPECT_GE(high.upper, 1.0);
  EXPECT_LE(high.upper, 1.0 + 1e-5);
}

TEST(RigorousBoundsTest, NoInteriorOnTheEqualityFormGivesAnInfiniteUpperSide) {
  // min X11 + X22 s.t. X11 = 0, X22 = 1: the only feasible X is diag(0, 1) (p* = 1), while the
  // LMI form C − y1 E11 − y2 E22 ⪰ 0 has an interior.
  Problem p;
  p.blocks = {{BlockKind::kSymmetric, 2}};
  p.C.add(0, 0, 0, 1);
  p.C.add(0, 1, 1, 1);
  p.A.resize(2);
  p.A[0].add(0, 0, 0, 1);
  p.A[1].add(0, 1, 1, 1);
  p.b = (VectorXd(2) << 0, 1).finished();
  finish(p);
  BlockMatrix X = delaylmi::sdp::zeros(p.blocks);
  X.blocks[0] << 1e-9, 0, 0, 1;
  const auto high = delaylmi::sdp::bound_from_x(p, X);
  EXPECT_EQ(high.upper_status, BoundStatus::kNoInteriorEqualityForm) << high.upper_reason;
  EXPECT_EQ(high.upper, kInf);
  const auto low = delaylmi::sdp::bound_from_y(p, (VectorXd(2) << 0.5, 0.999999).finished());
  ASSERT_EQ(low.lower_status, BoundStatus::kFinite) << low.lower_reason;
  EXPECT_LE(low.lower, 1.0);
  EXPECT_GE(low.lower, 1.0 - 1e-5);
}

TEST(RigorousBoundsTest, NoInteriorOnTheLmiFormGivesAnInfiniteLowerSide) {
  // min X22 s.t. 2·X12 = 1: p* = 0 (not attained); the LMI form [0 −y; −y 1] ⪰ 0 forces y = 0
  // (no interior), and no constraint bounds tr(X).
  Problem p;
  p.blocks = {{BlockKind::kSymmetric, 2}};
  p.C.add(0, 1, 1, 1);
  p.A.resize(1);
  p.A[0].add(0, 0, 1, 1);
  p.b = VectorXd::Ones(1);
  finish(p);
  for (const double y : {1e-9, -1e-9}) {
    const auto low = delaylmi::sdp::bound_from_y(p, VectorXd::Constant(1, y));
    EXPECT_EQ(low.lower_status, BoundStatus::kNoInteriorLmiForm) << low.lower_reason;
    EXPECT_EQ(low.lower, -kInf);
  }
  // y = 0 exactly: Z = diag(0, 1) is PSD, which only exact arithmetic decides: lower = 0 = p*.
  const auto exact = delaylmi::sdp::bound_from_y(p, VectorXd::Zero(1));
  ASSERT_EQ(exact.lower_status, BoundStatus::kFinite) << exact.lower_reason;
  EXPECT_LE(exact.lower, 0.0);
  EXPECT_GE(exact.lower, -1e-300);
  BlockMatrix X = delaylmi::sdp::zeros(p.blocks);
  X.blocks[0] << 1e3, 0.5, 0.5, 1e-3;
  const auto high = delaylmi::sdp::bound_from_x(p, X);
  ASSERT_EQ(high.upper_status, BoundStatus::kFinite) << high.upper_reason;
  EXPECT_GE(high.upper, 0.0);
  EXPECT_LE(high.upper, 2e-3);
}

TEST(RigorousBoundsTest, WrongApproximateSolutionsNeverExcludeTheOptimum) {
  // Soundness from both sides: ỹ pushed past the optimum (bᵀỹ > p*, Z̃ indefinite) and X̃
  // pushed off the feasible set or below the optimum, at every scale; a bound that excludes
  // p* would be a false proof.
  double optimum = 0;
  const Problem planted = planted_problem(&optimum);
  const Problem trace = trace_problem();
  std::mt19937 rng(33);
  std::normal_distribution<double> normal;
  int finite_lower = 0;
  int finite_upper = 0;
  for (const auto& [p, opt] : {std::pair{trace, 1.0}, std::pair{planted, optimum}}) {
    const auto result = delaylmi::sdp::solve(p);
    ASSERT_TRUE(result.solution);
    for (const double scale : {1e-15, 1e-12, 1e-9, 1e-6, 1e-3, 1e-1}) {
      for (int trial = 0; trial < 20; ++trial) {
        VectorXd y = result.solution->y;
        for (Eigen::Index i = 0; i < y.size(); ++i) y[i] += scale * normal(rng);
        if (trial % 2 == 0) y += scale * p.b / std::max(1e-300, p.b.norm());  // bᵀy up
        const auto low = delaylmi::sdp::bound_from_y(p, y);
        EXPECT_LE(low.lower, opt) << "scale " << scale << ": " << low.lower_reason;
        finite_lower += low.lower_status == BoundStatus::kFinite;
        BlockMatrix X = result.solution->X;
        for (auto& B : X.blocks) {
          Eigen::MatrixXd E = Eigen::MatrixXd::NullaryExpr(B.rows(), B.cols(), [&] {
            return scale * normal(rng);
          });
          if (B.cols() > 1) E = (E + E.transpose()).eval();
          B += E;
        }
        const auto high = delaylmi::sdp::bound_from_x(p, X);
        EXPECT_GE(high.upper, opt) << "scale " << scale << ": " << high.upper_reason;
        finite_upper += high.upper_status == BoundStatus::kFinite;
      }
    }
  }
  // The small perturbations still give finite bounds (the test exercises finite ones).
  EXPECT_GT(finite_lower, 20);
  EXPECT_GT(finite_upper, 20);
}

std::filesystem::path sdplib(const char* name) {
  return std::filesystem::path(DELAYLMI_TEST_DATA_DIR) / "sdplib" / name;
}

// A planted SDP whose optimal X is singular while the equality form has an interior, and where
// the moves of X̂ along the projections of its null space and of I cannot reach the cone. In S³,
// null(A) = span(N0, N1), N0 = diag(10, 1, 1) (the interior direction), N1 = diag(5, 1, −1); the
// A_i span the orthogonal complement: E12, E13, E23 and diag(−2, 15, 5) = (10,1,1) × (5,1,−1).
// Every feasible X is X* + s·N0 + t·N1 with X* = E11; Z* = diag(0, 1, 2) gives <Z*, X> = 3s − t
// > 0 unless s = t = 0, so X* is the unique optimum (y* = (1, −1, 2, 1), p* = bᵀy* = <C, X*>).
// The projections onto null(A) of E22 + E33 (the null space of X*) and of I are
// diag(0.157, −0.181, 0.606) and diag(1.14, −0.063, 0.646): indefinite there.
Problem boundary_problem(double* optimum, BlockMatrix* xstar, VectorXd* ystar) {
  Problem p;
  p.blocks = {{BlockKind::kSymmetric, 3}};
  p.A.resize(4);
  // Orthogonal (Frobenius) to N0 and N1: E12, E13, E23, and 2·E11 − 10·E22 − 10·E33 + ... — the
  // diagonal ones span the complement of (10, 1, 1) and (1, 1, −1) in the diagonal R³:
  // (10, 1, 1) × (1, 1, −1) = (−2, 11, 9).
  p.A[0].add(0, 0, 1, 1);
  p.A[1].add(0, 0, 2, 1);
  p.A[2].add(0, 1, 2, 1);
  p.A[3].add(0, 0, 0, -2);
  p.A[3].add(0, 1, 1, 15);
  p.A[3].add(0, 2, 2, 5);
  *ystar = (VectorXd(4) << 1, -1, 2, 1).finished();
  p.C.add(0, 1, 1, 1);
  p.C.add(0, 2, 2, 2);
  for (int i = 0; i < 4; ++i) {
    for (const auto& part : p.A[static_cast<std::size_t>(i)].parts) {
      for (std::size_t e = 0; e < part.value.size(); ++e)
        p.C.add(part.block, part.row[e], part.col[e], (*ystar)[i] * part.value[e]);
    }
  }
  *xstar = delaylmi::sdp::zeros(p.blocks);
  xstar->blocks[0](0, 0) = 1;
  p.b = VectorXd::Zero(4);
  finish(p);
  p.b = delaylmi::sdp::apply_A(p, *xstar);
  *optimum = p.b.dot(*ystar);
  return p;
}

TEST(RigorousBoundsTest, ABoundaryOptimumGetsBothBoundsThroughTheShiftedResolve) {
  double optimum = 0;
  BlockMatrix xstar;
  VectorXd ystar;
  const Problem p = boundary_problem(&optimum, &xstar, &ystar);
  EXPECT_EQ(optimum, -2.0);
  // The exact optimum as the solver's point: X* is singular, so X̂ = X* is not ⪰ ρ·I, and the
  // moves along P(D) do not reach the cone.
  delaylmi::sdp::Result exact;
  exact.status = delaylmi::sdp::Status::kOptimal;
  exact.solution = delaylmi::sdp::Solution{};
  exact.solution->X = xstar;
  exact.solution->y = ystar;
  delaylmi::sdp::VerifyOptions none;
  none.max_shifted_resolves = 0;
  const auto plain = delaylmi::sdp::verify_bounds(p, exact, none);
  EXPECT_EQ(plain.upper_status, BoundStatus::kNoInteriorEqualityForm) << plain.upper_reason;
  EXPECT_EQ(plain.lower_status, BoundStatus::kFinite) << plain.lower_reason;
  // With the re-solve of the shifted problem: both sides finite, bracketing p*, and tight.
  const auto shifted = delaylmi::sdp::verify_bounds(p, exact);
  ASSERT_EQ(shifted.upper_status, BoundStatus::kFinite) << shifted.upper_reason;
  EXPECT_EQ(shifted.upper_reason.rfind("shifted re-solve, ε = ", 0), 0u) << shifted.upper_reason;
  EXPECT_EQ(shifted.lower_status, BoundStatus::kFinite) << shifted.lower_reason;
  EXPECT_LE(shifted.lower, optimum);
  EXPECT_GE(shifted.upper, optimum);
  EXPECT_LE(shifted.upper - shifted.lower, 1e-6 * std::abs(optimum));
  // The same from the solver's own point.
  const auto result = delaylmi::sdp::solve(p);
  ASSERT_EQ(result.status, delaylmi::sdp::Status::kOptimal);
  const auto solved = delaylmi::sdp::verify_bounds(p, result);
  ASSERT_EQ(solved.upper_status, BoundStatus::kFinite) << solved.upper_reason;
  ASSERT_EQ(solved.lower_status, BoundStatus::kFinite) << solved.lower_reason;
  EXPECT_LE(solved.lower, optimum);
  EXPECT_GE(solved.upper, optimum);
  EXPECT_LE(solved.upper - solved.lower, 1e-6 * std::abs(optimum));
}

TEST(RigorousBoundsTest, WithoutAnInteriorTheShiftedResolveFailsAndSaysSo) {
  // min X11 + X22 s.t. X11 = 0, X22 = 1: X ⪰ ε·I is infeasible for every ε > 0.
  Problem p;
  p.blocks = {{BlockKind::kSymmetric, 2}};
  p.C.add(0, 0, 0, 1);
  p.C.add(0, 1, 1, 1);
  p.A.resize(2);
  p.A[0].add(0, 0, 0, 1);
  p.A[1].add(0, 1, 1, 1);
  p.b = (VectorXd(2) << 0, 1).finished();
  finish(p);
  const auto result = delaylmi::sdp::solve(p);
  const auto b = delaylmi::sdp::verify_bounds(p, result);
  EXPECT_EQ(b.upper_status, BoundStatus::kNoInteriorEqualityForm) << b.upper_reason;
  EXPECT_EQ(b.upper, kInf);
  // The constraint X11 = 0 (b = 0, E11 ⪰ 0) shows that there is no interior: no re-solve.
  EXPECT_NE(b.upper_reason.find("no shifted re-solve: constraint 1"), std::string::npos)
      << b.upper_reason;
  EXPECT_LE(b.lower, 1.0);
}

TEST(RigorousBoundsTest, WithoutAnInteriorShownByNoSingleConstraintTheReSolvesFail) {
  // X11 = X22, X11 = X12, X11 + X22 = 2: the only feasible X is [[1, 1], [1, 1]], singular, and
  // neither b = 0 constraint has a semidefinite matrix, so the re-solves are tried and fail.
  Problem p;
  p.blocks = {{BlockKind::kSymmetric, 2}};
  p.C.add(0, 0, 0, 1);
  p.A.resize(3);
  p.A[0].add(0, 0, 0, 1);
  p.A[0].add(0, 1, 1, -1);
  p.A[1].add(0, 0, 0, 1);
  p.A[1].add(0, 0, 1, -0.5);
  p.A[2].add(0, 0, 0, 1);
  p.A[2].add(0, 1, 1, 1);
  p.b = (VectorXd(3) << 0, 0, 2).finished();
  finish(p);
  const auto result = delaylmi::sdp::solve(p);
  const auto b = delaylmi::sdp::verify_bounds(p, result);
  EXPECT_EQ(b.upper_status, BoundStatus::kNoInteriorEqualityForm) << b.upper_reason;
  EXPECT_EQ(b.upper, kInf);
  EXPECT_NE(b.upper_reason.find("shifted re-solves"), std::string::npos) << b.upper_reason;
  EXPECT_LE(b.lower, 1.0 + 1e-6);  // p* = 1
}

TEST(RigorousBoundsTest, Control1IsBracketedOnBothSides) {
  // SDPLIB control1: the solver's X̃ lies closer to the boundary than its residual; the shifted
  // re-solve supplies the point of the equality form (p* = −17.78463 in the internal form).
  const Problem p = delaylmi::sdp::read_sdpa(sdplib("control1.dat-s"));
  const auto result = delaylmi::sdp::solve(p);
  ASSERT_EQ(result.status, delaylmi::sdp::Status::kOptimal);
  const auto b = delaylmi::sdp::verify_bounds(p, result);
  ASSERT_EQ(b.lower_status, BoundStatus::kFinite) << b.lower_reason;
  ASSERT_EQ(b.upper_status, BoundStatus::kFinite) << b.upper_reason;
  const double optimum = -17.78463;  // SDPLIB's value, 7 digits
  EXPECT_LE(b.lower, optimum + 1e-5);
  EXPECT_GE(b.upper, optimum - 1e-5);
  EXPECT_LE(b.upper - b.lower, 1e-6 * std::abs(optimum));
}

TEST(RigorousBoundsTest, InfeasibilityCertificatesAreProved) {
  // Planted: X11 = −1 with X ⪰ 0 is infeasible (ray y = −1: bᵀy = 1, −A*(y) = E11 ⪰ 0).
  Problem p;
  p.blocks = {{BlockKind::kSymmetric, 2}};
  p.C.add(0, 0, 0, 1);
  p.A.resize(1);
  p.A[0].add(0, 0, 0, 1);
  p.b = VectorXd::Constant(1, -1);
  finish(p);
  const auto planted = delaylmi::sdp::solve(p);
  ASSERT_EQ(planted.status, delaylmi::sdp::Status::kPrimalInfeasible);
  const auto pb = delaylmi::sdp::verify_bounds(p, planted);
  EXPECT_EQ(pb.infeasibility, InfeasibilityProof::kProved) << pb.infeasibility_reason;
  // SDPLIB's four infeasible problems, one certificate kind each way.
  for (const char* name : {"infp1.dat-s", "infp2.dat-s", "infd1.dat-s", "infd2.dat-s"}) {
    const Problem q = delaylmi::sdp::read_sdpa(sdplib(name));
    const auto r = delaylmi::sdp::solve(q);
    ASSERT_TRUE(r.certificate) << name;
    const auto b = delaylmi::sdp::verify_bounds(q, r);
    EXPECT_EQ(b.infeasibility, InfeasibilityProof::kProved) << name << ": " << b.infeasibility_reason;
  }
}

TEST(RigorousBoundsTest, AFalseCertificateIsNotProved) {
  // The planted problem is feasible: no ray can be proved, whatever the solver claimed.
  double optimum = 0;
  const Problem p = planted_problem(&optimum);
  delaylmi::sdp::Result fake;
  fake.status = delaylmi::sdp::Status::kPrimalInfeasible;
  delaylmi::sdp::Certificate c;
  c.kind = delaylmi::sdp::Certificate::Kind::kPrimalInfeasible;
  c.y = p.b / p.b.squaredNorm();  // bᵀy = 1, but A*(y) is not ⪯ 0
  fake.certificate = c;
  EXPECT_EQ(delaylmi::sdp::verify_bounds(p, fake).infeasibility, InfeasibilityProof::kUndecided);
  c.kind = delaylmi::sdp::Certificate::Kind::kDualInfeasible;
  c.X = delaylmi::sdp::zeros(p.blocks);
  c.X.blocks[0](2, 2) = 1.0 / 3;  // <C,X> = 5/3 > 0: not a ray
  fake.certificate = c;
  EXPECT_EQ(delaylmi::sdp::verify_bounds(p, fake).infeasibility, InfeasibilityProof::kUndecided);
}

}  // namespace
