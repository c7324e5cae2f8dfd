// The certified-delay search of analysis/delay/bessel_legendre_hierarchy.hpp: grow (or shrink)
// a bracket from the start delay by factors of 2, then narrow it by a safeguarded model-based
// step on the verified margins t*(h) of the certified delays (predicted_bound below; bisection
// when there is no model or the last certified step did not halve the bracket), or by bisection.
#include <chrono>
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include <analysis/delay/bessel_legendre_hierarchy.hpp>

namespace delaylmi::analysis::delay {

std::string to_string(SearchMethod m) {
  return m == SearchMethod::kPowerLaw ? "power-law" : "bisection";
}

std::string to_string(SearchPhase p) {
  switch (p) {
    case SearchPhase::kStart: return "start";
    case SearchPhase::kExpand: return "expand";
    case SearchPhase::kRefine: return "refine";
  }
  return "?";
}

void SearchSettings::validate() const {
  if (!(min_delay > 0) || !(start_delay >= min_delay) || !(max_delay > start_delay) ||
      !std::isfinite(max_delay)) {
    throw InvalidDelaySystem(fmt::format(
        "search delays: min {}, start {}, max {} (expected 0 < min ≤ start < max, finite)",
        min_delay, start_delay, max_delay));
  }
  if (!(tolerance > 0) || !(tolerance < 1)) {
    throw InvalidDelaySystem(fmt::format("tolerance = {}: expected 0 < tolerance < 1", tolerance));
  }
  if (max_sdps < 1) throw InvalidDelaySystem("max_sdps: expected at least 1");
}

namespace {

// The bound H predicted from the last certified delays h_i (moving towards the failed delay b)
// and margins t_i > 0 by the model t = c·|H − h|^p: with three points, H makes the two slopes
// p_12, p_23 of log t against log|H − h| equal (found by bisection between h_3 and b), and the
// prediction is the midpoint of that H and the chord's zero; with two points (or no such H before
// b), the chord's zero (p = 1). nullopt when the margins do not decrease.
std::optional<double> predicted_bound(const std::vector<std::pair<double, double>>& history,
                                      double b) {
  const std::size_t k = history.size();
  if (k < 2) return std::nullopt;
  const double u = b > history.back().first ? 1.0 : -1.0;  // direction of the search
  const auto [h2, t2] = history[k - 2];
  const auto [h3, t3] = history[k - 1];
  if (!(t2 > t3) || !(t3 > 0)) return std::nullopt;
  const double chord = h3 + t3 * (h3 - h2) / (t2 - t3);
  if (k < 3) return chord;
  const auto [h1, t1] = history[k - 3];
  if (!(t1 > t2)) return chord;
  const auto g = [&](double H) {
    const double p12 = std::log(t1 / t2) / std::log((u * (H - h1)) / (u * (H - h2)));
    const double p23 = std::log(t2 / t3) / std::log((u * (H - h2)) / (u * (H - h3)));
    return p12 - p23;
  };
  // g > 0 just past h3 (p_23 → 0); a root exists before b when g(b) < 0. Otherwise the data
  // fit no power law before b: the chord (which falls short of a convex margin's zero).
  if (!(g(b) < 0)) return chord;
  double lo = h3, hi = b;
  for (int it = 0; it < 100 && std::abs(hi - lo) > 1e-14 * std::abs(hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? lo : hi) = mid;
  }
  // The chord falls short of the bound and the fitted law tends to overshoot it (p grows near
  // the bound on the benchmarks): their midpoint.
  return 0.5 * (chord + 0.5 * (lo + hi));
}

struct Searcher {
  const std::function<HierarchyTest(double)>& test;  // the SDP at one delay
  const SearchSettings& search;
  const std::function<void(const SearchStep&)>& progress;
  HierarchyBound& out;

  HierarchyTest run(double h, SearchPhase phase) {
    HierarchyTest t = test(h);
    SearchStep s;
    s.sdp = ++out.sdps;
    s.delay = h;
    s.margin = t.verified_margin;
    s.feasible = t.feasible;
    s.proved = t.proved_feasible;
    s.phase = phase;
    s.seconds = t.seconds;
    out.seconds += t.seconds;
    out.scalars = t.scalars;
    out.blocks = t.blocks;
    out.phi_order = t.phi_order;
    out.steps.push_back(s);
    if (progress) progress(s);
    return t;
  }

  // The verified margin of a certified delay (the secant's data).
  static double value(const HierarchyTest& t) { return t.verified_margin.value_or(0.0); }

