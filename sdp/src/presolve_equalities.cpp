// Presolve of linear equalities stated as pairs of exactly negated LP rows (see the header).
#include "presolve_equalities.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>
#include <fmt/core.h>

namespace delaylmi::sdp::detail {
namespace {

constexpr Index kRemoved = -1;

/// One row of a diagonal block.
struct LpRow {
  Index block = 0;
  Index position = 0;
};

/// A pair found on the original problem, tracked through the eliminations.
struct Pair {
  LpRow plus;
  LpRow minus;
};

/// Our own bug (inconsistent presolve data): not something a caller can cause.
void check(bool ok, const char* what) {
  if (!ok) throw std::logic_error(std::string("presolve_equalities: ") + what);
}

/// Entry at diagonal position `position` of diagonal block `block` in a canonical matrix
/// (0 when absent). O(log nnz) by binary search: parts are sorted by block, entries by column.
double lp_entry(const SparseSymMatrix& S, const LpRow& r) {
  const auto part = std::lower_bound(
      S.parts.begin(), S.parts.end(), r.block, [](const BlockEntries& e, Index block) {
        return e.block < block;
      });
  if (part == S.parts.end() || part->block != r.block) return 0.0;
  const auto it = std::lower_bound(part->col.begin(), part->col.end(), r.position);
  if (it == part->col.end() || *it != r.position) return 0.0;
  return part->value[static_cast<std::size_t>(it - part->col.begin())];
}

/// How the rows and blocks of the problem before a step map to the problem after it.
struct RowRemoval {
  std::vector<Index> new_block;  // per block before: index after, or kRemoved
  std::vector<LpRow> rows;       // the removed rows, in the problem before the step

