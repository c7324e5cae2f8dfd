#pragma once
/// \file
/// Certified stability of the delayed closed loop u = fᵀq̇(t − τf) + gᵀq(t − τg) of
/// M q̈ + C q̇ + K q = B u for a fixed gain k = [f; g], by the segmented Bessel–Legendre
/// Lyapunov–Krasovskii LMI of docs/lmi-placement.md §2–§3 (the § below are that page's):
///  - ScaledModel: modal coordinates with time scaling T (§2);
///  - analyse(): the analysis SDP of §3.4 (min t, μ = −t) of Legendre orders (N1, N2), then
///    the a-posteriori certificate of §3.5 rebuilt in double precision from the returned
///    P, S_j, R_j (S_j, R_j projected onto the PSD cone): "certified" (numerically verified)
///    means only that check; where it passes, the proof of §3.5: Φ ≺ 0, Ppos ≻ 0, S_j, R_j ⪰ 0
///    for the exact matrices built from the problem's doubles and the solver's point
///    (sdp/definiteness.hpp), which rounding cannot fool: "proved";
///  - the decay-rate version (every root Re s < −α, §2 "Decay rate") and a bisection for the
///    largest proved (or numerically verified) α (§4.2 step 1).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <analysis/receptance/second_order_system.hpp>
#include <lmi/solve.hpp>
#include <sdp/definiteness.hpp>

namespace delaylmi::analysis::placement {

using Eigen::Index;

/// The model of §2 in scaled time t′ = t/T and modal state x_s = [η; v], q = Φη,
/// v = T η̇:  x_s′ = A0 x_s + b [kᵀWf x_s(t′ − hf) + kᵀWg x_s(t′ − hg)].
struct ScaledModel {
  double T = 0;                 // time scale [s]
  Eigen::MatrixXd modes;        // Φ, KΦ = MΦ diag(ω²), ΦᵀMΦ = I
  Eigen::VectorXd omega;        // ω [rad/s], ascending
  Eigen::MatrixXd A0;           // [[0, I], [−T² diag(ω²), −T ΦᵀCΦ]]
  Eigen::VectorXd b;            // T² [0; ΦᵀB]
  Eigen::MatrixXd Wf;           // [[0, Φ/T], [0, 0]]  (kᵀWf x_s = fᵀq̇)
  Eigen::MatrixXd Wg;           // [[0, 0], [Φ, 0]]    (kᵀWg x_s = gᵀq)
  double hf = 0;                // τf / T
  double hg = 0;                // τg / T
  double tau_f = 0, tau_g = 0;  // [s]

  [[nodiscard]] Index n() const { return A0.rows(); }  // 2N

