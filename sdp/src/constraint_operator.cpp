#include "constraint_operator.hpp"

#include <cmath>

namespace delaylmi::sdp::detail {

ConstraintOperator::ConstraintOperator(const Problem& p) : m_(p.num_constraints()) {
  std::size_t nnz = 0;
  std::size_t nparts = 0;
  for (const auto& A : p.A) {
    nparts += A.parts.size();
    for (const auto& part : A.parts) nnz += part.value.size();
  }
  seg_begin_.reserve(p.A.size() + 1);
  segments_.reserve(nparts);
  at_.reserve(nnz);
  at_mirror_.reserve(nnz);
  value_.reserve(nnz);
  weighted_.reserve(nnz);
  for (const auto& A : p.A) {
    seg_begin_.push_back(segments_.size());
    for (const auto& part : A.parts) {
      const auto b = static_cast<std::size_t>(part.block);
      const bool diagonal = p.blocks[b].kind == BlockKind::kDiagonal;
      const Index n = p.blocks[b].size;
      Segment seg;
      seg.block = b;
      seg.begin = value_.size();
      for (std::size_t t = 0; t < part.value.size(); ++t) {
        const Index r = part.row[t];
        const Index c = part.col[t];
        const double a = part.value[t];
        value_.push_back(a);
        if (diagonal) {
          at_.push_back(r);
          at_mirror_.push_back(-1);
          weighted_.push_back(a);
        } else {
          at_.push_back(r + c * n);
          at_mirror_.push_back(r == c ? -1 : c + r * n);
          weighted_.push_back((r == c ? 1.0 : 2.0) * a);  // exact: w·a·x rounds like (w·a)·x
        }
      }
      seg.end = value_.size();
      segments_.push_back(seg);
    }
  }
  seg_begin_.push_back(segments_.size());
}

void ConstraintOperator::apply(const BlockMatrix& X, Eigen::VectorXd& out) const {
  out.resize(m_);
  const Index* at = at_.data();
  const double* wv = weighted_.data();
  for (Index i = 0; i < m_; ++i) {
    double s = 0;
    const auto si = static_cast<std::size_t>(i);
    for (std::size_t g = seg_begin_[si]; g < seg_begin_[si + 1]; ++g) {
      const Segment& seg = segments_[g];
      const double* x = X.blocks[seg.block].data();
      for (std::size_t t = seg.begin; t < seg.end; ++t) s += wv[t] * x[at[t]];
    }
    out[i] = s;
  }
}

void ConstraintOperator::adjoint(const Eigen::VectorXd& y, BlockMatrix& out) const {
  for (auto& B : out.blocks) B.setZero();
  const Index* at = at_.data();
  const Index* mirror = at_mirror_.data();
  const double* a = value_.data();
  for (Index i = 0; i < m_; ++i) {
    const double yi = y[i];
    if (yi == 0.0) continue;
    const auto si = static_cast<std::size_t>(i);
    for (std::size_t g = seg_begin_[si]; g < seg_begin_[si + 1]; ++g) {
      const Segment& seg = segments_[g];
      double* B = out.blocks[seg.block].data();
      for (std::size_t t = seg.begin; t < seg.end; ++t) {
        const double v = yi * a[t];
        B[at[t]] += v;
        if (mirror[t] >= 0) B[mirror[t]] += v;
      }
    }
  }
}

void ConstraintOperator::absolute_sums(const BlockMatrix& X, const Eigen::VectorXd& y,
                                       Eigen::VectorXd& ax_abs, BlockMatrix& abs_out) const {
  ax_abs.setZero(m_);
  for (auto& B : abs_out.blocks) B.setZero();
  const Index* at = at_.data();
  const Index* mirror = at_mirror_.data();
  const double* a = value_.data();
  const double* wv = weighted_.data();
  for (Index i = 0; i < m_; ++i) {
    const double yi = std::abs(y[i]);
    const auto si = static_cast<std::size_t>(i);
    double s = 0;
    for (std::size_t g = seg_begin_[si]; g < seg_begin_[si + 1]; ++g) {
      const Segment& seg = segments_[g];
      const double* x = X.blocks[seg.block].data();
      double* B = abs_out.blocks[seg.block].data();
      for (std::size_t t = seg.begin; t < seg.end; ++t) {
        s += std::abs(wv[t]) * std::abs(x[at[t]]);
        const double v = yi * std::abs(a[t]);
        B[at[t]] += v;
        if (mirror[t] >= 0) B[mirror[t]] += v;
      }
    }
    ax_abs[i] = s;
  }
}

}  // namespace delaylmi::sdp::detail
