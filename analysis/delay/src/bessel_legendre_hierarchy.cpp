// The LMI of Seuret & Gouaisbaut (2015), Theorem 1, block by block with the paper's names
// (analysis/delay/bessel_legendre_hierarchy.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include <analysis/delay/bessel_legendre_hierarchy.hpp>
#include <lmi/expression.hpp>
#include <sdp/definiteness.hpp>

namespace delaylmi::analysis::delay {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using lmi::Expr;

// The strict LMIs, each written E − t·I ⪰ 0.
constexpr const char* kMargined[] = {"Phi", "P_pos", "S_pos", "R_pos"};

bool is_margined(const std::string& name) {
  return std::find_if(std::begin(kMargined), std::end(kMargined),
                      [&](const char* m) { return name == m; }) != std::end(kMargined);
}

void check_arguments(const LinearDelaySystem& system, double delay, int order) {
  system.validate();
  if (system.delays.size() != 1) {
    throw InvalidDelaySystem(fmt::format(
        "the Bessel–Legendre hierarchy for {} delays: not yet supported (one delay only)",
        system.delays.size()));
  }
  if (order < 0 || order > kMaxLegendreOrder) {
    throw InvalidDelaySystem(
        fmt::format("order N = {}: expected 0 ≤ N ≤ {}", order, kMaxLegendreOrder));
  }
  if (!(delay > 0) || !std::isfinite(delay)) {
    throw InvalidDelaySystem(fmt::format("delay h = {}: expected a finite value > 0", delay));
  }
}

struct Built {
  lmi::Problem p;
  lmi::Variable t;
};

Built build(const LinearDelaySystem& system, double h, int N) {
  check_arguments(system, h, N);
  const MatrixXd& A = system.A;
  const MatrixXd& Ad = system.delays[0].matrix;
  const Index n = A.rows();
  const Index cols = (N + 2) * n;  // dim ξ_N
  const MatrixXd I = MatrixXd::Identity(n, n);
  // e_i: the i-th n-block of ξ_N (1-based as in the paper).
  const auto e = [&](Index i) {
    MatrixXd E = MatrixXd::Zero(n, cols);
    E.block(0, (i - 1) * n, n, n) = I;
    return E;
  };
  // Γ_N(k) = e_1 − (−1)^k e_2 − Σ_{i<k} (2i+1)(1 − (−1)^{k+i}) e_{i+3}: dΩ_k/dt = Γ_N(k) ξ_N and
  // ∫_{t−h}^t ℒ_k ẋ ds = Γ_N(k) ξ_N (ℒ_k(1) = 1, ℒ_k(0) = (−1)^k, ℒ_k' = Σ (2i+1)(1 − (−1)^{k+i}) ℒ_i).
  const auto Gamma = [&](Index k) {
    MatrixXd G = e(1) - (k % 2 == 0 ? 1.0 : -1.0) * e(2);
    for (Index i = 0; i < k; ++i) {
      const double c = (2.0 * i + 1) * (1 - ((k + i) % 2 == 0 ? 1.0 : -1.0));
      if (c != 0) G -= c * e(i + 3);
    }
    return G;
  };
  // F_0 = A e_1 + Ad e_2: ẋ(t) = F_0 ξ_N.
  const MatrixXd F0 = A * e(1) + Ad * e(2);
  // G_N(h) = [e_1; h e_3; …; h e_{N+2}]: x_N = G_N(h) ξ_N.
  MatrixXd G((N + 1) * n, cols);
  G.topRows(n) = e(1);
  for (Index k = 0; k < N; ++k) G.middleRows((k + 1) * n, n) = h * e(k + 3);
  // H_N = [F_0; Γ_N(0); …; Γ_N(N−1)]: ẋ_N = H_N ξ_N.
  MatrixXd H((N + 1) * n, cols);
  H.topRows(n) = F0;
  for (Index k = 0; k < N; ++k) H.middleRows((k + 1) * n, n) = Gamma(k);
  // Γ_N = [Γ_N(0); …; Γ_N(N)] (the Bessel–Legendre inequality of order N).
  MatrixXd Gam((N + 1) * n, cols);
  for (Index k = 0; k <= N; ++k) Gam.middleRows(k * n, n) = Gamma(k);

  Built b{lmi::Problem{}, {}};
  lmi::Problem& p = b.p;
  const auto P = p.symmetric((N + 1) * n, "P");  // P_N
  const auto S = p.symmetric(n, "S");
  const auto R = p.symmetric(n, "R");
  b.t = p.scalar("t");
  // R_N = diag(R, 3R, …, (2N+1)R).
  std::vector<Expr> rn;
  for (Index k = 0; k <= N; ++k) rn.push_back((2.0 * k + 1) * R.expr);
  const Expr RN = lmi::block_diagonal(rn);
  const MatrixXd E1 = e(1), E2 = e(2);
  // Φ_N(h) = He(G_Nᵀ P_N H_N) + diag(S, −S, 0) + h² F_0ᵀ R F_0 − Γ_Nᵀ R_N Γ_N.
  const Expr Phi = lmi::He(MatrixXd(G.transpose()) * P * H) +
                   (MatrixXd(E1.transpose()) * S * E1 - MatrixXd(E2.transpose()) * S * E2) +
                   (h * h) * (MatrixXd(F0.transpose()) * R * F0) -
                   MatrixXd(Gam.transpose()) * RN * Gam;
  const auto tI = [&](Index size) { return lmi::times_identity(b.t, size); };
  p.add("Phi", -Phi - tI(cols) >= 0.0);
  p.add("P_pos", P - tI((N + 1) * n) >= 0.0);
  p.add("S_pos", S - tI(n) >= 0.0);
  p.add("R_pos", R - tI(n) >= 0.0);
  p.add("normalisation", lmi::trace(P) + lmi::trace(S) + lmi::trace(R) == 1.0);
  p.add("t_at_most_1", b.t.expr <= 1.0);
  p.maximize(b.t);
  return b;
}

// A rigorous lower bound of min λmin over the strict LMIs E_k (each stored as E_k − t·I): proves
// λmin(E_k − t·I) > −t, i.e. λmin(E_k) > 0, for the exact matrices at the returned point.
std::optional<double> proved_margin(const Built& b, const lmi::Result& r,
                                    const sdp::ProofOptions& proof) {
  const double t = r.value(b.t)(0, 0);
  double margin = HUGE_VAL;
  for (std::size_t i = 0; i < r.checks.size(); ++i) {
    if (!is_margined(r.checks[i].name)) continue;
    const lmi::Expr& e = b.p.constraints()[i].expr;
    const sdp::DefinitenessProof pr =
        sdp::prove_eigenvalue_bound(e.constant(), e.coefficients(), *r.y, -t, true, proof);
    if (pr.verdict != sdp::Verdict::kProved) return std::nullopt;
    margin = std::min(margin,
                      std::nextafter(std::nextafter(pr.lower_bound + t, -HUGE_VAL), -HUGE_VAL));
  }
  // The proofs imply λmin > 0 even where the rounded sum above falls a hair below it.
  if (!(margin > 0)) margin = std::nextafter(0.0, 1.0);
  return margin;
}

}  // namespace

