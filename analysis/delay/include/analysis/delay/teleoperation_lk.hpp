#pragma once
/// \file
/// Delay-dependent stability of bilateral teleoperation with saturated P+d control and
/// asymmetric time-varying delays: the Lyapunov-Krasovskii LMIs of de Lima & Souza
/// (Theorem 1, improved reciprocally convex lemma) and the Hua et al. 2017 style baseline
/// (classical Wirtinger reciprocally convex corollary), the maximum admissible delay by
/// bisection and the domain-of-attraction estimate of Observation 2.
///
/// Every block follows docs/teleoperation.md (§2, §3), which also explains why the published
/// 1.4690 s / 1.3997 s / δmax = 1.0551 / 1.0161 are not what the printed theorem gives (§6):
/// with ε = 0 the certified bound is ≈ 4.00 s
/// (total convention), and the baseline's 1.3997 s is the ε = 1e-6 strictness boundary
/// ("paper mode", an artifact of the margin, not a property of the delay system).
///
/// Soundness caveat (docs/teleoperation.md §6.4): LMI (9) bounds H·[q̇m, q̇s, e] only and leaves
/// out the delayed velocity integrals inside the saturation argument, so a "certified" bound is
/// certified for the LMIs as printed; reports say so.

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <lmi/solve.hpp>

#include "analysis/delay/search_method.hpp"

