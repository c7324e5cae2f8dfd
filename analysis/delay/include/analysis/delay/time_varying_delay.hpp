#pragma once
/// \file
/// Stability of ẋ(t) = A x(t) + Ad x(t − h(t)) for every time-varying delay with
/// h_min ≤ h(t) ≤ h_max and ḣ(t) ≤ μ: the Wirtinger-based inequality on each of the delay's
/// subintervals combined by the reciprocally convex lemma (Seuret & Gouaisbaut, "Wirtinger-based
/// integral inequality: application to time-delay systems", Automatica 49 (2013) 2860–2866,
/// §4; Park, Ko & Jeong, "Reciprocally convex approach to stability of systems with time-varying
/// delays", Automatica 47 (2011) 235–238). docs/delay-systems.md §7 gives the derivation.
///
/// With h_1 = h_min, h_2 = h_max, h_12 = h_2 − h_1 and
///   ξ = [x(t); x(t−h_1); x(t−h(t)); x(t−h_2); ν_0; ν_1; ν_2]  (e_1 … e_7 its n-blocks),
///   ν_0 = (1/h_1)∫_{t−h_1}^t x,  ν_1 = ∫_{t−h(t)}^{t−h_1} x / (h(t)−h_1),
///   ν_2 = ∫_{t−h_2}^{t−h(t)} x / (h_2−h(t)),
///   η = [x(t); ∫_{t−h_1}^t x; ∫_{t−h_2}^{t−h_1} x] = G(h(t)) ξ,
///   G(h) = [e_1; h_1 e_5; (h − h_1)e_6 + (h_2 − h)e_7],  η̇ = H ξ,  H = [F; e_1 − e_2; e_2 − e_4],
///   V = ηᵀP η + ∫_{t−h_1}^t xᵀS_1x + ∫_{t−h_2}^{t−h_1} xᵀS_2x + ∫_{t−h(t)}^t xᵀQ x
///       + h_1∫_{−h_1}^0∫_{t+θ}^t ẋᵀR_1ẋ + h_12∫_{−h_2}^{−h_1}∫_{t+θ}^t ẋᵀR_2ẋ,
/// the delay range is certified when P, S_1, S_2, Q, R_1, R_2 ≻ 0, the reciprocally convex
/// matrix [[R̃_2, X], [Xᵀ, R̃_2]] ≻ 0 (R̃ = diag(R, 3R), X free) and Φ(h_1) ≺ 0, Φ(h_2) ≺ 0 with
///   Φ(h) = He(G(h)ᵀP H) + e_1ᵀ(S_1 + Q)e_1 − e_2ᵀ(S_1 − S_2)e_2 − e_4ᵀS_2e_4 − (1 − μ)e_3ᵀQ e_3
///       + Fᵀ(h_1²R_1 + h_12²R_2)F − Γ_0ᵀR̃_1Γ_0 − [Γ_1; Γ_2]ᵀ[[R̃_2, X], [Xᵀ, R̃_2]][Γ_1; Γ_2],
/// which bounds V̇ ≤ ξᵀΦ(h(t))ξ and is affine in h(t), so its two ends cover the range;
/// F = A e_1 + Ad e_3, Γ_0 = [e_1 − e_2; e_1 + e_2 − 2e_5], Γ_1 = [e_2 − e_3; e_2 + e_3 − 2e_6],
/// Γ_2 = [e_3 − e_4; e_3 + e_4 − 2e_7]. With h_min = 0 the blocks x(t−h_1), ν_0, the second
/// block of η and the matrices S_1, R_1 drop out (e_2 = e_1). Without a rate bound (or μ ≥ 1) Q drops out. Only
/// the upper rate bound enters: the functional has no other ḣ-dependent term.
///
/// It is solved in margin form as the hierarchy is (bessel_legendre_hierarchy.hpp): maximise t
/// with every strict LMI written E − t·I ⪰ 0, the traces of the Lyapunov matrices summing to 1
/// and t ≤ 1; certified when t* > 0, proved when λmin(E) > 0 is proved for each exact E.

#include <functional>
#include <optional>

#include <lmi/problem.hpp>

#include "analysis/delay/bessel_legendre_hierarchy.hpp"
#include "analysis/delay/linear_delay_system.hpp"

namespace delaylmi::analysis::delay {

/// The delays allowed: h_min ≤ h(t) ≤ h_max, ḣ(t) ≤ rate_max (no bound when empty).
struct TimeVaryingDelay {
  double h_min = 0;
  double h_max = 1;
  std::optional<double> rate_max;
  /// Throws InvalidDelaySystem unless 0 ≤ h_min < h_max, both finite, and rate_max finite.
  void validate() const;
  /// Whether the Q term enters (a rate bound below 1).
  [[nodiscard]] bool uses_rate() const { return rate_max && *rate_max < 1; }
};

/// The margin-form problem (variables P, S_1, S_2, Q, R_1, R_2, X, t; constraints
/// "Phi_at_h_min", "Phi_at_h_max",
/// "P_pos", "S1_pos", "S2_pos", "Q_pos", "R1_pos", "R2_pos", "reciprocal", "normalisation",
/// "t_at_most_1", the ones that drop out omitted). Throws InvalidDelaySystem for invalid data,
/// an invalid range, or several delays.
[[nodiscard]] lmi::Problem time_varying_problem(const LinearDelaySystem& system,
                                                const TimeVaryingDelay& range);

/// Builds and solves the SDP for `range`; the result's `order` is 1 (Wirtinger) and its
/// `delay` is range.h_max.
[[nodiscard]] HierarchyTest test_time_varying(const LinearDelaySystem& system,
                                              const TimeVaryingDelay& range,
                                              const HierarchyOptions& options = {});

/// The largest h_max certified for the range [h_min, h_max] with ḣ ≤ rate_max, by the search of
/// bessel_legendre_hierarchy.hpp from search.start_delay (which must exceed h_min; a lower-end
/// search is refused). The bound's `order` is 1.
[[nodiscard]] HierarchyBound time_varying_max_delay(
    const LinearDelaySystem& system, double h_min, std::optional<double> rate_max,
    const HierarchyOptions& options = {}, const SearchSettings& search = {},
    const std::function<void(const SearchStep&)>& progress = {});

}  // namespace delaylmi::analysis::delay
