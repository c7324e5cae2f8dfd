#include "schur_assembly.hpp"

#include <algorithm>
#include <numeric>

namespace delaylmi::sdp::detail {

SchurAssembler::SchurAssembler(const Problem& problem) : m_(problem.num_constraints()) {
  plans_.resize(problem.blocks.size());
  for (std::size_t k = 0; k < problem.blocks.size(); ++k) {
    plans_[k].block = static_cast<Index>(k);
    plans_[k].kind = problem.blocks[k].kind;
    plans_[k].n = problem.blocks[k].size;
  }
  for (Index i = 0; i < m_; ++i) {
    for (const auto& e : problem.A[static_cast<std::size_t>(i)].parts) {
      ConstraintPart part;
      part.constraint = i;
      part.ur = e.row;
      part.uc = e.col;
      part.uv = e.value;
      const std::size_t full = 2 * e.value.size();
      part.fr.reserve(full);
      part.fc.reserve(full);
      part.fv.reserve(full);
      part.support.reserve(full);
      part.fr_local.reserve(full);
      part.fc_local.reserve(full);
      part.uo1.reserve(e.value.size());
      part.uo2.reserve(e.value.size());
      part.uw.reserve(e.value.size());
      for (std::size_t t = 0; t < e.value.size(); ++t) {
        part.fr.push_back(e.row[t]);
        part.fc.push_back(e.col[t]);
        part.fv.push_back(e.value[t]);
        if (e.row[t] != e.col[t]) {
          part.fr.push_back(e.col[t]);
          part.fc.push_back(e.row[t]);
          part.fv.push_back(e.value[t]);
        }
        part.support.push_back(e.row[t]);
        part.support.push_back(e.col[t]);
      }
      std::sort(part.support.begin(), part.support.end());
      part.support.erase(std::unique(part.support.begin(), part.support.end()),
                         part.support.end());
      auto local = [&](Index v) {
        return static_cast<Index>(
            std::lower_bound(part.support.begin(), part.support.end(), v) -
            part.support.begin());
      };
      for (std::size_t t = 0; t < part.fr.size(); ++t) {
        part.fr_local.push_back(local(part.fr[t]));
        part.fc_local.push_back(local(part.fc[t]));
      }
      const Index n = problem.blocks[static_cast<std::size_t>(e.block)].size;
      for (std::size_t t = 0; t < e.value.size(); ++t) {
        const Index r = e.row[t];
        const Index c = e.col[t];
        part.uo1.push_back(r + c * n);
        part.uo2.push_back(c + r * n);
        part.uw.push_back(r == c ? 0.5 * e.value[t] : e.value[t]);
      }
      plans_[static_cast<std::size_t>(e.block)].parts.push_back(std::move(part));
    }
  }
  for (auto& plan : plans_) {
    std::stable_sort(plan.parts.begin(), plan.parts.end(),
                     [](const ConstraintPart& a, const ConstraintPart& b) {
                       return a.fv.size() > b.fv.size();
                     });
    plan.suffix_nnz.assign(plan.parts.size() + 1, 0.0);
    for (std::size_t a = plan.parts.size(); a-- > 0;) {
      plan.suffix_nnz[a] = plan.suffix_nnz[a + 1] + static_cast<double>(plan.parts[a].fv.size());
    }
    if (plan.kind == BlockKind::kDiagonal) {
      plan.lp_entries.assign(static_cast<std::size_t>(plan.n), {});
      for (std::size_t a = 0; a < plan.parts.size(); ++a) {
        const auto& part = plan.parts[a];
        for (std::size_t t = 0; t < part.uv.size(); ++t) {
          plan.lp_entries[static_cast<std::size_t>(part.ur[t])].emplace_back(
              static_cast<Index>(a), part.uv[t]);
        }
      }
    }
  }
  // Structural density of M: number of distinct pairs (i ≥ j) sharing a block.
  std::vector<std::vector<Index>> blocks_of(static_cast<std::size_t>(m_));
  bool some_block_is_dense = false;
  for (std::size_t k = 0; k < plans_.size(); ++k) {
    if (static_cast<double>(plans_[k].parts.size()) > 0.5 * static_cast<double>(m_)) {
      some_block_is_dense = true;
    }
    for (const auto& part : plans_[k].parts) {
      blocks_of[static_cast<std::size_t>(part.constraint)].push_back(static_cast<Index>(k));
    }
  }
  const double full = 0.5 * static_cast<double>(m_) * static_cast<double>(m_ + 1);
  if (some_block_is_dense || m_ == 0) {
    density_ = 1.0;
    pattern_nnz_ = full;
    return;
  }
  std::vector<Index> marker(static_cast<std::size_t>(m_), -1);
  double count = 0;
  for (Index j = 0; j < m_; ++j) {
    for (const Index k : blocks_of[static_cast<std::size_t>(j)]) {
      for (const auto& part : plans_[static_cast<std::size_t>(k)].parts) {
        const Index i = part.constraint;
        if (i >= j && marker[static_cast<std::size_t>(i)] != j) {
          marker[static_cast<std::size_t>(i)] = j;
          count += 1;
        }
      }
    }
  }
  pattern_nnz_ = count;
  density_ = count / full;
}

void SchurAssembler::prepare(SchurStorage storage, SchurMatrix& m) {
  m.storage = storage;
  if (storage == SchurStorage::kDense) {
    m.dense = Eigen::MatrixXd::Zero(m_, m_);
    return;
  }
  // Pattern: every pair of constraints sharing a block, plus the diagonal.
  std::vector<Eigen::Triplet<double, int>> triplets;
  triplets.reserve(static_cast<std::size_t>(pattern_nnz_) + static_cast<std::size_t>(m_));
  for (Index i = 0; i < m_; ++i) triplets.emplace_back(i, i, 0.0);
  for (const auto& plan : plans_) {
    for (const auto& pa : plan.parts) {
      for (const auto& pb : plan.parts) {
        if (pa.constraint >= pb.constraint) {
          triplets.emplace_back(pa.constraint, pb.constraint, 0.0);
        }
      }
    }
  }
  m.sparse.resize(m_, m_);
  m.sparse.setFromTriplets(triplets.begin(), triplets.end(),
                           [](double a, double) { return a; });
  m.sparse.makeCompressed();
  const int* outer = m.sparse.outerIndexPtr();
  const int* inner = m.sparse.innerIndexPtr();
  auto position = [&](Index row, Index col) {
    const int* begin = inner + outer[col];
    const int* end = inner + outer[col + 1];
    return static_cast<int>(std::lower_bound(begin, end, static_cast<int>(row)) - inner);
  };
  for (auto& plan : plans_) {
    const std::size_t len = plan.parts.size();
    plan.sparse_pos.assign(len * len, -1);
    for (std::size_t a = 0; a < len; ++a) {
      for (std::size_t b = a; b < len; ++b) {
        const Index i = plan.parts[a].constraint;
        const Index j = plan.parts[b].constraint;
        plan.sparse_pos[a * len + b] = position(std::max(i, j), std::min(i, j));
      }
    }
  }
}

namespace {

// Adds v to M at the pair of constraints (parts a, b) of the plan.
struct Sink {
  const BlockPlan& plan;
  SchurMatrix& m;
  void operator()(std::size_t a, std::size_t b, double v) const {
    if (m.storage == SchurStorage::kDense) {
      const Index i = plan.parts[a].constraint;
      const Index j = plan.parts[b].constraint;
      m.dense(std::max(i, j), std::min(i, j)) += v;
    } else {
      const std::size_t lo = std::min(a, b);
      const std::size_t hi = std::max(a, b);
      m.sparse.valuePtr()[plan.sparse_pos[lo * plan.parts.size() + hi]] += v;
    }
  }
};

// <A_b, F> for a general (nonsymmetric) dense F, from A_b's upper-triangle entries.
double inner_upper(const ConstraintPart& pb, const Eigen::MatrixXd& F) {
  const double* f = F.data();
  const Index* o1 = pb.uo1.data();
  const Index* o2 = pb.uo2.data();
  const double* w = pb.uw.data();
  double s = 0;
  for (std::size_t t = 0; t < pb.uw.size(); ++t) s += w[t] * (f[o1[t]] + f[o2[t]]);
  return s;
}

void assemble_dense_block(const BlockPlan& plan, const Eigen::MatrixXd& X,
                          const Eigen::MatrixXd& W, SchurMatrix& m) {
  const Sink sink{plan, m};
  const auto n = static_cast<double>(plan.n);
  Eigen::MatrixXd Tt;
  Eigen::MatrixXd XK;
  Eigen::MatrixXd F;
  Eigen::MatrixXd H;
  Eigen::MatrixXd Ht;
  Eigen::MatrixXd WK;
  Eigen::MatrixXd Xt;  // Xᵀ, formed when F3 is first used in this block
  bool have_Xt = false;
  for (std::size_t a = 0; a < plan.parts.size(); ++a) {
    const ConstraintPart& pa = plan.parts[a];
    const auto k = static_cast<Index>(pa.support.size());
    const auto nnz_a = static_cast<double>(pa.fv.size());
    const double rest = plan.suffix_nnz[a];
    // Costs in flops, gathers weighted ×3 against BLAS-3 work.
    const double cost1 = n * nnz_a + n * n * static_cast<double>(k) + 3 * rest;
    const double cost2 = 3 * (n * nnz_a + static_cast<double>(k) * rest);
    const double cost3 = 3 * nnz_a * rest;
    if (cost1 <= cost2 && cost1 <= cost3) {
      // F1: F = X[:,K] · (A_a W)[K,:], dense, then <A_b, F>.
      Tt.setZero(plan.n, k);
      for (std::size_t t = 0; t < pa.fv.size(); ++t) {
        Tt.col(pa.fr_local[t]).noalias() += pa.fv[t] * W.col(pa.fc[t]);
      }
      XK.resize(plan.n, k);
      for (Index c = 0; c < k; ++c) XK.col(c) = X.col(pa.support[static_cast<std::size_t>(c)]);
      F.noalias() = XK * Tt.transpose();
      for (std::size_t b = a; b < plan.parts.size(); ++b) {
        sink(a, b, inner_upper(plan.parts[b], F));
      }
    } else if (cost2 <= cost3) {
      // F2: H = (X A_a)[:,K]; F(r,s) = H(r,:)·W(K,s) only where A_b has entries.
      H.setZero(plan.n, k);
      for (std::size_t t = 0; t < pa.fv.size(); ++t) {
        H.col(pa.fc_local[t]).noalias() += pa.fv[t] * X.col(pa.fr[t]);
      }
      Ht = H.transpose();
      WK.resize(k, plan.n);
      for (Index r = 0; r < k; ++r) WK.row(r) = W.row(pa.support[static_cast<std::size_t>(r)]);
      for (std::size_t b = a; b < plan.parts.size(); ++b) {
        const ConstraintPart& pb = plan.parts[b];
        double s = 0;
        for (std::size_t t = 0; t < pb.uv.size(); ++t) {
          const Index r = pb.ur[t];
          const Index c = pb.uc[t];
          const double frc = Ht.col(r).dot(WK.col(c));
          s += r == c ? pb.uv[t] * frc : pb.uv[t] * (frc + Ht.col(c).dot(WK.col(r)));
        }
        sink(a, b, s);
      }
    } else {
      // F3: Σ_{(p,q)∈A_a} Σ_{(r,s)∈A_b} A_a[p,q] A_b[r,s] X[q,r] W[s,p]. X[q,r] is read as
      // Xᵀ[r,q] (an exact transpose, not the symmetry of X: the same numbers), so that both
      // factors come from one column (q of Xᵀ, p of W) instead of a row of X.
      if (!have_Xt) {
        Xt = X.transpose();
        have_Xt = true;
      }
      for (std::size_t b = a; b < plan.parts.size(); ++b) {
        const ConstraintPart& pb = plan.parts[b];
        const double* fv_b = pb.fv.data();
        const Index* fr_b = pb.fr.data();
        const Index* fc_b = pb.fc.data();
        const std::size_t len_b = pb.fv.size();
        double s = 0;
        for (std::size_t t = 0; t < pa.fv.size(); ++t) {
          const double* xq = Xt.data() + pa.fc[t] * plan.n;
          const double* wp = W.data() + pa.fr[t] * plan.n;
          double inner = 0;
          for (std::size_t u = 0; u < len_b; ++u) inner += fv_b[u] * xq[fr_b[u]] * wp[fc_b[u]];
          s += pa.fv[t] * inner;
        }
        sink(a, b, s);
      }
    }
  }
}

void assemble_diagonal_block(const BlockPlan& plan, const Eigen::MatrixXd& x,
                             const Eigen::MatrixXd& w, SchurMatrix& m) {
  const Sink sink{plan, m};
  for (std::size_t p = 0; p < plan.lp_entries.size(); ++p) {
    const auto& list = plan.lp_entries[p];
    const double xw = x(static_cast<Index>(p), 0) * w(static_cast<Index>(p), 0);
    for (std::size_t u = 0; u < list.size(); ++u) {
      for (std::size_t v = u; v < list.size(); ++v) {
        sink(static_cast<std::size_t>(list[u].first), static_cast<std::size_t>(list[v].first),
             list[u].second * list[v].second * xw);
      }
    }
  }
}

}  // namespace

void SchurAssembler::assemble(const BlockMatrix& X, const BlockMatrix& W, SchurMatrix& m) const {
  if (m.storage == SchurStorage::kDense) {
    m.dense.setZero();
  } else {
    std::fill(m.sparse.valuePtr(), m.sparse.valuePtr() + m.sparse.nonZeros(), 0.0);
  }
  for (const auto& plan : plans_) {
    const auto k = static_cast<std::size_t>(plan.block);
    if (plan.kind == BlockKind::kDiagonal) {
      assemble_diagonal_block(plan, X.blocks[k], W.blocks[k], m);
    } else {
      assemble_dense_block(plan, X.blocks[k], W.blocks[k], m);
    }
  }
}

}  // namespace delaylmi::sdp::detail
