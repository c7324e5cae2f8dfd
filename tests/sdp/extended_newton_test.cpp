// The end game's Newton system in double-double (sdp/src/extended_newton.cpp): the same
// direction as the double system on well-conditioned data, and on data as ill-conditioned as
// a degenerate end game (cond(M) ≈ 1e20) a direction whose defect A(dX) − (b − A(X)) — what
// a full step leaves as primal residual — is still at the rounding of dX to double.
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <sdp/problem.hpp>

#include "extended_newton.hpp"

namespace delaylmi {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using sdp::BlockKind;
using sdp::BlockMatrix;

// Blocks 6 (symmetric), 3 (diagonal), 4 (symmetric) by default; m constraints (at most the
// number of upper-triangle positions of the symmetric blocks: 31 by default) with random
// entries in random blocks, either triangle, and each a dominant entry (5.0) at a position of
// its own (the constraints are independent); constraint `empty` (if ≥ 0) has none.
sdp::Problem random_problem(Index m, std::uint64_t seed, Index empty = -1,
                            std::vector<sdp::BlockSpec> blocks = {{BlockKind::kSymmetric, 6},
                                                                  {BlockKind::kDiagonal, 3},
                                                                  {BlockKind::kSymmetric, 4}}) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  sdp::Problem p;
  p.blocks = std::move(blocks);
  const auto nb = static_cast<Index>(p.blocks.size());
  p.A.resize(static_cast<std::size_t>(m));
  p.b = VectorXd::Zero(m);
  for (Index i = 0; i < m; ++i) {
    p.b[i] = g(rng);
    if (i == empty) continue;
    auto& A = p.A[static_cast<std::size_t>(i)];
    {  // position i of the upper triangles of the symmetric blocks, in block order
      Index t = i, k = 0;
      for (; k < nb; ++k) {
        const auto& spec = p.blocks[static_cast<std::size_t>(k)];
        if (spec.kind == BlockKind::kDiagonal) continue;
        const Index positions = spec.size * (spec.size + 1) / 2;
        if (t < positions) break;
        t -= positions;
      }
      if (k == nb) throw std::invalid_argument("random_problem: m too large for the blocks");
      Index c = 0;
      while (t > c) t -= ++c;  // column c holds positions c(c+1)/2 … c(c+1)/2 + c
      A.add(k, t, c, 5.0);
    }
    for (Index k = 0; k < nb; ++k) {
      if (k != i % nb && u(rng) < 0.5) continue;  // every constraint has some block
      const auto& spec = p.blocks[static_cast<std::size_t>(k)];
      const int count = 1 + static_cast<int>(u(rng) * 4);
      for (int e = 0; e < count; ++e) {
        const auto r = static_cast<Index>(u(rng) * static_cast<double>(spec.size));
        const auto c = spec.kind == BlockKind::kDiagonal
                           ? r
                           : static_cast<Index>(u(rng) * static_cast<double>(spec.size));
        A.add(k, r, c, g(rng));
      }
    }
    A.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "A");
  }
  p.C.add(0, 0, 0, 1.0);
  p.C.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "C");
  p.validate();
  return p;
}

// A positive definite block matrix with eigenvalues spread over [lo, hi] (log-uniform), and
// its inverse; `basis` fixes the eigenvectors of the symmetric blocks (shared by X and Z in
// the ill-conditioned case, as near a complementary solution).
struct Pd {
  BlockMatrix V, Vinv;
};
Pd random_pd(const sdp::Problem& p, double lo, double hi, const std::vector<MatrixXd>& basis,
             bool reverse) {
  Pd out{sdp::zeros(p.blocks), sdp::zeros(p.blocks)};
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    const Index n = p.blocks[k].size;
    VectorXd ev(n);
    for (Index i = 0; i < n; ++i) {
      const double t = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
      ev[i] = std::exp(std::log(lo) + (reverse ? 1 - t : t) * (std::log(hi) - std::log(lo)));
    }
    if (p.blocks[k].kind == BlockKind::kDiagonal) {
      out.V.blocks[k] = ev;
      out.Vinv.blocks[k] = ev.cwiseInverse();
      continue;
    }
    const MatrixXd& Q = basis[k];
    out.V.blocks[k] = Q * ev.asDiagonal() * Q.transpose();
    out.Vinv.blocks[k] = Q * ev.cwiseInverse().asDiagonal() * Q.transpose();
    out.V.blocks[k] = 0.5 * (out.V.blocks[k] + out.V.blocks[k].transpose()).eval();
    out.Vinv.blocks[k] = 0.5 * (out.Vinv.blocks[k] + out.Vinv.blocks[k].transpose()).eval();
  }
  return out;
}

