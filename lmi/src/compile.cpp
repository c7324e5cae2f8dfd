// lmi::compile: the Problem as an sdp::Problem in the internal dual form (see solve.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <lmi/solve.hpp>

namespace delaylmi::lmi {

namespace {

using Sparse = Eigen::SparseMatrix<double>;

constexpr double kHomogeneousMargin = 1.0;

bool same_expr(const Expr& a, const Expr& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  if (a.constant() != b.constant()) return false;
  const Sparse& ta = a.coefficients();
  const Sparse& tb = b.coefficients();
  if (ta.nonZeros() != tb.nonZeros()) return false;
  const Index n = std::max(ta.cols(), tb.cols());
  for (Index k = 0; k < n; ++k) {
    const bool ha = k < ta.cols();
    const bool hb = k < tb.cols();
    Sparse::InnerIterator ia(ta, ha ? k : 0);
    Sparse::InnerIterator ib(tb, hb ? k : 0);
    if (!ha && !hb) continue;
    if (!ha || !hb) {
      if ((ha && ia) || (hb && ib)) return false;
      continue;
    }
    for (; ia && ib; ++ia, ++ib) {
      if (ia.row() != ib.row() || ia.value() != ib.value()) return false;
    }
    if (ia || ib) return false;
  }
  return true;
}

/// A hash that is equal for expressions same_expr() calls equal (entries hashed by value
/// bits, with −0.0 as 0.0); buckets the duplicate search, which compared every pair.
std::uint64_t expr_hash(const Expr& e) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a offset basis
  const auto mix = [&h](std::uint64_t v) {
    h ^= v;
    h *= 1099511628211ULL;
  };
  const auto bits = [](double v) {
    if (v == 0) v = 0.0;
    std::uint64_t u = 0;
    std::memcpy(&u, &v, sizeof u);
    return u;
  };
  mix(static_cast<std::uint64_t>(e.rows()));
  mix(static_cast<std::uint64_t>(e.cols()));
  const Eigen::MatrixXd& c = e.constant();
  for (Index k = 0; k < c.size(); ++k) mix(bits(c.data()[k]));
  const Sparse& t = e.coefficients();
  mix(static_cast<std::uint64_t>(t.nonZeros()));
  for (Index k = 0; k < t.outerSize(); ++k) {
    for (Sparse::InnerIterator it(t, k); it; ++it) {
      mix(static_cast<std::uint64_t>(k));
      mix(static_cast<std::uint64_t>(it.row()));
      mix(bits(it.value()));
    }
  }
  return h;
}

double lambda_min_sym(const Eigen::MatrixXd& m) {
  if (m.rows() == 1) return m(0, 0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (m + m.transpose()),
                                                    Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

}  // namespace

std::string ProblemSize::block_summary() const {
  std::string s;
  for (const auto& [size, count] : block_histogram) {
    if (!s.empty()) s += ", ";
    s += fmt::format("{}×{}", size, count);
  }
  if (lp_rows > 0) {
    if (!s.empty()) s += ", ";
    s += fmt::format("{} LP rows", lp_rows);
  }
  return s.empty() ? "none" : s;
}

Eigen::VectorXd CompiledProblem::expand(const Eigen::VectorXd& y) const {
  Eigen::VectorXd full = Eigen::VectorXd::Zero(static_cast<Index>(scalar_to_y.size()));
  for (std::size_t i = 0; i < y_to_scalar.size(); ++i) {
    full[y_to_scalar[i]] = y[static_cast<Index>(i)];
  }
  return full;
}

CompiledProblem compile(const Problem& problem) {
  const auto t0 = std::chrono::steady_clock::now();
  CompiledProblem out;
  const Index nscal = problem.num_scalars();
  const auto& cons = problem.constraints();
  if (cons.empty() && problem.sense() == Sense::kFeasibility) {
    throw InvalidModel("the problem has no constraints and no objective");
  }

  // 1. Which scalars are used.
  std::vector<char> used(static_cast<std::size_t>(nscal), 0);
  auto mark = [&](const Expr& e) {
    const Sparse& T = e.coefficients();
    for (Index k = 0; k < T.outerSize(); ++k) {
      if (Sparse::InnerIterator(T, k)) used[static_cast<std::size_t>(k)] = 1;
    }
  };
  for (const Constraint& c : cons) mark(c.expr);
  if (problem.sense() != Sense::kFeasibility) mark(problem.objective());
  out.scalar_to_y.assign(static_cast<std::size_t>(nscal), -1);
  for (Index k = 0; k < nscal; ++k) {
    if (used[static_cast<std::size_t>(k)] != 0) {
      out.scalar_to_y[static_cast<std::size_t>(k)] = static_cast<Index>(out.y_to_scalar.size());
      out.y_to_scalar.push_back(k);
    }
  }
  for (const Variable& v : problem.variables()) {
    bool any = false;
    for (Index k = v.offset; k < v.offset + v.count; ++k)
      any = any || used[static_cast<std::size_t>(k)] != 0;
    if (!any) out.unused_variables.push_back(v.name);
  }
  const auto m = static_cast<Index>(out.y_to_scalar.size());
  if (m == 0) {
    throw InvalidModel("no decision variable appears in a constraint or the objective");
  }

  // Homogeneous feasibility problems: strict margins normalised to 1 (see solve.hpp).
  out.margins.reserve(cons.size());
  bool homogeneous = problem.sense() == Sense::kFeasibility;
  bool any_strict = false;
  for (const Constraint& c : cons) {
    homogeneous = homogeneous && c.expr.constant().cwiseAbs().maxCoeff() == 0.0;
    any_strict = any_strict || c.strict;
  }
  out.homogeneous_normalised = homogeneous && any_strict;
  for (const Constraint& c : cons) {
    out.margins.push_back(out.homogeneous_normalised && c.strict ? kHomogeneousMargin : c.margin);
  }

  // 2. Placement of every constraint: dense blocks first, one LP block last.
  sdp::Problem& sdp = out.sdp;
  sdp.A.assign(static_cast<std::size_t>(m), {});
  out.placement.resize(cons.size());
  std::map<Index, Index> histogram;
  struct LpRow {
    std::size_t constraint;
    Index entry_row;  // entry of the constraint's expression (for equalities)
    Index entry_col;
    double sign;  // +1: E ≥ margin, −1: −E ≥ 0 (second half of an equality)
  };
  std::vector<LpRow> lp_rows;
  // Earlier non-constant, non-duplicate constraints by expression hash, in order (the first
  // equal one is the one a duplicate refers to).
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> by_hash;
  for (std::size_t ci = 0; ci < cons.size(); ++ci) {
    const Constraint& c = cons[ci];
    Placement& pl = out.placement[ci];
    std::vector<std::size_t>& candidates = by_hash[expr_hash(c.expr)];
    for (const std::size_t prev : candidates) {
      if (cons[prev].relation == c.relation && out.margins[prev] == out.margins[ci] &&
          same_expr(cons[prev].expr, c.expr)) {
        pl.kind = Placement::Kind::kDuplicate;
        pl.duplicate_of = static_cast<Index>(prev);
        break;
      }
    }
    if (pl.kind == Placement::Kind::kDuplicate) continue;
    if (!c.expr.is_constant()) candidates.push_back(ci);
    if (c.expr.is_constant()) {
      pl.kind = Placement::Kind::kConstant;
      const Eigen::MatrixXd& e = c.expr.constant();
      if (c.relation == Relation::kPsd) {
        const double lmin = lambda_min_sym(e);
        const double tol = 1e-12 * (1.0 + e.cwiseAbs().maxCoeff());
        if (!(lmin >= out.margins[ci] - tol) || (c.strict && !(lmin > 0))) {
          out.constant_violations.emplace_back(c.name, lmin);
        }
      } else {
        const double emax = e.cwiseAbs().maxCoeff();
        if (!(emax <= 0.0)) out.constant_violations.emplace_back(c.name, emax);
      }
      continue;
    }
    if (c.relation == Relation::kPsd && c.expr.rows() > 1) {
      pl.kind = Placement::Kind::kBlock;
      pl.block = static_cast<Index>(sdp.blocks.size());
      sdp.blocks.push_back({sdp::BlockKind::kSymmetric, c.expr.rows()});
      ++histogram[c.expr.rows()];
      continue;
    }
    pl.kind = Placement::Kind::kLpRows;
    pl.first_row = static_cast<Index>(lp_rows.size());
    if (c.relation == Relation::kPsd) {
      lp_rows.push_back({ci, 0, 0, 1.0});
    } else {
      const Eigen::MatrixXd& e0 = c.expr.constant();
      const Sparse& T = c.expr.coefficients();
      // Entries with a variable: upper triangle only when the equality is symmetric.
      const bool sym = c.expr.is_square() &&
                       c.expr.constant().isApprox(c.expr.constant().transpose(), 0.0) &&
                       same_expr(c.expr, c.expr.transpose());
      std::vector<char> has_var(static_cast<std::size_t>(c.expr.rows() * c.expr.cols()), 0);
      for (Index k = 0; k < T.outerSize(); ++k) {
        for (Sparse::InnerIterator it(T, k); it; ++it)
          has_var[static_cast<std::size_t>(it.row())] = 1;
      }
      for (Index j = 0; j < c.expr.cols(); ++j) {
        for (Index i = 0; i < c.expr.rows(); ++i) {
          if (sym && i > j) continue;
          const auto p = static_cast<std::size_t>(j * c.expr.rows() + i);
          if (has_var[p] == 0) {
            if (e0(i, j) != 0.0) out.constant_violations.emplace_back(c.name, std::abs(e0(i, j)));
            continue;
          }
          lp_rows.push_back({ci, i, j, 1.0});
          lp_rows.push_back({ci, i, j, -1.0});
        }
      }
    }
    pl.rows = static_cast<Index>(lp_rows.size()) - pl.first_row;
  }
  const Index lp_block = lp_rows.empty() ? -1 : static_cast<Index>(sdp.blocks.size());
  if (!lp_rows.empty())
    sdp.blocks.push_back({sdp::BlockKind::kDiagonal, static_cast<Index>(lp_rows.size())});
  for (auto& pl : out.placement) {
    if (pl.kind == Placement::Kind::kLpRows) pl.block = lp_block;
  }
  if (sdp.blocks.empty()) {
    // Every constraint is constant: keep a trivial 1×1 LP row 1 ≥ 0 so the SDP is well formed.
    sdp.blocks.push_back({sdp::BlockKind::kDiagonal, 1});
    sdp.C.add(0, 0, 0, 1.0);
  }

  // 3. Coefficients: C = E₀ − ε·I, A_k = −E_k (upper triangle of each block).
  for (std::size_t ci = 0; ci < cons.size(); ++ci) {
    const Placement& pl = out.placement[ci];
    if (pl.kind != Placement::Kind::kBlock) continue;
    const Constraint& c = cons[ci];
    const Index n = c.expr.rows();
    const Eigen::MatrixXd& e0 = c.expr.constant();
    for (Index j = 0; j < n; ++j) {
      for (Index i = 0; i <= j; ++i) {
        const double v = e0(i, j) - (i == j ? out.margins[ci] : 0.0);
        if (v != 0.0) sdp.C.add(pl.block, i, j, v);
      }
    }
    const Sparse& T = c.expr.coefficients();
    for (Index k = 0; k < T.outerSize(); ++k) {
      const Index yk = out.scalar_to_y[static_cast<std::size_t>(k)];
      for (Sparse::InnerIterator it(T, k); it; ++it) {
        const Index i = it.row() % n;
        const Index j = it.row() / n;
        if (i <= j) sdp.A[static_cast<std::size_t>(yk)].add(pl.block, i, j, -it.value());
      }
    }
  }
  for (std::size_t r = 0; r < lp_rows.size(); ++r) {
    const LpRow& row = lp_rows[r];
    const Constraint& c = cons[row.constraint];
    const Index nr = c.expr.rows();
    const Index p = row.entry_col * nr + row.entry_row;
    const auto ri = static_cast<Index>(r);
    const double v0 = row.sign * c.expr.constant()(row.entry_row, row.entry_col) -
                      (c.relation == Relation::kPsd ? out.margins[row.constraint] : 0.0);
    if (v0 != 0.0) sdp.C.add(lp_block, ri, ri, v0);
    const Sparse& T = c.expr.coefficients();
    for (Index k = 0; k < T.outerSize(); ++k) {
      for (Sparse::InnerIterator it(T, k); it; ++it) {
        if (it.row() != p) continue;
        const Index yk = out.scalar_to_y[static_cast<std::size_t>(k)];
        sdp.A[static_cast<std::size_t>(yk)].add(lp_block, ri, ri, -row.sign * it.value());
      }
    }
  }
  sdp.C.canonicalize(sdp::SparseSymMatrix::Duplicates::kSum, "C");
  for (Index k = 0; k < m; ++k) {
    sdp.A[static_cast<std::size_t>(k)].canonicalize(sdp::SparseSymMatrix::Duplicates::kSum,
                                                    fmt::format("A{}", k + 1));
  }

  // 4. Objective: internal max bᵀy.
  sdp.b = Eigen::VectorXd::Zero(m);
  if (problem.sense() != Sense::kFeasibility) {
    const Expr& f = problem.objective();
    out.objective_constant = f.constant()(0, 0);
    out.objective_sign = problem.sense() == Sense::kMinimize ? -1.0 : 1.0;
    const Sparse& T = f.coefficients();
    for (Index k = 0; k < T.outerSize(); ++k) {
      for (Sparse::InnerIterator it(T, k); it; ++it) {
        sdp.b[out.scalar_to_y[static_cast<std::size_t>(k)]] = out.objective_sign * it.value();
      }
    }
  }

  // 5. Size report.
  out.size.scalar_variables = nscal;
  out.size.used_scalar_variables = m;
  out.size.constraints = static_cast<Index>(cons.size());
  out.size.lp_rows = static_cast<Index>(lp_rows.size());
  for (auto it = histogram.rbegin(); it != histogram.rend(); ++it) {
    out.size.block_histogram.emplace_back(it->first, it->second);
    out.size.lmi_blocks += it->second;
  }
  out.compile_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace delaylmi::lmi
