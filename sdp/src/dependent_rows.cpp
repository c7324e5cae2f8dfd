// The dependent-constraint presolve (dependent_rows.hpp).
#include "dependent_rows.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace delaylmi::sdp::detail {
namespace {

/// Dependent rows are found once from the Gram matrix G_ij = <A_i, A_j> (M at X = Z = I),
/// scaled to unit diagonal and factored by LDLᵀ with diagonal pivoting: pivots below
/// kDependencyTol mark candidate rows. A candidate i ≈ Σ c_j A_j (j kept) is redundant when
/// b_i = Σ c_j b_j (to 1e-9 relative) and removed. Otherwise y = e_i − Σ c_j e_j, scaled to
/// bᵀy = 1, is a Farkas certificate that (P) is infeasible only if A*(y) vanishes to rounding
/// (kExactRayTol): a small pivot alone does not make rows dependent (A_1 = diag(1, 0),
/// A_2 = diag(1, 1e-7) have the pivot 1e-14 and a feasible (P) for every b), so such a row is
/// kept and the interior-point method decides.
constexpr double kDependencyTol = 1e-12;

/// Fast path of the dependency check: true when the scaled Gram matrix Gs = D⁻¹ G D⁻¹
/// (D = diag ‖A_i‖_F, unit diagonal) is clearly positive definite: its blocked Cholesky
/// factor exists with every pivot above kDependencyTol, and inverse iteration with that factor
/// (a deterministic start, four steps: a near-dependency is an isolated tiny eigenvalue, which
/// dominates G⁻¹ after one step) estimates λmin(Gs) above 100·kDependencyTol. Otherwise the
/// pivoted LDLᵀ below decides. `G` (lower triangle) is overwritten by the factor.
bool no_dependent_rows(Eigen::MatrixXd& G, const std::vector<double>& norms) {
  const Index m = G.rows();
  for (Index j = 0; j < m; ++j) {
    const double nj = norms[static_cast<std::size_t>(j)];
    for (Index i = j; i < m; ++i) G(i, j) /= norms[static_cast<std::size_t>(i)] * nj;
  }
  const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(G);  // in place: no m×m copy
  if (llt.info() != Eigen::Success) return false;
  const Eigen::VectorXd pivots = llt.matrixLLT().diagonal().array().square();
  if (!pivots.allFinite() || !(pivots.minCoeff() > kDependencyTol)) return false;
  Eigen::VectorXd v(m);
  for (Index i = 0; i < m; ++i) v[i] = 1.0 + 0.5 * std::sin(0.7 * static_cast<double>(i) + 0.3);
  v.normalize();
  double rayleigh_inverse = 0;  // vᵀ Gs⁻¹ v ≤ 1/λmin
  for (int it = 0; it < 4; ++it) {
    Eigen::VectorXd w = llt.solve(v);
    rayleigh_inverse = v.dot(w);
    const double nw = w.norm();
    if (!std::isfinite(nw) || !(nw > 0)) return false;
    v = w / nw;
  }
  return rayleigh_inverse > 0 && 1.0 / rayleigh_inverse > 100 * kDependencyTol;
}

}  // namespace