  // One end: `up` grows from `start` (certified, margin f_start), otherwise shrinks.
  SearchEnd end(const HierarchyTest& start, bool up) {
    SearchEnd e;
    e.certified = start.delay;
    e.at_certified = start;
    const double limit = up ? search.max_delay : search.min_delay;
    double a = start.delay;
    double b = 0;
    std::vector<std::pair<double, double>> history{{a, value(start)}};  // certified (h, t*)
    bool model_failed = false;
    int budget = search.max_sdps;
    for (;;) {
      if (budget-- <= 0) return e;
      const double x = up ? std::min(2 * a, limit) : std::max(a / 2, limit);
      HierarchyTest t = run(x, SearchPhase::kExpand);
      if (t.feasible) {
        a = x;
        history.emplace_back(x, value(t));
        e.certified = x;
        e.at_certified = std::move(t);
        if (x == limit) {
          e.at_limit = true;
          return e;
        }
        continue;
      }
      b = x;
      e.failed = x;
      break;
    }
    // The margin t*(h) of a certified delay decreases to 0 at the bound like c·d^p, d the
    // distance to it (p ≈ 1.5 on the benchmarks, so a chord falls short and creeps). The last
    // three certified delays fix (c, p, bound). On the failed side t* is 0, not negative,
    // whenever a singular non-strict solution exists (a stable subsystem certified alone gives
    // one, as in the first benchmark), so only certified delays enter the model.
    while (std::abs(b - a) > search.tolerance * a) {
      if (budget-- <= 0) return e;
      const double delta = 0.45 * search.tolerance * a;
      double x = 0.5 * (a + b);
      const double lo = std::min(a, b) + delta, hi = std::max(a, b) - delta;
      if (search.method == SearchMethod::kPowerLaw && lo < hi && !model_failed) {
        if (const std::optional<double> r = predicted_bound(history, b)) {
          // One half-tolerance past the prediction: an accurate one then closes the bracket
          // with one SDP on each side.
          x = std::clamp(*r + (b > a ? delta : -delta), lo, hi);
        }
      }
      const double width = std::abs(b - a);
      HierarchyTest t = run(x, SearchPhase::kRefine);
      if (t.feasible) {
        a = x;
        history.emplace_back(x, value(t));
        e.certified = x;
        e.at_certified = std::move(t);
      } else {
        b = x;
        e.failed = x;
      }
      // A step that did not halve the bracket: the model is poor here; bisect once.
      model_failed = std::abs(b - a) > 0.5 * width;
    }
    e.converged = true;
    return e;
  }
};

}  // namespace

HierarchyBound max_certified_delay(const std::function<HierarchyTest(double)>& test, int order,
                                   const SearchSettings& search,
                                   const std::function<void(const SearchStep&)>& progress) {
  search.validate();
  HierarchyBound out;
  out.order = order;
  out.method = search.method;
  Searcher s{test, search, progress, out};
  const HierarchyTest start = s.run(search.start_delay, SearchPhase::kStart);
  out.certified_at_start = start.feasible;
  if (!start.feasible) {
    out.upper.failed = search.start_delay;
    out.message = fmt::format("not certified at the start delay {:.6g} ({}, margin {})",
                              search.start_delay, lmi::to_string(start.status),
                              start.verified_margin ? fmt::format("{:.3g}", *start.verified_margin)
                                                    : std::string("none"));
    return out;
  }
  out.upper = s.end(start, true);
  if (search.lower_end) out.lower = s.end(start, false);
  const auto describe = [](const SearchEnd& e, const char* which) {
    if (e.at_limit) return fmt::format("{}: certified up to the limit {:.6g}", which, *e.certified);
    if (!e.converged) return fmt::format("{}: stopped at the SDP budget", which);
    return fmt::format("{}: [{:.6g}, {:.6g}]", which, *e.certified, *e.failed);
  };
  out.message = describe(out.upper, "upper");
  if (out.lower) out.message += "; " + describe(*out.lower, "lower");
  out.message += fmt::format("; {} SDPs", out.sdps);
  return out;
}

HierarchyBound hierarchy_max_delay(const LinearDelaySystem& system, int order,
                                   const HierarchyOptions& options, const SearchSettings& search,
                                   const std::function<void(const SearchStep&)>& progress) {
  return max_certified_delay(
      [&](double h) { return test_hierarchy(system, h, order, options); }, order, search,
      progress);
}

}  // namespace delaylmi::analysis::delay
