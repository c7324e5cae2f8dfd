// Presolve of linear equalities stated as two exactly negated LP rows (YALMIP's SDPA export):
// detection, the reduced problem, and the maps of points and Farkas rays back to the original.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <sdp/sdpa_io.hpp>
#include <sdp/solver.hpp>

#include "../../sdp/src/presolve_equalities.hpp"
#include "support/certify.hpp"
#include "support/random_sdp.hpp"

namespace delaylmi {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using sdp::detail::EqualityPresolve;
using sdp::detail::expand_certificate;
using sdp::detail::expand_solution;
using sdp::detail::presolve_equalities;
using test::certify::rel_error;

constexpr std::uint64_t kSeeds[] = {1, 2, 3, 5, 8};

std::filesystem::path spec_file(const char* name) {
  return std::filesystem::path(DELAYLMI_TEST_DATA_DIR) / "specs" / name;
}

/// Problem data written densely, to edit rows and blocks by hand: A[i][k] is block k of A_i
/// and C[k] block k of C, as full matrices (diagonal blocks as diagonal matrices).
struct DenseData {
  std::vector<sdp::BlockSpec> blocks;
  std::vector<std::vector<MatrixXd>> A;
  std::vector<MatrixXd> C;
  VectorXd b;

  static DenseData from(const sdp::Problem& p) {
    DenseData d;
    d.blocks = p.blocks;
    d.b = p.b;
    for (std::size_t k = 0; k < p.blocks.size(); ++k) {
      d.C.push_back(test::certify::dense_block(p.C, p, k));
    }
    for (const auto& Ai : p.A) {
      d.A.emplace_back();
      for (std::size_t k = 0; k < p.blocks.size(); ++k) {
        d.A.back().push_back(test::certify::dense_block(Ai, p, k));
      }
    }
    return d;
  }
  [[nodiscard]] Index m() const { return b.size(); }
  [[nodiscard]] sdp::Problem problem() const {
    sdp::Problem p;
    p.blocks = blocks;
    p.b = b;
    p.A.resize(A.size());
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const bool diag = blocks[k].kind == sdp::BlockKind::kDiagonal;
      test::random_sdp::add_dense(p.C, static_cast<Index>(k), C[k], diag);
      for (std::size_t i = 0; i < A.size(); ++i) {
        test::random_sdp::add_dense(p.A[i], static_cast<Index>(k), A[i][k], diag);
      }
    }
    p.C.canonicalize(sdp::SparseSymMatrix::Duplicates::kReject, "C");
    for (auto& Ai : p.A) Ai.canonicalize(sdp::SparseSymMatrix::Duplicates::kReject, "A");
    p.validate();
    return p;
  }
  /// Inserts a diagonal block of size n (all zero) before block k.
  void insert_lp_block(std::size_t k, Index n) {
    const auto at = static_cast<std::ptrdiff_t>(k);
    blocks.insert(blocks.begin() + at, {sdp::BlockKind::kDiagonal, n});
    C.insert(C.begin() + at, MatrixXd::Zero(n, n));
    for (auto& Ai : A) Ai.insert(Ai.begin() + at, MatrixXd::Zero(n, n));
  }
  /// Appends one zero row to diagonal block k; returns its position.
  Index grow_lp_block(std::size_t k) {
    const Index n = blocks[k].size++;
    auto grow = [n](MatrixXd& M) {
      M.conservativeResize(n + 1, n + 1);
      M.row(n).setZero();
      M.col(n).setZero();
    };
    grow(C[k]);
    for (auto& Ai : A) grow(Ai[k]);
    return n;
  }
  /// Row t of diagonal block k: A_i = a_i, C = c.
  void set_lp_row(std::size_t k, Index t, const VectorXd& a, double c) {
    C[k](t, t) = c;
    for (Index i = 0; i < m(); ++i) A[static_cast<std::size_t>(i)][k](t, t) = a[i];
  }
  /// The equality aᵀy = c as the rows (k⁺, t⁺) and (k⁻, t⁻) with exactly negated data.
  void set_equality(
      std::size_t kp, Index tp, std::size_t km, Index tm, const VectorXd& a, double c) {
    set_lp_row(kp, tp, a, c);
    set_lp_row(km, tm, -a, -c);
  }
};