  /// Builds the model; time_scale ≤ 0 means T = max(τf, τg) (§2; 1 if both
  /// delays are 0). Throws receptance::InvalidInput for an invalid plant or delays.
  [[nodiscard]] static ScaledModel build(const receptance::SecondOrderSystem& plant,
                                         const receptance::Delays& delays,
                                         double time_scale = 0);
};

/// Legendre orders per delay segment (§3.1): (0,0) Jensen, (1,1) Wirtinger, (2,1) recommended.
/// With equal delays (one segment) only n1 is used.
struct LegendreOrders {
  int n1 = 2;
  int n2 = 1;
};

struct AnalysisOptions {
  LegendreOrders orders;
  double alpha = 0;  // decay rate [1/s]: certify every root Re s < −α (α < 0 allowed)
  /// tr(S_j), tr(R_j) ≤ trace_cap_factor · dim(Ppos) (§3.4; inactive on the bundled cases).
  double trace_cap_factor = 1e3;
  double t_lower_bound = -1;  // t ≥ −1 (§3.4)
  /// §3.5: λmax(Φ) < −rel·s and λmin(Ppos) > rel·s, s the largest entry magnitude.
  double certificate_rel_tol = 1e-10;
  lmi::SolveOptions solve;  // backend, solver settings, optional .dat-s export
  /// The proof of §3.5 (attempted where the floating-point certificate passes); the exact
  /// rational fallback decides blocks up to this order where the floating-point bound is too
  /// coarse (sdp::ProofOptions; Φ is 24×24 at (2,1) on the arm).
  sdp::ProofOptions proof;
};

/// The a-posteriori check of §3.5, from the returned matrices alone.
struct Certificate {
  bool certified = false;
  double max_eig_phi = 0;   // λmax(Φ) after projecting S_j, R_j onto the PSD cone
  double min_eig_ppos = 0;  // λmin(Ppos)
  double scale = 0;         // s = max |entry| of Φ and Ppos
  double clipped = 0;       // the most negative eigenvalue removed from S_j, R_j (≤ 0)
};

/// Which verdict decides a decay rate or a delay scale: the proof of §3.5, or the
/// floating-point certificate alone.
enum class Evidence { kProved, kNumeric };
/// "proved", "numeric".
[[nodiscard]] const char* to_string(Evidence e);

/// The proof of §3.5 at the solver's point y (every scalar a double, hence a rational): with
/// t = y_t, λmin(tI − Φ(y)) > t (Φ ≺ 0), λmin(Ppos(y) + tI) > t (Ppos ≻ 0) and
/// λmin(S_j(y)), λmin(R_j(y)) ≥ 0, each for the exact matrix built from the constraint's
/// coefficients (the problem data, doubles) and y, by sdp::prove_eigenvalue_bound. These are
/// the conditions of the theorem (§3.3); the normalisation and the caps of §3.4 only scale and
/// bound the point.
struct Proof {
  sdp::Verdict verdict = sdp::Verdict::kUndecided;  // kRefuted: an LMI is proved false at y
  /// Rigorous: min(λmin(−Φ), λmin(Ppos)) ≥ margin > 0 (engaged when proved).
  std::optional<double> margin;
  std::string reason;  // the LMI not proved and why, or "attempted only where ..." (not run)
  double seconds = 0;
  [[nodiscard]] bool proved() const { return verdict == sdp::Verdict::kProved; }
};

struct AnalysisReport {
  lmi::Status status = lmi::Status::kSolverFailure;  // of the SDP (not the certificate)
  std::string message;
  std::optional<double> margin;  // μ = −t at the returned point
  Certificate certificate;  // the floating-point check of §3.5 ("numerically verified")
  Proof proof;              // the proof of §3.5, attempted when the certificate passes
  [[nodiscard]] bool certified() const { return certificate.certified; }
  [[nodiscard]] bool proved() const { return proof.proved(); }
  /// The verdict `e` asks for: proved() or certified().
  [[nodiscard]] bool accepted(Evidence e) const {
    return e == Evidence::kProved ? proved() : certified();
  }
  double alpha = 0;
  LegendreOrders orders;
  Index segments = 0;  // m
  Index xi_dim = 0;    // dim ξ = n(1 + m + ΣNj) (size of Φ)
  Index ppos_dim = 0;  // n(1 + ΣNj)
  lmi::ProblemSize size;
  double seconds = 0;
  // The returned matrices (scaled coordinates), when the solver returned a point.
  Eigen::MatrixXd P;
  std::vector<Eigen::MatrixXd> S, R;
};

/// The analysis SDP of §3.4 for the gain k = [f; g] (2N entries) with its certificate.
/// Throws receptance::InvalidInput for a wrong-sized or non-finite k or bad options.
[[nodiscard]] AnalysisReport analyse(const ScaledModel& model,
                                     const Eigen::VectorXd& k,
                                     const AnalysisOptions& options = {});

/// Builds the lmi::Problem of §3.4 without solving it (for export and inspection).
[[nodiscard]] lmi::Problem analysis_problem(const ScaledModel& model,
                                            const Eigen::VectorXd& k,
                                            const AnalysisOptions& options = {});

/// The proof of §3.5 at any point y of analysis_problem(model, k, options) (all its scalars,
/// e.g. lmi::Result::y), whatever the floating-point certificate says there (analyse() runs it
/// only where that passes). A y of the wrong size or not finite gives kUndecided.
[[nodiscard]] Proof prove_certificate(const ScaledModel& model,
                                      const Eigen::VectorXd& k,
                                      const AnalysisOptions& options,
                                      const Eigen::VectorXd& y);

struct DecayRateOptions {
  double tolerance = 0.01;  // tol_α [1/s] (§4.2)
  double max_alpha = 64;    // stop doubling here [1/s]
  double min_alpha = -64;   // stop stepping down here [1/s]
  Evidence decide_on = Evidence::kProved;  // the verdict the search brackets on
};

struct DecayRateReport {
  Evidence decided_on = Evidence::kProved;
  std::optional<double> alpha;  // the largest α the deciding verdict accepted (nullopt: none ≥ min_alpha)
  std::optional<double> upper;  // smallest tested α that it did not accept
  /// The largest α tested whose certificate is proved, and the largest tested that is
  /// numerically verified (the proof is attempted only where the certificate passes, so
  /// alpha_proved ≤ alpha_numeric).
  std::optional<double> alpha_proved;
  std::optional<double> alpha_numeric;
  AnalysisReport at_alpha;      // the accepted analysis at *alpha (certificate and proof)
  int sdps = 0;
  double seconds = 0;
};

/// Largest certified α (§4.2 step 1): from α = 0 step down −1, −2, −4, … until accepted (or
/// up 1, 2, 4, … while accepted), then bisect to `tolerance`; "accepted" is the verdict
/// search.decide_on (default: proved). options.alpha is ignored.
[[nodiscard]] DecayRateReport max_certified_decay_rate(const ScaledModel& model,
                                                       const Eigen::VectorXd& k,
                                                       const AnalysisOptions& options = {},
                                                       const DecayRateOptions& search = {});

struct DelayScaleOptions {
  double tolerance = 2e-3;  // bisection tolerance on c (§3.7)
  double c_min = 0.01;      // smallest scale tested
  double c_max = 20;        // largest scale tested
  Evidence decide_on = Evidence::kProved;  // what "certified" means for each scale
};

/// The certified delay-scale interval of §3.7: delays c·τf, c·τg, analysed with the time scale
/// T = max(c·τmax, 1/ω_max) (§3.7, for small delays). Searched from c = 1 outward by
/// doubling/halving to c_max/c_min, then bisection; it assumes the certified set is an interval
/// around 1 (the test at c = 1 must pass).
struct DelayScaleReport {
  bool certified_at_one = false;
  std::optional<double> lower;       // smallest certified c found
  std::optional<double> lower_fail;  // largest failed c below `lower` (nullopt: c_min passed)
  std::optional<double> upper;       // largest certified c found
  std::optional<double> upper_fail;  // smallest failed c above `upper` (nullopt: c_max passed)
  int sdps = 0;
  double seconds = 0;
};

[[nodiscard]] DelayScaleReport certified_delay_scale(const receptance::SecondOrderSystem& plant,
                                                     const receptance::Delays& delays,
                                                     const Eigen::VectorXd& k,
                                                     const AnalysisOptions& options = {},
                                                     const DelayScaleOptions& search = {});

}  // namespace delaylmi::analysis::placement
