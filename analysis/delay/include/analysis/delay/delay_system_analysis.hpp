#pragma once
/// \file
/// The whole analysis of a linear system with one or several delays, as `delaylmi delay` runs
/// it: the exact crossing analysis (crossings.hpp, one delay) and, for each Legendre order N,
/// the certified delay range of the Bessel–Legendre hierarchy (bessel_legendre_hierarchy.hpp;
/// for several delays the range of the scale c of h_i = c·nominal_i), compared with each other.

#include <functional>
#include <optional>
#include <vector>

#include "analysis/delay/bessel_legendre_hierarchy.hpp"
#include "analysis/delay/crossings.hpp"
#include "analysis/delay/delay_independent.hpp"
#include "analysis/delay/time_varying_delay.hpp"

namespace delaylmi::analysis::delay {

/// The time-varying-delay question (time_varying_delay.hpp): the largest h_max such that every
/// delay with h_min ≤ h(t) ≤ h_max and ḣ ≤ rate_max (no bound when empty) keeps it stable.
struct TimeVaryingQuestion {
  double h_min = 0;
  std::optional<double> rate_max;
};

struct DelaySystemOptions {
  std::vector<int> orders{0, 1, 2, 3};
  HierarchyOptions hierarchy;
  /// The search; lower_end is switched on by the analysis when A + Ad is not Hurwitz (the
  /// system can only be stable for delays bounded away from 0).
  SearchSettings search;
  ExactSettings exact;
  /// Also solve the delay-independent LMI (delay_independent.hpp) when A + Ad is Hurwitz.
  bool delay_independent_test = true;
  /// Start each order's search from what is known (SearchSettings::Hints): the certified ends
  /// of the lower orders already searched, and the ends of the exact stability interval (one
  /// delay) as the first trials beyond them. Off: every order searches from start_delay.
  bool warm_start = true;
  /// Also search the time-varying bound (one delay only; the search starts at
  /// search.start_delay, which must exceed h_min).
  std::optional<TimeVaryingQuestion> time_varying;
};

inline constexpr int kTimeVaryingRow = -1;

struct HierarchyRow {
  HierarchyBound bound;
  /// 100·(exact − certified)/exact for the upper end, against the exact interval that holds the
  /// start delay (engaged when both exist).
  std::optional<double> gap_percent;
  /// A certified end lies outside the exact interval (above its upper or below its lower end):
  /// the LMI certified an unstable delay, which would be a soundness bug (never expected).
  bool outside_exact = false;
};

struct DelaySystemReport {
  ExactReport exact;
  /// The exact stability interval that holds the start delay (the one the search explores).
  std::optional<StabilityInterval> explored_interval;
  bool lower_end_searched = false;
  /// The delay-independent LMI (engaged when solved: A + Ad Hurwitz and the option set).
  std::optional<DelayIndependentTest> delay_independent_lmi;
  std::vector<HierarchyRow> rows;  // one per order, in the order given
  /// The time-varying bound (engaged with DelaySystemOptions::time_varying); never above the
  /// exact constant-delay margin, which `outside_exact` of its row checks.
  std::optional<HierarchyRow> time_varying;
  double seconds = 0;
};

/// Throws InvalidDelaySystem for invalid data or options or an order outside 0..8. `progress`
/// gets (N, step) for every SDP (N = kTimeVaryingRow for the time-varying search).
[[nodiscard]] DelaySystemReport analyse_delay_system(
    const LinearDelaySystem& system, const DelaySystemOptions& options = {},
    const std::function<void(int, const SearchStep&)>& progress = {});

}  // namespace delaylmi::analysis::delay
