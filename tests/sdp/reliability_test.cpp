// Regressions of the solver defects of issue 29: false infeasibility certificates from nearly
// dependent constraints, tolerances and limits out of range, the time-limit status, memory
// refused before allocating, messages in the file's convention, stalls reported honestly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include <sdp/sdpa_io.hpp>
#include <sdp/solver.hpp>

#include "support/random_sdp.hpp"

namespace {

using namespace delaylmi;
using sdp::Status;

std::filesystem::path data(const std::string& name) {
  return std::filesystem::path(DELAYLMI_TEST_DATA_DIR) / "reliability" / name;
}

sdp::Settings with_tol(double tol) {
  sdp::Settings s;
  s.tol_gap_rel = s.tol_feas_rel = s.tol_infeas = tol;
  return s;
}

bool infeasibility_verdict(Status s) {
  return s == Status::kPrimalInfeasible || s == Status::kDualInfeasible;
}

// A_1 = diag(1, 0), A_2 = diag(1, 1e-7): the scaled Gram pivot is 1e-14, below the presolve's
// dependency threshold, and the right-hand sides are "inconsistent" — but the rows are
// independent and the problem feasible (optimum −1 − 0.5/1e-7). The presolve used to return
// the Farkas ray (violation 2e-7, never compared with a tolerance) as a certificate.
TEST(ReliabilityTest, NearlyDependentRowsAreSolvedNotDeclaredInfeasible) {
  for (const auto& [file, optimum] : {std::pair{"near_dependent_1e-7.dat-s", -1 - 0.5 / 1e-7},
                                      std::pair{"near_dependent_1e-8.dat-s", -1 - 0.5 / 1e-8}}) {
    const sdp::Problem p = sdp::read_sdpa(data(file));
    for (const double tol : {1e-8, 1e-6}) {
      const sdp::Result r = sdp::solve(p, with_tol(tol));
      EXPECT_FALSE(infeasibility_verdict(r.status))
          << file << " tol " << tol << ": " << r.status << ": " << r.info.message;
      if (r.status == Status::kOptimal) {
        const sdp::SdpaReport rep = sdp::to_sdpa_convention(r);
        EXPECT_NEAR(rep.primal_objective, optimum, 1e-5 * std::abs(optimum)) << file;
      }
    }
    EXPECT_EQ(sdp::solve(p).status, Status::kOptimal) << file;
  }
}

// Exactly dependent rows (A_2 = 2 A_1) with inconsistent right-hand sides are still certified
// infeasible by the presolve: the ray's violation is 0, not just small.
TEST(ReliabilityTest, ExactlyDependentInconsistentRowsAreInfeasible) {
  sdp::Problem p;
  p.blocks = {{sdp::BlockKind::kSymmetric, 2}};
  p.A.resize(2);
  p.A[0].add(0, 0, 0, 1.0);
  p.A[0].add(0, 0, 1, 0.5);
  p.A[1].add(0, 0, 0, 2.0);
  p.A[1].add(0, 0, 1, 1.0);
  for (auto& A : p.A) A.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "A");
  p.C.add(0, 0, 0, 1.0);
  p.C.add(0, 1, 1, 1.0);
  p.C.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "C");
  p.b = Eigen::Vector2d(1.0, 3.0);
  const sdp::Result r = sdp::solve(p);
  ASSERT_EQ(r.status, Status::kPrimalInfeasible) << r.info.message;
  ASSERT_TRUE(r.certificate);
  EXPECT_LE(r.certificate->violation, 1e-14);
}

