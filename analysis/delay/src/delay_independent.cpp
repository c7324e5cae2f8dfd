// The delay-independent LMI of analysis/delay/delay_independent.hpp.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include <analysis/delay/delay_independent.hpp>
#include <lmi/expression.hpp>
#include <sdp/definiteness.hpp>

namespace delaylmi::analysis::delay {

DelayIndependentTest test_delay_independent(const LinearDelaySystem& system,
                                            const HierarchyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  system.validate();
  if (system.delays.size() != 1) {
    throw InvalidDelaySystem(fmt::format(
        "the delay-independent test for {} delays: not yet supported (one delay only)",
        system.delays.size()));
  }
  const Eigen::MatrixXd& A = system.A;
  const Eigen::MatrixXd& Ad = system.delays[0].matrix;
  const Eigen::Index n = A.rows();
  lmi::Problem p;
  const auto P = p.symmetric(n, "P");
  const auto S = p.symmetric(n, "S");
  const auto t = p.scalar("t");
  const lmi::Expr M = lmi::block_matrix({{lmi::He(P * A) + S, P * Ad}, {lmi::star, -S.expr}});
  const char* margined[] = {"M", "P_pos", "S_pos"};
  p.add("M", -M - lmi::times_identity(t, 2 * n) >= 0.0);
  p.add("P_pos", P - lmi::times_identity(t, n) >= 0.0);
  p.add("S_pos", S - lmi::times_identity(t, n) >= 0.0);
  p.add("normalisation", lmi::trace(P) + lmi::trace(S) == 1.0);
  p.add("t_at_most_1", t.expr <= 1.0);
  p.maximize(t);
  const lmi::Result r = lmi::solve(p, options.solve);
  DelayIndependentTest out;
  out.status = r.status;
  out.message = r.message;
  out.scalars = r.size.used_scalar_variables;
  if (r.y) {
    const double tv = r.value(t)(0, 0);
    const auto is_margined = [&](const std::string& name) {
      return std::find_if(std::begin(margined), std::end(margined),
                          [&](const char* m) { return name == m; }) != std::end(margined);
    };
    double verified = HUGE_VAL;
    bool others_ok = true;
    for (const lmi::ConstraintCheck& c : r.checks) {
      if (is_margined(c.name)) {
        verified = std::min(verified, c.min_eigenvalue + tv);
      } else if (c.name != "t_at_most_1") {
        others_ok = others_ok && c.satisfied;
      }
    }
    out.verified_margin = verified;
    out.numerically_feasible = others_ok && verified > 0;
    if (verified > 0) {
      // λmin(E − t·I) > −t, i.e. λmin(E) > 0, for the exact matrices at the point.
      sdp::ProofOptions proof;
      proof.exact_max_order = 40;
      double margin = HUGE_VAL;
      bool proved = true;
      for (std::size_t i = 0; i < r.checks.size() && proved; ++i) {
        if (!is_margined(r.checks[i].name)) continue;
        const lmi::Expr& e = p.constraints()[i].expr;
        const sdp::DefinitenessProof pr =
            sdp::prove_eigenvalue_bound(e.constant(), e.coefficients(), *r.y, -tv, true, proof);
        proved = pr.verdict == sdp::Verdict::kProved;
        margin = std::min(margin, std::nextafter(std::nextafter(pr.lower_bound + tv, -HUGE_VAL),
                                                 -HUGE_VAL));
      }
      if (proved) out.proved_margin = margin > 0 ? margin : std::nextafter(0.0, 1.0);
    }
    out.proved_feasible = out.proved_margin.has_value();
  }
  out.feasible =
      options.decide_on == Evidence::kProved ? out.proved_feasible : out.numerically_feasible;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace delaylmi::analysis::delay
