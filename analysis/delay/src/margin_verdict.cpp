// The margin-form verdict of analysis/delay/margin_verdict.hpp.
#include <algorithm>
#include <cmath>

#include <analysis/delay/margin_verdict.hpp>
#include <sdp/definiteness.hpp>

namespace delaylmi::analysis::delay {

MarginVerdict margin_verdict(const lmi::Problem& problem, const lmi::Result& result,
                             const std::vector<std::size_t>& margined,
                             const std::vector<std::size_t>& also_satisfied, double t) {
  MarginVerdict v;
  double verified = HUGE_VAL;
  for (const std::size_t i : margined) {
    verified = std::min(verified, result.checks.at(i).min_eigenvalue + t);
  }
  v.verified = verified;
  const bool others_ok = std::all_of(also_satisfied.begin(), also_satisfied.end(),
                                     [&](std::size_t i) { return result.checks.at(i).satisfied; });
  v.numerically_feasible = others_ok && verified > 0;
  if (!(verified > 0)) return v;
  // λmin(E_k − t·I) > −t, i.e. λmin(E_k) > 0, for the exact matrices at the point.
  sdp::ProofOptions proof;
  proof.exact_max_order = 40;
  double margin = HUGE_VAL;
  for (const std::size_t i : margined) {
    const lmi::Expr& e = problem.constraints()[i].expr;
    const sdp::DefinitenessProof pr =
        sdp::prove_eigenvalue_bound(e.constant(), e.coefficients(), *result.y, -t, true, proof);
    if (pr.verdict != sdp::Verdict::kProved) return v;
    // Two steps down: the sum pr.lower_bound + t is rounded.
    margin = std::min(margin,
                      std::nextafter(std::nextafter(pr.lower_bound + t, -HUGE_VAL), -HUGE_VAL));
  }
  // The proofs imply λmin > 0 even where the rounded sum falls a hair below it.
  v.proved = margin > 0 ? margin : std::nextafter(0.0, 1.0);
  return v;
}

}  // namespace delaylmi::analysis::delay