// Planted optima (known value) rescaled by a random diagonal congruence per block
// (d in 10^[−3, 3]: entries of D A D over 12 orders of magnitude) and random constraint
// scalings s_i in 10^[−6, 6], some with a nearly dependent extra row A_0 + δR (δ in
// 10^[−10, −6], consistent: b from X*). Every verdict is the right optimum or an honest
// failure, never an infeasibility, at --tol 1e-8 and 1e-6.
TEST(ReliabilityTest, RescaledPlantedOptimaNeverGetAnInfeasibilityVerdict) {
  constexpr std::uint64_t kSeeds = 24;
  int optimal = 0;
  int runs = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    test::random_sdp::Spec spec;
    spec.blocks = {3, -2};
    spec.m = 4;
    test::random_sdp::Planted planted = test::random_sdp::planted_optimum(spec, 1000 + seed);
    sdp::Problem& p = planted.problem;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    if (seed % 2 == 0) {  // a nearly dependent row: A_0 + δR on block 0, b from X*
      const double delta = std::pow(10.0, -10 + 4 * u(rng));
      sdp::SparseSymMatrix A = p.A[0];
      const Eigen::MatrixXd R = test::random_sdp::random_sym(3, false, 1.0, rng);
      test::random_sdp::add_dense(A, 0, delta * R, false);
      A.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "A");
      double bi = 0;
      for (const auto& part : A.parts) {
        const Eigen::MatrixXd& X = planted.X_star[static_cast<std::size_t>(part.block)];
        for (std::size_t t = 0; t < part.value.size(); ++t) {
          const auto r = part.row[t];
          const auto c = part.col[t];
          bi += (r == c ? 1.0 : 2.0) * part.value[t] * X(r, c);
        }
      }
      p.A.push_back(A);
      p.b.conservativeResize(p.b.size() + 1);
      p.b[p.b.size() - 1] = bi;
    }
    std::vector<Eigen::VectorXd> d(p.blocks.size());
    for (std::size_t k = 0; k < p.blocks.size(); ++k) {
      d[k].resize(p.blocks[k].size);
      for (auto& v : d[k]) v = std::pow(10.0, -3 + 6 * u(rng));
    }
    auto congruence = [&](sdp::SparseSymMatrix& S, double s) {
      for (auto& part : S.parts) {
        const auto& dk = d[static_cast<std::size_t>(part.block)];
        for (std::size_t t = 0; t < part.value.size(); ++t) {
          part.value[t] *= s * dk[part.row[t]] * dk[part.col[t]];
        }
      }
    };
    for (std::size_t i = 0; i < p.A.size(); ++i) {
      const double s = std::pow(10.0, -6 + 12 * u(rng));
      congruence(p.A[i], s);
      p.b[static_cast<Eigen::Index>(i)] *= s;
    }
    congruence(p.C, 1.0);
    for (const double tol : {1e-8, 1e-6}) {
      const sdp::Result r = sdp::solve(p, with_tol(tol));
      ++runs;
      ASSERT_FALSE(infeasibility_verdict(r.status))
          << "seed " << seed << " tol " << tol << ": " << r.status << ": " << r.info.message;
      ASSERT_TRUE(r.status == Status::kOptimal || r.status == Status::kNumericalProblems ||
                  r.status == Status::kMaxIterations)
          << "seed " << seed << ": " << r.status << ": " << r.info.message;
      if (r.status == Status::kOptimal) {
        ++optimal;
        EXPECT_NEAR(r.info.primal_objective, planted.optimal_value,
                    1e3 * tol * (1 + std::abs(planted.optimal_value)))
            << "seed " << seed << " tol " << tol;
      }
    }
  }
  // Most are solved: the family is badly scaled, not hard.
  EXPECT_GE(optimal, runs / 2);
}

// Tolerances outside (0, 1e-2] and a time limit of 0, below 0 or NaN are refused by name,
// with the bounds printed as numbers a person reads. (--tol 0.9 used to end
// primal_infeasible at iteration 0.)
TEST(ReliabilityTest, SettingsOutOfRangeAreRefused) {
  const sdp::Problem p = sdp::read_sdpa(data("tiny_feasible_opt2.dat-s"));
  for (const double tol : {0.9, 10.0, 0.0, -1e-8, std::nan("")}) {
    const sdp::Result r = sdp::solve(p, with_tol(tol));
    EXPECT_EQ(r.status, Status::kInvalidInput) << tol;
    EXPECT_NE(r.info.message.find("tol_gap_rel"), std::string::npos) << r.info.message;
    EXPECT_NE(r.info.message.find("(0, 0.01]"), std::string::npos) << r.info.message;
  }
  EXPECT_EQ(sdp::solve(p, with_tol(1e-2)).status, Status::kOptimal);
  for (const double t : {0.0, -1.0, std::nan("")}) {
    sdp::Settings s;
    s.time_limit_seconds = t;
    const sdp::Result r = sdp::solve(p, s);
    EXPECT_EQ(r.status, Status::kInvalidInput) << t;
    EXPECT_NE(r.info.message.find("time_limit_seconds"), std::string::npos) << r.info.message;
  }
  sdp::Settings s;
  s.max_memory_bytes = -1;
  EXPECT_EQ(sdp::solve(p, s).status, Status::kInvalidInput);
  s = {};
  s.extended_max_work = -std::numeric_limits<double>::max();
  const sdp::Result r = sdp::solve(p, s);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_LT(r.info.message.size(), 200u) << r.info.message;
}