/// y* of random_sdp::planted_optimum read off its diagonal block k: rows t < max(1, n/2) have
/// Z*_t = 0 there, so C_t = Σ_i y*_i A_i[t]. Needs at least m such rows (then y* is unique).
VectorXd planted_y(const DenseData& d, std::size_t k) {
  const Index r = std::max<Index>(1, d.blocks[k].size / 2);
  MatrixXd E(r, d.m());
  VectorXd rhs(r);
  for (Index t = 0; t < r; ++t) {
    rhs[t] = d.C[k](t, t);
    for (Index i = 0; i < d.m(); ++i) E(t, i) = d.A[static_cast<std::size_t>(i)][k](t, t);
  }
  return E.colPivHouseholderQr().solve(rhs);
}

VectorXd random_vector(Index n, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  VectorXd v(n);
  for (Index i = 0; i < n; ++i) v[i] = g(rng);
  return v;
}

/// Solves the reduced problem, expands, and certifies the point on the original problem.
///
/// The map keeps the absolute residuals and gap (‖A(X) − b‖ = ‖A'(X') − b'‖, the dual
/// residual is unchanged on the kept rows and 0 on the removed ones, and both objectives move
/// by objective_offset), but the relative measures are normalised by 1 + ‖b‖, 1 + ‖C‖ and
/// 1 + |pobj| + |dobj|, which the elimination changes. So the reduced problem is solved to the
/// tolerances that give 1e-8 on the original normalisation.
void expect_expanded_optimum(const EqualityPresolve& pre,
                             const sdp::Problem& original,
                             double optimal_value) {
  constexpr double kTol = 1e-8;  // the solver's default, required on the original problem
  const double reduced_value = optimal_value - pre.objective_offset;
  sdp::Settings settings;
  settings.tol_gap_rel =
      kTol * std::min(1.0, (1 + 2 * std::abs(optimal_value)) / (1 + 2 * std::abs(reduced_value)));
  settings.tol_feas_rel =
      kTol *
      std::min({1.0,
                (1 + original.b.norm()) / (1 + pre.reduced.b.norm()),
                (1 + sdp::frobenius_norm(original.C)) / (1 + sdp::frobenius_norm(pre.reduced.C))});
  const sdp::Result r = sdp::solve(pre.reduced, settings);
  ASSERT_EQ(r.status, sdp::Status::kOptimal) << r.info.message;
  const sdp::Solution s = expand_solution(pre, original, *r.solution);
  ASSERT_EQ(s.y.size(), original.num_constraints());
  const auto c = test::certify::optimality(original, s);
  EXPECT_LE(c.primal_infeasibility_rel, kTol);
  EXPECT_LE(c.dual_infeasibility_rel, kTol);
  EXPECT_LE(c.gap_rel, kTol);
  EXPECT_GE(std::min(c.min_eig_X, c.min_eig_Z), -1e-10);
  EXPECT_LE(rel_error(s.primal_objective, optimal_value), 1e-7);
  EXPECT_LE(rel_error(s.dual_objective, optimal_value), 1e-7);
  // The returned objectives are those of the original data (recomputed independently), and
  // differ from the reduced ones by the offset: c·n·eps on the scale of the summed terms
  // (Cauchy-Schwarz bounds Σ|C_ij X_ij| by ‖C‖‖X‖).
  const double pscale = 1 + sdp::frobenius_norm(original.C) * sdp::frobenius_norm(s.X);
  const double dscale = 1 + original.b.norm() * s.y.norm() + std::abs(pre.objective_offset);
  EXPECT_NEAR(s.primal_objective, c.primal_objective, 1e-13 * pscale);
  EXPECT_NEAR(s.dual_objective, c.dual_objective, 1e-13 * dscale);
  EXPECT_NEAR(s.dual_objective, r.solution->dual_objective + pre.objective_offset, 1e-13 * dscale);
  // Z vanishes exactly on the rows of every eliminated equality; X is λ⁺, λ⁻ there. The
  // step's rows are in the numbering of the problem before it, which for the first step is
  // the original one.
  const auto& first = pre.steps.front();
  EXPECT_EQ(s.Z.blocks[static_cast<std::size_t>(first.block_plus)](first.position_plus, 0), 0.0);
  EXPECT_EQ(s.Z.blocks[static_cast<std::size_t>(first.block_minus)](first.position_minus, 0), 0.0);
  const double xp = s.X.blocks[static_cast<std::size_t>(first.block_plus)](first.position_plus, 0);
  const double xm =
      s.X.blocks[static_cast<std::size_t>(first.block_minus)](first.position_minus, 0);
  EXPECT_EQ(std::min(xp, xm), 0.0);
  EXPECT_GE(std::max(xp, xm), 0.0);
}

