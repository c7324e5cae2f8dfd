// The verdict of a margin-form SDP (margin_verdict.hpp).
#include "margin_verdict.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <sdp/definiteness.hpp>

namespace delaylmi::analysis::delay::detail {

void MarginProblem::add_margined(const std::string& name, lmi::ConstraintSpec spec) {
  margined.push_back(p.constraints().size());
  p.add(name, std::move(spec));
}

void MarginProblem::add_required(const std::string& name, lmi::ConstraintSpec spec) {
  required.push_back(p.constraints().size());
  p.add(name, std::move(spec));
}

MarginVerdict margin_verdict(const MarginProblem& mp, const lmi::Result& r) {
  MarginVerdict out;
  if (!r.y) return out;
  const double t = r.value(mp.t)(0, 0);
  out.margin = t;
  double verified = HUGE_VAL;
  for (const std::size_t i : mp.margined) {
    verified = std::min(verified, r.checks[i].min_eigenvalue + t);
  }
  bool required_ok = true;
  for (const std::size_t i : mp.required) required_ok = required_ok && r.checks[i].satisfied;
  out.verified_margin = verified;
  out.numerically_feasible = required_ok && verified > 0;
  // The normalisation only scales the point; the strict LMIs alone imply the conclusion.
  if (verified > 0) {
    sdp::ProofOptions proof;
    proof.exact_max_order = 40;
    double margin = HUGE_VAL;
    for (const std::size_t i : mp.margined) {
      const lmi::Expr& e = mp.p.constraints()[i].expr;
      const sdp::DefinitenessProof pr =
          sdp::prove_eigenvalue_bound(e.constant(), e.coefficients(), *r.y, -t, true, proof);
      if (pr.verdict != sdp::Verdict::kProved) return out;
      margin = std::min(margin,
                        std::nextafter(std::nextafter(pr.lower_bound + t, -HUGE_VAL), -HUGE_VAL));
    }
    // The proofs imply λmin > 0 even where the rounded sum above falls a hair below it.
    out.proved_margin = margin > 0 ? margin : std::nextafter(0.0, 1.0);
    out.proved_feasible = true;
  }
  return out;
}

HierarchyTest solve_margin_test(const MarginProblem& mp, const HierarchyOptions& options) {
  HierarchyTest out;
  const lmi::CompiledProblem compiled = lmi::compile(mp.p);
  out.scalars = compiled.size.used_scalar_variables;
  out.blocks = compiled.size.block_summary();
  const lmi::Result r = lmi::solve(mp.p, compiled, options.solve);
  out.status = r.status;
  out.message = r.message;
  const MarginVerdict v = margin_verdict(mp, r);
  out.margin = v.margin;
  out.verified_margin = v.verified_margin;
  out.proved_margin = v.proved_margin;
  out.numerically_feasible = v.numerically_feasible;
  out.proved_feasible = v.proved_feasible;
  out.feasible =
      options.decide_on == Evidence::kProved ? out.proved_feasible : out.numerically_feasible;
  return out;
}

}  // namespace delaylmi::analysis::delay::detail