std::vector<MatrixXd> random_bases(const sdp::Problem& p, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  std::vector<MatrixXd> b;
  for (const auto& spec : p.blocks) {
    MatrixXd G(spec.size, spec.size);
    for (Index j = 0; j < G.cols(); ++j) {
      for (Index i = 0; i < G.rows(); ++i) G(i, j) = g(rng);
    }
    const MatrixXd Q = Eigen::HouseholderQR<MatrixXd>(G).householderQ();
    b.push_back(Q);
  }
  return b;
}

BlockMatrix random_symmetric(const sdp::Problem& p, std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> g;
  BlockMatrix V = sdp::zeros(p.blocks);
  for (auto& B : V.blocks) {
    for (Index j = 0; j < B.cols(); ++j) {
      for (Index i = 0; i < B.rows(); ++i) B(i, j) = scale * g(rng);
    }
    if (B.cols() > 1) B = (0.5 * (B + B.transpose())).eval();
  }
  return V;
}

// <A_i, V> in long double over the data's entries, for every i.
std::vector<long double> apply_A_ld(const sdp::Problem& p, const BlockMatrix& V) {
  std::vector<long double> out(p.A.size(), 0.0L);
  for (std::size_t i = 0; i < p.A.size(); ++i) {
    for (const auto& part : p.A[i].parts) {
      const auto& B = V.blocks[static_cast<std::size_t>(part.block)];
      const bool diag = B.cols() == 1;
      for (std::size_t t = 0; t < part.value.size(); ++t) {
        const Index r = part.row[t], c = part.col[t];
        const long double a = part.value[t];
        if (diag) {
          out[i] += a * B(r, 0);
        } else if (r == c) {
          out[i] += a * B(r, c);
        } else {
          out[i] += a * (static_cast<long double>(B(r, c)) + B(c, r));
        }
      }
    }
  }
  return out;
}

BlockMatrix sym_lsr(const BlockMatrix& L, const BlockMatrix& S, const BlockMatrix& R) {
  BlockMatrix out = L;
  for (std::size_t k = 0; k < L.blocks.size(); ++k) {
    if (L.blocks[k].cols() == 1) {
      out.blocks[k] = L.blocks[k].cwiseProduct(S.blocks[k]).cwiseProduct(R.blocks[k]);
    } else {
      const MatrixXd P = L.blocks[k] * S.blocks[k] * R.blocks[k];
      out.blocks[k] = 0.5 * (P + P.transpose());
    }
  }
  return out;
}

/// The data of one Newton system on p: X, Z (with Z⁻¹), the dual residual and the corrector's
/// second-order term.
struct NewtonData {
  Pd X, Z;
  BlockMatrix Rd, second;
};
/// Spectra in [0.5, 2] with independent eigenvectors; Rd ~ 0.1, second-order term ~ 0.01.
NewtonData well_conditioned(const sdp::Problem& p, std::mt19937_64& rng) {
  Pd X = random_pd(p, 0.5, 2.0, random_bases(p, rng), false);
  Pd Z = random_pd(p, 0.5, 2.0, random_bases(p, rng), false);
  BlockMatrix Rd = random_symmetric(p, rng, 0.1);
  BlockMatrix second = random_symmetric(p, rng, 0.01);
  return {std::move(X), std::move(Z), std::move(Rd), std::move(second)};
}
/// Common eigenvectors, eigenvalues 1e-10…1 for X and 1…1e-10 for Z (complementary, as at the
/// end of a degenerate problem): ‖X‖‖Z⁻¹‖ = 1e10 and cond(M) up to ~1e20; Rd ~ 1e-9,
/// second-order term ~ 1e-12.
NewtonData ill_conditioned(const sdp::Problem& p, std::mt19937_64& rng) {
  const auto basis = random_bases(p, rng);
  Pd X = random_pd(p, 1e-10, 1.0, basis, false);
  Pd Z = random_pd(p, 1e-10, 1.0, basis, true);
  BlockMatrix Rd = random_symmetric(p, rng, 1e-9);
  BlockMatrix second = random_symmetric(p, rng, 1e-12);
  return {std::move(X), std::move(Z), std::move(Rd), std::move(second)};
}

