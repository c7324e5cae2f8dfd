#pragma once
// Internal to analysis/delay: the verdict of a margin-form SDP (maximise t with E_k − t·I ⪰ 0 for
// the strict LMIs E_k ≻ 0 and a normalisation), shared by the hierarchy and the
// delay-independent test. Not installed; include only from analysis/delay/src.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <analysis/delay/bessel_legendre_hierarchy.hpp>
#include <lmi/problem.hpp>
#include <lmi/solve.hpp>

namespace delaylmi::analysis::delay::detail {

/// A margin-form problem: `margined` are the indices of the constraints E_k − t·I ⪰ 0 and
/// `required` those that must hold at the point (the normalisation); the others (t ≤ 1) only
/// bound the problem.
struct MarginProblem {
  lmi::Problem p;
  lmi::Variable t;
  std::vector<std::size_t> margined;
  std::vector<std::size_t> required;
  /// p.add, recording the constraint's index as margined or required.
  void add_margined(const std::string& name, lmi::ConstraintSpec spec);
  void add_required(const std::string& name, lmi::ConstraintSpec spec);
};

struct MarginVerdict {
  std::optional<double> margin;           // t* from the solver
  std::optional<double> verified_margin;  // min λmin(E_k) recomputed at the point
  std::optional<double> proved_margin;    // a rigorous lower bound of it (when proved)
  bool numerically_feasible = false;      // the required constraints hold and verified > 0
  bool proved_feasible = false;           // λmin(E_k) > 0 proved for the exact matrices
};

/// The verdict at the solver's point: λmin(E_k) = λmin(E_k − t·I) + t from the checks, and the
/// proof of λmin(E_k − t·I) > −t (sdp/definiteness.hpp, exact fallback up to order 40).
[[nodiscard]] MarginVerdict margin_verdict(const MarginProblem& mp, const lmi::Result& r);

/// Compiles and solves `mp` and fills what every margin test reports: the size (scalars,
/// blocks), the solver's status and message, the margins and the verdicts, and `feasible` on
/// options.decide_on. The caller sets order, delay, phi_order and seconds.
[[nodiscard]] HierarchyTest solve_margin_test(const MarginProblem& mp,
                                              const HierarchyOptions& options);

}  // namespace delaylmi::analysis::delay::detail
