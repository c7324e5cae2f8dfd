#pragma once
/// \file
/// Backends that factor the Schur complement M (m×m, symmetric positive definite) of each
/// interior-point step. Assembly (schur_assembly.cpp) fills a SchurMatrix in the backend's
/// storage(); a new backend never touches interior-point code.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <string>
#include <string_view>

#include <sdp/settings.hpp>

namespace delaylmi::sdp {

enum class SchurStorage {
  kDense,        // full m×m, lower triangle significant
  kSparseLower,  // compressed column lower triangle with a pattern fixed at analyze()
};

/// The Schur matrix in one of the two storages. Only the lower triangle is read.
struct SchurMatrix {
  SchurStorage storage = SchurStorage::kDense;
  Eigen::MatrixXd dense;                          // kDense
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> sparse;  // kSparseLower (compressed)
  [[nodiscard]] Eigen::Index size() const {
    return storage == SchurStorage::kDense ? dense.rows() : sparse.rows();
  }
  /// max_i M_ii (scale for shifts).
  [[nodiscard]] double max_diagonal() const;
  /// M += shift·I.
  void add_to_diagonal(double shift);
};

enum class FactorStatus { kOk, kNotPositiveDefinite, kOutOfMemory, kBackendError };

struct FactorReport {
  FactorStatus status = FactorStatus::kOk;
  std::string message;
};

struct BackendStats {
  double nnz_factor = 0;  // nonzeros of L (dense: m(m+1)/2)
  int factorizations = 0;
};

class SchurSolver {
 public:
  SchurSolver() = default;
  SchurSolver(const SchurSolver&) = delete;
  SchurSolver& operator=(const SchurSolver&) = delete;
  SchurSolver(SchurSolver&&) = delete;
  SchurSolver& operator=(SchurSolver&&) = delete;
  virtual ~SchurSolver() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  [[nodiscard]] virtual SchurStorage storage() const = 0;
  /// Symbolic analysis, once per problem (sparse backends use the pattern of `m`).
  virtual void analyze(const SchurMatrix& m) = 0;
  /// Numeric factorisation, every iteration. Does not modify `m`.
  virtual FactorReport factorize(const SchurMatrix& m) = 0;
  /// The same factorisation, allowed to overwrite `m` with the factor (the dense backend
  /// factors its lower triangle in place: no m×m copy, no second m×m allocation). Afterwards
  /// `m` holds no usable Schur matrix, also when the factorisation fails; solve() keeps
  /// working until `m` is modified or destroyed. Default: factorize(m).
  virtual FactorReport factorize_in_place(SchurMatrix& m) { return factorize(m); }
  /// Solves M x = rhs in place with the last successful factorisation.
  virtual void solve(Eigen::Ref<Eigen::VectorXd> rhs_then_solution) const = 0;
  [[nodiscard]] virtual BackendStats stats() const = 0;
};

/// kDense → dense LLT; kCholmod → CHOLMOD supernodal; kAuto is resolved by the caller.
[[nodiscard]] std::unique_ptr<SchurSolver> make_schur_solver(SchurSolverKind kind);

}  // namespace delaylmi::sdp
