#pragma once
/// \file
/// The exact delay margin and stability intervals of ẋ = A x(t) + Σ_i A_i x(t − h_i) along the
/// ray h_i = c·nominal_i (one delay: h = c): every scale c > 0 at which a root of
/// det(sI − A − Σ A_i e^{−s h_i}) = 0 lies on the imaginary axis, with its frequency and crossing
/// direction, found without a frequency sweep. Several delays must be commensurate: every
/// nominal_i = k_i·τ for integers k_i ≤ max_degree (0 allowed: a term without delay), so that
/// the characteristic function is a polynomial in z = e^{−scτ}.
///
/// Method: s = jω is an eigenvalue of A(z) = A + Σ A_i z^{k_i} with z = e^{−jωcτ} on the unit
/// circle, and then −jω is an eigenvalue of A(z̄) = A(1/z), so A(z) ⊕ A(1/z) is singular:
///   det( Σ_d C_d z^d ) = 0,  C_q = A ⊗ I + I ⊗ A,  C_{q+k_i} += A_i ⊗ I,  C_{q−k_i} += I ⊗ A_i
/// (q = max k_i; for one delay z²(Ad ⊗ I) + z(A ⊕ A) + I ⊗ Ad, the Chen–Gu–Nett pencil), a matrix
/// polynomial of degree 2q and size n², linearised to a 2q·n² generalised eigenproblem (Eigen's
/// QZ, so a singular leading matrix only gives infinite eigenvalues). Each root z with |z| = 1
/// gives the eigenvalues jω, ω > 0, of A(z), the phase θ = −arg z ∈ [0, 2π) and the crossings
/// c_m = (θ + 2πm)/(ωτ); each (ω, θ) is refined by Newton's method on det M(jω, θ), and the
/// direction is the sign of Re ds/dc = Re[−s v*(Σ k_iτ E_i)u / (v*(I + Σ h_i E_i)u)],
/// E_i = A_i e^{−s h_i}, u, v the right and left null vectors of M(s, c) = sI − A − Σ E_i. The
/// number of roots in Re s > 0 at c = 0⁺ is that of A + Σ A_i; each crossing changes it by its
/// direction times its multiplicity, which gives the intervals of c with none.

#include <optional>
#include <string>
#include <vector>

#include "analysis/delay/linear_delay_system.hpp"

namespace delaylmi::analysis::delay {

/// The sign of Re ds/dh at a crossing.
enum class CrossingDirection {
  kDestabilising,  // Re ds/dh > 0: roots move into the right half plane
  kStabilising,    // Re ds/dh < 0
  kTangent,        // |Re ds/dh| below the tolerance: touches the axis, the count is unchanged
};
[[nodiscard]] std::string to_string(CrossingDirection d);  // "destabilising", ...

/// What the exact analysis could decide.
enum class ExactOutcome {
  kDecided,            // crossings and intervals below are complete up to `delay_cap`
  kZeroRootAtAllDelays,  // det(A + Ad) = 0: s = 0 is a root for every h (never asymptotically stable)
  kSingularPencil,     // the quadratic pencil is singular (det ≡ 0 in z): not decided
  kMarginalAtZero,     // A + Ad has an eigenvalue on the imaginary axis: the count at 0⁺ is unknown
  kIncommensurateDelays,  // the nominal delays are not multiples k_i·τ with k_i ≤ max_degree
  kPencilTooLarge,        // 2·max k_i·n² > max_pencil_order: not analysed
};
[[nodiscard]] std::string to_string(ExactOutcome o);

struct Crossing {
  double delay = 0;  // h > 0 (several delays: the scale c, h_i = c·nominal_i)
  double omega = 0;  // ω > 0: the roots ±jω
  CrossingDirection direction = CrossingDirection::kTangent;
  double rate = 0;        // Re ds/dh
  int multiplicity = 1;   // conjugate pairs crossing at (ω, h)
  double residual = 0;    // σmin(M(jω, h)) / (1 + ‖A‖ + ‖Ad‖ + ω) after refinement
};

/// An open interval of delays without roots in Re s ≥ 0; `upper` nullopt: up to infinity.
struct StabilityInterval {
  double lower = 0;
  std::optional<double> upper;
};

struct ExactSettings {
  /// Crossings are listed for h ≤ delay_cap; 0 means automatic: ten times the largest
  /// (θ + 2π)/ω over the frequencies found (every frequency crosses at least twice).
  double delay_cap = 0;
  double unit_circle_tolerance = 1e-6;  // accept |z| within this of 1
  double axis_tolerance = 1e-7;         // |Re λ| ≤ this·(1 + |λ|) counts as on the axis
  int max_degree = 12;             // several delays: the largest multiple k_i of τ
  Eigen::Index max_pencil_order = 2048;  // 2·max k_i·n²: the size of the QZ problem
  /// Throws InvalidDelaySystem for a negative cap or non-positive tolerances.
  void validate() const;
};

struct ExactReport {
  ExactOutcome outcome = ExactOutcome::kDecided;
  std::string note;
  int unstable_at_zero = 0;   // roots in Re s > 0 at h = 0⁺ (eigenvalues of A + Ad)
  bool stable_at_zero = false;
  std::vector<double> frequencies;  // the distinct ω > 0
  std::vector<Crossing> crossings;  // sorted by delay
  std::vector<StabilityInterval> stability_intervals;
  /// The first delay at which stability is lost (engaged when stable at 0⁺ and some
  /// destabilising crossing exists).
  std::optional<double> delay_margin;
  bool delay_independent = false;  // stable at 0⁺ and no crossing at all
  double delay_cap = 0;            // the cap the list was made with
  double base_delay = 1;           // τ: nominal_i = k_i·τ (1 for one delay)
  std::vector<int> multiples;      // the k_i ≥ 1 of the delayed terms (terms with k_i = 0 are in A)
};

/// The exact analysis (throws InvalidDelaySystem for invalid data). Delays and intervals are
/// scales c for several delays; incommensurate delays (kIncommensurateDelays) or a pencil over
/// the size limit (kPencilTooLarge) give no crossings and no margin.
[[nodiscard]] ExactReport exact_delay_analysis(const LinearDelaySystem& system,
                                               const ExactSettings& settings = {});

}  // namespace delaylmi::analysis::delay