// The double-precision Newton system of the solver's HKM direction (dense, by definition).
struct DoubleDirection {
  VectorXd dy;
  BlockMatrix dX;
};
DoubleDirection double_direction(const sdp::Problem& p, const BlockMatrix& L, const BlockMatrix& R,
                                 const BlockMatrix& W, const BlockMatrix& X, const BlockMatrix& Rd,
                                 const BlockMatrix& second, double target) {
  const Index m = p.num_constraints();
  MatrixXd M(m, m);
  for (Index j = 0; j < m; ++j) {
    const BlockMatrix Aj = sdp::to_dense(p.A[static_cast<std::size_t>(j)], p.blocks);
    M.col(j) = sdp::apply_A(p, sym_lsr(L, Aj, R));
  }
  VectorXd rhs = p.b - target * sdp::apply_A(p, W) + sdp::apply_A(p, sym_lsr(L, Rd, R)) +
                 sdp::apply_A(p, second);
  DoubleDirection d;
  d.dy = Eigen::LDLT<MatrixXd>(0.5 * (M + M.transpose())).solve(rhs);
  BlockMatrix dZ = Rd;
  const BlockMatrix Aty = sdp::apply_At(p, d.dy);
  for (std::size_t k = 0; k < dZ.blocks.size(); ++k) dZ.blocks[k] -= Aty.blocks[k];
  const BlockMatrix S = sym_lsr(L, dZ, R);
  d.dX = X;
  for (std::size_t k = 0; k < X.blocks.size(); ++k) {
    d.dX.blocks[k] = target * W.blocks[k] - X.blocks[k] - S.blocks[k] - second.blocks[k];
  }
  return d;
}

// max_i |<A_i, X + dX> − b_i| in long double, relative to 1 + ‖b‖∞.
double defect(const sdp::Problem& p, const BlockMatrix& X, const BlockMatrix& dX) {
  const auto ax = apply_A_ld(p, X);
  const auto adx = apply_A_ld(p, dX);
  long double worst = 0;
  for (std::size_t i = 0; i < ax.size(); ++i) {
    const long double d = ax[i] + adx[i] - p.b[static_cast<Index>(i)];
    worst = std::max(worst, d < 0 ? -d : d);
  }
  return static_cast<double>(worst) / (1 + p.b.lpNorm<Eigen::Infinity>());
}

