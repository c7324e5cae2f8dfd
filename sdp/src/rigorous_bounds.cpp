// Rigorous optimal-value bounds and proved infeasibility certificates
// (sdp/include/sdp/rigorous_bounds.hpp; the method is docs/sdp-solver.md §8). Internal form:
// p* = inf{<C,X> : A(X) = b, X ⪰ 0}; every number that enters a bound is an enclosure or a
// directed bound of the exact quantity (rigorous_kernels.hpp).
#include <sdp/rigorous_bounds.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <fmt/core.h>

#include <sdp/definiteness.hpp>

#include "rigorous_data.hpp"
#include "rigorous_kernels.hpp"
#include "rigorous_shifted.hpp"

namespace delaylmi::sdp {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using rigorous::down;
using rigorous::Enclosure;
using rigorous::inflated;
using rigorous::kInf;
using rigorous::up;

using rigorous::identity_blocks;
using rigorous::Side;

// ---- Step 1: a-priori bounds t̄_j ≥ tr(X_j): rigorous::trace_bounds (rigorous_data.cpp). ---

// ---- Step 2: the LMI form. Z̃ = C − A*(ỹ) per block, with ‖Z − Z̃‖_F bounded. ------------------
struct FormedBlock {
  MatrixXd value;   // fl(Z̃_j) by Dot2, both triangles (n×1 for a diagonal block)
  MatrixXd radius;  // |Z_j − value| ≤ radius, entrywise
};

std::vector<FormedBlock> form_slack(const Problem& p, const SparseSymMatrix* C,
                                    const VectorXd& y) {
  std::vector<std::vector<rigorous::Dot2>> acc(p.blocks.size());
  for (std::size_t j = 0; j < p.blocks.size(); ++j) {
    const Index n = p.blocks[j].size;
    const Index cols = p.blocks[j].kind == BlockKind::kDiagonal ? 1 : n;
    acc[j].resize(static_cast<std::size_t>(n * cols));
  }
  auto add = [&](const SparseSymMatrix& S, double alpha) {
    for (const auto& part : S.parts) {
      const auto j = static_cast<std::size_t>(part.block);
      const bool diagonal = p.blocks[j].kind == BlockKind::kDiagonal;
      const Index n = p.blocks[j].size;
      for (std::size_t e = 0; e < part.value.size(); ++e) {
        const Index at = diagonal ? part.row[e] : part.row[e] + part.col[e] * n;
        acc[j][static_cast<std::size_t>(at)].add(alpha, part.value[e]);
      }
    }
  };
  if (C != nullptr) add(*C, 1.0);
  for (Index i = 0; i < p.num_constraints(); ++i) {
    if (y[i] != 0) add(p.A[static_cast<std::size_t>(i)], -y[i]);
  }
  std::vector<FormedBlock> z(p.blocks.size());
  for (std::size_t j = 0; j < p.blocks.size(); ++j) {
    const Index n = p.blocks[j].size;
    const bool diagonal = p.blocks[j].kind == BlockKind::kDiagonal;
    const Index cols = diagonal ? 1 : n;
    z[j].value = MatrixXd::Zero(n, cols);
    z[j].radius = MatrixXd::Zero(n, cols);
    for (Index c = 0; c < cols; ++c) {
      for (Index r = 0; r <= (diagonal ? n - 1 : c); ++r) {
        const Enclosure e = acc[j][static_cast<std::size_t>(r + c * n)].result();
        z[j].value(r, c) = e.mid;
        z[j].radius(r, c) = e.radius;
        if (!diagonal) {  // the lower triangle is the upper one: exactly symmetric
          z[j].value(c, r) = e.mid;
          z[j].radius(c, r) = e.radius;
        }
      }
    }
  }
  return z;
}

// A proved lower bound λ_j ≤ λmin(Z_j), or −∞; `estimate` its floating-point value.
rigorous::EigenBound slack_eigen_bound(const FormedBlock& f) {
  if (f.value.cols() == 1) {
    rigorous::EigenBound b;
    b.proved = true;
    b.bound = kInf;
    b.estimate = kInf;
    for (Index r = 0; r < f.value.rows(); ++r) {
      b.bound = std::min(b.bound, down(f.value(r, 0) - f.radius(r, 0)));
      b.estimate = std::min(b.estimate, f.value(r, 0));
    }
    return b;
  }
  const double error = rigorous::frobenius_upper(f.radius);  // ‖Z − fl(Z)‖₂ ≤ ‖·‖_F
  rigorous::EigenBound b = rigorous::prove_at_least(f.value, error, 0.0);
  if (b.proved) return b;
  if (rigorous::prove_psd_scaled(f.value, f.radius)) {
    b.proved = true;
    b.bound = 0;
    return b;
  }
  return rigorous::best_lower_bound(f.value, error);
}

// lower ≤ inf{<C,X> : A(X) = b, X ⪰ 0} (C = 0 when `C` is null): bᵀỹ + Σ_j min(0, λ_j)·t̄_j.
Side lmi_side(const Problem& p, const SparseSymMatrix* C, const VectorXd& y,
              const std::vector<double>& trace) {
  Side s;
  if (y.size() != p.num_constraints() || !y.allFinite()) {
    s.status = BoundStatus::kNonFinite;
    s.reason = "ỹ is missing or not finite";
    return s;
  }
  const std::vector<FormedBlock> z = form_slack(p, C, y);
  double correction = 0;  // Σ_j min(0, λ_j)·t̄_j, rounded down
  double worst = kInf;
  for (std::size_t j = 0; j < z.size(); ++j) {
    rigorous::EigenBound b = slack_eigen_bound(z[j]);
    if (!(b.bound >= 0) && p.blocks[j].kind == BlockKind::kSymmetric &&
        p.blocks[j].size <= rigorous::kExactMaxOrder && rigorous::exactly_psd(p, C, y, j, -1)) {
      b.proved = true;
      b.bound = 0;
    }
    if (!(b.bound >= 0) && p.blocks[j].kind == BlockKind::kDiagonal) {
      bool all = true;  // the entries not proved ≥ 0 in floating point, one by one
      for (Index r = 0; r < z[j].value.rows() && all; ++r) {
        if (!(down(z[j].value(r, 0) - z[j].radius(r, 0)) >= 0) && z[j].value(r, 0) >= 0)
          all = rigorous::exactly_psd(p, C, y, j, r);
        else
          all = z[j].value(r, 0) >= 0;
      }
      if (all) b.bound = 0;
    }
    worst = std::min(worst, b.proved ? b.bound : -kInf);
    if (b.proved && b.bound >= 0) continue;
    if (!b.proved || !std::isfinite(trace[j])) {
      s.status = BoundStatus::kNoInteriorLmiForm;
      s.reason = fmt::format(
          "no interior on the LMI form: λmin(C − Σ ỹ_i A_i) of block {} ≈ {:.3g}{}, not proved "
          "≥ 0, and the data give no a-priori bound on tr(X) of that block",
          j + 1, b.estimate, b.proved ? fmt::format(" (proved ≥ {:.3g})", b.bound) : "");
      s.value = -kInf;
      s.shortfall = std::max(std::abs(b.estimate), b.proved ? std::abs(b.bound) : 0.0);
      return s;
    }
    correction = down(correction + down(b.bound * trace[j]));
  }
  const Enclosure by = rigorous::dot_enclosure(p.b, y);
  s.value = down(by.lower() + correction);
  if (!std::isfinite(s.value)) {
    s.status = BoundStatus::kNonFinite;
    s.reason = "bᵀỹ overflows";
    s.value = -kInf;
    return s;
  }
  s.reason = correction == 0
                 ? fmt::format("bᵀỹ, λmin(C − Σ ỹ_i A_i) ≥ {:.3g} proved on every block", worst)
                 : fmt::format("bᵀỹ − {:.3g}: λmin(C − Σ ỹ_i A_i) ≥ {:.3g} proved, times the "
                               "a-priori trace bounds of X from the data",
                               -correction, worst);
  return s;
}

// ỹ moved to ỹ − t·d, d = G̃⁻¹A(I): Z grows by t·A*(d), the part of t·I that the constraints
// span, which lifts a boundary Z̃ into the cone where A*(d) is positive there (bᵀỹ drops by
// t·bᵀd). Tried with t = 100^k·shortfall, k = 1, 2, 3, when ỹ itself gives no bound.
Side lmi_side_moved(const Problem& p, const VectorXd& y, const std::vector<double>& trace,
                    const VectorXd& d) {
  Side s = lmi_side(p, &p.C, y, trace);
  if (s.status != BoundStatus::kNoInteriorLmiForm || d.size() != y.size() || !d.allFinite())
    return s;
  for (int k = 1; k <= 3; ++k) {
    const double t = std::max(s.shortfall, 1e-300) * std::pow(100.0, k);
    Side moved = lmi_side(p, &p.C, y - t * d, trace);
    if (moved.status == BoundStatus::kFinite) {
      moved.reason += fmt::format(", at ỹ − {:.3g}·G⁻¹A(I)", t);
      return moved;
    }
  }
  s.reason += ", nor after moving ỹ along G⁻¹A(I)";
  return s;
}

// ---- Step 3: the equality form. G = A A* (G_ik = <A_i, A_k>), with ‖G − G̃‖_F bounded. --------
struct Gram {
  MatrixXd value;
  double error = 0;
};

Gram gram(const Problem& p) {
  std::vector<Index> offset(p.blocks.size() + 1, 0);
  for (std::size_t j = 0; j < p.blocks.size(); ++j) {
    const Index n = p.blocks[j].size;
    offset[j + 1] = offset[j] + (p.blocks[j].kind == BlockKind::kDiagonal ? n : n * n);
  }
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> v;
  std::vector<Triplet> w;
  double most = 1;
  for (Index i = 0; i < p.num_constraints(); ++i) {
    const SparseSymMatrix& A = p.A[static_cast<std::size_t>(i)];
    for (const auto& part : A.parts) {
      const auto j = static_cast<std::size_t>(part.block);
      const Index n = p.blocks[j].size;
      const bool diagonal = p.blocks[j].kind == BlockKind::kDiagonal;
      for (std::size_t e = 0; e < part.value.size(); ++e) {
        const Index pos = offset[j] + (diagonal ? part.row[e] : part.row[e] + part.col[e] * n);
        const double weight = (diagonal || part.row[e] == part.col[e]) ? 1.0 : 2.0;
        v.emplace_back(pos, i, part.value[e]);
        w.emplace_back(pos, i, weight * part.value[e]);
      }
    }
    most = std::max(most, static_cast<double>(A.nnz()));
  }
  Eigen::SparseMatrix<double> V(offset.back(), p.num_constraints());
  Eigen::SparseMatrix<double> W(offset.back(), p.num_constraints());
  V.setFromTriplets(v.begin(), v.end());
  W.setFromTriplets(w.begin(), w.end());
  Gram g;
  g.value = MatrixXd(Eigen::SparseMatrix<double>(V.transpose()) * W);
  const MatrixXd abs = MatrixXd(Eigen::SparseMatrix<double>(V.cwiseAbs().transpose()) *
                                W.cwiseAbs());
  const double m = static_cast<double>(p.num_constraints());
  g.error = up(inflated(rigorous::gamma_bound(most + 1) *
                            inflated(rigorous::frobenius_upper(abs), most + 1),
                        2) +
               up(m * most * rigorous::kEta));
  return g;
}

// σ ≤ λmin(G) proved, below an inverse-iteration estimate with the factor of G̃.
double gram_lower_bound(const Gram& g, const Eigen::LLT<MatrixXd>& llt) {
  const Index m = g.value.rows();
  if (m == 0) return kInf;
  VectorXd v = VectorXd::Ones(m) / std::sqrt(static_cast<double>(m));
  double estimate = kInf;
  for (int it = 0; it < 30; ++it) {
    VectorXd w = llt.solve(v);
    const double norm = w.norm();
    if (!(norm > 0) || !std::isfinite(norm)) return -kInf;
    estimate = 1 / norm;
    v = w / norm;
  }
  for (const double f : {0.5, 0.1, 1e-3}) {
    const rigorous::EigenBound b = rigorous::prove_at_least(g.value, g.error, f * estimate);
    if (b.proved && b.bound > 0) return b.bound;
  }
  return -kInf;
}

// upper ≥ inf{<C,X> : A(X) = rhs, X ⪰ 0}, from X̃ (with the Gram matrix and its factor).
Side equality_side(const Problem& p, const BlockMatrix& X, const VectorXd& rhs, const Gram& g,
                   const Eigen::LLT<MatrixXd>& llt, double sigma) {
  Side s;
  s.value = kInf;
  bool finite = X.blocks.size() == p.blocks.size();
  for (const auto& b : X.blocks) finite = finite && b.allFinite();
  if (!finite) {
    s.status = BoundStatus::kNonFinite;
    s.reason = "X̃ is missing or not finite";
    return s;
  }
  if (!(sigma > 0)) {
    s.status = BoundStatus::kDependentConstraints;
    s.reason = fmt::format(
        "λmin(A A*) is not proved > 0 (‖G − G̃‖_F ≤ {:.2g}): the constraints may be linearly "
        "dependent, and no exactly feasible X near X̃ is determined",
        g.error);
    return s;
  }
  // X̂ = X̃ + A*(μ), G̃μ = rhs − A(X̃), twice (an approximation; only X̂ itself is used below).
  BlockMatrix Xh = X;
  for (int step = 0; step < 2; ++step) {
    const VectorXd mu = llt.solve(rhs - apply_A(p, Xh));
    const BlockMatrix dX = apply_At(p, mu);
    for (std::size_t j = 0; j < Xh.blocks.size(); ++j) Xh.blocks[j] += dX.blocks[j];
  }
  // X̂ + t·P(D), P(D) = D − A*(G̃⁻¹A(D)) (≈ the projection on the null space of A: the residual
  // barely changes), moves a boundary X̂ into the cone where P(D) is positive on the near-null
  // space of X̂: D the projector onto that space (eigenvalues below 1e-7·max(1, λmax)), then
  // D = I. t = 0 first.
  auto project = [&](BlockMatrix D) {
    const BlockMatrix dD = apply_At(p, llt.solve(apply_A(p, D)));
    for (std::size_t j = 0; j < D.blocks.size(); ++j) D.blocks[j] -= dD.blocks[j];
    return D;
  };
  auto near_null = [&]() {
    BlockMatrix D = delaylmi::sdp::zeros(p.blocks);
    for (std::size_t j = 0; j < D.blocks.size(); ++j) {
      const MatrixXd& B = Xh.blocks[j];
      if (p.blocks[j].kind == BlockKind::kDiagonal) {
        const double cut = 1e-7 * std::max(1.0, B.maxCoeff());
        for (Index r = 0; r < B.rows(); ++r) D.blocks[j](r, 0) = B(r, 0) < cut ? 1.0 : 0.0;
        continue;
      }
      const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(B);
      if (eig.info() != Eigen::Success) continue;
      const double cut = 1e-7 * std::max(1.0, eig.eigenvalues().maxCoeff());
      for (Index k = 0; k < B.rows(); ++k) {
        if (eig.eigenvalues()[k] < cut)
          D.blocks[j] += eig.eigenvectors().col(k) * eig.eigenvectors().col(k).transpose();
      }
    }
    return D;
  };
  BlockMatrix D = delaylmi::sdp::zeros(p.blocks);
  double t = 0;
  double first_estimate = kInf;
  double first_rho = 0;
  for (int attempt = 0; attempt < 7; ++attempt) {
    BlockMatrix Xt = Xh;
    for (std::size_t j = 0; j < Xt.blocks.size(); ++j) {
      MatrixXd& B = Xt.blocks[j];
      B += t * D.blocks[j];
      // Exactly symmetric: the matrix the proof is about.
      if (p.blocks[j].kind != BlockKind::kDiagonal) B = ((B + B.transpose()) * 0.5).eval();
    }
    // r' = rhs − A(X̂) enclosed; the exact correction A*(ν), Gν = r', has ‖A*(ν)‖_F ≤ ‖r'‖/√σ.
    std::vector<Enclosure> r(static_cast<std::size_t>(p.num_constraints()));
    for (Index i = 0; i < p.num_constraints(); ++i) {
      r[static_cast<std::size_t>(i)] = rigorous::minus(
          {rhs[i], 0}, rigorous::inner_enclosure(p.A[static_cast<std::size_t>(i)], Xt, p.blocks));
    }
    const double rho = up(rigorous::norm_upper(r) / down(std::sqrt(sigma)));
    if (!std::isfinite(rho)) {
      s.status = BoundStatus::kNonFinite;
      s.reason = "the residual of X̂ overflows";
      return s;
    }
    // X = X̂ + A*(ν) ⪰ 0 when λmin(X̂_j) ≥ ρ ≥ ‖A*(ν)_j‖₂ on every block.
    double worst = kInf;
    std::size_t worst_block = 0;
    for (std::size_t j = 0; j < Xt.blocks.size() && !(worst < rho); ++j) {
      const MatrixXd& B = Xt.blocks[j];
      rigorous::EigenBound e;
      if (p.blocks[j].kind == BlockKind::kDiagonal) {
        e.estimate = B.minCoeff();
        e.proved = e.estimate >= rho;
      } else {
        e = rigorous::prove_at_least(B, 0.0, rho);
      }
      if (!e.proved) {
        worst = e.estimate;
        worst_block = j;
      }
    }
    if (!(worst < rho)) {
      const Enclosure cx = rigorous::inner_enclosure(p.C, Xt, p.blocks);
      s.value = up(cx.upper() + up(rigorous::frobenius_upper(p.C) * rho));
      if (!std::isfinite(s.value)) {
        s.status = BoundStatus::kNonFinite;
        s.reason = "<C, X̂> overflows";
        s.value = kInf;
        return s;
      }
      s.reason = fmt::format(
          "<C, X̂> + ‖C‖_F·ρ: X̂ within ρ = {:.3g} of an exactly feasible X ⪰ 0, λmin(A A*) ≥ "
          "{:.3g}{}",
          rho, sigma, t > 0 ? fmt::format(", X̂ moved by {:.3g}·P(D) into the cone", t) : "");
      return s;
    }
    if (attempt == 0) {
      first_estimate = worst;
      s.reason = fmt::format(
          "no interior on the equality form: λmin(X̂) of block {} ≈ {:.3g} is not proved ≥ ρ = "
          "{:.3g}, the distance to an exactly feasible X",
          worst_block + 1, worst, rho);
    }
    if (attempt == 0) first_rho = rho;
    if (!std::isfinite(first_estimate)) break;
    if (attempt == 0) D = project(near_null());
    if (attempt == 3) D = project(identity_blocks(p));
    t = (std::max(0.0, -first_estimate) + first_rho + 1e-14) * std::pow(100.0, attempt % 3 + 1);
  }
  s.status = BoundStatus::kNoInteriorEqualityForm;
  s.shortfall = std::max(0.0, -first_estimate) + first_rho;
  s.reason += ", nor after moving X̂ along the projections of its near-null space and of I";
  return s;
}

struct GramFactor {
  Gram g;
  Eigen::LLT<MatrixXd> llt;
  double sigma = -kInf;
};

GramFactor factor_gram(const Problem& p) {
  GramFactor f;
  f.g = gram(p);
  if (!f.g.value.allFinite()) return f;
  f.llt.compute(f.g.value);
  if (f.llt.info() == Eigen::Success) f.sigma = gram_lower_bound(f.g, f.llt);
  return f;
}

// d = G̃⁻¹A(I) for lmi_side_moved (empty without a factor of G̃).
VectorXd interior_direction(const Problem& p, const GramFactor& f) {
  if (f.llt.info() != Eigen::Success || f.llt.rows() != p.num_constraints()) return {};
  return f.llt.solve(apply_A(p, identity_blocks(p)));
}

void set_lower(RigorousBounds& out, Side s) {
  out.lower = s.status == BoundStatus::kFinite ? s.value : -kInf;
  out.lower_status = s.status;
  out.lower_reason = std::move(s.reason);
}

void set_upper(RigorousBounds& out, Side s) {
  out.upper = s.status == BoundStatus::kFinite ? s.value : kInf;
  out.upper_status = s.status;
  out.upper_reason = std::move(s.reason);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const char* to_string(BoundStatus s) {
  switch (s) {
    case BoundStatus::kFinite:
      return "finite";
    case BoundStatus::kNoApproximateSolution:
      return "no_approximate_solution";
    case BoundStatus::kNoInteriorLmiForm:
      return "no_interior_lmi_form";
    case BoundStatus::kNoInteriorEqualityForm:
      return "no_interior_equality_form";
    case BoundStatus::kDependentConstraints:
      return "dependent_constraints";
    case BoundStatus::kNonFinite:
      break;
  }
  return "non_finite";
}

const char* to_string(InfeasibilityProof p) {
  switch (p) {
    case InfeasibilityProof::kProved:
      return "proved";
    case InfeasibilityProof::kUndecided:
      return "undecided";
    case InfeasibilityProof::kNotClaimed:
      break;
  }
  return "not_claimed";
}

RigorousBounds bound_from_y(const Problem& problem, const VectorXd& y) {
  const auto t0 = std::chrono::steady_clock::now();
  RigorousBounds out;
  const GramFactor f = factor_gram(problem);
  set_lower(out, lmi_side_moved(problem, y, rigorous::trace_bounds(problem), interior_direction(problem, f)));
  out.verify_seconds = seconds_since(t0);
  return out;
}

RigorousBounds bound_from_x(const Problem& problem, const BlockMatrix& X) {
  const auto t0 = std::chrono::steady_clock::now();
  RigorousBounds out;
  const GramFactor f = factor_gram(problem);
  set_upper(out, equality_side(problem, X, problem.b, f.g, f.llt, f.sigma));
  out.verify_seconds = seconds_since(t0);
  return out;
}

RigorousBounds verify_bounds(const Problem& problem, const Result& result,
                             const VerifyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RigorousBounds out;
  if (result.certificate) {
    // A Farkas ray proves infeasibility when the homogeneous problem it solves has a rigorous
    // bound of the right sign: (P) infeasible if inf{0 : A(X) = b, X ⪰ 0} > 0 is proved from y
    // (bᵀy > 0, −A*(y) ⪰ 0 up to the trace bounds); (D) infeasible if
    // inf{<C,X> : A(X) = 0, X ⪰ 0} < 0 is proved from the ray X (then it is −∞).
    const Certificate& c = *result.certificate;
    const char* which = c.kind == Certificate::Kind::kPrimalInfeasible ? "equality" : "LMI";
    Side s;
    bool proved = false;
    if (c.kind == Certificate::Kind::kPrimalInfeasible) {
      s = lmi_side(problem, nullptr, c.y, rigorous::trace_bounds(problem));
      proved = s.status == BoundStatus::kFinite && s.value > 0;
      if (s.status == BoundStatus::kFinite)
        s.reason = fmt::format("inf{{0 : A(X) = b, X ⪰ 0}} ≥ {:.6g} from the ray y ({})",
                               s.value, s.reason);
    } else {
      const GramFactor f = factor_gram(problem);
      s = equality_side(problem, c.X, VectorXd::Zero(problem.num_constraints()), f.g, f.llt,
                        f.sigma);
      proved = s.status == BoundStatus::kFinite && s.value < 0;
      if (s.status == BoundStatus::kFinite)
        s.reason = fmt::format("an exact ray X ⪰ 0, A(X) = 0 with <C,X> ≤ {:.6g} ({})", s.value,
                               s.reason);
    }
    out.infeasibility = proved ? InfeasibilityProof::kProved : InfeasibilityProof::kUndecided;
    out.infeasibility_reason =
        fmt::format("the {} form is infeasible: {}{}", which, proved ? "" : "not proved: ",
                    s.reason);
    out.lower_status = out.upper_status = BoundStatus::kNoApproximateSolution;
    out.lower_reason = out.upper_reason =
        "the solve returned an infeasibility certificate, verified instead";
    out.verify_seconds = seconds_since(t0);
    return out;
  }
  const Solution& point = result.solution ? *result.solution : result.last_iterate;
  if (point.y.size() != problem.num_constraints() || point.X.blocks.size() != problem.blocks.size()) {
    out.lower_reason = out.upper_reason = "the solve returned no approximate solution";
    out.verify_seconds = seconds_since(t0);
    return out;
  }
  const GramFactor f = factor_gram(problem);
  set_lower(out, lmi_side_moved(problem, point.y, rigorous::trace_bounds(problem),
                                interior_direction(problem, f)));
  // X̃ too close to the boundary: a point from the problem shifted into the interior, proved
  // against the original data (rigorous_shifted.hpp).
  const rigorous::EqualityProof prove = [&](const BlockMatrix& X) {
    return equality_side(problem, X, problem.b, f.g, f.llt, f.sigma);
  };
  set_upper(out, rigorous::equality_side_shifted(problem, point.X, prove(point.X), prove, options));
  out.verify_seconds = seconds_since(t0);
  return out;
}

}  // namespace delaylmi::sdp
