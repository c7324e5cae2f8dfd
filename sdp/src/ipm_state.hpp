#pragma once
/// \file
/// The state of the interior-point iteration, in named parts: the iterate, its residuals, a
/// Newton direction, the best iterate seen, the cone factors with the scaling of the
/// direction, and the block-sized workspaces. Each part is sized once, at the start of a solve.

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <sdp/problem.hpp>

#include "ipm_products.hpp"

namespace delaylmi::sdp::detail {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Adds the seconds of its lifetime to a total (the timers of Info).
class Stopwatch {
 public:
  explicit Stopwatch(double& total) : total_(total), t0_(Clock::now()) {}
  Stopwatch(const Stopwatch&) = delete;
  Stopwatch& operator=(const Stopwatch&) = delete;
  ~Stopwatch() { total_ += seconds_since(t0_); }

 private:
  double& total_;
  Clock::time_point t0_;
};

/// A primal-dual point (X, y, Z).
struct Iterate {
  BlockMatrix X;
  Eigen::VectorXd y;
  BlockMatrix Z;
};

/// The data of the iteration that do not change: the problem with C dense and the norms that
/// scale the residuals.
struct ProblemData {
  explicit ProblemData(const Problem& problem);
  const Problem& p;
  BlockMatrix C;  // dense copy of C
  double norm_b = 0, norm_C = 0;
  double n_total = 0;  // total order of the blocks (the μ of XZ = μI)
  [[nodiscard]] bool is_diag(std::size_t k) const {
    return p.blocks[k].kind == BlockKind::kDiagonal;
  }
};

struct Residuals {
  Eigen::VectorXd Rp;  // b − A(X)
  BlockMatrix Rd;      // C − A*(y) − Z
  double pobj = 0, dobj = 0, pinf = 0, dinf = 0, gap = 0, mu = 0;
  // ⟨X, Z⟩ / (1 + |pobj| + |dobj|) (DIMACS err6). pobj − dobj = ⟨X, Z⟩ + ⟨X, Rd⟩ − yᵀRp: with
  // a huge X or y the last two terms are not small although Rp and Rd are, and the objective
  // gap alone then under-states the distance to the optimum (hinf4, qap10). Both are tested.
  double xz_gap = 0;
  // What rounding alone leaves in pinf, dinf and gap at this point (see compute_residuals): a
  // residual below its floor is noise, so optimality is judged on max(value, floor). xz_gap
  // needs none: where it decides, it is summed in double-double (accurate_inner).
  double pinf_floor = 0, dinf_floor = 0, gap_floor = 0;
  [[nodiscard]] bool finite() const {
    return std::isfinite(pobj) && std::isfinite(dobj) && std::isfinite(pinf) &&
           std::isfinite(dinf) && std::isfinite(mu);
  }
};

struct NewtonDirection {
  BlockMatrix dX;
  BlockMatrix dZ;
  Eigen::VectorXd dy;
};

/// Primal and dual step lengths.
struct StepLengths {
  double primal = 0, dual = 0;
};

/// The iterate with the smallest optimality measure seen (CSDP keeps its best solution the
/// same way): where the iteration ends when it cannot go on.
struct BestIterate {
  double measure = kInf;
  Iterate point;
  Residuals r;
};

/// The Nesterov–Todd scaling W = G Gᵀ (W Z W = X) of each block, with G⁻¹ and
/// G⁻¹ X G⁻ᵀ = Gᵀ Z G = diag(d).
struct NtScaling {
  BlockMatrix W;
  std::vector<Eigen::MatrixXd> G, Ginv;
  std::vector<Eigen::VectorXd> d;
  std::vector<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>> eig;
  std::vector<Eigen::MatrixXd> ws1, ws2;  // workspaces of the NT products
};

/// The Cholesky factors of X and Z and the scaling of the direction at the current iterate.
struct ConeScaling {
  std::vector<Eigen::LLT<Eigen::MatrixXd>> chol_X, chol_Z;
  BlockMatrix Zinv;  // Z⁻¹
  // chol_X, chol_Z are already the factors of the current X, Z (left by the last step's
  // take_step); cleared by factor_cones and wherever X or Z are replaced.
  bool factored = false;
  bool nt = false;  // the NT direction (else HKM)
  NtScaling nts;
  /// The two matrices of the scaling: M_ij = tr(A_i L A_j R), dX ∋ −sym(L dZ R). HKM: L = X,
  /// R = Z⁻¹; NT: L = R = W.
  [[nodiscard]] const BlockMatrix& left(const Iterate& it) const { return nt ? nts.W : it.X; }
  [[nodiscard]] const BlockMatrix& right() const { return nt ? nts.W : Zinv; }
};

/// Per-block workspaces of the step-length computation (ipm_step_length.hpp).
struct StepWorkspace {
  std::vector<Eigen::MatrixXd> work, sym;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt;
  std::vector<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>> eig;
  BlockMatrix trial;  // the trial point of take_step
  std::size_t binding[2] = {0, 0};  // block that bound the last primal/dual step
  void size_for(const std::vector<BlockSpec>& blocks);
};

/// The block-sized workspaces of the products, residuals and trial points.
struct Workspace {
  BlockMatrix At;       // A*(·) (residuals, direction, operator products, polish)
  BlockMatrix second;   // the corrector's second-order term
  Eigen::VectorXd ax_abs;  // residuals(): ⟨|A_i|, |X|⟩
  Iterate candidate;    // a point tested for optimality: the affine-scaling point, the polished one
  Residuals candidate_r;
  std::vector<Eigen::MatrixXd> TW, XTW, sym;
  SparseColumns sparse;  // sym_product's sparse path
  void size_for(const std::vector<BlockSpec>& blocks);
};

}  // namespace delaylmi::sdp::detail
