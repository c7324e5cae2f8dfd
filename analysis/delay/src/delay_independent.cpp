// The delay-independent LMI of analysis/delay/delay_independent.hpp.
#include <chrono>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <analysis/delay/delay_independent.hpp>
#include <lmi/expression.hpp>

#include "margin_verdict.hpp"

namespace delaylmi::analysis::delay {

DelayIndependentTest test_delay_independent(const LinearDelaySystem& system,
                                            const HierarchyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  system.validate();
  const Eigen::MatrixXd& A = system.A;
  const Eigen::Index n = A.rows();
  const std::size_t K = system.delays.size();
  detail::MarginProblem mp{lmi::Problem{}, {}, {}, {}};
  lmi::Problem& p = mp.p;
  const auto P = p.symmetric(n, "P");
  std::vector<lmi::Variable> S;
  for (std::size_t i = 0; i < K; ++i) {
    S.push_back(p.symmetric(n, K == 1 ? std::string("S") : fmt::format("S{}", i + 1)));
  }
  mp.t = p.scalar("t");
  // M: the first block row [AᵀP + PA + Σ S_i, P A_1, …, P A_K], then −S_i on the diagonal.
  lmi::Expr top_left = lmi::He(P * A);
  for (const lmi::Variable& Si : S) top_left += Si.expr;
  std::vector<std::vector<lmi::Cell>> rows(K + 1, std::vector<lmi::Cell>(K + 1, lmi::zero));
  rows[0][0] = top_left;
  for (std::size_t i = 0; i < K; ++i) {
    rows[0][i + 1] = lmi::Expr(P * system.delays[i].matrix);
    rows[i + 1][0] = lmi::star;
    rows[i + 1][i + 1] = lmi::Expr(-S[i].expr);
  }
  const lmi::Expr M = lmi::block_matrix(rows);
  const auto tI = [&](Eigen::Index size) { return lmi::times_identity(mp.t, size); };
  mp.add_margined("M", -M - tI(static_cast<Eigen::Index>(K + 1) * n) >= 0.0);
  mp.add_margined("P_pos", P - tI(n) >= 0.0);
  lmi::Expr traces = lmi::trace(P);
  for (std::size_t i = 0; i < K; ++i) {
    mp.add_margined(K == 1 ? std::string("S_pos") : fmt::format("S{}_pos", i + 1),
                    S[i] - tI(n) >= 0.0);
    traces += lmi::trace(S[i]);
  }
  mp.add_required("normalisation", traces == 1.0);
  p.add("t_at_most_1", mp.t.expr <= 1.0);
  p.maximize(mp.t);
  const HierarchyTest r = detail::solve_margin_test(mp, options);
  DelayIndependentTest out;
  out.status = r.status;
  out.message = r.message;
  out.scalars = r.scalars;
  out.verified_margin = r.verified_margin;
  out.proved_margin = r.proved_margin;
  out.numerically_feasible = r.numerically_feasible;
  out.proved_feasible = r.proved_feasible;
  out.feasible = r.feasible;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace delaylmi::analysis::delay
