#pragma once
/// \file
/// Affine matrix expressions in the scalar decision variables of one lmi::Problem.
///
/// An Expr of size r×c is  E(y) = E₀ + Σ_k y_k E_k  with a dense constant E₀ and sparse
/// coefficient matrices E_k, stored together as one sparse (r·c)×n matrix T whose column k is
/// vec(E_k) (column-major vec). Every operation below is exact in this representation:
/// sums, scalar multiples, products with constant matrices on either side, transpose,
/// He(X) = X + Xᵀ, Kronecker products with constants, sub-blocks, and block matrices written
/// row by row, where a block may be left as the symmetric completion `star` of its mirror.
///
/// Sizes are checked when an expression is built; a mismatch throws lmi::InvalidModel naming
/// the operation (for block matrices, the block (row, column), 1-based as in papers) and both
/// sizes.

#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace delaylmi::lmi {

using Index = Eigen::Index;

/// Thrown for a modelling mistake (wrong sizes, a non-symmetric matrix inequality, a variable
/// of another problem, NaN data). Derived from std::invalid_argument as everywhere in delaylmi.
class InvalidModel : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Expr {
 public:
  /// The 0×0 expression (the neutral element of block assembly only).
  Expr() = default;
  /// A constant matrix (checked for NaN/Inf).
  Expr(const Eigen::MatrixXd& constant);  // NOLINT(google-explicit-constructor): reads like math
  /// Any other Eigen dense expression (a product, a transpose, a block, a sum of constants):
  /// its value, so that `A.transpose() * P + P * A + C.transpose() * C` reads as in a paper.
  template <class Derived>
  Expr(const Eigen::MatrixBase<Derived>& constant)  // NOLINT(google-explicit-constructor)
      : Expr(Eigen::MatrixXd(constant)) {}
  /// A constant scalar (1×1).
  Expr(double constant);  // NOLINT(google-explicit-constructor)
  /// Internal: a constant plus a coefficient matrix T ((rows·cols)×n), owned by problem `owner`.
  Expr(Eigen::MatrixXd constant, Eigen::SparseMatrix<double> coefficients, std::uint64_t owner);

  [[nodiscard]] Index rows() const { return constant_.rows(); }
  [[nodiscard]] Index cols() const { return constant_.cols(); }
  [[nodiscard]] bool is_square() const { return rows() == cols(); }
  [[nodiscard]] bool is_scalar() const { return rows() == 1 && cols() == 1; }
  /// True when no decision variable appears (all coefficients are zero).
  [[nodiscard]] bool is_constant() const { return coefficients_.nonZeros() == 0; }

  [[nodiscard]] const Eigen::MatrixXd& constant() const { return constant_; }
  /// (rows·cols)×n, column k = vec of the coefficient of scalar variable k; n may be smaller
  /// than the problem's number of scalars (missing columns are zero).
  [[nodiscard]] const Eigen::SparseMatrix<double>& coefficients() const { return coefficients_; }
  /// 0 for a constant expression, else the id of the lmi::Problem its variables belong to.
  [[nodiscard]] std::uint64_t owner() const { return owner_; }

  /// E(y) for a vector of all the problem's scalar variables (longer vectors are allowed).
  [[nodiscard]] Eigen::MatrixXd evaluate(const Eigen::VectorXd& y) const;

  /// Entry (i, j), a 1×1 expression.
  [[nodiscard]] Expr operator()(Index i, Index j) const;
  /// The rows×cols sub-block starting at (i, j).
  [[nodiscard]] Expr block(Index i, Index j, Index rows, Index cols) const;
  [[nodiscard]] Expr transpose() const;

  Expr& operator+=(const Expr& other);
  Expr& operator-=(const Expr& other);
  Expr& operator*=(double s);

  friend Expr operator+(Expr a, const Expr& b) { return a += b; }
  friend Expr operator-(Expr a, const Expr& b) { return a -= b; }
  friend Expr operator-(Expr a) { return a *= -1.0; }
  friend Expr operator*(double s, Expr a) { return a *= s; }
  friend Expr operator*(Expr a, double s) { return a *= s; }
  /// Constant matrix times expression, expression times constant matrix.
  /// (Hidden friends: found only when an operand is an Expr, so MatrixXd·MatrixXd stays Eigen's.)
  friend Expr operator*(const Eigen::MatrixXd& L, const Expr& e) { return left_product(L, e); }
  friend Expr operator*(const Expr& e, const Eigen::MatrixXd& R) { return right_product(e, R); }
  [[nodiscard]] static Expr left_product(const Eigen::MatrixXd& L, const Expr& e);
  [[nodiscard]] static Expr right_product(const Expr& e, const Eigen::MatrixXd& R);
  /// Scalar expression times a constant matrix (e.g. t·I) or the other way round.
  [[nodiscard]] Expr times_scalar_expr(const Eigen::MatrixXd& M) const;

