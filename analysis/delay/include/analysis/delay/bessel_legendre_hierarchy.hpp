#pragma once
/// \file
/// The Bessel–Legendre hierarchy of LMI stability conditions for ẋ = A x(t) + Ad x(t − h) with
/// a constant delay h: Seuret & Gouaisbaut, "Hierarchy of LMI conditions for the stability
/// analysis of time-delay systems", Systems & Control Letters 81 (2015) 1–7, Theorem 1.
///
/// For the order N (0 = Jensen, 1 = Wirtinger) the LMI of one delay h is, with the paper's names,
///   ξ_N = [x(t); x(t−h); Ω_0/h; …; Ω_{N−1}/h],  Ω_k = ∫_{t−h}^t ℒ_k((s−t+h)/h) x(s) ds,
///   V_N = x_Nᵀ P_N x_N + ∫_{t−h}^t xᵀS x + h ∫_{−h}^0∫_{t+θ}^t ẋᵀR ẋ,  x_N = [x; Ω_0; …; Ω_{N−1}],
///   Φ_N(h) = He(G_N(h)ᵀ P_N H_N) + diag(S, −S, 0) + h² F_0ᵀ R F_0 − Γ_Nᵀ R_N Γ_N ≺ 0,
///   P_N ≻ 0, S ≻ 0, R ≻ 0,
/// F_0 = A e_1 + Ad e_2, G_N(h) = [e_1; h e_3; …; h e_{N+2}], H_N = [F_0; Γ_N(0); …; Γ_N(N−1)],
/// Γ_N = [Γ_N(0); …; Γ_N(N)], R_N = diag(R, 3R, …, (2N+1)R) and
///   Γ_N(k) = e_1 − (−1)^k e_2 − Σ_{i=0}^{k−1} (2i+1)(1 − (−1)^{k+i}) e_{i+3}.
/// It is solved in margin form: maximise t with P_N, S, R, −Φ_N ⪰ t·I and the normalisation
/// tr P_N + tr S + tr R = 1 (the LMIs are homogeneous, so without it t* would only be 0 or 1);
/// the delay is certified when t* > 0, and proved when λmin > 0 is proved for the exact matrices
/// at the returned point (sdp/definiteness.hpp).
///
/// Several delays h_i = c·nominal_i (LinearDelaySystem::delays_at) use the segmented functional
/// of bessel_legendre_functional.hpp with the order N on every segment [η_{j−1}, η_j] between
/// the distinct delays: ξ = [x; x(t−η_1); …; x(t−η_m); Ω_{1,·}/δ_1; …; Ω_{m,·}/δ_m], F_0 = A e_1 +
/// Σ_i A_i e_{slot(h_i)}, one S_j, R_j per segment, Φ_N = He(Hᵀ P_N G) + Σ_j (E_{j−1}ᵀS_jE_{j−1} −
/// E_jᵀS_jE_j) + Σ_j δ_j² F_0ᵀR_jF_0 − Σ_j Σ_i (2i+1) F_{j,i}ᵀR_jF_{j,i}, and the normalisation
/// tr P_N + Σ_j (tr S_j + tr R_j) = 1. For one segment this is Theorem 1 above, block for block;
/// equal delays share a segment (their matrices add in F_0).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <lmi/problem.hpp>
#include <lmi/solve.hpp>

#include "analysis/delay/linear_delay_system.hpp"
#include "analysis/delay/search_method.hpp"
#include "analysis/delay/teleoperation_lk.hpp"  // Evidence

