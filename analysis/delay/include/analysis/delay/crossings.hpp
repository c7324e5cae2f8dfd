#pragma once
/// \file
/// The exact delay margin and stability intervals of ẋ = A x(t) + Ad x(t − h) (one delay):
/// every delay h > 0 at which a root of det(sI − A − Ad e^{−sh}) = 0 lies on the imaginary
/// axis, with its frequency and crossing direction, found without a frequency sweep.
///
/// Method: s = jω is an eigenvalue of A + Ad z with z = e^{−jωh} on the unit circle, and then
/// −jω is an eigenvalue of A + Ad z̄ = A + Ad/z, so (A + Ad z) ⊕ (A + Ad/z) is singular:
///   det( z²(Ad ⊗ I) + z(A ⊗ I + I ⊗ A) + (I ⊗ Ad) ) = 0,
/// a quadratic eigenvalue problem of size n², linearised to a 2n² generalised eigenproblem
/// (Eigen's QZ, so a singular leading matrix only gives infinite eigenvalues). Each root z with
/// |z| = 1 gives the eigenvalues jω, ω > 0, of A + Ad z, the phase θ = −arg z ∈ [0, 2π) and the
/// crossings h_k = (θ + 2πk)/ω; each (ω, h) is refined by Newton's method on det M(jω, h), and
/// the direction is the sign of Re ds/dh = Re[−s v*Ad e^{−sh}u / (v*(I + h Ad e^{−sh})u)], u, v
/// the right and left null vectors of M(s, h) = sI − A − Ad e^{−sh}. The number of roots in
/// Re s > 0 at h = 0⁺ is that of A + Ad; each crossing changes it by its direction times its
/// multiplicity, which gives the intervals of h with none.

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
  kSeveralDelays,      // more than one delay: not analysed (the method covers one delay)
};
[[nodiscard]] std::string to_string(ExactOutcome o);

struct Crossing {
  double delay = 0;  // h > 0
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
};

/// The exact analysis of a system with one delay (throws InvalidDelaySystem for invalid data);
/// for several delays the outcome is kSeveralDelays, with no crossings and no margin.
[[nodiscard]] ExactReport exact_delay_analysis(const LinearDelaySystem& system,
                                               const ExactSettings& settings = {});

}  // namespace delaylmi::analysis::delay
