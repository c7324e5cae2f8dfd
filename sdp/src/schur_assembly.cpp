#include "schur_assembly.hpp"

#include <algorithm>
#include <numeric>

namespace delaylmi::sdp::detail {

namespace {

constexpr std::size_t kLanes = 8;  // F1 rows a summed side by side (four SSE2 registers)
constexpr Index kRegisterOrder = 64;  // form_Tt sums in registers up to this block order

// FKN's choice for part a of a symmetric block (Fujisawa, Kojima, Nakata 1997, §3): costs in
// flops, gathers weighted ×3 against BLAS-3 work.
Kernel choose_kernel(const BlockPlan& plan, std::size_t a) {
  const ConstraintPart& pa = plan.parts[a];
  const auto n = static_cast<double>(plan.n);
  const auto k = static_cast<double>(pa.support.size());
  const auto nnz_a = static_cast<double>(pa.fv.size());
  const double rest = plan.suffix_nnz[a];
  const double cost1 = n * nnz_a + n * n * k + 3 * rest;
  const double cost2 = 3 * (n * nnz_a + k * rest);
  const double cost3 = 3 * nnz_a * rest;
  if (cost1 <= cost2 && cost1 <= cost3) return Kernel::kF1;
  return cost2 <= cost3 ? Kernel::kF2 : Kernel::kF3;
}

// Kernels, F1 parts and the position table of a symmetric block (BlockPlan).
void plan_kernels(BlockPlan& plan, std::size_t table_bytes) {
  plan.kernel.resize(plan.parts.size());
  std::vector<Index> next;
  for (std::size_t a = 0; a < plan.parts.size(); ++a) {
    plan.kernel[a] = choose_kernel(plan, a);
    if (plan.kernel[a] != Kernel::kF1) continue;
    plan.f1_parts.push_back(a);
    ConstraintPart& part = plan.parts[a];
    const std::size_t k = part.support.size();
    part.full_support = static_cast<Index>(k) == plan.n;  // support is sorted and unique
    if (!part.full_support || plan.n > kRegisterOrder) continue;  // form_Tt's axpy path
    part.tptr.assign(k + 1, 0);
    for (const Index s : part.fr_local) ++part.tptr[static_cast<std::size_t>(s) + 1];
    for (std::size_t s = 0; s < k; ++s) part.tptr[s + 1] += part.tptr[s];
    next.assign(part.tptr.begin(), part.tptr.end() - 1);
    part.tc.resize(part.fv.size());
    part.tv.resize(part.fv.size());
    for (std::size_t t = 0; t < part.fv.size(); ++t) {
      const auto e = static_cast<std::size_t>(next[static_cast<std::size_t>(part.fr_local[t])]++);
      part.tc[e] = part.fc[t];
      part.tv[e] = part.fv[t];
    }
  }
  if (plan.f1_parts.size() < 2) return;  // one row: the direct gather is as good
  // Worth it? In gathers: row by row, Σ_{a ∈ F1} Σ_{b ≥ a} |A_b|; through the table, the
  // table (|F1|·positions) plus one group of kLanes rows a ≤ b, counted as two, per entry of b.
  double gathers = 0;
  double groups = 0;
  std::size_t lanes = 0;
  double suffix = 0;
  std::size_t upper_entries = 0;
  for (std::size_t b = plan.parts.size(); b-- > 0;) {
    suffix += static_cast<double>(plan.parts[b].uw.size());
    if (plan.kernel[b] == Kernel::kF1) gathers += suffix;
  }
  for (std::size_t b = 0; b < plan.parts.size(); ++b) {
    if (plan.kernel[b] == Kernel::kF1) ++lanes;
    const std::size_t len = plan.parts[b].uw.size();
    groups += 2.0 * static_cast<double>(len * ((lanes + kLanes - 1) / kLanes));
    upper_entries += len;
  }
  if (groups >= gathers) {  // not even with an empty table
    plan.f1_parts.clear();
    return;
  }
  // The positions: r + c·n (r ≤ c) of every upper-triangle entry, sorted and unique.
  auto code_of = [&](const ConstraintPart& part, std::size_t t) {
    return std::min(part.ur[t], part.uc[t]) + std::max(part.ur[t], part.uc[t]) * plan.n;
  };
  std::vector<Index> codes;
  std::vector<int> slot;  // small blocks: position of each code (−1: none), no sort
  const bool small = plan.n <= 256;
  if (small) {
    slot.assign(static_cast<std::size_t>(plan.n * plan.n), -1);
    for (const auto& part : plan.parts) {
      for (std::size_t t = 0; t < part.ur.size(); ++t) {
        slot[static_cast<std::size_t>(code_of(part, t))] = 0;
      }
    }
    for (std::size_t c = 0; c < slot.size(); ++c) {
      if (slot[c] == 0) {
        slot[c] = static_cast<int>(codes.size());
        codes.push_back(static_cast<Index>(c));
      }
    }
  } else {
    codes.reserve(upper_entries);
    for (const auto& part : plan.parts) {
      for (std::size_t t = 0; t < part.ur.size(); ++t) codes.push_back(code_of(part, t));
    }
    std::sort(codes.begin(), codes.end());
    codes.erase(std::unique(codes.begin(), codes.end()), codes.end());
  }
  if (groups + static_cast<double>(plan.f1_parts.size() * codes.size()) >= gathers) {
    plan.f1_parts.clear();
    return;
  }
  const std::size_t per_part = codes.size() * sizeof(double);
  const std::size_t chunk = per_part == 0 ? 0 : table_bytes / per_part;
  // A table of fewer than eight parts at a time (huge blocks) gains nothing over the gathers.
  if (chunk < std::min<std::size_t>(8, plan.f1_parts.size())) {
    plan.f1_parts.clear();
    return;
  }
  plan.f1_chunk = std::min(chunk, plan.f1_parts.size());
  plan.pos_o1.reserve(codes.size());
  plan.pos_o2.reserve(codes.size());
  for (const Index code : codes) {
    const Index r = code % plan.n;
    const Index c = code / plan.n;
    plan.pos_o1.push_back(r + c * plan.n);
    plan.pos_o2.push_back(c + r * plan.n);
  }
  for (auto& part : plan.parts) {
    part.up.resize(part.ur.size());
    for (std::size_t t = 0; t < part.ur.size(); ++t) {
      const Index code = code_of(part, t);
      part.up[t] = small ? static_cast<Index>(slot[static_cast<std::size_t>(code)])
                         : static_cast<Index>(std::lower_bound(codes.begin(), codes.end(), code) -
                                              codes.begin());
    }
  }
}

}  // namespace

SchurAssembler::SchurAssembler(const Problem& problem, std::size_t table_bytes)
    : m_(problem.num_constraints()) {
  plans_.resize(problem.blocks.size());
  for (std::size_t k = 0; k < problem.blocks.size(); ++k) {
    plans_[k].block = static_cast<Index>(k);
    plans_[k].kind = problem.blocks[k].kind;
    plans_[k].n = problem.blocks[k].size;
  }
  std::vector<std::size_t> parts_per_block(plans_.size(), 0);
  for (const auto& A : problem.A) {
    for (const auto& e : A.parts) ++parts_per_block[static_cast<std::size_t>(e.block)];
  }
  for (std::size_t k = 0; k < plans_.size(); ++k) plans_[k].parts.reserve(parts_per_block[k]);
  // position[v]: v's place in the support of the part being built (−1 between parts, −2 while
  // v is only marked as used).
  Index max_order = 0;
  for (const auto& b : problem.blocks) max_order = std::max(max_order, b.size);
  std::vector<Index> position(static_cast<std::size_t>(max_order), -1);
  for (Index i = 0; i < m_; ++i) {
    for (const auto& e : problem.A[static_cast<std::size_t>(i)].parts) {
      ConstraintPart part(arena_.get());
      part.constraint = i;
      part.ur.assign(e.row.begin(), e.row.end());
      part.uc.assign(e.col.begin(), e.col.end());
      part.uv.assign(e.value.begin(), e.value.end());
      if (problem.blocks[static_cast<std::size_t>(e.block)].kind == BlockKind::kDiagonal) {
        // diagonal: the entry lists are the upper ones; no kernels
        part.fv.assign(e.value.begin(), e.value.end());
        plans_[static_cast<std::size_t>(e.block)].parts.push_back(std::move(part));
        continue;
      }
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
      const Index n = problem.blocks[static_cast<std::size_t>(e.block)].size;
      for (std::size_t t = 0; t < e.value.size(); ++t) {
        part.fr.push_back(e.row[t]);
        part.fc.push_back(e.col[t]);
        part.fv.push_back(e.value[t]);
        if (e.row[t] != e.col[t]) {
          part.fr.push_back(e.col[t]);
          part.fc.push_back(e.row[t]);
          part.fv.push_back(e.value[t]);
        }
      }
      // K = the sorted distinct rows/columns: by marking and one scan of 0..n−1 when the part
      // is not tiny against n (16·2·entries ≥ n), else by sorting its indices.
      if (16 * full >= static_cast<std::size_t>(n)) {
        for (std::size_t t = 0; t < e.value.size(); ++t) {
          position[static_cast<std::size_t>(e.row[t])] = -2;
          position[static_cast<std::size_t>(e.col[t])] = -2;
        }
        for (Index v = 0; v < n; ++v) {
          if (position[static_cast<std::size_t>(v)] == -2) {
            position[static_cast<std::size_t>(v)] = static_cast<Index>(part.support.size());
            part.support.push_back(v);
          }
        }
      } else {
        for (std::size_t t = 0; t < e.value.size(); ++t) {
          part.support.push_back(e.row[t]);
          part.support.push_back(e.col[t]);
        }
        std::sort(part.support.begin(), part.support.end());
        part.support.erase(std::unique(part.support.begin(), part.support.end()),
                           part.support.end());
        for (std::size_t q = 0; q < part.support.size(); ++q) {
          position[static_cast<std::size_t>(part.support[q])] = static_cast<Index>(q);
        }
      }
      for (std::size_t t = 0; t < part.fr.size(); ++t) {
        part.fr_local.push_back(position[static_cast<std::size_t>(part.fr[t])]);
        part.fc_local.push_back(position[static_cast<std::size_t>(part.fc[t])]);
      }
      for (const Index v : part.support) position[static_cast<std::size_t>(v)] = -1;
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
    // Densest first (stable): sort an index, then move each part once.
    std::vector<std::size_t> order(plan.parts.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return plan.parts[a].fv.size() > plan.parts[b].fv.size();
    });
    std::vector<ConstraintPart> sorted;
    sorted.reserve(plan.parts.size());
    for (const std::size_t a : order) sorted.push_back(std::move(plan.parts[a]));
    plan.parts.swap(sorted);
    plan.suffix_nnz.assign(plan.parts.size() + 1, 0.0);
    for (std::size_t a = plan.parts.size(); a-- > 0;) {
      plan.suffix_nnz[a] = plan.suffix_nnz[a + 1] + static_cast<double>(plan.parts[a].fv.size());
    }
    if (plan.kind != BlockKind::kDiagonal) plan_kernels(plan, table_bytes);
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

// Rows [i0, i0 + R) of Σ_e tv[e]·W[:, tc[e]] over e in [e0, e1), summed in registers.
template <Index R>
void sum_columns(const ConstraintPart& pa, const Eigen::MatrixXd& W, std::size_t e0,
                 std::size_t e1, Index i0, double* o) {
  using Rows = Eigen::Array<double, R, 1>;
  Rows acc = Rows::Zero();
  for (std::size_t e = e0; e < e1; ++e) {
    acc += pa.tv[e] * typename Rows::ConstMapType(W.data() + pa.tc[e] * W.rows() + i0);
  }
  typename Rows::MapType(o + i0) = acc;
}

// Tt = (A_a W)ᵀ[:, K] for an F1 part: column s is Σ tv[e]·W[:, tc[e]]. For a block of
// order ≤ 64 and a part on all of it (control-type data: dense A_i), the columns are summed
// in registers eight (then four, two, one) rows at a time: with a few entries per column,
// axpys into memory would wait on each other's stores. Each entry is 0 + the terms in entry
// order either way, as the column-by-column axpys `Tt.col(s) += v·W.col(c)` give it.
void form_Tt(const ConstraintPart& pa, const Eigen::MatrixXd& W, Eigen::MatrixXd& Tt) {
  const Index n = W.rows();
  const auto k = static_cast<Index>(pa.support.size());
  if (pa.tptr.empty()) {  // no column groups (plan_kernels: not full support, or n > 64)
    // Long columns, or a small support (few columns, short sums): one axpy per entry, in
    // entry order (streams W's columns), as FKN's F1 has it.
    Tt.setZero(n, k);
    for (std::size_t t = 0; t < pa.fv.size(); ++t) {
      Tt.col(pa.fr_local[t]).noalias() += pa.fv[t] * W.col(pa.fc[t]);
    }
    return;
  }
  Tt.resize(n, k);
  for (Index s = 0; s < k; ++s) {
    double* o = Tt.col(s).data();
    const auto e0 = static_cast<std::size_t>(pa.tptr[static_cast<std::size_t>(s)]);
    const auto e1 = static_cast<std::size_t>(pa.tptr[static_cast<std::size_t>(s) + 1]);
    Index i0 = 0;
    for (; i0 + 8 <= n; i0 += 8) sum_columns<8>(pa, W, e0, e1, i0, o);
    if (i0 + 4 <= n) {
      sum_columns<4>(pa, W, e0, e1, i0, o);
      i0 += 4;
    }
    if (i0 + 2 <= n) {
      sum_columns<2>(pa, W, e0, e1, i0, o);
      i0 += 2;
    }
    if (i0 < n) sum_columns<1>(pa, W, e0, e1, i0, o);
  }
}

using Lanes = Eigen::Array<double, kLanes, 1>;

// F1 for part a: F = X[:,K] · (A_a W)[K,:] (dense n×n), K = the support of A_a.
inline void f1_product(const BlockPlan& plan, const ConstraintPart& pa,
                       const Eigen::MatrixXd& X, const Eigen::MatrixXd& W, AssemblyWork& work) {
  const auto k = static_cast<Index>(pa.support.size());
  form_Tt(pa, W, work.Tt);
  if (pa.full_support) {
    work.F.noalias() = X * work.Tt.transpose();
    return;
  }
  work.XK.resize(plan.n, k);
  for (Index c = 0; c < k; ++c) {
    work.XK.col(c) = X.col(pa.support[static_cast<std::size_t>(c)]);
  }
  work.F.noalias() = work.XK * work.Tt.transpose();
}

// The F1 rows of a block through the table (BlockPlan::f1_parts): for a chunk of F1 parts,
// S[p][j] = F_j[pos_o1[p]] + F_j[pos_o2[p]] with the chunk's parts j side by side; then for
// every part b, M(a_j, b) = Σ_t uw[t]·S[up[t]][j] for all a_j ≤ b at once. Each M(a, b) is the
// same sum, in the same order, as inner_upper(parts[b], F_a): the same numbers to the last bit.
void assemble_f1_rows(const BlockPlan& plan, const Eigen::MatrixXd& X, const Eigen::MatrixXd& W,
                      const Sink& sink, AssemblyWork& work) {
  const std::size_t positions = plan.pos_o1.size();
  const std::size_t total = plan.f1_parts.size();
  for (std::size_t c0 = 0; c0 < total; c0 += plan.f1_chunk) {
    const std::size_t width = std::min(plan.f1_chunk, total - c0);  // parts in this table
    // Rows of the table padded with zeros to whole groups of kLanes.
    const std::size_t stride = (width + kLanes - 1) / kLanes * kLanes;
    work.table.resize(positions * stride);
    double* S = work.table.data();
    for (std::size_t p = 0; p < positions; ++p) {
      std::fill(S + p * stride + width, S + (p + 1) * stride, 0.0);
    }
    auto tabulate = [&](std::size_t j, const double* f) {
      for (std::size_t p = 0; p < positions; ++p) {
        S[p * stride + j] = f[plan.pos_o1[p]] + f[plan.pos_o2[p]];
      }
    };
    // One product per part: a batched X·[Tt_1 … Tt_q]ᵀ was tried (one BLAS call) and gains
    // ≈ 5 % here, but the BLAS rounds it differently from the single products for some
    // block orders (14, 9: last-bit differences), and the rows are meant to be the same
    // numbers as the gathers'.
    for (std::size_t j = 0; j < width; ++j) {
      f1_product(plan, plan.parts[plan.f1_parts[c0 + j]], X, W, work);
      tabulate(j, work.F.data());
    }
    const auto first = plan.f1_parts.begin() + static_cast<std::ptrdiff_t>(c0);
    const auto last = first + static_cast<std::ptrdiff_t>(width);
    for (std::size_t b = *first; b < plan.parts.size(); ++b) {
      // The parts a_j ≤ b of this chunk: j < lanes.
      const auto lanes =
          static_cast<std::size_t>(std::upper_bound(first, last, b) - first);
      const ConstraintPart& pb = plan.parts[b];
      const std::size_t len = pb.uw.size();
      const double* w = pb.uw.data();
      const Index* up = pb.up.data();
      for (std::size_t j0 = 0; j0 < lanes; j0 += kLanes) {
        Lanes acc = Lanes::Zero();
        for (std::size_t t = 0; t < len; ++t) {
          acc += w[t] * Lanes::ConstMapType(S + static_cast<std::size_t>(up[t]) * stride + j0);
        }
        const std::size_t valid = std::min(kLanes, lanes - j0);
        for (std::size_t l = 0; l < valid; ++l) {
          sink(plan.f1_parts[c0 + j0 + l], b, acc(static_cast<Index>(l)));
        }
      }
    }
  }
}

// Row a of M from F2: H = (X A_a)[:,K]; F(r,s) = H(r,:)·W(K,s) only where A_b has entries.
void f2_row(const BlockPlan& plan, std::size_t a, const Eigen::MatrixXd& X,
            const Eigen::MatrixXd& W, const Sink& sink, AssemblyWork& work) {
  const ConstraintPart& pa = plan.parts[a];
  const auto k = static_cast<Index>(pa.support.size());
  work.H.setZero(plan.n, k);
  for (std::size_t t = 0; t < pa.fv.size(); ++t) {
    work.H.col(pa.fc_local[t]).noalias() += pa.fv[t] * X.col(pa.fr[t]);
  }
  work.Ht = work.H.transpose();
  work.WK.resize(k, plan.n);
  for (Index r = 0; r < k; ++r) {
    work.WK.row(r) = W.row(pa.support[static_cast<std::size_t>(r)]);
  }
  const Eigen::MatrixXd& Ht = work.Ht;
  const Eigen::MatrixXd& WK = work.WK;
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
}

// Row a of M from F3: Σ_{(p,q)∈A_a} Σ_{(r,s)∈A_b} A_a[p,q] A_b[r,s] X[q,r] W[s,p]. X[q,r] is
// read as Xᵀ[r,q] (Xt: an exact transpose, not the symmetry of X: the same numbers), so that
// both factors come from one column (q of Xᵀ, p of W) instead of a row of X.
void f3_row(const BlockPlan& plan, std::size_t a, const Eigen::MatrixXd& Xt,
            const Eigen::MatrixXd& W, const Sink& sink) {
  const ConstraintPart& pa = plan.parts[a];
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

void assemble_dense_block(const BlockPlan& plan, const Eigen::MatrixXd& X,
                          const Eigen::MatrixXd& W, SchurMatrix& m, AssemblyWork& work) {
  const Sink sink{plan, m};
  const bool tabulated = plan.f1_chunk > 0;
  bool have_Xt = false;  // work.Xt = Xᵀ of this block, formed when F3 is first used
  if (tabulated) assemble_f1_rows(plan, X, W, sink, work);
  for (std::size_t a = 0; a < plan.parts.size(); ++a) {
    switch (plan.kernel[a]) {
      case Kernel::kF1: {
        if (tabulated) break;
        // F1: F = X[:,K] · (A_a W)[K,:], dense, then <A_b, F>.
        f1_product(plan, plan.parts[a], X, W, work);
        for (std::size_t b = a; b < plan.parts.size(); ++b) {
          sink(a, b, inner_upper(plan.parts[b], work.F));
        }
        break;
      }
      case Kernel::kF2:
        f2_row(plan, a, X, W, sink, work);
        break;
      case Kernel::kF3:
        if (!have_Xt) {
          work.Xt = X.transpose();
          have_Xt = true;
        }
        f3_row(plan, a, work.Xt, W, sink);
        break;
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

std::array<Index, 4> SchurAssembler::kernel_counts() const {
  std::array<Index, 4> n{};
  for (const auto& plan : plans_) {
    for (const Kernel k : plan.kernel) ++n[static_cast<std::size_t>(k)];
    if (plan.f1_chunk > 0) n[3] += static_cast<Index>(plan.f1_parts.size());
  }
  return n;
}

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
      assemble_dense_block(plan, X.blocks[k], W.blocks[k], m, work_);
    }
  }
}

}  // namespace delaylmi::sdp::detail