  /// Position after the step of row `position` of block `block` (kRemoved if removed).
  [[nodiscard]] Index new_position(Index block, Index position) const {
    Index shift = 0;
    for (const auto& r : rows) {
      if (r.block != block) continue;
      if (r.position == position) return kRemoved;
      if (r.position < position) ++shift;
    }
    return position - shift;
  }
  [[nodiscard]] bool touches(Index block) const {
    return std::any_of(
        rows.begin(), rows.end(), [block](const LpRow& r) { return r.block == block; });
  }
};

RowRemoval make_removal(const std::vector<BlockSpec>& blocks,
                        const LpRow& plus,
                        const LpRow& minus,
                        std::vector<Index>* removed_blocks) {
  RowRemoval rm;
  rm.rows = {plus, minus};
  rm.new_block.resize(blocks.size());
  Index next = 0;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const auto block = static_cast<Index>(k);
    const Index lost = (plus.block == block ? 1 : 0) + (minus.block == block ? 1 : 0);
    if (lost == blocks[k].size) {
      rm.new_block[k] = kRemoved;
      if (removed_blocks != nullptr) removed_blocks->push_back(block);
    } else {
      rm.new_block[k] = next++;
    }
  }
  return rm;
}

/// Drops the removed rows from a canonical matrix and renumbers positions and blocks. The
/// maps are monotone, so the result stays sorted and hence canonical.
void remove_rows(SparseSymMatrix& S, const RowRemoval& rm) {
  std::vector<BlockEntries> parts;
  parts.reserve(S.parts.size());
  for (auto& p : S.parts) {
    const Index nb = rm.new_block[static_cast<std::size_t>(p.block)];
    if (nb == kRemoved) continue;  // every entry was on a removed row
    if (rm.touches(p.block)) {
      BlockEntries out{nb, {}, {}, {}};
      for (std::size_t t = 0; t < p.value.size(); ++t) {
        const Index pos = rm.new_position(p.block, p.col[t]);  // diagonal: row == col
        if (pos == kRemoved) continue;
        out.row.push_back(pos);
        out.col.push_back(pos);
        out.value.push_back(p.value[t]);
      }
      if (!out.value.empty()) parts.push_back(std::move(out));
    } else {
      p.block = nb;
      parts.push_back(std::move(p));
    }
  }
  S.parts = std::move(parts);
}

/// S + alpha·T, canonical (kSum, exact zeros dropped).
SparseSymMatrix add_scaled(const SparseSymMatrix& S, double alpha, const SparseSymMatrix& T) {
  SparseSymMatrix out = S;
  for (const auto& p : T.parts) {
    BlockEntries e{p.block, p.row, p.col, p.value};
    for (double& v : e.value) v *= alpha;
    out.parts.push_back(std::move(e));
  }
  out.canonicalize(SparseSymMatrix::Duplicates::kSum, "presolve_equalities");
  return out;
}

/// Exact negated pairs of LP rows of a canonical problem, each row in at most one pair.
///
/// Every row of every diagonal block gets the signature (i, value) over C (i = −1) and the
/// A_i with an entry there, in increasing i. Rows p, q pair iff their signatures have the same
/// indices and bitwise negated values. The signature is normalised by the sign of its first
/// A entry (rows without an A entry have a = 0 and are skipped); pairs are then equal
/// normalised signatures of opposite sign. Rows are sorted by (hash, normalised signature),
/// so the search costs O(N log N) comparisons for N LP rows plus O(LP nnz) to build.
/// The row whose first A entry is positive is the "plus" row.
std::vector<Pair> find_pairs(const Problem& P) {
  std::vector<LpRow> rows;
  std::vector<std::size_t> offset(P.blocks.size() + 1, 0);  // first row id of each block
  for (std::size_t k = 0; k < P.blocks.size(); ++k) {
    offset[k + 1] = offset[k];
    if (P.blocks[k].kind != BlockKind::kDiagonal) continue;
    for (Index t = 0; t < P.blocks[k].size; ++t) rows.push_back({static_cast<Index>(k), t});
    offset[k + 1] += static_cast<std::size_t>(P.blocks[k].size);
  }
  if (rows.size() < 2) return {};
  std::vector<std::vector<std::pair<Index, double>>> sig(rows.size());
  auto collect = [&](const SparseSymMatrix& S, Index i) {
    for (const auto& p : S.parts) {
      const auto k = static_cast<std::size_t>(p.block);
      if (P.blocks[k].kind != BlockKind::kDiagonal) continue;
      for (std::size_t t = 0; t < p.value.size(); ++t) {
        sig[offset[k] + static_cast<std::size_t>(p.col[t])].emplace_back(i, p.value[t]);
      }
    }
  };
  collect(P.C, -1);
  for (std::size_t i = 0; i < P.A.size(); ++i) collect(P.A[i], static_cast<Index>(i));

  // sign[r] = ±1 by the first A entry, 0 when row r has none (a = 0).
  std::vector<double> sign(rows.size(), 0.0);
  std::vector<std::uint64_t> hash(rows.size(), 0);
  std::vector<std::size_t> candidates;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (const auto& [i, v] : sig[r]) {
      if (i >= 0) {
        sign[r] = v > 0 ? 1.0 : -1.0;
        break;
      }
    }
    if (sign[r] == 0.0) continue;
    std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a offset basis, mixed per entry
    for (const auto& [i, v] : sig[r]) {
      for (const std::uint64_t word :
           {static_cast<std::uint64_t>(i), std::bit_cast<std::uint64_t>(sign[r] * v)}) {
        h ^= word + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      }
    }
    hash[r] = h;
    candidates.push_back(r);
  }
  // Strict weak order on normalised signatures (values compared by their bits: exact).
  auto less = [&](std::size_t r, std::size_t s) {
    if (hash[r] != hash[s]) return hash[r] < hash[s];
    const auto& x = sig[r];
    const auto& z = sig[s];
    if (x.size() != z.size()) return x.size() < z.size();
    for (std::size_t t = 0; t < x.size(); ++t) {
      if (x[t].first != z[t].first) return x[t].first < z[t].first;
      const auto bx = std::bit_cast<std::uint64_t>(sign[r] * x[t].second);
      const auto bz = std::bit_cast<std::uint64_t>(sign[s] * z[t].second);
      if (bx != bz) return bx < bz;
    }
    return false;
  };
  std::stable_sort(candidates.begin(), candidates.end(), less);
  std::vector<Pair> pairs;
  for (std::size_t begin = 0; begin < candidates.size();) {
    std::size_t end = begin + 1;
    while (end < candidates.size() && !less(candidates[begin], candidates[end])) ++end;
    std::vector<std::size_t> plus, minus;  // in row order (stable sort)
    for (std::size_t t = begin; t < end; ++t) {
      (sign[candidates[t]] > 0 ? plus : minus).push_back(candidates[t]);
    }
    for (std::size_t t = 0; t < std::min(plus.size(), minus.size()); ++t) {
      pairs.push_back({rows[plus[t]], rows[minus[t]]});
    }
    begin = end;
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& z) {
    return x.plus.block != z.plus.block ? x.plus.block < z.plus.block
                                        : x.plus.position < z.plus.position;
  });
  return pairs;
}

