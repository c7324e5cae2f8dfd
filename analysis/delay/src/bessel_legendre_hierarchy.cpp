// The LMI of Seuret & Gouaisbaut (2015), Theorem 1, block by block with the paper's names
// (analysis/delay/bessel_legendre_hierarchy.hpp), on the segments between several delays
// through the segmented functional (analysis/delay/bessel_legendre_functional.hpp).
#include <algorithm>
#include <string>
#include <vector>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include <analysis/delay/bessel_legendre_functional.hpp>
#include <analysis/delay/bessel_legendre_hierarchy.hpp>
#include <lmi/expression.hpp>

#include "margin_verdict.hpp"

namespace delaylmi::analysis::delay {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using lmi::Expr;

void check_arguments(const LinearDelaySystem& system, double scale, int order) {
  system.validate();
  if (order < 0 || order > kMaxLegendreOrder) {
    throw InvalidDelaySystem(
        fmt::format("order N = {}: expected 0 ≤ N ≤ {}", order, kMaxLegendreOrder));
  }
  const char* what = system.delays.size() == 1 ? "delay h" : "delay scale c";
  if (!(scale > 0) || !std::isfinite(scale)) {
    throw InvalidDelaySystem(fmt::format("{} = {}: expected a finite value > 0", what, scale));
  }
  const std::vector<double> h = system.delays_at(scale);
  if (std::none_of(h.begin(), h.end(), [](double x) { return x > 0; })) {
    throw InvalidDelaySystem(
        "delay[*].nominal: every nominal delay is 0 (expected at least one > 0)");
  }
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!std::isfinite(h[i])) {
      throw InvalidDelaySystem(fmt::format("delay h_{} = {}·{}: not finite", i + 1, scale,
                                           system.delays[i].nominal));
    }
  }
}

detail::MarginProblem build(const LinearDelaySystem& system, double scale, int N) {
  check_arguments(system, scale, N);
  const std::vector<double> h = system.delays_at(scale);
  const Index n = system.order();
  // The segments [η_{j−1}, η_j] between the distinct delays, each with the order N and the
  // paper's state z = x_N = [x; Ω_{j,i}] (bessel_legendre_functional.hpp).
  const std::vector<double> ends = segment_ends(h);
  SegmentedLayout L = segmented_layout(n, ends, std::vector<int>(ends.size(), N),
                                       FunctionalState::kIntegrals);
  // F_0 = A e_1 + Σ_i A_i e_{slot(h_i)}: ẋ(t) = F_0 ξ (a zero delay adds to A).
  MatrixXd F0 = system.A * L.E[0];
  for (std::size_t i = 0; i < h.size(); ++i) {
    F0 += system.delays[i].matrix * L.E[static_cast<std::size_t>(L.slot(h[i]))];
  }
  with_dynamics(L, F0);

  detail::MarginProblem b{lmi::Problem{}, {}, {}, {}};
  lmi::Problem& p = b.p;
  const auto P = p.symmetric(L.pdim, "P");  // P_N
  std::vector<lmi::Variable> Sv, Rv;
  const bool one = L.m == 1;
  for (Index j = 0; j < L.m; ++j) {
    Sv.push_back(p.symmetric(n, one ? std::string("S") : fmt::format("S{}", j + 1)));
    Rv.push_back(p.symmetric(n, one ? std::string("R") : fmt::format("R{}", j + 1)));
  }
  b.t = p.scalar("t");
  std::vector<Expr> S(Sv.begin(), Sv.end()), R(Rv.begin(), Rv.end());
  // Φ_N = He(G_N(h)ᵀ P_N H_N) + Σ_j diag(S_j at η_{j−1}, −S_j at η_j)
  //       + Σ_j δ_j² F_0ᵀ R_j F_0 − Σ_j Γ_{N,j}ᵀ R_{N,j} Γ_{N,j}   ((Φ) of the functional).
  const Expr Phi = assemble_phi(L, Expr(P), S, R);
  const auto tI = [&](Index size) { return lmi::times_identity(b.t, size); };
  b.add_margined("Phi", -Phi - tI(L.dim) >= 0.0);
  b.add_margined("P_pos", P - tI(L.pdim) >= 0.0);
  Expr traces = lmi::trace(P);
  for (Index j = 0; j < L.m; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    b.add_margined(one ? std::string("S_pos") : fmt::format("S{}_pos", j + 1), S[ju] - tI(n) >= 0.0);
    traces += lmi::trace(S[ju]);
  }
  for (Index j = 0; j < L.m; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    b.add_margined(one ? std::string("R_pos") : fmt::format("R{}_pos", j + 1), R[ju] - tI(n) >= 0.0);
    traces += lmi::trace(R[ju]);
  }
  b.add_required("normalisation", traces == 1.0);
  p.add("t_at_most_1", b.t.expr <= 1.0);
  p.maximize(b.t);
  return b;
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
  const detail::MarginProblem b = build(system, delay, order);
  HierarchyTest out = detail::solve_margin_test(b, options);
  out.order = order;
  out.delay = delay;
  out.phi_order = b.p.constraints()[b.margined[0]].expr.rows();  // dim ξ
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace delaylmi::analysis::delay
