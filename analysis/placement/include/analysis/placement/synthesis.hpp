#pragma once
/// \file
/// Synthesis of k = k0 + V·kr (docs/lmi-placement.md §4; the § below are that page's): the
/// assigned poles stay exactly where the receptance stage put them (G V = 0), and kr is chosen
/// so that every other root of the delayed closed loop is certified left of −α, α as large as
/// the method finds.
///
///  - Finsler (descriptor) form of the analysis LMI (§4.1): Φ_d + He(Y Ad(kr)) ⪯ tI, lossless
///    for fixed kr; with the rank-one split Y = y b⁺ + ZΠ it is jointly linear in
///    (P, S, R, Z, kr, t) for a fixed y = Y b.
///  - Alternation (§4.2): A) Finsler analysis at (kr, α) gives y; B) the SDP in (…, Z, kr) at
///    that y gives kr′ (the current kr stays feasible, so t never increases); C) extrapolation
///    kr + β(kr′ − kr), β ∈ {4, 2}, tried at α + d; D) raise α by d while certified. Every SDP
///    runs at a certified α and α is the continuation parameter.
///  - Every accepted iterate carries a certificate re-verified in double precision (§3.5), of
///    the direct form or of the Finsler form (a Finsler certificate implies the direct one).
///  - Optional Ms constraint (§4.4): Re(z̄_c z(kr))/|z_c| ≥ ρ on a frequency grid, linear in
///    kr, an inner approximation of |z| ≥ ρ with z = 1 + L(jω).

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <analysis/placement/bessel_legendre_analysis.hpp>