TEST(ExtendedNewton, MatchesTheDoubleSystemWhenWellConditioned) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    const sdp::Problem p = random_problem(12, seed);
    std::mt19937_64 rng(seed + 100);
    const auto [X, Z, Rd, second] = well_conditioned(p, rng);
    sdp::detail::ExtendedNewton ext(p);
    EXPECT_GT(ext.estimated_work(), 0.0);
    ASSERT_TRUE(ext.factor(X.V, Z.Vinv));
    VectorXd dy;
    BlockMatrix dX, dZ;
    ext.solve(X.V, Z.Vinv, Z.Vinv, X.V, Rd, &second, 0.3, dy, dX, dZ);
    const DoubleDirection d = double_direction(p, X.V, Z.Vinv, Z.Vinv, X.V, Rd, second, 0.3);
    EXPECT_LE((dy - d.dy).norm(), 1e-10 * (1 + d.dy.norm()));
    for (std::size_t k = 0; k < p.blocks.size(); ++k) {
      EXPECT_LE((dX.blocks[k] - d.dX.blocks[k]).norm(), 1e-10 * (1 + d.dX.blocks[k].norm()));
    }
    // dZ = Rd − A*(dy) (to the rounding of the double-double result to double).
    const BlockMatrix Aty = sdp::apply_At(p, dy);
    for (std::size_t k = 0; k < p.blocks.size(); ++k) {
      EXPECT_LE((dZ.blocks[k] - (Rd.blocks[k] - Aty.blocks[k])).norm(), 1e-13);
    }
    EXPECT_LE(defect(p, X.V, dX), 1e-13);
    // The predictor (no second-order term) too.
    ext.solve(X.V, Z.Vinv, Z.Vinv, X.V, Rd, nullptr, 0.0, dy, dX, dZ);
    EXPECT_LE(defect(p, X.V, dX), 1e-13);
  }
}

// On ill-conditioned data (see ill_conditioned): the double-double direction's defect is at
// the rounding of dX to double (each <A_i, dX> perturbed by ~ε·Σ|a|·|dX|). Returns whether
// the double system's defect is more than 100× larger.
bool ill_conditioned_defect_at_rounding(const sdp::Problem& p, std::mt19937_64& rng) {
  const auto [X, Z, Rd, second] = ill_conditioned(p, rng);
  sdp::detail::ExtendedNewton ext(p);
  if (!ext.factor(X.V, Z.Vinv)) {
    ADD_FAILURE() << "M not positive definite in double-double";
    return false;
  }
  VectorXd dy;
  BlockMatrix dX, dZ;
  ext.solve(X.V, Z.Vinv, Z.Vinv, X.V, Rd, &second, 1e-10, dy, dX, dZ);
  double scale = 0;
  for (const auto& B : dX.blocks) scale = std::max(scale, B.cwiseAbs().maxCoeff());
  for (const auto& B : X.V.blocks) scale = std::max(scale, B.cwiseAbs().maxCoeff());
  const double dd = defect(p, X.V, dX);
  EXPECT_LE(dd, 1e-13 * (1 + scale));
  const DoubleDirection d = double_direction(p, X.V, Z.Vinv, Z.Vinv, X.V, Rd, second, 1e-10);
  return defect(p, X.V, d.dX) > 100 * dd;
}

TEST(ExtendedNewton, FullStepLeavesNoPrimalResidualWhenIllConditioned) {
  int double_worse = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937_64 rng(seed + 200);
    if (ill_conditioned_defect_at_rounding(random_problem(12, seed), rng)) ++double_worse;
  }
  // The reason for the double-double system: the double one's defect is far larger here.
  EXPECT_GE(double_worse, 8);
}

// Larger blocks and m = 100: several panels of the blocked Cholesky factorisation, trailing
// columns updated a panel at a time, interleaved sums of M's entries — still the double
// system's direction on well-conditioned data.
const std::vector<sdp::BlockSpec> kLargerBlocks = {
    {BlockKind::kSymmetric, 12}, {BlockKind::kDiagonal, 5}, {BlockKind::kSymmetric, 9}};

TEST(ExtendedNewton, LargerSystemMatchesTheDoubleOne) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const sdp::Problem p = random_problem(100, seed, -1, kLargerBlocks);
    std::mt19937_64 rng(seed + 300);
    const auto [X, Z, Rd, second] = well_conditioned(p, rng);
    sdp::detail::ExtendedNewton ext(p);
    ASSERT_TRUE(ext.factor(X.V, Z.Vinv));
    VectorXd dy;
    BlockMatrix dX, dZ;
    ext.solve(X.V, Z.Vinv, Z.Vinv, X.V, Rd, &second, 0.3, dy, dX, dZ);
    const DoubleDirection d = double_direction(p, X.V, Z.Vinv, Z.Vinv, X.V, Rd, second, 0.3);
    EXPECT_LE((dy - d.dy).norm(), 1e-9 * (1 + d.dy.norm()));
    for (std::size_t k = 0; k < p.blocks.size(); ++k) {
      EXPECT_LE((dX.blocks[k] - d.dX.blocks[k]).norm(), 1e-9 * (1 + d.dX.blocks[k].norm()));
    }
    EXPECT_LE(defect(p, X.V, dX), 1e-13);
  }
}