namespace delaylmi::analysis::delay {

inline constexpr int kMaxLegendreOrder = 8;

struct HierarchyOptions {
  Evidence decide_on = Evidence::kProved;
  lmi::SolveOptions solve = default_solve_options();
  /// Relative gap and residuals 1e-10 (t* is small near the bound) and the exact proof
  /// fallback up to order 40.
  [[nodiscard]] static lmi::SolveOptions default_solve_options();
};

/// One SDP: the order-N LMI at one delay (or delay scale c, for several delays).
struct HierarchyTest {
  int order = 0;
  double delay = 0;  // h, or c for several delays
  bool feasible = false;              // the verdict HierarchyOptions::decide_on chose
  bool numerically_feasible = false;  // every LMI's λmin, computed in double, is > 0
  bool proved_feasible = false;       // λmin > 0 proved for the exact matrices at the point
  std::optional<double> margin;           // t* from the solver
  std::optional<double> verified_margin;  // min λmin of P_N, S, R, −Φ_N recomputed at the point
  std::optional<double> proved_margin;    // rigorous lower bound of it (when proved)
  lmi::Status status = lmi::Status::kSolverFailure;
  std::string message;
  Eigen::Index scalars = 0;  // scalar decision variables used
  std::string blocks;        // "8×1, 2×2, 1×1 (LP)"
  Eigen::Index phi_order = 0;  // dim ξ: (N+2)n for one delay, n(1 + m(N+1)) for m segments
  double seconds = 0;
};

/// The margin-form problem (variables P, S, R, t; constraints "Phi", "P_pos", "S_pos",
/// "R_pos", "normalisation", "t_at_most_1"; with m ≥ 2 segments S1, R1, …, "S1_pos", …,
/// "R1_pos", …). `delay` is h for one delay and the scale c of h_i = c·nominal_i for several.
/// Throws InvalidDelaySystem for invalid data, an order outside 0..kMaxLegendreOrder, a delay
/// (scale) that is not finite and > 0, or several delays whose nominal values are all 0.
[[nodiscard]] lmi::Problem hierarchy_problem(const LinearDelaySystem& system, double delay,
                                             int order);

/// Builds and solves the order-N SDP at `delay`.
[[nodiscard]] HierarchyTest test_hierarchy(const LinearDelaySystem& system, double delay,
                                           int order, const HierarchyOptions& options = {});


enum class SearchPhase { kStart, kExpand, kRefine };
[[nodiscard]] std::string to_string(SearchPhase p);  // "start", "expand", "refine"

struct SearchSettings {
  SearchMethod method = SearchMethod::kPowerLaw;
  double start_delay = 1;  // must be certified; the bracket grows from it by factors of 2
  double tolerance = 1e-4;  // stop when (infeasible − certified) ≤ tolerance·certified
  double max_delay = 1e3;   // give up growing here ("certified up to the cap")
  double min_delay = 1e-4;  // the lower-end search gives up shrinking here
  /// Also search the smallest certified delay below start_delay (for systems that need the
  /// delay to be stable: A + Ad not Hurwitz).
  bool lower_end = false;
  int max_sdps = 80;  // per end
  /// What is known before the search (delay_system_analysis.hpp fills it; every entry
  /// optional). Delays a weaker test certified — the lower orders of the hierarchy, since the
  /// order-N LMI feasible at h implies the order-(N+1) LMI feasible at h — where an end starts
  /// instead of start_delay (start_delay again when such a start is not certified); and delays
  /// where every sound test fails — the ends of the exact stability interval — tried first
  /// instead of the doubling.
  struct Hints {
    std::optional<double> certified_above;  // start of the upper end (> start_delay)
    std::optional<double> certified_below;  // start of the lower end (< start_delay)
    std::optional<double> fails_above;      // first trial above the upper end's start
    std::optional<double> fails_below;      // first trial below the lower end's start
  };
  Hints hints;
  /// Throws InvalidDelaySystem unless 0 < min_delay ≤ start_delay < max_delay, 0 < tolerance < 1
  /// and max_sdps ≥ 1.
  void validate() const;
};

struct SearchStep {
  int sdp = 0;  // 1, 2, … over the whole search
  double delay = 0;
  std::optional<double> margin;  // verified margin
  bool feasible = false;
  bool proved = false;
  SearchPhase phase = SearchPhase::kStart;
  double seconds = 0;
};

/// One end of the certified set: `certified` passed the test, `failed` (when engaged) did not,
/// and |failed − certified| ≤ tolerance·certified when `converged`.
struct SearchEnd {
  std::optional<double> certified;
  std::optional<double> failed;
  bool converged = false;
  bool at_limit = false;  // the cap (max_delay, or min_delay below) was certified
  HierarchyTest at_certified;  // the certificate at `certified`
};

struct HierarchyBound {
  int order = 0;
  SearchMethod method = SearchMethod::kPowerLaw;
  bool certified_at_start = false;
  SearchEnd upper;                // the max delay
  std::optional<SearchEnd> lower;  // with SearchSettings::lower_end
  std::vector<SearchStep> steps;
  int sdps = 0;
  double seconds = 0;
  Eigen::Index scalars = 0;
  std::string blocks;
  Eigen::Index phi_order = 0;
  std::string message;
};

/// The largest delay (and, with lower_end, the smallest) at which `test` certifies, by
/// SearchSettings::method; `order` is only recorded in the result. Each call of `test` solves
/// one SDP at the delay it is given.
[[nodiscard]] HierarchyBound max_certified_delay(
    const std::function<HierarchyTest(double)>& test, int order, const SearchSettings& search,
    const std::function<void(const SearchStep&)>& progress = {});

/// The largest delay (and, with lower_end, the smallest) at which the order-N LMI is
/// certified, by SearchSettings::method; for several delays the largest (smallest) scale c
/// (the delays there are system.delays_at(c), and the settings' delays are scales). Each SDP certifies its own delay; calling the bracket a
/// delay interval assumes, as the published searches do, that the certified set is an interval.
/// `progress` gets one call per SDP.
[[nodiscard]] HierarchyBound hierarchy_max_delay(
    const LinearDelaySystem& system, int order, const HierarchyOptions& options = {},
    const SearchSettings& search = {},
    const std::function<void(const SearchStep&)>& progress = {});

}  // namespace delaylmi::analysis::delay