// A run stopped by the time limit has its own status (it used to be max_iterations with
// "time limit" in the message, which solve() then tested as a string).
TEST(ReliabilityTest, TimeLimitHasItsOwnStatus) {
  const sdp::Problem p = sdp::read_sdpa(data("stall_sparse_050.dat-s"));
  sdp::Settings s;
  s.time_limit_seconds = 1e-9;
  const sdp::Result r = sdp::solve(p, s);
  EXPECT_EQ(r.status, Status::kTimeLimit) << r.info.message;
  EXPECT_EQ(sdp::to_string(r.status), "time_limit");
}

// Memory: three dense blocks of order 50000 (≈ 20 GB per block-sized matrix) are refused
// before anything is allocated, and so is a small problem over an explicit limit.
TEST(ReliabilityTest, MemoryBeyondTheLimitIsRefusedBeforeAllocating) {
  const sdp::Problem big = sdp::read_sdpa(data("oom_3_dense_blocks_50000.dat-s"));
  const sdp::Result r = sdp::solve(big);
  EXPECT_EQ(r.status, Status::kOutOfMemory) << r.info.message;
  EXPECT_NE(r.info.message.find("out of memory"), std::string::npos) << r.info.message;
  EXPECT_NE(r.info.message.find("50000"), std::string::npos) << r.info.message;
  EXPECT_EQ(sdp::to_string(r.status), "out_of_memory");
  const sdp::Problem small = sdp::read_sdpa(data("tiny_feasible_opt2.dat-s"));
  sdp::Settings s;
  s.max_memory_bytes = 100;
  const sdp::Result rs = sdp::solve(small, s);
  EXPECT_EQ(rs.status, Status::kOutOfMemory) << rs.info.message;
  EXPECT_NE(rs.info.message.find("max_memory_bytes"), std::string::npos) << rs.info.message;
  s.max_memory_bytes = std::numeric_limits<double>::infinity();
  EXPECT_EQ(sdp::solve(small, s).status, Status::kOptimal);
}

// The message in SDPA's naming: primal and dual swapped as whole words and word prefixes.
TEST(ReliabilityTest, MessagesAreRestatedInTheFilesConvention) {
  EXPECT_EQ(sdp::swap_primal_dual_names(
                "primal infeasible: (P) has no X; dual infeasibility 1e-9, duality, Primal"),
            "dual infeasible: (D) has no X; primal infeasibility 1e-9, duality, Dual");
  EXPECT_EQ(sdp::swap_primal_dual_names("primal_infeasible"), "dual_infeasible");
}

// Item 6: a sparse feasible problem on which the method stalled at a relative gap of 2e-4
// (numerical_problems at the default tolerance, optimal at 1e-6); csdp's optimum −38.398820.
TEST(ReliabilityTest, SparseStallIsSolvedByTheEndGame) {
  const sdp::Problem p = sdp::read_sdpa(data("stall_sparse_050.dat-s"));
  const sdp::Result r = sdp::solve(p);
  ASSERT_EQ(r.status, Status::kOptimal) << r.info.message;
  EXPECT_NEAR(sdp::to_sdpa_convention(r).primal_objective, -38.398820, 1e-5);
  EXPECT_GT(r.info.extended_iterations, 0);
}

}  // namespace