namespace delaylmi::analysis::placement {

/// Why the alternation of synthesise() stopped.
enum class StopReason {
  kStall,               // n_stall iterations without a raise of α
  kAlphaGoal,           // α reached SynthesisOptions::alpha_goal
  kMaxIterations,       // max_iterations done
  kWallClock,           // wall_seconds used up
  kNoStartCertificate,  // no certified α*(k0) to start from
  kFinslerFailure,      // the Finsler analysis gave no y at a certified point
};
/// "stall", "alpha_goal", "max_iterations", "wall_clock", "no_start_certificate",
/// "finsler_failure" (the words of `delaylmi place --json`).
[[nodiscard]] const char* to_string(StopReason r);

/// Why the Ms phase of synthesise() stopped.
enum class MsPhaseStop {
  kTargetMet,       // the distance to −1 reached 1/Ms
  kTrustRegion,     // the trust region shrank below 1e-4
  kIterations,      // phase_iterations done
  kWallClock,       // wall_seconds used up
  kFinslerFailure,  // the Finsler analysis gave no y at α_fix
  kNotCertified,    // the start point is not certified at α_fix
};
/// "target_met", "trust_region", "iterations", "wall_clock", "finsler_failure",
/// "not_certified".
[[nodiscard]] const char* to_string(MsPhaseStop s);

/// Ms constraint for step B: z(ω_i; k) = 1 − a_i k with a_i = rows.row(i) (the loop-gain rows
/// a(jω_i) of the receptance method, 1 + L = 1 − a k). At the grid's local minima of the current
/// |z_c| that are ≤ activation (and `neighbours` points either side), step B requires
/// Re(z̄_c z)/|z_c| ≥ min(1/target, (1 − 1e-3)|z_c|) — linear in kr, an inner approximation of
/// |z| ≥ that bound, strictly satisfied by the current kr — and every accepted step (B,
/// extrapolation, raise) needs min_i |z_i| ≥ min(1/target, min_i |z_c,i|) − 1e-6 on the whole
/// grid: the distance to −1 never falls below 1/target, nor below the current one.
///
/// Ms phase (§4.4): the rows above keep the distance
/// but cannot raise it from a start that violates 1/target. If the α search ends with
/// min |z| < 1/target, α is lowered to α_fix = α − phase_alpha_drop·max(1, |α|) and the
/// alternation runs with a new step B: y fixed, maximise ρ subject to Re(z̄_c z(kr))/|z_c| ≥ ρ
/// at the active grid points, |kr_l − kr_c,l| ≤ Δ (trust region) and the Finsler LMI at α_fix
/// with margin t ≤ ½·t_A (the current kr satisfies all of it). A step is accepted when it is
/// certified at α_fix and the true grid distance grows (Δ × 1.5, else Δ / 2); the phase ends
/// at min |z| ≥ 1/target, Δ < 1e-4 or phase_iterations, and α is then raised again while
/// certified (the distance kept by the rule above).
struct MsConstraint {
  double target = 2;        // Ms bound (> 1)
  Eigen::MatrixXcd rows;    // nω × 2N
  double activation = 1.5;  // linearise only where |z_c| ≤ activation (must be ≥ 1/target)
  int neighbours = 3;       // grid points either side of each local minimum
  int phase_iterations = 40;       // 0: no Ms phase
  double phase_alpha_drop = 0.05;  // α_fix = α − drop·max(1, |α|)
  double phase_trust = 0.05;       // first trust-region half-width Δ on each kr_l
};

struct SynthesisOptions {
  /// Legendre orders of the synthesis. nullopt: the order rule of §4.3 — (1,1) if α*(k0) with
  /// (1,1) is within max(0.05, 5 %) of α*(k0) with (2,1), else (2,1).
  std::optional<LegendreOrders> orders;
  double tol_alpha = 0.01;          // [1/s] bisection tolerance and smallest step d
  double d0 = 0.25;                 // first α step [1/s]
  double d_max = 2;                 // largest α step [1/s]
  double grow = 1.5;                // d := min(grow·d, d_max) after a raise
  std::vector<double> extrapolation = {4, 2};
  int n_stall = 4;                  // stop after this many iterations without a raise
  double back_off = 0.02;           // start at α*(k0) − back_off [1/s]
  int max_iterations = 100;
  double wall_seconds = 600;        // wall-clock limit (checked between SDPs)
  std::optional<double> alpha_goal;  // stop once α ≥ goal
  double y_box = 1e3;                // |Y_ij| ≤ y_box in the Finsler SDPs (§4.1)
  /// After the design, sharpen the certified α of the final kr with these orders (§4.2
  /// step 4); nullopt: no sharpening.
  std::optional<LegendreOrders> sharpen_orders = LegendreOrders{2, 1};
  std::optional<MsConstraint> ms;
  AnalysisOptions analysis;  // solver, trace caps, certificate tolerance (orders/α overridden)
  /// The α* search of step 0 and of the sharpening, deciding on decay.decide_on (default: the
  /// proof of §3.5); the continuation steps run on the floating-point certificate.
  DecayRateOptions decay;
};

/// One iteration of §4.2 step 2.
struct SynthesisIteration {
  int iteration = 0;
  double alpha = 0;              // certified α after the iteration
  double step = 0;               // d after the iteration
  std::optional<double> t_a;     // margin t of step A (< 0 when y is usable)
  std::optional<double> t_b;     // margin t of step B
  bool b_certified = false;      // kr′ certified (Finsler or direct form)
  std::string b_status;          // lmi status of the step-B SDP
  int ms_rows = 0;               // linearised Ms rows in step B
  std::optional<double> beta;    // the extrapolation taken, if any
  int raises = 0;                // α raises in step D
  Eigen::VectorXd kr;            // after the iteration
  std::optional<double> min_distance;  // min |1 + L| on the Ms grid (when ms is set)
  bool ms_phase = false;         // an iteration of the Ms phase (at α_fix, see MsConstraint)
  double trust = 0;              // Ms phase: the trust-region half-width Δ after the iteration
  double seconds = 0;            // since the start of the synthesis
};

struct SynthesisReport {
  bool certified = false;    // final direct-form certificate of (k, alpha) at `orders`
  LegendreOrders orders;     // used for the design
  std::string orders_rule;   // why these orders
  Eigen::VectorXd kr;
  Eigen::VectorXd k;         // k0 + V kr
  double alpha = 0;          // certified decay rate of k at `orders` [1/s]
  std::optional<double> start_alpha;  // α*(k0) at `orders`
  std::optional<double> sharpened_alpha;  // α*(k) at sharpen_orders
  std::optional<LegendreOrders> sharpen_orders;
  AnalysisReport final_analysis;  // at (k, alpha, orders), with the proof of §3.5
  int iterations = 0;
  int sdps = 0;
  double seconds = 0;
  StopReason stop_reason = StopReason::kMaxIterations;
  std::vector<SynthesisIteration> history;
  std::optional<double> ms_phase_alpha;  // α_fix of the Ms phase, when it ran
  std::optional<MsPhaseStop> ms_phase_stop;  // when the Ms phase ran
};

/// §4.2 for k = k0 + V kr (k0: 2N, V: 2N × r). Throws receptance::InvalidInput for wrong
/// sizes, non-finite data or invalid settings.
[[nodiscard]] SynthesisReport synthesise(const ScaledModel& model,
                                         const Eigen::VectorXd& k0,
                                         const Eigen::MatrixXd& V,
                                         const SynthesisOptions& options = {});

/// The Finsler-form analysis at a fixed k (§4.1; step A of §4.2): margin and the verified
/// certificate (Φ_d + He(Y Ad) rebuilt in double precision). Exposed for tests: for fixed k it
/// is equivalent to analyse() (Finsler's lemma is lossless), up to the box on Y.
struct FinslerReport {
  AnalysisReport analysis;  // margin, certificate (of the Finsler matrix), P, S, R
  Eigen::MatrixXd Y;        // dim_d × n
};
[[nodiscard]] FinslerReport finsler_analyse(const ScaledModel& model,
                                            const Eigen::VectorXd& k,
                                            const AnalysisOptions& options = {},
                                            double y_box = 1e3);

}  // namespace delaylmi::analysis::placement