DependentRows find_dependent_constraints(const Problem& p, SchurAssembler& assembler) {
  DependentRows out;
  const Index m = p.num_constraints();
  std::vector<double> norms(static_cast<std::size_t>(m));
  for (Index i = 0; i < m; ++i) norms[static_cast<std::size_t>(i)] = frobenius_norm(p.A[static_cast<std::size_t>(i)]);
  // Dense Gram matrix only when M is dense anyway (the sparse path checks zero rows only).
  std::vector<Index> nonzero;
  for (Index i = 0; i < m; ++i) {
    if (norms[static_cast<std::size_t>(i)] > 0) nonzero.push_back(i);
  }
  Eigen::MatrixXd G;
  const bool dense_check = assembler.density() >= 0.2 || m < 100;
  if (dense_check && !nonzero.empty()) {
    SchurMatrix gram;
    assembler.prepare(SchurStorage::kDense, gram);
    BlockMatrix I = zeros(p.blocks);
    for (std::size_t k = 0; k < p.blocks.size(); ++k) {
      if (p.blocks[k].kind == BlockKind::kDiagonal) {
        I.blocks[k].setOnes();
      } else {
        I.blocks[k].setIdentity();
      }
    }
    assembler.assemble(I, I, gram);
    if (static_cast<Index>(nonzero.size()) == m && no_dependent_rows(gram.dense, norms)) {
      out.keep = nonzero;
      out.gram = GramFactor{std::move(gram.dense), std::move(norms)};
      return out;
    }
    assembler.assemble(I, I, gram);  // no_dependent_rows factored it in place
    G = gram.dense.selfadjointView<Eigen::Lower>();
  }
  std::vector<Index> dependent;
  for (Index i = 0; i < m; ++i) {
    if (!(norms[static_cast<std::size_t>(i)] > 0)) dependent.push_back(i);
  }
  if (G.size() > 0) {
    const auto nz = static_cast<Index>(nonzero.size());
    Eigen::MatrixXd Gn(nz, nz);
    for (Index a = 0; a < nz; ++a) {
      for (Index b = 0; b < nz; ++b) {
        const auto i = nonzero[static_cast<std::size_t>(a)];
        const auto j = nonzero[static_cast<std::size_t>(b)];
        Gn(a, b) = G(i, j) / (norms[static_cast<std::size_t>(i)] * norms[static_cast<std::size_t>(j)]);
      }
    }
    Eigen::LDLT<Eigen::MatrixXd> ldlt(Gn);
    const Eigen::VectorXd d = ldlt.vectorD();
    const auto& perm = ldlt.transpositionsP();
    // Apply the transpositions to find which original index sits at each pivot position.
    std::vector<Index> order(static_cast<std::size_t>(nz));
    for (Index a = 0; a < nz; ++a) order[static_cast<std::size_t>(a)] = a;
    for (Index a = 0; a < nz; ++a) std::swap(order[static_cast<std::size_t>(a)], order[static_cast<std::size_t>(perm.coeff(a))]);
    std::vector<bool> is_dep(static_cast<std::size_t>(nz), false);
    for (Index a = 0; a < nz; ++a) {
      if (!(d[a] > kDependencyTol)) is_dep[static_cast<std::size_t>(order[static_cast<std::size_t>(a)])] = true;
    }
    for (Index a = 0; a < nz; ++a) {
      if (is_dep[static_cast<std::size_t>(a)]) {
        dependent.push_back(nonzero[static_cast<std::size_t>(a)]);
      } else {
        out.keep.push_back(nonzero[static_cast<std::size_t>(a)]);
      }
    }
    std::sort(dependent.begin(), dependent.end());
    // Consistency of each dependent row: A_i = Σ c_j A_j ⇒ need b_i = Σ c_j b_j.
    if (!dependent.empty() && !out.keep.empty()) {
      const auto r = static_cast<Index>(out.keep.size());
      Eigen::MatrixXd Gkk(r, r);
      for (Index a = 0; a < r; ++a)
        for (Index b = 0; b < r; ++b) Gkk(a, b) = G(out.keep[static_cast<std::size_t>(a)], out.keep[static_cast<std::size_t>(b)]);
      const Eigen::LDLT<Eigen::MatrixXd> kk(Gkk);
      Eigen::VectorXd bk(r);
      for (Index a = 0; a < r; ++a) bk[a] = p.b[out.keep[static_cast<std::size_t>(a)]];
      std::vector<Index> redundant;
      const std::vector<Index> basis = out.keep;
      for (const Index i : dependent) {
        if (!(norms[static_cast<std::size_t>(i)] > 0)) continue;  // zero rows: below
        Eigen::VectorXd gi(r);
        for (Index a = 0; a < r; ++a) gi[a] = G(out.keep[static_cast<std::size_t>(a)], i);
        const Eigen::VectorXd c = kk.solve(gi);
        const double predicted = c.dot(bk);
        const double scale = 1 + std::abs(p.b[i]) + c.cwiseAbs().dot(bk.cwiseAbs());
        if (std::abs(p.b[i] - predicted) <= 1e-9 * scale) {
          redundant.push_back(i);
          continue;
        }
        Eigen::VectorXd y = Eigen::VectorXd::Zero(m);
        y[i] = 1;
        for (Index a = 0; a < r; ++a) y[out.keep[static_cast<std::size_t>(a)]] = -c[a];
        y /= p.b.dot(y);
        const double violation = std::max(0.0, farkas_lambda_max(p, y));
        if (!out.farkas && std::isfinite(violation) &&
            violation <= kExactRayTol * farkas_scale(p, y)) {
          Certificate cert;
          cert.kind = Certificate::Kind::kPrimalInfeasible;
          cert.y = std::move(y);
          cert.violation = violation;
          out.farkas = std::move(cert);
          redundant.push_back(i);  // irrelevant once infeasible
        } else {
          // Only nearly dependent: kept (as its residual) for the interior-point method.
          out.near_dependent.push_back({i, basis, c});
        }
      }
      for (const auto& nd : out.near_dependent) out.keep.push_back(nd.row);
      std::sort(out.keep.begin(), out.keep.end());
      std::vector<Index> zero_rows;
      for (const Index i : dependent) {
        if (!(norms[static_cast<std::size_t>(i)] > 0)) zero_rows.push_back(i);
      }
      dependent = std::move(redundant);
      dependent.insert(dependent.end(), zero_rows.begin(), zero_rows.end());
      std::sort(dependent.begin(), dependent.end());
    }
  } else {
    out.keep = nonzero;
  }
  for (const Index i : dependent) {
    if (!(norms[static_cast<std::size_t>(i)] > 0) && p.b[i] != 0 && !out.farkas) {
      Certificate cert;  // A_i = 0 but b_i ≠ 0
      cert.kind = Certificate::Kind::kPrimalInfeasible;
      cert.y = Eigen::VectorXd::Zero(m);
      cert.y[i] = 1 / p.b[i];
      out.farkas = std::move(cert);
    }
  }
  out.removed = static_cast<Index>(dependent.size());
  return out;
}

