// The certified delay-scale interval of spec belotti_lmi_placement.md §5.
#include <algorithm>
#include <chrono>
#include <cmath>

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
    return analyse(ScaledModel::build(plant, dc, T), k, options).certified();
  };
  out.certified_at_one = test(1.0);
  if (!out.certified_at_one) {
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  // Upper edge.
  double lo = 1, hi = 0;
  for (double c = 2;; c *= 2) {
    const double cc = std::min(c, search.c_max);
    if (test(cc)) {
      lo = cc;
      if (cc >= search.c_max) break;
    } else {
      hi = cc;
      break;
    }
  }
  if (hi > 0) {
    while (hi - lo > search.tolerance) {
      const double mid = 0.5 * (lo + hi);
      (test(mid) ? lo : hi) = mid;
    }
    out.upper_fail = hi;
  }
  out.upper = lo;
  // Lower edge.
  double up = 1, down = 0;
  for (double c = 0.5;; c *= 0.5) {
    const double cc = std::max(c, search.c_min);
    if (test(cc)) {
      up = cc;
      if (cc <= search.c_min) break;
    } else {
      down = cc;
      break;
    }
  }
  if (down > 0) {
    while (up - down > search.tolerance) {
      const double mid = 0.5 * (up + down);
      (test(mid) ? up : down) = mid;
    }
    out.lower_fail = down;
  }
  out.lower = up;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace delaylmi::analysis::placement
