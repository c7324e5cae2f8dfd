// Dense Cholesky backend for the Schur complement (Eigen LLT, blocked, lower triangle).
#include <Eigen/Cholesky>
#include <cmath>
#include <optional>

#include <fmt/core.h>
#include <sdp/schur_solver.hpp>

namespace delaylmi::sdp {

double SchurMatrix::max_diagonal() const {
  if (storage == SchurStorage::kDense) return dense.diagonal().maxCoeff();
  double m = 0;
  for (int j = 0; j < sparse.outerSize(); ++j) {
    for (Eigen::SparseMatrix<double, Eigen::ColMajor, int>::InnerIterator it(sparse, j); it;
         ++it) {
      if (it.row() == j) m = std::max(m, it.value());
    }
  }
  return m;
}

void SchurMatrix::add_to_diagonal(double shift) {
  if (storage == SchurStorage::kDense) {
    dense.diagonal().array() += shift;
    return;
  }
  for (int j = 0; j < sparse.outerSize(); ++j) {
    for (Eigen::SparseMatrix<double, Eigen::ColMajor, int>::InnerIterator it(sparse, j); it;
         ++it) {
      if (it.row() == j) it.valueRef() += shift;
    }
  }
}

namespace {

class DenseLlt final : public SchurSolver {
 public:
  [[nodiscard]] std::string_view name() const override { return "dense-llt"; }
  [[nodiscard]] SchurStorage storage() const override { return SchurStorage::kDense; }
  void analyze(const SchurMatrix& /*m*/) override {}
  FactorReport factorize(const SchurMatrix& m) override {
    in_place_.reset();
    llt_.compute(m.dense);  // reads the lower triangle
    return report(llt_, m.size());
  }
  FactorReport factorize_in_place(SchurMatrix& m) override {
    // Eigen's LLT on a Ref factors the referenced storage itself, by the same blocked
    // algorithm as the copying LLT (identical rounding).
    in_place_.emplace(m.dense);
    return report(*in_place_, m.size());
  }
  void solve(Eigen::Ref<Eigen::VectorXd> x) const override {
    if (in_place_) {
      x = in_place_->solve(x);
    } else {
      x = llt_.solve(x);
    }
  }
  [[nodiscard]] BackendStats stats() const override { return stats_; }

 private:
  template <class Llt>
  FactorReport report(const Llt& llt, Eigen::Index size) {
    ++stats_.factorizations;
    stats_.nnz_factor = 0.5 * static_cast<double>(size) * static_cast<double>(size + 1);
    if (llt.info() != Eigen::Success) {
      return {FactorStatus::kNotPositiveDefinite,
              "dense LLT: Schur complement not positive definite"};
    }
    if (size == 0) return {};
    // A factor with a non-finite entry is a failure, not a solution.
    const double min_pivot = llt.matrixLLT().diagonal().minCoeff();
    if (!std::isfinite(min_pivot) || min_pivot <= 0) {
      return {FactorStatus::kNotPositiveDefinite,
              fmt::format("dense LLT: smallest pivot {:.3g} is not positive and finite",
                          min_pivot)};
    }
    return {};
  }

  Eigen::LLT<Eigen::MatrixXd> llt_;                               // factorize(): a copy
  std::optional<Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>> in_place_;  // factorize_in_place()
  BackendStats stats_;
};

}  // namespace

std::unique_ptr<SchurSolver> make_cholmod_schur_solver();  // schur_solver_cholmod.cpp

std::unique_ptr<SchurSolver> make_schur_solver(SchurSolverKind kind) {
  if (kind == SchurSolverKind::kCholmod) return make_cholmod_schur_solver();
  return std::make_unique<DenseLlt>();
}

}  // namespace delaylmi::sdp
