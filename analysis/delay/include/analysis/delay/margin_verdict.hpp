#pragma once
/// \file
/// The verdict of a margin-form SDP (maximise t with every strict LMI written E_k − t·I ⪰ 0):
/// the margin min_k λmin(E_k) recomputed at the returned point, and its proof for the exact
/// matrices E_k built from the problem's doubles and the returned doubles (sdp/definiteness.hpp).

#include <cstddef>
#include <optional>
#include <vector>

#include <lmi/problem.hpp>
#include <lmi/solve.hpp>

namespace delaylmi::analysis::delay {

struct MarginVerdict {
  double verified = 0;  // min_k λmin(E_k), computed in double at the point
  bool numerically_feasible = false;  // verified > 0 and every `also_satisfied` check passes
  std::optional<double> proved;       // a rigorous lower bound of min_k λmin(E_k) > 0
};

/// `margined` and `also_satisfied` are indices into problem.constraints() (= result.checks);
/// `t` is the returned margin. Requires result.y.
[[nodiscard]] MarginVerdict margin_verdict(const lmi::Problem& problem, const lmi::Result& result,
                                           const std::vector<std::size_t>& margined,
                                           const std::vector<std::size_t>& also_satisfied,
                                           double t);

}  // namespace delaylmi::analysis::delay
