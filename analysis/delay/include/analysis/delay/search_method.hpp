#pragma once
/// \file
/// How a certified-delay search narrows its bracket [certified, failed] (the hierarchy search of
/// bessel_legendre_hierarchy.hpp and the teleoperation search of teleoperation_lk.hpp).

#include <string>

namespace delaylmi::analysis::delay {

enum class SearchMethod {
  /// A safeguarded root finder on the verified margins t*(h) of the certified delays: the
  /// midpoint of the chord's zero (last two) and of the bound of the law t = c·|bound − h|^p
  /// fitted through the last three, one half-tolerance past it and kept inside the bracket;
  /// bisection without a model or after a step that did not halve the bracket. (Regula falsi is
  /// not usable: on the failed side t* is 0, not negative, whenever a singular non-strict
  /// solution exists, e.g. from a stable subsystem — the first benchmark has one.)
  kPowerLaw,
  kBisection,  // the midpoint of the bracket
};
[[nodiscard]] std::string to_string(SearchMethod m);  // "power-law", "bisection"

}  // namespace delaylmi::analysis::delay