TEST(PresolveTest, Tc2TraceEqualityIsOnePair) {
  const sdp::Problem p = sdp::read_sdpa(spec_file("tc2_analysis_21.dat-s"));
  const EqualityPresolve pre = presolve_equalities(p);
  ASSERT_EQ(pre.steps.size(), 1u);
  const auto& step = pre.steps[0];
  // SDPA positions 6 and 7 of block 7: F_1 = −1 at position 6, so A_1 = +1 (the plus row),
  // and F_0 = −16 there, so c = 16: tr(P) = 16.
  EXPECT_EQ(step.block_plus, 6);
  EXPECT_EQ(step.position_plus, 5);
  EXPECT_EQ(step.block_minus, 6);
  EXPECT_EQ(step.position_minus, 6);
  EXPECT_EQ(step.c, 16.0);
  EXPECT_EQ(step.a[0], 1.0);
  EXPECT_EQ(std::abs(step.a[step.variable]), step.a.cwiseAbs().maxCoeff());
  EXPECT_NO_THROW(pre.reduced.validate());
  EXPECT_EQ(pre.reduced.num_constraints(), p.num_constraints() - 1);
  ASSERT_EQ(pre.reduced.blocks.size(), p.blocks.size());
  for (std::size_t k = 0; k + 1 < p.blocks.size(); ++k) {
    EXPECT_EQ(pre.reduced.blocks[k].kind, p.blocks[k].kind);
    EXPECT_EQ(pre.reduced.blocks[k].size, p.blocks[k].size);
  }
  EXPECT_EQ(pre.reduced.blocks[6].kind, sdp::BlockKind::kDiagonal);
  EXPECT_EQ(pre.reduced.blocks[6].size, p.blocks[6].size - 2);
  // The presolve of the reduced problem finds nothing more.
  EXPECT_TRUE(presolve_equalities(pre.reduced).empty());
}

TEST(PresolveTest, Tc2ReducedProblemSolvesToCsdpValue) {
  const sdp::Problem p = sdp::read_sdpa(spec_file("tc2_analysis_21.dat-s"));
  const EqualityPresolve pre = presolve_equalities(p);
  const sdp::Result r = sdp::solve(pre.reduced);
  ASSERT_EQ(r.status, sdp::Status::kOptimal) << r.info.message;
  const sdp::Solution s = expand_solution(pre, p, *r.solution);
  const auto c = test::certify::optimality(p, s);
  EXPECT_LE(c.primal_infeasibility_rel, 1e-8);
  EXPECT_LE(c.dual_infeasibility_rel, 1e-8);
  EXPECT_LE(c.gap_rel, 1e-8);
  EXPECT_GE(c.min_eig_Z, 0.0);  // the LMI holds at the returned point
  EXPECT_GE(c.min_eig_X, 0.0);
  // μ = −t = bᵀy (SDPA-P objective cᵀx = −bᵀy = t). As in spec_instances_test: CSDP
  // 0.128264, cvxopt 0.128253; they agree to about 1e-4 relative.
  EXPECT_NEAR(s.dual_objective, 0.12826, 2e-5);
}

