#include <algorithm>
#include <chrono>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <analysis/delay/delay_system_analysis.hpp>

namespace delaylmi::analysis::delay {

namespace {

// The gap to the exact interval that holds the start delay, and whether a certified end lies
// outside it (a soundness bug, never expected).
void judge(HierarchyRow& row, const DelaySystemReport& out) {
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
}

// What the search of order N may start from: the certified ends of the lower orders (the
// hierarchy is nested: order N feasible at h implies order N + 1 feasible at h) and the ends of
// the exact interval that holds the start delay, where no sound test certifies.
SearchSettings::Hints known_before(int order, const DelaySystemReport& out) {
  SearchSettings::Hints k;
  for (const HierarchyRow& row : out.rows) {
    if (row.bound.order >= order || row.outside_exact) continue;
    if (const std::optional<double>& c = row.bound.upper.certified)
      k.certified_above = std::max(k.certified_above.value_or(*c), *c);
    if (row.bound.lower && row.bound.lower->certified) {
      const double c = *row.bound.lower->certified;
      k.certified_below = std::min(k.certified_below.value_or(c), c);
    }
  }
  if (out.explored_interval) {
    k.fails_above = out.explored_interval->upper;
    if (out.explored_interval->lower > 0) k.fails_below = out.explored_interval->lower;
  }
  return k;
}

}  // namespace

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
  if (options.time_varying) {
    if (system.delays.size() != 1) {
      throw InvalidDelaySystem(fmt::format(
          "time-varying delays: one delay only (the file has {})", system.delays.size()));
    }
    const TimeVaryingDelay range{options.time_varying->h_min, options.search.start_delay,
                                 options.time_varying->rate_max};
    range.validate();  // h_min ≥ 0, below the start delay, a finite rate bound
  }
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
  // The orders are searched from the lowest (each starts from the ones below) and reported in
  // the order given.
  std::vector<int> ascending = options.orders;
  std::sort(ascending.begin(), ascending.end());
  for (const int N : ascending) {
    HierarchyRow row;
    search.hints = options.warm_start ? known_before(N, out) : SearchSettings::Hints{};
    row.bound = hierarchy_max_delay(
        system, N, options.hierarchy, search,
        [&](const SearchStep& s) {
          if (progress) progress(N, s);
        });
    judge(row, out);
    out.rows.push_back(std::move(row));
  }
  std::vector<HierarchyRow> given;
  for (const int N : options.orders) {
    given.push_back(*std::find_if(out.rows.begin(), out.rows.end(),
                                  [&](const HierarchyRow& r) { return r.bound.order == N; }));
  }
  out.rows = std::move(given);
  if (options.time_varying) {
    SearchSettings tv = options.search;
    tv.lower_end = false;
    HierarchyRow row;
    row.bound = time_varying_max_delay(
        system, options.time_varying->h_min, options.time_varying->rate_max, options.hierarchy,
        tv, [&](const SearchStep& s) {
          if (progress) progress(kTimeVaryingRow, s);
        });
    judge(row, out);
    // The range [h_min, h_max] holds the constant delays h_min too.
    if (row.bound.certified_at_start && out.explored_interval &&
        options.time_varying->h_min < out.explored_interval->lower) {
      row.outside_exact = true;
    }
    out.time_varying = std::move(row);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace delaylmi::analysis::delay