/// One elimination on `P` (canonical); false, with `P` untouched, when the pair no longer
/// states an equality (a = 0, or the data at the rows are not exactly negated) or when
/// removing the rows would leave no block.
bool eliminate(Problem& P, const Pair& pair, EliminatedEquality& step, double& offset) {
  const Index m = P.num_constraints();
  if (m == 0) return false;
  Eigen::VectorXd a(m);
  for (Index i = 0; i < m; ++i) {
    a[i] = lp_entry(P.A[static_cast<std::size_t>(i)], pair.plus);
    // Nonzero finite doubles compare equal iff their bits do; 0 means "no entry".
    if (lp_entry(P.A[static_cast<std::size_t>(i)], pair.minus) != -a[i]) return false;
  }
  const double c = lp_entry(P.C, pair.plus);
  if (lp_entry(P.C, pair.minus) != -c) return false;
  Index j = 0;
  const double amax = a.cwiseAbs().maxCoeff(&j);
  if (!(amax > 0)) return false;

  std::vector<Index> removed_blocks;
  const RowRemoval rm = make_removal(P.blocks, pair.plus, pair.minus, &removed_blocks);
  if (removed_blocks.size() == P.blocks.size()) return false;

  step.variable = j;
  step.a = a;
  step.c = c;
  step.block_plus = pair.plus.block;
  step.position_plus = pair.plus.position;
  step.block_minus = pair.minus.block;
  step.position_minus = pair.minus.position;
  step.A_j = P.A[static_cast<std::size_t>(j)];
  step.b_j = P.b[j];
  step.blocks = P.blocks;
  step.removed_blocks = removed_blocks;

  const double aj = a[j];
  const SparseSymMatrix& Aj = step.A_j;
  // A'_i = A_i − (a_i/a_j) A_j,  b'_i = b_i − (a_i/a_j) b_j,  C' = C − (c/a_j) A_j.
  std::vector<SparseSymMatrix> A;
  A.reserve(static_cast<std::size_t>(m - 1));
  Eigen::VectorXd b(m - 1);
  for (Index i = 0, t = 0; i < m; ++i) {
    if (i == j) continue;
    auto& Ai = P.A[static_cast<std::size_t>(i)];
    const double r = a[i] / aj;
    A.push_back(a[i] == 0.0 ? std::move(Ai) : add_scaled(Ai, -r, Aj));
    b[t++] = P.b[i] - r * P.b[j];
  }
  if (c != 0.0) P.C = add_scaled(P.C, -c / aj, Aj);
  P.A = std::move(A);
  P.b = std::move(b);
  remove_rows(P.C, rm);
  for (auto& Ai : P.A) remove_rows(Ai, rm);
  std::vector<BlockSpec> blocks;
  for (std::size_t k = 0; k < P.blocks.size(); ++k) {
    if (rm.new_block[k] == kRemoved) continue;
    BlockSpec spec = P.blocks[k];
    for (const auto& row : rm.rows) spec.size -= row.block == static_cast<Index>(k) ? 1 : 0;
    blocks.push_back(spec);
  }
  P.blocks = std::move(blocks);
  offset += c * step.b_j / aj;
  return true;
}

