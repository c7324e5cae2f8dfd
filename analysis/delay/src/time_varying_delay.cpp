// The Wirtinger-based LMI with the reciprocally convex combination for a time-varying delay
// (analysis/delay/time_varying_delay.hpp), block by block with the names of the header.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <analysis/delay/time_varying_delay.hpp>
#include <lmi/expression.hpp>

#include "margin_verdict.hpp"

namespace delaylmi::analysis::delay {

void TimeVaryingDelay::validate() const {
  if (!std::isfinite(h_min) || !std::isfinite(h_max) || !(h_min >= 0) || !(h_max > h_min)) {
    throw InvalidDelaySystem(fmt::format(
        "delay range [{}, {}]: expected 0 ≤ h_min < h_max, both finite", h_min, h_max));
  }
  if (rate_max && !std::isfinite(*rate_max)) {
    throw InvalidDelaySystem(fmt::format("rate bound μ = {}: expected a finite value", *rate_max));
  }
}

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using lmi::Expr;

detail::MarginProblem build(const LinearDelaySystem& system, const TimeVaryingDelay& range) {
  system.validate();
  range.validate();
  if (system.delays.size() != 1) {
    throw InvalidDelaySystem(fmt::format(
        "the time-varying-delay condition for {} delays: one delay only",
        system.delays.size()));
  }
  const MatrixXd& A = system.A;
  const MatrixXd& Ad = system.delays[0].matrix;
  const Index n = A.rows();
  const double h1 = range.h_min, h2 = range.h_max, h12 = h2 - h1;
  const bool lower = h1 > 0;            // x(t−h_1), ν_0, S_1, R_1 present
  const bool rate = range.uses_rate();  // Q present
  // Positions of e_1 … e_7 in ξ (without the lower segment, e_2 = e_1 and e_5 is absent).
  const std::vector<Index> slot = lower ? std::vector<Index>{0, 1, 2, 3, 4, 5, 6}
                                        : std::vector<Index>{0, 0, 1, 2, -1, 3, 4};
  const Index cols = (lower ? 7 : 5) * n;
  const MatrixXd I = MatrixXd::Identity(n, n);
  const auto e = [&](Index i) {
    MatrixXd E = MatrixXd::Zero(n, cols);
    E.block(0, slot[i - 1] * n, n, n) = I;
    return E;
  };
  const auto stack = [&](const MatrixXd& a, const MatrixXd& b) {
    MatrixXd S(a.rows() + b.rows(), cols);
    S << a, b;
    return S;
  };
  const auto tr = [](const MatrixXd& M) { return MatrixXd(M.transpose()); };
  // F = A e_1 + Ad e_3: ẋ(t) = F ξ.
  const MatrixXd F = A * e(1) + Ad * e(3);
  // Γ_1 = [e_2 − e_3; e_2 + e_3 − 2e_6], Γ_2 = [e_3 − e_4; e_3 + e_4 − 2e_7] (Wirtinger on
  // [t−h(t), t−h_1] and [t−h_2, t−h(t)]).
  const MatrixXd G12 = stack(stack(e(2) - e(3), e(2) + e(3) - 2 * e(6)),
                             stack(e(3) - e(4), e(3) + e(4) - 2 * e(7)));

  // η = G(h(t)) ξ with G(h) = [e_1; h_1 e_5; (h − h_1)e_6 + (h_2 − h)e_7] (the h_1 rows only
  // with the lower segment), affine in h(t); η̇ = H ξ with H = [F; e_1 − e_2; e_2 − e_4].
  const auto G = [&](double h) {
    MatrixXd M = e(1);
    if (lower) M = stack(M, h1 * e(5));
    return stack(M, (h - h1) * e(6) + (h2 - h) * e(7));
  };
  MatrixXd H = F;
  if (lower) H = stack(H, e(1) - e(2));
  H = stack(H, e(2) - e(4));
  const Index eta = H.rows();

  detail::MarginProblem b;
  lmi::Problem& p = b.p;
  const auto P = p.symmetric(eta, "P");
  const auto S2 = p.symmetric(n, "S2");
  const auto R2 = p.symmetric(n, "R2");
  const auto X = p.full(2 * n, 2 * n, "X");
  b.t = p.scalar("t");
  const Expr R2t = lmi::block_diagonal({R2.expr, 3.0 * R2.expr});  // R̃_2
  const Expr RC = lmi::block_matrix({{R2t, X.expr}, {lmi::star, R2t}});
  // Φ without its He(G(h)ᵀPH) term, which is the only one that depends on h(t).
  Expr Phi = tr(e(2)) * S2 * e(2) - tr(e(4)) * S2 * e(4) + (h12 * h12) * (tr(F) * R2 * F) -
             tr(G12) * RC * G12;
  Expr trace = lmi::trace(P) + lmi::trace(S2) + lmi::trace(R2);
  std::vector<std::pair<std::string, Expr>> positive{
      {"P_pos", P.expr}, {"S2_pos", S2.expr}, {"R2_pos", R2.expr}, {"reciprocal", RC}};
  if (lower) {
    // + e_1ᵀS_1e_1 − e_2ᵀS_1e_2 + h_1² FᵀR_1F − Γ_0ᵀR̃_1Γ_0, Γ_0 = [e_1 − e_2; e_1 + e_2 − 2e_5].
    const auto S1 = p.symmetric(n, "S1");
    const auto R1 = p.symmetric(n, "R1");
    const MatrixXd G0 = stack(e(1) - e(2), e(1) + e(2) - 2 * e(5));
    const Expr R1t = lmi::block_diagonal({R1.expr, 3.0 * R1.expr});
    Phi = Phi + tr(e(1)) * S1 * e(1) - tr(e(2)) * S1 * e(2) + (h1 * h1) * (tr(F) * R1 * F) -
          tr(G0) * R1t * G0;
    trace = trace + lmi::trace(S1) + lmi::trace(R1);
    positive.emplace_back("S1_pos", S1.expr);
    positive.emplace_back("R1_pos", R1.expr);
  }
  if (rate) {
    // + e_1ᵀQ e_1 − (1 − μ) e_3ᵀQ e_3 (d/dt ∫_{t−h(t)}^t xᵀQx with ḣ ≤ μ and Q ⪰ 0).
    const auto Q = p.symmetric(n, "Q");
    Phi = Phi + tr(e(1)) * Q * e(1) - (1 - *range.rate_max) * (tr(e(3)) * Q * e(3));
    trace = trace + lmi::trace(Q);
    positive.emplace_back("Q_pos", Q.expr);
  }
  const auto tI = [&](Index size) { return lmi::times_identity(b.t, size); };
  // Φ(h(t)) is affine in h(t): Φ(h_1) ≺ 0 and Φ(h_2) ≺ 0 give it on the whole range.
  for (const auto& [name, h] : {std::pair{"Phi_at_h_min", h1}, std::pair{"Phi_at_h_max", h2}}) {
    const Expr Phi_h = lmi::He(tr(G(h)) * P * H) + Phi;
    b.add_margined(name, -Phi_h - tI(cols) >= 0.0);
  }
  for (const auto& [name, E] : positive) b.add_margined(name, E - tI(E.rows()) >= 0.0);
  b.add_required("normalisation", trace == 1.0);
  p.add("t_at_most_1", b.t.expr <= 1.0);
  p.maximize(b.t);
  return b;
}

}  // namespace

