// The common test of infeasibility certificates (certificate_check.hpp).
#include "certificate_check.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/core.h>

#include "dependent_rows.hpp"

namespace delaylmi::sdp::detail {
namespace {

bool refuse(std::string* why, std::string reason) {
  if (why != nullptr) *why = std::move(reason);
  return false;
}

}  // namespace

bool certificate_stands(const Problem& p, Certificate& c, const Settings& settings,
                        const RayEvidence& evidence, std::string* why) {
  constexpr double kNormTol = 1e-8;
  constexpr double kRoundingPsd = 1e-14;  // λmin(X) ≥ −this·‖X‖_F: ⪰ 0 to rounding
  if (c.kind == Certificate::Kind::kPrimalInfeasible) {
    if (c.y.size() != p.num_constraints() || !c.y.allFinite()) {
      return refuse(why, "the ray y is not finite");
    }
    const double by = p.b.dot(c.y);
    if (!(std::abs(by - 1) <= kNormTol * (1 + p.b.cwiseAbs().dot(c.y.cwiseAbs())))) {
      return refuse(why, fmt::format("bᵀy = {:.3g} instead of 1", by));
    }
    c.violation = std::max(0.0, farkas_lambda_max(p, c.y));
    if (!(c.violation <= settings.tol_infeas)) {
      return refuse(why, fmt::format("the ray y has λmax(A*(y)) = {:.2e} > tolerance {:.1e}",
                                     c.violation, settings.tol_infeas));
    }
    if (evidence.X != nullptr) {
      const double overlap = c.y.dot(apply_A(p, *evidence.X));  // <A*(y), X>
      if (!(overlap <= kMaxRayOverlap)) {
        return refuse(why, fmt::format("an iterate X ⪰ 0 has <A*(y), X> = {:.2e} for the ray y "
                                       "(bᵀy = 1): (P) is nearly feasible, with a large X",
                                       overlap));
      }
    }
    return true;
  }
  if (c.X.blocks.size() != p.blocks.size()) return refuse(why, "the ray X has the wrong blocks");
  for (const auto& b : c.X.blocks) {
    if (!b.allFinite()) return refuse(why, "the ray X is not finite");
  }
  const double cx = inner(p.C, c.X, p.blocks);
  if (!(std::abs(cx + 1) <= kNormTol * (1 + std::abs(cx)))) {
    return refuse(why, fmt::format("<C,X> = {:.3g} instead of −1", cx));
  }
  if (!(min_eigenvalue(c.X, p.blocks) >= -kRoundingPsd * frobenius_norm(c.X))) {
    return refuse(why, "the ray X is not ⪰ 0");
  }
  const Eigen::VectorXd AX = apply_A(p, c.X);
  c.violation = AX.norm();
  if (!(c.violation <= settings.tol_infeas)) {
    return refuse(why, fmt::format("the ray X has ‖A(X)‖ = {:.2e} > tolerance {:.1e}",
                                   c.violation, settings.tol_infeas));
  }
  if (evidence.y != nullptr && evidence.Z != nullptr) {
    const double overlap = evidence.y->dot(AX) + inner(*evidence.Z, c.X, p.blocks);
    if (!(overlap <= kMaxRayOverlap)) {
      return refuse(why, fmt::format("an iterate (y, Z ⪰ 0) has yᵀA(X) + <Z, X> = {:.2e} for "
                                     "the ray X (<C,X> = −1): (D) is nearly feasible, with a "
                                     "large y",
                                     overlap));
    }
  }
  return true;
}

}  // namespace delaylmi::sdp::detail
