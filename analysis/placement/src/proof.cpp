// The proof of docs/lmi-placement.md §3.5: the conditions of the theorem (§3.3) for the exact
// matrices at the solver's point, by sdp::prove_eigenvalue_bound (sdp/definiteness.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "layout.hpp"

namespace delaylmi::analysis::placement::detail {

namespace {

// One LMI of the theorem: λmin(E(y)) > threshold (strict) or ≥ threshold, E the constraint's
// expression (constant and coefficients: the problem's doubles) at the point y.
sdp::DefinitenessProof prove_one(const lmi::Constraint& c,
                                 const Eigen::VectorXd& y,
                                 double threshold,
                                 bool strict,
                                 const sdp::ProofOptions& options) {
  return sdp::prove_eigenvalue_bound(
      c.expr.constant(), c.expr.coefficients(), y, threshold, strict, options);
}

std::string failure(const lmi::Constraint& c, const char* claim, const sdp::DefinitenessProof& p) {
  return fmt::format("{} ({}): {} — {}", c.name, claim, sdp::to_string(p.verdict), p.reason);
}

}  // namespace

Proof prove(const lmi::Problem& p,
            const MarginConstraints& c,
            const Eigen::VectorXd& y,
            const lmi::Variable& t_var,
            const sdp::ProofOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Proof out;
  const auto done = [&](sdp::Verdict v, std::string reason) {
    out.verdict = v;
    out.reason = std::move(reason);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };
  if (y.size() != p.num_scalars()) {
    return done(sdp::Verdict::kUndecided,
                fmt::format("the point has {} scalars, the problem {}", y.size(), p.num_scalars()));
  }
  // t is the scalar y_t itself, so t·I in the expressions is exact.
  const double t = y(t_var.offset);
  const auto& cs = p.constraints();
  // Φ ≺ 0 ⇔ λmin(tI − Φ) > t; Ppos ≻ 0 ⇔ λmin(Ppos + tI) > t.
  double margin = HUGE_VAL;
  for (const auto& [index, claim] : {std::pair{c.phi, "Phi < 0"}, std::pair{c.ppos, "Ppos > 0"}}) {
    const sdp::DefinitenessProof pr = prove_one(cs[index], y, t, true, options);
    if (pr.verdict != sdp::Verdict::kProved) return done(pr.verdict, failure(cs[index], claim, pr));
    // λmin of Φ's negative (of Ppos) ≥ lower_bound − t, rounded down.
    margin = std::min(margin,
                      std::nextafter(std::nextafter(pr.lower_bound - t, -HUGE_VAL), -HUGE_VAL));
  }
  // S_j, R_j ⪰ 0 (non-strict: the Bessel–Legendre bound needs only positive semidefiniteness).
  for (const std::size_t index : c.psd) {
    const sdp::DefinitenessProof pr = prove_one(cs[index], y, 0.0, false, options);
    if (pr.verdict != sdp::Verdict::kProved) return done(pr.verdict, failure(cs[index], ">= 0", pr));
  }
  // The proofs imply λmin > 0 even where the rounded difference above falls a hair below it.
  out.margin = margin > 0 ? margin : std::nextafter(0.0, 1.0);
  return done(sdp::Verdict::kProved,
              fmt::format("Phi < 0, Ppos > 0 and the {} S_j, R_j >= 0 proved at the point for the "
                          "exact matrices",
                          c.psd.size()));
}

}  // namespace delaylmi::analysis::placement::detail