TEST(PresolveTest, PlantedOptimumWithEqualityIsRecovered) {
  for (const std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const auto planted = test::random_sdp::planted_optimum({.blocks = {5, -12}, .m = 6}, seed);
    DenseData d = DenseData::from(planted.problem);
    const VectorXd y_star = planted_y(d, 1);
    std::mt19937_64 rng(seed + 1000);
    const VectorXd a = random_vector(d.m(), rng);
    // X* = 0 and Z* = c − aᵀy* = 0 on the new rows: the planted optimum stays optimal.
    const Index t0 = d.grow_lp_block(1);
    const Index t1 = d.grow_lp_block(1);
    d.set_equality(1, t1, 1, t0, a, a.dot(y_star));
    const sdp::Problem original = d.problem();

    const EqualityPresolve pre = presolve_equalities(original);
    ASSERT_EQ(pre.steps.size(), 1u);
    EXPECT_NO_THROW(pre.reduced.validate());
    EXPECT_EQ(pre.reduced.num_constraints(), original.num_constraints() - 1);
    EXPECT_EQ(pre.reduced.blocks[1].size, 12);
    expect_expanded_optimum(pre, original, planted.optimal_value);
  }
}

TEST(PresolveTest, TwoEqualitiesAcrossBlocksAndAnEmptiedBlock) {
  for (const std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const auto planted = test::random_sdp::planted_optimum({.blocks = {4, -12, 3}, .m = 6}, seed);
    DenseData d = DenseData::from(planted.problem);
    const VectorXd y_star = planted_y(d, 1);
    std::mt19937_64 rng(seed + 2000);
    std::uniform_real_distribution<double> omega(0.5, 2.0);
    // Blocks: [S4, LP2 (equality 2 only), LP13 (12 + minus row of equality 1),
    //          LP3 (generic, plus row of equality 1, generic), S3].
    d.insert_lp_block(2, 3);
    for (const Index t : {Index{0}, Index{2}}) {  // X* = 0, Z* = ω > 0
      const VectorXd g = random_vector(d.m(), rng);
      d.set_lp_row(2, t, g, g.dot(y_star) + omega(rng));
    }
    const Index t_minus = d.grow_lp_block(1);
    const VectorXd a1 = random_vector(d.m(), rng);
    d.set_equality(2, 1, 1, t_minus, a1, a1.dot(y_star));
    d.insert_lp_block(1, 2);
    const VectorXd a2 = random_vector(d.m(), rng);
    d.set_equality(1, 1, 1, 0, a2, a2.dot(y_star));
    const sdp::Problem original = d.problem();
    ASSERT_EQ(original.blocks.size(), 5u);

    const EqualityPresolve pre = presolve_equalities(original);
    ASSERT_EQ(pre.steps.size(), 2u);
    EXPECT_NO_THROW(pre.reduced.validate());
    EXPECT_EQ(pre.reduced.num_constraints(), original.num_constraints() - 2);
    ASSERT_EQ(pre.reduced.blocks.size(), 4u);
    const Index sizes[] = {4, 12, 2, 3};
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(pre.reduced.blocks[k].size, sizes[k]);
    int across = 0, emptied = 0;
    for (const auto& step : pre.steps) {
      across += step.block_plus != step.block_minus ? 1 : 0;
      emptied += static_cast<int>(step.removed_blocks.size());
    }
    EXPECT_EQ(across, 1);
    EXPECT_EQ(emptied, 1);
    expect_expanded_optimum(pre, original, planted.optimal_value);
  }
}

/// A problem with a planted (P) Farkas ray y0 (A*(y0) ≺ 0 off the pair rows, bᵀy0 = 1) and
/// the equality aᵀy = c with aᵀy0 = 0 as the rows (block 1, 1) and (block 2, 0): any primal
/// ray must satisfy aᵀy = 0 there.
struct PlantedRay {
  sdp::Problem problem;
  VectorXd y;          // (P) ray
  sdp::BlockMatrix X;  // (D) ray
};