// The same on the larger blocks and m = 100: the kernels' four-lane paths (blocks of order
// ≥ 8) and several panels of the factor, whose updates are accumulated unnormalised
// (sub_panel, add_panel), keep the defect at the rounding of dX to double.
TEST(ExtendedNewton, LargerSystemLeavesNoPrimalResidualWhenIllConditioned) {
  int double_worse = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937_64 rng(seed + 400);
    const sdp::Problem p = random_problem(100, seed, -1, kLargerBlocks);
    if (ill_conditioned_defect_at_rounding(p, rng)) ++double_worse;
  }
  EXPECT_GE(double_worse, 2);
}

// The run-time check of the AVX2+FMA kernels (its own CPUID/XGETBV test, so that the program
// does not link libgcc's start-up CPU-model constructor) agrees with the compiler's builtin.
TEST(ExtendedNewton, FmaDetectionAgreesWithTheCompilersBuiltin) {
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
  const bool builtin = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  EXPECT_EQ(sdp::detail::ExtendedNewton::fma_kernels_available(), builtin);
#else
  EXPECT_FALSE(sdp::detail::ExtendedNewton::fma_kernels_available());
#endif
}

// The AVX2+FMA kernels and the baseline ones give the same bits (exactly rounded fma either
// way, no contraction, no reordering): the solver's results do not depend on the CPU.
TEST(ExtendedNewton, FmaKernelsGiveTheBaselineNumbersBitForBit) {
  if (!sdp::detail::ExtendedNewton::fma_kernels_available()) {
    GTEST_SKIP() << "this CPU has no AVX2+FMA: only the baseline kernels exist here";
  }
  using Kernels = sdp::detail::ExtendedNewton::Kernels;
  const sdp::Problem p = random_problem(100, 7, -1, kLargerBlocks);
  std::mt19937_64 rng(17);
  // Ill-conditioned (as in the end game), where every last bit of M's factor matters.
  const auto [X, Z, Rd, second] = ill_conditioned(p, rng);
  sdp::detail::ExtendedNewton fast(p, Kernels::kAuto), base(p, Kernels::kBaseline);
  ASSERT_TRUE(fast.factor(X.V, Z.Vinv));
  ASSERT_TRUE(base.factor(X.V, Z.Vinv));
  VectorXd dy1, dy2;
  BlockMatrix dX1, dZ1, dX2, dZ2;
  fast.solve(X.V, Z.Vinv, Z.Vinv, X.V, Rd, &second, 1e-10, dy1, dX1, dZ1);
  base.solve(X.V, Z.Vinv, Z.Vinv, X.V, Rd, &second, 1e-10, dy2, dX2, dZ2);
  EXPECT_TRUE(dy1 == dy2) << "max |Δdy| = " << (dy1 - dy2).cwiseAbs().maxCoeff();
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    EXPECT_TRUE(dX1.blocks[k] == dX2.blocks[k]) << "block " << k;
    EXPECT_TRUE(dZ1.blocks[k] == dZ2.blocks[k]) << "block " << k;
  }
}

TEST(ExtendedNewton, RefusesASingularM) {
  // An empty constraint makes M_ii = 0: not positive definite, say so (the solver keeps its
  // double factor then).
  const sdp::Problem p = random_problem(6, 3, 4);
  std::mt19937_64 rng(5);
  const Pd X = random_pd(p, 0.5, 2.0, random_bases(p, rng), false);
  const Pd Z = random_pd(p, 0.5, 2.0, random_bases(p, rng), false);
  sdp::detail::ExtendedNewton ext(p);
  EXPECT_FALSE(ext.factor(X.V, Z.Vinv));
}

}  // namespace
}  // namespace delaylmi
