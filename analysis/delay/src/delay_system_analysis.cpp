#include <chrono>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <analysis/delay/delay_system_analysis.hpp>

namespace delaylmi::analysis::delay {

DelaySystemReport analyse_delay_system(const LinearDelaySystem& system,
                                       const DelaySystemOptions& options,
                                       const std::function<void(int, const SearchStep&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  system.validate();
  if (options.orders.empty()) throw InvalidDelaySystem("orders: expected at least one order");
  for (const int N : options.orders) {
    if (N < 0 || N > kMaxLegendreOrder)
      throw InvalidDelaySystem(fmt::format("order N = {}: expected 0 ≤ N ≤ {}", N, kMaxLegendreOrder));
  }
  options.search.validate();
  DelaySystemReport out;
  out.exact = exact_delay_analysis(system, options.exact);
  const double h0 = options.search.start_delay;
  for (const StabilityInterval& iv : out.exact.stability_intervals) {
    if (iv.lower < h0 && (!iv.upper || h0 < *iv.upper)) out.explored_interval = iv;
  }
  SearchSettings search = options.search;
  const Eigen::VectorXcd lam =
      Eigen::EigenSolver<Eigen::MatrixXd>(system.zero_delay_matrix(), false).eigenvalues();
  search.lower_end = search.lower_end || lam.real().maxCoeff() >= 0;
  out.lower_end_searched = search.lower_end;
  if (options.delay_independent_test && lam.real().maxCoeff() < 0) {
    out.delay_independent_lmi = test_delay_independent(system, options.hierarchy);
  }
  for (const int N : options.orders) {
    HierarchyRow row;
    row.bound = hierarchy_max_delay(
        system, N, options.hierarchy, search,
        [&](const SearchStep& s) {
          if (progress) progress(N, s);
        });
    const SearchEnd& up = row.bound.upper;
    if (up.certified && out.explored_interval && out.explored_interval->upper) {
      const double exact = *out.explored_interval->upper;
      row.gap_percent = 100 * (exact - *up.certified) / exact;
      row.outside_exact = *up.certified > exact;
    }
    if (row.bound.certified_at_start && !out.explored_interval &&
        out.exact.outcome == ExactOutcome::kDecided) {
      row.outside_exact = true;  // certified at a delay the exact analysis calls unstable
    }
    const std::optional<SearchEnd>& low = row.bound.lower;
    if (low && low->certified && out.explored_interval &&
        *low->certified < out.explored_interval->lower) {
      row.outside_exact = true;
    }
    out.rows.push_back(std::move(row));
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace delaylmi::analysis::delay