DenseData ray_shape(Index m, std::mt19937_64& rng) {
  DenseData d;
  d.blocks = {{sdp::BlockKind::kSymmetric, 3},
              {sdp::BlockKind::kDiagonal, 4},
              {sdp::BlockKind::kDiagonal, 2}};
  d.b = random_vector(m, rng);
  for (Index i = 0; i <= m; ++i) {
    std::vector<MatrixXd> blocks;
    for (const auto& spec : d.blocks) {
      const bool diag = spec.kind == sdp::BlockKind::kDiagonal;
      MatrixXd S = test::random_sdp::random_sym(spec.size, diag, 1.0, rng);
      if (diag) S = MatrixXd(S.diagonal().asDiagonal());
      blocks.push_back(S);
    }
    (i < m ? d.A.emplace_back() : d.C) = blocks;
  }
  return d;
}

PlantedRay planted_primal_ray(std::uint64_t seed) {
  constexpr Index m = 5;
  std::mt19937_64 rng(seed);
  DenseData d = ray_shape(m, rng);
  const VectorXd y0 = random_vector(m, rng) + VectorXd::Constant(m, 0.1);
  // A_{m−1} makes Σ y0_i A_i = −S with S ≻ 0 in every block.
  for (std::size_t k = 0; k < d.blocks.size(); ++k) {
    const Index n = d.blocks[k].size;
    MatrixXd sum = MatrixXd::Zero(n, n);
    for (Index i = 0; i < m; ++i) sum += y0[i] * d.A[static_cast<std::size_t>(i)][k];
    MatrixXd S = test::random_sdp::random_sym(n, false, 1.0, rng);
    S = S * S.transpose() + MatrixXd::Identity(n, n);
    if (d.blocks[k].kind == sdp::BlockKind::kDiagonal) S = MatrixXd(S.diagonal().asDiagonal());
    d.A[m - 1][k] -= (S + sum) / y0[m - 1];
  }
  VectorXd a = random_vector(m, rng);
  a -= a.dot(y0) / y0.squaredNorm() * y0;  // aᵀy0 = 0 (to rounding)
  d.set_equality(1, 1, 2, 0, a, 0.7);
  d.b += (1.0 - d.b.dot(y0)) / y0.squaredNorm() * y0;  // bᵀy0 = 1
  return {d.problem(), y0, {}};
}

/// A problem with a planted (D) Farkas ray X0 ≻ 0 off the pair rows (X0 = 0.7 and 0.2 on
/// them), A(X0) = 0, <C, X0> = −1, and the equality rows at (block 1, 1) and (block 2, 0).
PlantedRay planted_dual_ray(std::uint64_t seed) {
  constexpr Index m = 5;
  std::mt19937_64 rng(seed);
  DenseData d = ray_shape(m, rng);
  const VectorXd a = random_vector(m, rng);
  d.set_equality(1, 1, 2, 0, a, 0.3);
  std::vector<MatrixXd> X0;
  double norm2 = 0;  // ‖X0‖² off the pair rows
  for (const auto& spec : d.blocks) {
    const bool diag = spec.kind == sdp::BlockKind::kDiagonal;
    MatrixXd S = test::random_sdp::random_sym(spec.size, diag, 1.0, rng);
    S = S * S.transpose() + MatrixXd::Identity(spec.size, spec.size);
    if (diag) S = MatrixXd(S.diagonal().asDiagonal());
    X0.push_back(S);
  }
  X0[1](1, 1) = 0;
  X0[2](0, 0) = 0;
  for (const auto& S : X0) norm2 += S.squaredNorm();
  // Make <M, X0> = target for M = A_i (target 0) and C (target −1), changing M off the pair
  // rows only (X0 vanishes there, so the pair rows keep their exact data).
  auto project = [&](std::vector<MatrixXd>& M, double pair_part, double target) {
    double ip = pair_part;
    for (std::size_t k = 0; k < M.size(); ++k) ip += M[k].cwiseProduct(X0[k]).sum();
    for (std::size_t k = 0; k < M.size(); ++k) M[k] -= (ip - target) / norm2 * X0[k];
  };
  for (Index i = 0; i < m; ++i) {
    project(d.A[static_cast<std::size_t>(i)], a[i] * (0.7 - 0.2), 0.0);
  }
  project(d.C, 0.3 * (0.7 - 0.2), -1.0);
  X0[1](1, 1) = 0.7;
  X0[2](0, 0) = 0.2;
  PlantedRay out{d.problem(), {}, {}};
  for (std::size_t k = 0; k < X0.size(); ++k) {
    out.X.blocks.push_back(
        d.blocks[k].kind == sdp::BlockKind::kDiagonal ? MatrixXd(X0[k].diagonal()) : X0[k]);
  }
  return out;
}