Problem transform_near_dependent(const Problem& p, const std::vector<NearDependentRow>& rows,
                                 std::vector<double>& scales) {
  Problem out = p;
  scales.assign(rows.size(), 0.0);  // 0: not transformed
  for (std::size_t t = 0; t < rows.size(); ++t) {
    const NearDependentRow& nd = rows[t];
    const auto i = static_cast<std::size_t>(nd.row);
    SparseSymMatrix R;
    double bi = p.b[nd.row];
    auto add = [&R](const SparseSymMatrix& A, double f) {
      for (const auto& part : A.parts) {
        for (std::size_t e = 0; e < part.value.size(); ++e) {
          R.add(part.block, part.row[e], part.col[e], f * part.value[e]);
        }
      }
    };
    add(p.A[i], 1.0);
    for (std::size_t a = 0; a < nd.basis.size(); ++a) {
      const double cj = nd.c[static_cast<Index>(a)];
      if (cj == 0) continue;
      add(p.A[static_cast<std::size_t>(nd.basis[a])], -cj);
      bi -= cj * p.b[nd.basis[a]];
    }
    R.canonicalize(SparseSymMatrix::Duplicates::kSum, "nearly dependent row");
    const double norm_r = frobenius_norm(R);
    if (!(norm_r > 0) || !std::isfinite(norm_r)) continue;  // keep the row as it was
    const double s = frobenius_norm(p.A[i]) / norm_r;
    for (auto& part : R.parts) {
      for (auto& v : part.value) v *= s;
    }
    out.A[i] = std::move(R);
    out.b[nd.row] = s * bi;
    scales[t] = s;
  }
  return out;
}

Eigen::VectorXd untransform_y(const std::vector<NearDependentRow>& rows,
                              const std::vector<double>& scales, const Eigen::VectorXd& yt) {
  Eigen::VectorXd y = yt;
  for (std::size_t t = 0; t < rows.size(); ++t) {
    const NearDependentRow& nd = rows[t];
    if (scales[t] == 0.0) continue;  // the row was kept as it was
    const double sy = scales[t] * yt[nd.row];
    y[nd.row] = sy;
    for (std::size_t a = 0; a < nd.basis.size(); ++a) {
      y[nd.basis[a]] -= nd.c[static_cast<Index>(a)] * sy;
    }
  }
  return y;
}

double farkas_lambda_max(const Problem& p, const Eigen::VectorXd& y) {
  const BlockMatrix Aty = apply_At(p, y);
  double lmax = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    if (p.blocks[k].kind == BlockKind::kDiagonal) {
      lmax = std::max(lmax, Aty.blocks[k].maxCoeff());
    } else {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Aty.blocks[k], Eigen::EigenvaluesOnly);
      lmax = std::max(lmax, es.eigenvalues()(es.eigenvalues().size() - 1));
    }
  }
  return lmax;
}

double farkas_scale(const Problem& p, const Eigen::VectorXd& y) {
  double s = 0;
  for (Index i = 0; i < p.num_constraints(); ++i) {
    if (y[i] != 0) s += std::abs(y[i]) * frobenius_norm(p.A[static_cast<std::size_t>(i)]);
  }
  return s;
}

}  // namespace delaylmi::sdp::detail
