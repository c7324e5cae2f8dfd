// The certified delay-scale interval of docs/lmi-placement.md §3.7.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include <analysis/placement/bessel_legendre_analysis.hpp>
#include <analysis/receptance/invalid_input.hpp>

namespace delaylmi::analysis::placement {

DelayScaleReport certified_delay_scale(const receptance::SecondOrderSystem& plant,
                                       const receptance::Delays& delays,
                                       const Eigen::VectorXd& k,
                                       const AnalysisOptions& options,
                                       const DelayScaleOptions& search) {
  if (!(search.tolerance > 0) || !(search.c_min > 0) || !(search.c_min < 1) ||
      !(search.c_max > 1) || !std::isfinite(search.c_max)) {
    throw receptance::InvalidInput(
        fmt::format("placement: delay-scale search needs tolerance > 0 and 0 < c_min < 1 < c_max "
                    "(got {}, {}, {})",
                    search.tolerance,
                    search.c_min,
                    search.c_max));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const ScaledModel nominal = ScaledModel::build(plant, delays);
  const double omega_max = nominal.omega.maxCoeff();
  if (!(delays.max() > 0)) {
    throw receptance::InvalidInput("placement: delay-scale search needs a positive delay");
  }
  DelayScaleReport out;
  const auto test = [&](double c) {
    const receptance::Delays dc{c * delays.tau_f, c * delays.tau_g};
    const double T = std::max(c * delays.max(), omega_max > 0 ? 1.0 / omega_max : 0.0);
    ++out.sdps;
    return analyse(ScaledModel::build(plant, dc, T), k, options).accepted(search.decide_on);
  };
  out.certified_at_one = test(1.0);
  if (!out.certified_at_one) {
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  // One edge: from c = 1 multiply by `factor` (2 up, 1/2 down) up to `limit` while certified,
  // then bisect between the last certified and the first failed scale.
  const auto edge = [&](double factor, double limit) {
    double inside = 1;
    std::optional<double> outside;
    for (double c = factor;; c *= factor) {
      const double cc = factor > 1 ? std::min(c, limit) : std::max(c, limit);
      if (!test(cc)) {
        outside = cc;
        break;
      }
      inside = cc;
      if (cc == limit) break;
    }
    if (outside) {
      while (std::abs(*outside - inside) > search.tolerance) {
        const double mid = 0.5 * (inside + *outside);
        (test(mid) ? inside : *outside) = mid;
      }
    }
    return std::make_pair(inside, outside);
  };
  std::tie(out.upper, out.upper_fail) = edge(2.0, search.c_max);
  std::tie(out.lower, out.lower_fail) = edge(0.5, search.c_min);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace delaylmi::analysis::placement