TEST(PresolveTest, PrimalRayExpandsToACertificate) {
  for (const std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const PlantedRay planted = planted_primal_ray(seed);
    const sdp::Problem& original = planted.problem;
    const auto check0 = test::certify::primal_infeasibility(original, planted.y);
    ASSERT_LE(check0.lambda_max, 1e-12);  // the planted ray is one (c·n·eps)
    const EqualityPresolve pre = presolve_equalities(original);
    ASSERT_EQ(pre.steps.size(), 1u);
    // The reduced ray by hand: y0 without its entry j (then aᵀy0 = 0 restores y0_j).
    const Index j = pre.steps[0].variable;
    sdp::Certificate reduced;
    reduced.kind = sdp::Certificate::Kind::kPrimalInfeasible;
    reduced.y.resize(original.num_constraints() - 1);
    for (Index i = 0, t = 0; i < original.num_constraints(); ++i) {
      if (i != j) reduced.y[t++] = planted.y[i];
    }
    const auto on_reduced = test::certify::primal_infeasibility(pre.reduced, reduced.y);
    ASSERT_NEAR(on_reduced.b_dot_y, 1.0, 1e-12);
    ASSERT_LT(on_reduced.lambda_max, 0.0);

    const sdp::Certificate cert = expand_certificate(pre, original, reduced);
    EXPECT_EQ(cert.kind, sdp::Certificate::Kind::kPrimalInfeasible);
    ASSERT_EQ(cert.y.size(), original.num_constraints());
    const auto c = test::certify::primal_infeasibility(original, cert.y);
    EXPECT_NEAR(c.b_dot_y, 1.0, 1e-12);
    EXPECT_LE(c.lambda_max, 1e-12);  // 0 up to rounding on the two equality rows
    EXPECT_NEAR(cert.violation, std::max(c.lambda_max, 0.0), 1e-14);
    EXPECT_LE((cert.y - planted.y).norm(), 1e-12 * planted.y.norm());
  }
}

TEST(PresolveTest, DualRayExpandsToACertificate) {
  for (const std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const PlantedRay planted = planted_dual_ray(seed);
    const sdp::Problem& original = planted.problem;
    const auto check0 = test::certify::dual_infeasibility(original, planted.X);
    ASSERT_NEAR(check0.c_dot_x, -1.0, 1e-12);
    ASSERT_LE(check0.norm_AX, 1e-12);
    const EqualityPresolve pre = presolve_equalities(original);
    ASSERT_EQ(pre.steps.size(), 1u);
    const auto& step = pre.steps[0];
    ASSERT_NE(step.block_plus, step.block_minus);
    // The reduced ray by hand: X0 without the two rows (any (D) ray restricts to one).
    sdp::Certificate reduced;
    reduced.kind = sdp::Certificate::Kind::kDualInfeasible;
    reduced.X = planted.X;
    auto drop_row = [&](std::size_t k, Index t) {
      auto& B = reduced.X.blocks[k];
      const Index n = B.rows();
      B.middleRows(t, n - t - 1) = B.bottomRows(n - t - 1).eval();
      B.conservativeResize(n - 1, 1);
    };
    drop_row(1, 1);
    drop_row(2, 0);
    const auto on_reduced = test::certify::dual_infeasibility(pre.reduced, reduced.X);
    ASSERT_NEAR(on_reduced.c_dot_x, -1.0, 1e-12);
    ASSERT_LE(on_reduced.norm_AX, 1e-12);
    ASSERT_GT(on_reduced.min_eig_X, 0.0);

    const sdp::Certificate cert = expand_certificate(pre, original, reduced);
    EXPECT_EQ(cert.kind, sdp::Certificate::Kind::kDualInfeasible);
    const auto c = test::certify::dual_infeasibility(original, cert.X);
    EXPECT_NEAR(c.c_dot_x, -1.0, 1e-12);
    EXPECT_LE(c.norm_AX, 1e-12);
    EXPECT_GE(c.min_eig_X, 0.0);
    EXPECT_NEAR(cert.violation, c.norm_AX, 1e-14);
    // λ = X0_plus − X0_minus = ±0.5 is put on one row, the other is 0.
    const double xp =
        cert.X.blocks[static_cast<std::size_t>(step.block_plus)](step.position_plus, 0);
    const double xm =
        cert.X.blocks[static_cast<std::size_t>(step.block_minus)](step.position_minus, 0);
    EXPECT_EQ(std::min(xp, xm), 0.0);
    EXPECT_NEAR(std::abs(xp - xm), 0.5, 1e-12);
  }
}