lmi::SolveOptions HierarchyOptions::default_solve_options() {
  lmi::SolveOptions o;
  o.sdp.tol_gap_rel = 1e-10;
  o.sdp.tol_feas_rel = 1e-10;
  return o;
}

lmi::Problem hierarchy_problem(const LinearDelaySystem& system, double delay, int order) {
  return build(system, delay, order).p;
}

HierarchyTest test_hierarchy(const LinearDelaySystem& system, double delay, int order,
                             const HierarchyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const Built b = build(system, delay, order);
  HierarchyTest out;
  out.order = order;
  out.delay = delay;
  out.phi_order = (order + 2) * system.order();
  const lmi::CompiledProblem compiled = lmi::compile(b.p);
  out.scalars = compiled.size.used_scalar_variables;
  out.blocks = compiled.size.block_summary();
  const lmi::Result r = lmi::solve(b.p, compiled, options.solve);
  out.status = r.status;
  out.message = r.message;
  if (r.y) {
    const double t = r.value(b.t)(0, 0);
    out.margin = t;
    double verified = HUGE_VAL;
    bool others_ok = true;
    for (const lmi::ConstraintCheck& c : r.checks) {
      if (is_margined(c.name)) {
        verified = std::min(verified, c.min_eigenvalue + t);
      } else if (c.name != "t_at_most_1") {
        others_ok = others_ok && c.satisfied;
      }
    }
    out.verified_margin = verified;
    out.numerically_feasible = others_ok && verified > 0;
    // The normalisation only scales the point; the strict LMIs alone imply stability.
    if (verified > 0) {
      sdp::ProofOptions proof;
      proof.exact_max_order = 40;
      out.proved_margin = proved_margin(b, r, proof);
    }
    out.proved_feasible = out.proved_margin.has_value();
  }
  out.feasible =
      options.decide_on == Evidence::kProved ? out.proved_feasible : out.numerically_feasible;
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace delaylmi::analysis::delay