/// A block matrix of the problem after `step` mapped to the problem before it, with zeros on
/// the two removed rows (and the removed blocks).
BlockMatrix insert_rows(const EliminatedEquality& step, const BlockMatrix& after) {
  const RowRemoval rm = make_removal(step.blocks,
                                     {step.block_plus, step.position_plus},
                                     {step.block_minus, step.position_minus},
                                     nullptr);
  BlockMatrix before = zeros(step.blocks);
  for (std::size_t k = 0; k < step.blocks.size(); ++k) {
    const Index nb = rm.new_block[k];
    if (nb == kRemoved) continue;
    check(nb < static_cast<Index>(after.blocks.size()), "block count of the reduced point");
    const Eigen::MatrixXd& src = after.blocks[static_cast<std::size_t>(nb)];
    Eigen::MatrixXd& dst = before.blocks[k];
    if (!rm.touches(static_cast<Index>(k))) {
      check(src.rows() == dst.rows() && src.cols() == dst.cols(), "block size of reduced point");
      dst = src;
      continue;
    }
    Index lost = 0;
    for (const auto& r : rm.rows) lost += r.block == static_cast<Index>(k) ? 1 : 0;
    check(src.cols() == 1 && src.rows() + lost == dst.rows(), "diagonal block of reduced point");
    for (Index t = 0; t < dst.rows(); ++t) {
      const Index pos = rm.new_position(static_cast<Index>(k), t);
      if (pos != kRemoved) dst(t, 0) = src(pos, 0);
    }
  }
  return before;
}

/// y' of the problem after `step` as y of the problem before it, y_j = (c0 − Σ a_i y_i)/a_j
/// (c0 = c for points, 0 for rays).
Eigen::VectorXd insert_variable(const EliminatedEquality& step,
                                const Eigen::VectorXd& after,
                                double c0) {
  const Index m = step.a.size();
  check(after.size() == m - 1, "length of the reduced y");
  Eigen::VectorXd y(m);
  double rest = 0;
  for (Index i = 0, t = 0; i < m; ++i) {
    if (i == step.variable) continue;
    y[i] = after[t++];
    rest += step.a[i] * y[i];
  }
  y[step.variable] = (c0 - rest) / step.a[step.variable];
  return y;
}

/// Sets the two rows of X (zero there on entry) to λ⁺ on the plus row and λ⁻ on the minus row.
void split_on_rows(const EliminatedEquality& step, double lambda, BlockMatrix& X) {
  X.blocks[static_cast<std::size_t>(step.block_plus)](step.position_plus, 0) =
      std::max(lambda, 0.0);
  X.blocks[static_cast<std::size_t>(step.block_minus)](step.position_minus, 0) =
      std::max(-lambda, 0.0);
}

}  // namespace

EqualityPresolve presolve_equalities(const Problem& original) {
  EqualityPresolve pre;
  std::vector<Pair> pairs = find_pairs(original);
  // Nothing to eliminate (most problems): no copy of the data, `reduced` stays empty.
  if (pairs.empty()) return pre;
  pre.reduced = original;
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    EliminatedEquality step;
    if (!eliminate(pre.reduced, pairs[s], step, pre.objective_offset)) continue;
    // Renumber the pending pairs for the reduced problem (their rows are never removed: each
    // row is in one pair; their blocks keep at least those two rows).
    const RowRemoval rm = make_removal(step.blocks,
                                       {step.block_plus, step.position_plus},
                                       {step.block_minus, step.position_minus},
                                       nullptr);
    for (std::size_t t = s + 1; t < pairs.size(); ++t) {
      for (LpRow* r : {&pairs[t].plus, &pairs[t].minus}) {
        const Index pos = rm.new_position(r->block, r->position);
        const Index blk = rm.new_block[static_cast<std::size_t>(r->block)];
        check(pos != kRemoved && blk != kRemoved, "a pending pair lost its row");
        *r = {blk, pos};
      }
    }
    pre.steps.push_back(std::move(step));
  }
  if (!pre.steps.empty()) pre.reduced.validate();
  return pre;
}