TEST(PresolveTest, NoPairsLeavesTheProblemAlone) {
  for (const std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const auto planted = test::random_sdp::planted_optimum({.blocks = {4, -6, -3}, .m = 5}, seed);
    const EqualityPresolve pre = presolve_equalities(planted.problem);
    EXPECT_TRUE(pre.empty());
    EXPECT_EQ(pre.objective_offset, 0.0);
    // Not copied: with no pair the original problem applies, and expanding is the identity.
    EXPECT_TRUE(pre.reduced.blocks.empty());
    EXPECT_EQ(pre.reduced.num_constraints(), 0);
    const sdp::Result r = sdp::solve(planted.problem);
    ASSERT_EQ(r.status, sdp::Status::kOptimal) << r.info.message;
    const sdp::Solution s = expand_solution(pre, planted.problem, *r.solution);
    EXPECT_EQ(s.y, r.solution->y);
    EXPECT_LE(rel_error(s.primal_objective, planted.optimal_value), 1e-7);
  }
}

TEST(PresolveTest, OnlyExactNegatedPairsWithNonzeroACount) {
  std::mt19937_64 rng(7);
  const auto planted = test::random_sdp::planted_optimum({.blocks = {3, -4}, .m = 4}, 7);
  const DenseData base = DenseData::from(planted.problem);
  const VectorXd a = random_vector(base.m(), rng);
  auto with_rows = [&](const std::vector<std::pair<VectorXd, double>>& rows) {
    DenseData d = base;
    for (const auto& [row, c] : rows) d.set_lp_row(1, d.grow_lp_block(1), row, c);
    return d.problem();
  };
  // One bit off in one coefficient: not an equality.
  VectorXd off = -a;
  off[2] = std::nextafter(off[2], 0.0);
  EXPECT_TRUE(presolve_equalities(with_rows({{a, 1.5}, {off, -1.5}})).empty());
  // C not negated.
  EXPECT_TRUE(presolve_equalities(with_rows({{a, 1.5}, {-a, 1.5}})).empty());
  // Equal rows (same sign) are no equality.
  EXPECT_TRUE(presolve_equalities(with_rows({{a, 1.5}, {a, 1.5}})).empty());
  // a = 0: 0 ≤ c and 0 ≤ −c is left to the interior-point method.
  const VectorXd zero = VectorXd::Zero(base.m());
  EXPECT_TRUE(presolve_equalities(with_rows({{zero, 1.5}, {zero, -1.5}})).empty());
  // C = 0 on both rows pairs; each row is used once: two plus copies and one minus row give
  // one equality, and the spare copy stays.
  const EqualityPresolve pre = presolve_equalities(with_rows({{a, 0.0}, {-a, 0.0}, {a, 0.0}}));
  ASSERT_EQ(pre.steps.size(), 1u);
  EXPECT_EQ(pre.steps[0].c, 0.0);
  EXPECT_EQ(pre.reduced.blocks[1].size, 5);
  EXPECT_NO_THROW(pre.reduced.validate());
}

}  // namespace
}  // namespace delaylmi