 private:
  Eigen::MatrixXd constant_;
  Eigen::SparseMatrix<double> coefficients_;
  std::uint64_t owner_ = 0;
};

/// Product of a constant matrix and an expression is not defined for two expressions (the
/// result would not be affine): there is deliberately no Expr*Expr.

/// He(X) = X + Xᵀ (X square).
[[nodiscard]] Expr He(const Expr& X);
/// Kronecker products with a constant matrix: A ⊗ E and E ⊗ A.
[[nodiscard]] Expr kron(const Eigen::MatrixXd& A, const Expr& E);
[[nodiscard]] Expr kron(const Expr& E, const Eigen::MatrixXd& A);
/// Trace of a square expression (1×1).
[[nodiscard]] Expr trace(const Expr& E);
/// Scalar expression s times the n×n identity (s·I).
[[nodiscard]] Expr times_identity(const Expr& s, Index n);
/// A vertical or horizontal concatenation.
[[nodiscard]] Expr vcat(const std::vector<Expr>& parts);
[[nodiscard]] Expr hcat(const std::vector<Expr>& parts);

/// Placeholders in block matrices:
///  - `star`: the symmetric completion, block (i, j) = block (j, i)ᵀ (allowed on either side of
///    the diagonal, as long as its mirror is given);
///  - `zero`: a zero block whose size is inferred from its row and column;
///  - `ident`: an identity block of inferred (square) size.
struct StarBlock {};
struct ZeroBlock {};
struct IdentityBlock {};
inline constexpr StarBlock star{};
inline constexpr ZeroBlock zero{};
inline constexpr IdentityBlock ident{};

struct Variable;

/// One cell of a block matrix: an expression, a variable, a constant, or a placeholder.
class Cell {
 public:
  Cell(const Variable& v);                                 // NOLINT(google-explicit-constructor)
  Cell(const Expr& e) : v_(e) {}                           // NOLINT(google-explicit-constructor)
  Cell(const Eigen::MatrixXd& m) : v_(Expr(m)) {}          // NOLINT(google-explicit-constructor)
  template <class Derived>
  Cell(const Eigen::MatrixBase<Derived>& m) : v_(Expr(m)) {}  // NOLINT(google-explicit-constructor)
  Cell(double s) : v_(Expr(s)) {}                          // NOLINT(google-explicit-constructor)
  Cell(StarBlock /*unused*/) : v_(StarBlock{}) {}          // NOLINT(google-explicit-constructor)
  Cell(ZeroBlock /*unused*/) : v_(ZeroBlock{}) {}          // NOLINT(google-explicit-constructor)
  Cell(IdentityBlock /*unused*/) : v_(IdentityBlock{}) {}  // NOLINT(google-explicit-constructor)
  [[nodiscard]] const std::variant<Expr, StarBlock, ZeroBlock, IdentityBlock>& value() const {
    return v_;
  }

 private:
  std::variant<Expr, StarBlock, ZeroBlock, IdentityBlock> v_;
};

/// A block matrix written row by row:
///   block_matrix({{A, B}, {star, C}})  ==  [[A, B], [Bᵀ, C]].
/// Every row must have the same number of cells; the sizes of each block row and column are
/// taken from the cells that determine them (a zero/identity/star block needs its size to be
/// known from its row and column, else InvalidModel names the block). Sizes must agree; the
/// error names the block (row, column), 1-based, and both sizes.
[[nodiscard]] Expr block_matrix(const std::vector<std::vector<Cell>>& rows);

/// One block of a symmetric block matrix given by its upper triangle: (row, col) are 1-based as
/// in the tables of papers ("(1,5) = K̂m + W"), row ≤ col.
struct UpperBlock {
  Index row = 0;
  Index col = 0;
  Expr value;
};

/// The symmetric block matrix with the given block sizes whose blocks on and above the
/// diagonal are listed (each at most once); unlisted blocks are zero and every block below the
/// diagonal is the transpose of its mirror. InvalidModel names a block that is out of range,
/// below the diagonal, listed twice, or of the wrong size.
[[nodiscard]] Expr symmetric_block_matrix(const std::vector<Index>& block_sizes,
                                          const std::vector<UpperBlock>& upper);

/// Block-diagonal matrix of the given square or rectangular blocks.
[[nodiscard]] Expr block_diagonal(const std::vector<Expr>& blocks);

}  // namespace delaylmi::lmi