// Inverse of one step (problem k → k+1, primes for k+1, X₀ = X' with zeros on the two rows):
//   y:  y_i = y'_i (i ≠ j), y_j = (c − Σ_{i≠j} a_i y_i)/a_j, so aᵀy = c.
//   Z:  on every kept row, C' − Σ_{i≠j} y_i A'_i = C − (c/a_j)A_j − Σ_{i≠j} y_i A_i
//       + (Σ_{i≠j} a_i y_i / a_j) A_j = C − Σ_i y_i A_i, i.e. Z = Z' there; on the plus row
//       Z = c − aᵀy = 0, on the minus row −(c − aᵀy) = 0.
//   X:  λ = (b_j − <A_j, X₀>)/a_j, X_plus = λ⁺, X_minus = λ⁻ (so X ⪰ 0, X_plus − X_minus = λ).
//       <A_j, X> = <A_j, X₀> + a_j λ = b_j, and for i ≠ j
//       <A_i, X> = <A_i, X₀> + a_i λ = <A'_i, X'> + (a_i/a_j)<A_j, X₀> + a_i λ
//                = b'_i + (a_i/a_j) b_j = b_i  (A'_i vanishes on the two removed rows).
//   Objectives: <C, X> = <C', X'> + c b_j/a_j and bᵀy = b'ᵀy' + c b_j/a_j; <X, Z> = <X', Z'>.
// The steps are undone last to first, each on the problem before it.
Solution expand_solution(const EqualityPresolve& pre,
                         const Problem& original,
                         const Solution& reduced_solution) {
  Solution s = reduced_solution;
  for (auto step = pre.steps.rbegin(); step != pre.steps.rend(); ++step) {
    s.y = insert_variable(*step, s.y, step->c);
    s.Z = insert_rows(*step, s.Z);
    s.X = insert_rows(*step, s.X);
    const double lambda =
        (step->b_j - inner(step->A_j, s.X, step->blocks)) / step->a[step->variable];
    split_on_rows(*step, lambda, s.X);
  }
  s.primal_objective = inner(original.C, s.X, original.blocks);
  s.dual_objective = original.b.dot(s.y);
  return s;
}

// Inverse of one step for Farkas rays (same notation as expand_solution).
//   kPrimalInfeasible, y' with A'*(y') ⪯ 0, b'ᵀy' = 1: y_i = y'_i (i ≠ j),
//     y_j = −Σ_{i≠j} (a_i/a_j) y'_i (the homogeneous equality aᵀy = 0). Then
//     A*(y) = Σ_{i≠j} y'_i (A_i − (a_i/a_j) A_j) = A'*(y') on the kept rows, aᵀy = 0 and
//     −aᵀy = 0 on the two rows, and bᵀy = Σ_{i≠j} (b_i − (a_i/a_j) b_j) y'_i = b'ᵀy'.
//   kDualInfeasible, X' ⪰ 0 with A'(X') = 0, <C', X'> < 0: λ = −<A_j, X₀>/a_j split as
//     X_plus = λ⁺, X_minus = λ⁻. Then <A_j, X> = <A_j, X₀> + a_j λ = 0,
//     <A_i, X> = <A_i, X₀> + a_i λ = <A'_i, X'> = 0 (i ≠ j) and
//     <C, X> = <C, X₀> + c λ = <C, X₀> − (c/a_j)<A_j, X₀> = <C', X'>.
// So the normalisation (bᵀy = 1 resp. <C, X> = −1) carries over; the violation is recomputed
// here on the original data (λmax₊(A*(y)) resp. ‖A(X)‖₂).
Certificate expand_certificate(const EqualityPresolve& pre,
                               const Problem& original,
                               const Certificate& reduced_certificate) {
  Certificate cert = reduced_certificate;
  const bool primal = cert.kind == Certificate::Kind::kPrimalInfeasible;
  for (auto step = pre.steps.rbegin(); step != pre.steps.rend(); ++step) {
    if (primal) {
      cert.y = insert_variable(*step, cert.y, 0.0);
    } else {
      cert.X = insert_rows(*step, cert.X);
      const double lambda = -inner(step->A_j, cert.X, step->blocks) / step->a[step->variable];
      split_on_rows(*step, lambda, cert.X);
    }
  }
  if (pre.steps.empty()) return cert;
  if (primal) {
    const BlockMatrix Aty = apply_At(original, cert.y);
    double lmax = 0;  // λmax₊
    for (std::size_t k = 0; k < original.blocks.size(); ++k) {
      if (original.blocks[k].kind == BlockKind::kDiagonal) {
        lmax = std::max(lmax, Aty.blocks[k].maxCoeff());
      } else {
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Aty.blocks[k],
                                                                Eigen::EigenvaluesOnly);
        lmax = std::max(lmax, es.eigenvalues()(es.eigenvalues().size() - 1));
      }
    }
    cert.violation = lmax;
  } else {
    cert.violation = apply_A(original, cert.X).norm();
  }
  return cert;
}

}  // namespace delaylmi::sdp::detail