namespace delaylmi::analysis::delay {

using Index = Eigen::Index;

enum class Lemma {
  kImproved,   // Theorem 1: Lemma 3 (Seuret-Gouaisbaut 2016), X1, X2, Y1, Y2
  kClassical,  // baseline: classical reciprocally convex corollary, one Y
};
enum class DelayConvention {
  kTotal,       // reported value = d2 (round trip), dm2 = ds2 = d2/2
  kPerChannel,  // reported value = dm2 = ds2, d2 = 2·value
};
[[nodiscard]] std::string to_string(Lemma l);
[[nodiscard]] std::string to_string(DelayConvention c);

/// The data of the LMIs (n joints). Gains are n×n; the inertia bounds come from the arm model.
struct TeleoperationLmiData {
  Eigen::MatrixXd alpha_m, alpha_s;  // αm, αs
  Eigen::MatrixXd K_m, K_s;          // Km, Ks
  Eigen::VectorXd saturation;        // S_i
  double rho_m1 = 0, rho_s1 = 0;     // ϱ•1: λmin bounds of the inertia (enter LMI (9))
  double rho_m2 = 0, rho_s2 = 0;     // ϱ•2: λmax bounds (only in the optional Γδ term)
  double mu1 = 0, mu2 = 0;           // μ1 ≤ ḋ ≤ μ2
  [[nodiscard]] Index dof() const { return K_m.rows(); }
  /// Throws std::invalid_argument naming the field: sizes, symmetric gains, finite values,
  /// ϱ•1 > 0, S > 0, μ1 ≤ μ2 (and μ2 < 1 is not required by the LMIs).
  void validate() const;
};

/// How strictness is decided (docs/teleoperation.md §3, §6.2).
struct Strictness {
  /// A delay is feasible iff the verified margin t (max t with every strict LMI ⪰ t·I) is
  /// > epsilon (epsilon = 0: the certified ε = 0 test) or ≥ epsilon (epsilon > 0: the fixed-
  /// margin test; 1e-6 is the paper mode of docs/teleoperation.md §6.2, an artifact).
  double epsilon = 0;
  /// Apply the margin to X1, X2 ⪰ t·I too (Theorem 1 lists them as positive definite).
  bool margin_on_X = true;
};

/// Which verdict decides a delay: a proof about the exact matrices built from the returned point
/// (sdp/definiteness.hpp; rounding cannot fool it), or the double-precision check of λmin.
enum class Evidence { kProved, kNumeric };

struct LkOptions {
  Lemma lemma = Lemma::kImproved;
  Evidence decide_on = Evidence::kProved;
  DelayConvention convention = DelayConvention::kTotal;
  Strictness strictness;
  bool include_lmi9 = true;           // drop it only to reproduce variant G (19.99 s)
  bool independent_vertices = false;  // variant E: separate saturation vertex for each arm
  bool include_rho2 = false;          // Observation 2: δmax = 1/√(ω̄ + ϱm2 + ϱs2)
  /// Solver and check tolerance. The margin near the bound is ~1e-10 (docs/teleoperation.md
  /// §3), so the default asks the in-house solver for a relative gap and residuals of 1e-11
  /// (the default 1e-8 would leave t* uncertain by more than its value and the bound ~5e-3 s
  /// low).
  lmi::SolveOptions solve = default_solve_options();
  [[nodiscard]] static lmi::SolveOptions default_solve_options();
};

/// The delays of one test, from the reported value and the convention.
struct Delays {
  double reported = 0;
  double d2 = 0, dm2 = 0, ds2 = 0;
};
[[nodiscard]] Delays delays_for(double reported, DelayConvention c);

/// One feasibility SDP (margin form, docs/teleoperation.md §3) at one delay.
struct DelayTest {
  Delays delays;
  bool feasible = false;  // the verdict LkOptions::decide_on chose
  bool numerically_feasible = false;  // every LMI's λmin, computed in double, passes
  bool proved_feasible = false;       // proved for the exact matrices at the returned point
  /// Rigorous lower bound on min λmin over the strict LMIs (engaged when every one is proved).
  std::optional<double> proved_margin;
  /// Optimal margin t* reported by the solver (engaged when it returned a point).
  std::optional<double> margin;
  /// min over the strict LMIs of λmin at the returned point, recomputed; the verdict uses it.
  std::optional<double> verified_margin;
  /// An upper bound on t* from the dual (engaged when the solver certified optimality): a
  /// negative value certifies that no t > that value is feasible.
  std::optional<double> margin_upper_bound;
  lmi::Status status = lmi::Status::kSolverFailure;
  std::string message;
  std::vector<lmi::ConstraintCheck> checks;  // every LMI at the returned point
  Index scalar_variables = 0;
  std::string blocks;  // "18×16, 8×2, ..."
  double compile_seconds = 0;
  double solve_seconds = 0;
};

/// Builds and solves the margin SDP at the reported delay `reported`.
[[nodiscard]] DelayTest test_delay(const TeleoperationLmiData& data,
                                   double reported,
                                   const LkOptions& options);

/// The margin-form problem itself (for export, benchmarks and tests): maximise t subject to
/// the LMIs at the given delays. Variables are named as in docs/teleoperation.md §2 (W, Z, R,
/// Rm, Rs, X1, X2, Y1, Y2 or Y, Hkm, Hks, Ham, Has, t); constraints
/// "lmi10[D=..,ddot=..,alpha=..]", "lmi8a", "lmi8b", "lmi9[master,i]", "W_pos", ...
[[nodiscard]] lmi::Problem margin_problem(const TeleoperationLmiData& data,
                                          const Delays& d,
                                          const LkOptions& options);

struct BisectionSettings {
  double start_delay = 0.02;  // lo: must be feasible
  double tolerance = 1e-4;    // on the reported delay [s]
  double max_delay = 1000;    // give up doubling here ("feasible up to the cap")
  int max_steps = 200;
  /// How the bracket is narrowed once found (search_method.hpp).
  SearchMethod method = SearchMethod::kBisection;
};

struct BisectionStep {
  int step = 0;
  double delay = 0;
  std::optional<double> margin;  // verified margin
  std::optional<double> proved_margin;
  bool feasible = false;  // the deciding verdict
  bool proved = false;
  double seconds = 0;
  std::string phase;  // "start", "expand", "bisect" (or "refine" with the power-law method)
};

struct MaxDelayResult {
  bool found = false;           // a bracket [lo feasible, hi infeasible] was found and narrowed
  double max_delay = 0;         // lo: the largest delay certified feasible
  double infeasible_above = 0;  // hi: the smallest delay found not feasible
  /// The largest delay tested whose certificate is proved, and the largest tested that is
  /// numerically verified (the search brackets on LkOptions::decide_on; the other verdict is
  /// reported for the delays it tried).
  std::optional<double> max_delay_proved;
  std::optional<double> max_delay_numeric;
  DelayTest at_bound;           // the test at max_delay (certificate)
  DelayTest above_bound;        // the test at infeasible_above
  std::vector<BisectionStep> steps;
  double solve_seconds = 0;  // all SDPs
  std::string message;
};

/// Maximum admissible delay: from start_delay, double hi until not feasible, then bisect to
/// the tolerance. `progress` (optional) gets one call per SDP.
[[nodiscard]] MaxDelayResult max_delay(
    const TeleoperationLmiData& data,
    const LkOptions& options,
    const BisectionSettings& bisection = {},
    const std::function<void(const BisectionStep&)>& progress = {});

/// Observation 2: minimise ω̄ = ω1 + d2 ω2 + ½dm2² ω3 + ½ds2² ω4 + ½d2³ ω5 subject to
/// ω1 I ⪰ W, ω2 I ⪰ Z, ω3 I ⪰ Rm, ω4 I ⪰ Rs, ω5 I ⪰ R and (8), (9), (10) with ε = 0;
/// δmax = 1/√ω̄ (or 1/√(ω̄ + ϱm2 + ϱs2) with include_rho2).
struct DoaResult {
  Delays delays;
  /// Every LMI re-verified at the returned point: δmax is then a certified estimate (any
  /// feasible point gives one), whether or not the solver also proved it optimal.
  bool certified = false;
  bool optimal = false;  // the solver certified optimality as well (gap within tolerance)
  double delta_max = 0;
  /// Every LMI proved at the returned point: ω̄ rounded up is then a rigorous upper bound of the
  /// optimal ω̄ and delta_max_proved = 1/√(ω̄ + ϱ) rounded down a proved lower bound of δmax.
  bool proved = false;
  std::optional<double> delta_max_proved;
  double omega_bar = 0;
  std::array<double, 5> omega{};          // ω1..ω5
  std::array<double, 5> weights{};        // 1, d2, ½dm2², ½ds2², ½d2³
  std::array<double, 5> contributions{};  // weight·ω
  double rho2_term = 0;                   // ϱm2 + ϱs2 when included
  lmi::Status status = lmi::Status::kSolverFailure;
  std::string message;
  std::vector<lmi::ConstraintCheck> checks;
  double solve_seconds = 0;
};
[[nodiscard]] DoaResult domain_of_attraction(const TeleoperationLmiData& data,
                                             double reported,
                                             const LkOptions& options);

/// The verified margin at each delay (nullopt where the solver returned no point).
[[nodiscard]] std::vector<std::pair<double, std::optional<double>>> margin_curve(
    const TeleoperationLmiData& data, const LkOptions& options, const std::vector<double>& delays);

}  // namespace delaylmi::analysis::delay
