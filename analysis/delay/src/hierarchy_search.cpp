// The certified-delay search of analysis/delay/bessel_legendre_hierarchy.hpp: grow (or shrink)
// a bracket from the start delay (or from a delay a weaker test certified, SearchSettings::Hints)
// by factors of 2 (after trying a delay known to fail, when one is known), then narrow it by a safeguarded model-based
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

#include "bound_model.hpp"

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

  // One end: `up` grows from `start` (certified, margin f_start), otherwise shrinks; the first
  // trial is `first_trial` when it lies beyond the start and within the limit.
  SearchEnd end(const HierarchyTest& start, bool up, std::optional<double> first_trial) {
    SearchEnd e;
    e.certified = start.delay;
    e.at_certified = start;
    const double limit = up ? search.max_delay : search.min_delay;
    if (start.delay == limit) {  // a start at the cap (from a weaker test's end at the cap)
      e.at_limit = true;
      return e;
    }
    const auto beyond = [&](double x, double a) {
      return up ? x > a && x <= limit : x < a && x >= limit;
    };
    if (first_trial && !beyond(*first_trial, start.delay)) first_trial.reset();
    Bracket bracket(search.method, start.delay, value(start));
    int budget = search.max_sdps;
    for (;;) {
      if (budget-- <= 0) return e;
      const double a = bracket.certified();
      double x = up ? std::min(2 * a, limit) : std::max(a / 2, limit);
      if (first_trial) x = *std::exchange(first_trial, std::nullopt);
      HierarchyTest t = run(x, SearchPhase::kExpand);
      if (t.feasible) {
        bracket.certify(x, value(t));
        e.certified = x;
        e.at_certified = std::move(t);
        if (x == limit) {
          e.at_limit = true;
          return e;
        }
        continue;
      }
      bracket.fail(x, t.verified_margin);
      e.failed = x;
      break;
    }
    // The margin t*(h) of a certified delay decreases to 0 at the bound like c·d^p, d the
    // distance to it (p ≈ 1.5 on the benchmarks, so a chord falls short and creeps). The last
    // three certified delays fix (c, p, bound). On the failed side t* is often 0, not negative
    // (a singular non-strict solution exists whenever a stable subsystem is certified alone, as
    // in the first benchmark); where it is negative, regula falsi on both ends (bound_model.hpp).
    bracket.start_refining();
    while (std::abs(bracket.failed() - bracket.certified()) >
           search.tolerance * bracket.certified()) {
      if (budget-- <= 0) return e;
      const double x = bracket.next(0.45 * search.tolerance * bracket.certified());
      HierarchyTest t = run(x, SearchPhase::kRefine);
      if (t.feasible) {
        bracket.certify(x, value(t));
        e.certified = x;
        e.at_certified = std::move(t);
      } else {
        bracket.fail(x, t.verified_margin);
        e.failed = x;
      }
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
  const SearchSettings::Hints& hints = search.hints;
  // Each end starts from the delay certified by a weaker test when there is one (and it is
  // certified here too), otherwise from start_delay.
  std::optional<HierarchyTest> start_above, start_below;
  if (hints.certified_above && *hints.certified_above > search.start_delay &&
      *hints.certified_above <= search.max_delay) {
    start_above = s.run(*hints.certified_above, SearchPhase::kStart);
    if (!start_above->feasible) start_above.reset();
  }
  if (search.lower_end && hints.certified_below && *hints.certified_below < search.start_delay &&
      *hints.certified_below >= search.min_delay) {
    start_below = s.run(*hints.certified_below, SearchPhase::kStart);
    if (!start_below->feasible) start_below.reset();
  }
  std::optional<HierarchyTest> plain;
  if (!start_above || (search.lower_end && !start_below)) {
    plain = s.run(search.start_delay, SearchPhase::kStart);
    if (plain->feasible) {
      if (!start_above) start_above = plain;
      if (!start_below) start_below = plain;
    }
  }
  if (start_above && !start_below) start_below = start_above;
  out.certified_at_start = start_above.has_value();
  if (!start_above) {
    const HierarchyTest& start = *plain;
    out.upper.failed = search.start_delay;
    out.message = fmt::format("not certified at the start delay {:.6g} ({}, margin {})",
                              search.start_delay, lmi::to_string(start.status),
                              start.verified_margin ? fmt::format("{:.3g}", *start.verified_margin)
                                                    : std::string("none"));
    return out;
  }
  out.upper = s.end(*start_above, true, hints.fails_above);
  if (search.lower_end) out.lower = s.end(*start_below, false, hints.fails_below);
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