lmi::Problem time_varying_problem(const LinearDelaySystem& system,
                                  const TimeVaryingDelay& range) {
  return build(system, range).p;
}

HierarchyTest test_time_varying(const LinearDelaySystem& system, const TimeVaryingDelay& range,
                                const HierarchyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const detail::MarginProblem b = build(system, range);
  HierarchyTest out = detail::solve_margin_test(b, options);
  out.order = 1;
  out.delay = range.h_max;
  out.phi_order = (range.h_min > 0 ? 7 : 5) * system.order();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

HierarchyBound time_varying_max_delay(const LinearDelaySystem& system, double h_min,
                                      std::optional<double> rate_max,
                                      const HierarchyOptions& options,
                                      const SearchSettings& search,
                                      const std::function<void(const SearchStep&)>& progress) {
  if (search.lower_end) {
    throw InvalidDelaySystem("time-varying delays: the search of a lower end is not offered");
  }
  if (!(search.start_delay > h_min)) {
    throw InvalidDelaySystem(fmt::format(
        "time-varying delays: the start delay {} must exceed h_min = {}", search.start_delay,
        h_min));
  }
  return max_certified_delay(
      [&](double h) { return test_time_varying(system, {h_min, h, rate_max}, options); }, 1,
      search, progress);
}

}  // namespace delaylmi::analysis::delay
