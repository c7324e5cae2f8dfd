#pragma once
// The constraint operator A(X) = [<A_i, X>] and its adjoint A*(y) = Σ y_i A_i, compiled once
// into flat entry lists so that the interior-point method's many applications per iteration
// (residuals, right-hand sides, every refinement pass) are branch-free loops over contiguous
// arrays. Each result is the same sum in the same order as sdp::apply_A / apply_At (problem.cpp)
// computes it, so the numbers are identical to the last bit (asserted by the tests).

#include <vector>

#include <sdp/problem.hpp>

namespace delaylmi::sdp::detail {

class ConstraintOperator {
 public:
  explicit ConstraintOperator(const Problem& p);

  /// out := A(X), out[i] = Σ over A_i's upper-triangle entries of w·a·X(r, c) (w = 2 off the
  /// diagonal), accumulated part by part in the order of the data.
  void apply(const BlockMatrix& X, Eigen::VectorXd& out) const;
  [[nodiscard]] Eigen::VectorXd apply(const BlockMatrix& X) const {
    Eigen::VectorXd out;
    apply(X, out);
    return out;
  }
  /// out := A*(y) into a block matrix of the problem's structure (its blocks are zeroed first;
  /// constraints with y_i = 0 are skipped, as apply_At does).
  void adjoint(const Eigen::VectorXd& y, BlockMatrix& out) const;
  /// The sums of absolute values the rounding floors of the residuals are made of:
  /// ax_abs[i] = Σ |w·a|·|X(r, c)| (as apply) and abs_out = Σ |y_i|·|A_i| (as adjoint, every y_i).
  void absolute_sums(const BlockMatrix& X, const Eigen::VectorXd& y, Eigen::VectorXd& ax_abs,
                     BlockMatrix& abs_out) const;

 private:
  struct Segment {
    std::size_t block = 0;
    std::size_t begin = 0;  // entries [begin, end)
    std::size_t end = 0;
  };
  Index m_ = 0;
  std::vector<std::size_t> seg_begin_;  // constraint i: segments [seg_begin_[i], seg_begin_[i+1])
  std::vector<Segment> segments_;
  std::vector<Index> at_;         // column-major offset of (r, c) in its block (r: diagonal block)
  std::vector<Index> at_mirror_;  // offset of (c, r); −1 on the diagonal and in diagonal blocks
  std::vector<double> value_;     // a
  std::vector<double> weighted_;  // w·a (w = 2 off the diagonal of a symmetric block, else 1)
};

}  // namespace delaylmi::sdp::detail
