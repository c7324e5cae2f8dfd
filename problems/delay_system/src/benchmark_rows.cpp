#include "problems/delay_system/benchmark_rows.hpp"

#include <chrono>
#include <cmath>

#include <fmt/core.h>

#include <analysis/delay/delay_system_analysis.hpp>

#include "problems/delay_system/delay_system_problem.hpp"

namespace delaylmi::problems::delay_system {
namespace {

namespace dl = analysis::delay;

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

BenchmarkRow exact_row(const std::string& system, const std::string& quantity,
                       const PrintedNumber& published, const std::optional<double>& computed,
                       double seconds) {
  BenchmarkRow row{system, quantity, published.text, 0, RowStatus::kFailed, seconds, ""};
  if (!computed) {
    row.note = "the exact analysis found no such value";
    return row;
  }
  row.computed = *computed;
  // Printed rounded, or truncated (the paper prints 6.17258… as 6.1725).
  const bool truncated =
      *computed >= published.value && *computed < published.value + 2 * published.half_unit;
  row.status = published.matches(*computed) || truncated ? RowStatus::kOk : RowStatus::kDiffers;
  row.note = published.matches(*computed) ? "exact (crossing analysis)"
             : truncated                  ? "exact (crossing analysis); printed truncated"
                                          : "exact (crossing analysis)";
  return row;
}

}  // namespace

std::string to_string(RowStatus s) {
  switch (s) {
    case RowStatus::kOk: return "ok";
    case RowStatus::kDiffers: return "differs";
    case RowStatus::kFailed: return "failed";
  }
  return "?";
}

std::vector<BenchmarkRow> delay_benchmark_rows() {
  std::vector<BenchmarkRow> rows;
  for (const std::string& name : benchmark_names()) {
    const DelaySystemProblem p = benchmark_problem(name);
    const PublishedValues& pub = p.published;
    auto t0 = std::chrono::steady_clock::now();
    const dl::ExactReport ex = dl::exact_delay_analysis(p.system);
    const double exact_seconds = since(t0);
    if (pub.delay_margin) {
      rows.push_back(
          exact_row(name, "exact delay margin", *pub.delay_margin, ex.delay_margin, exact_seconds));
    }
    if (pub.stability_interval) {
      const bool one = ex.stability_intervals.size() == 1;
      rows.push_back(exact_row(name, "exact stability interval, lower end",
                               pub.stability_interval->first,
                               one ? std::optional(ex.stability_intervals[0].lower) : std::nullopt,
                               exact_seconds));
      rows.push_back(exact_row(name, "exact stability interval, upper end",
                               pub.stability_interval->second,
                               one ? ex.stability_intervals[0].upper : std::nullopt, 0));
    }
    for (const auto& [N, printed] : pub.max_delay) {
      t0 = std::chrono::steady_clock::now();
      dl::SearchSettings search;
      search.start_delay = p.start_delay;
      search.tolerance = p.tolerance;
      const dl::HierarchyBound b = dl::hierarchy_max_delay(p.system, N, {}, search);
      BenchmarkRow row{name, fmt::format("certified max delay N = {}", N), printed.text, 0,
                       RowStatus::kFailed, since(t0), b.message};
      if (b.certified_at_start && b.upper.certified && b.upper.converged) {
        row.computed = *b.upper.certified;
        // The search stops within tolerance·h of the LMI's bound, below it.
        const bool close = std::abs(row.computed - printed.value) <=
                           printed.half_unit + p.tolerance * printed.value;
        row.status = close ? RowStatus::kOk : RowStatus::kDiffers;
        row.note = fmt::format("{}; {} SDPs",
                               b.upper.at_certified.proved_feasible ? "proved"
                                                                    : "numerically verified",
                               b.sdps);
      }
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace delaylmi::problems::delay_system
