#pragma once
/// \file
/// Characteristic roots of the delayed closed loop
///   det D(s) = 0,  D(s) = s²M + s(C − B fᵀe^{−sτf}) + K − B gᵀe^{−sτg},
/// in the half plane Re s > σ. Candidates come from a pseudospectral (Chebyshev collocation)
/// discretisation of the infinitesimal generator (Breda, Maset, Vermiglio, SIAM J. Sci. Comput.
/// 27 (2005) 482–495), are refined by Newton's method on det D and counted against the
/// argument principle on a rectangle that provably contains every root of the region.

#include <complex>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "analysis/receptance/second_order_system.hpp"

namespace delaylmi::analysis::receptance {

/// Options of delayed_spectrum().
struct SpectrumSettings {
  double sigma = -20;                   // report roots with Re s > σ
  int collocation_nodes = 60;           // N: Chebyshev nodes 0..N on [−τ, 0]
  int check_nodes = 0;                  // if > 0, a second discretisation; its roots are merged in
  bool argument_principle = true;       // count the roots in the region independently
  int contour_samples_per_side = 4000;  // initial samples; refined where the phase jumps
  int newton_max_iterations = 60;
  double newton_tolerance = 1e-12;  // relative |Δs| / (1 + |s|)

  /// Throws InvalidInput for a non-finite σ, fewer than 2 nodes or fewer than 16 samples.
  void validate(std::string_view where = "spectrum") const;
};

/// The order 2N(nodes + 1) of the collocated generator for N degrees of freedom, and the largest
/// order delayed_spectrum() accepts: a dense 3000 × 3000 matrix is 72 MB and its eigenvalues take
/// seconds; 2N(nodes + 1) grows past any memory long before more nodes help (60 suffice here).
[[nodiscard]] inline double generator_order(Eigen::Index dofs, int nodes) {
  return 2.0 * static_cast<double>(dofs) * (static_cast<double>(nodes) + 1);
}
inline constexpr int kMaxGeneratorOrder = 3000;
/// The most collocation nodes within kMaxGeneratorOrder for N degrees of freedom.
[[nodiscard]] inline int max_collocation_nodes(Eigen::Index dofs) {
  return static_cast<int>(kMaxGeneratorOrder / (2 * dofs)) - 1;
}

/// One refined root.
struct Root {
  std::complex<double> s;
  double residual = 0;  // |det D(s)| / (det M · (1 + |s|)^{2N}), relative
};

/// The roots in Re s > σ. `roots` holds every root found (conjugates both listed), sorted by
/// decreasing real part, then increasing imaginary part.
struct Spectrum {
  std::vector<Root> roots;
  double sigma = 0;
  double radius_bound = 0;  // every root with Re s > σ has |s| ≤ radius_bound
  std::optional<int> argument_principle_count;  // nullopt if not requested or not reliable
  std::string note;                             // why the count is missing, or what disagreed
  int collocation_nodes = 0;
  std::optional<double> check_difference;  // max distance between the N and check-N root sets

  [[nodiscard]] int count() const { return static_cast<int>(roots.size()); }
  /// True iff the argument principle was computed and agrees with the number of roots found.
  [[nodiscard]] bool count_verified() const {
    return argument_principle_count && *argument_principle_count == count();
  }
  /// Rightmost real part (−∞ if the region holds no root).
  [[nodiscard]] double abscissa() const;
  /// Every root has Re s < 0 and the count is verified.
  [[nodiscard]] bool stable() const { return count_verified() && abscissa() < 0; }
};

/// det D(s) for the gain k = [f; g] (size 2N).
std::complex<double> characteristic_function(const SecondOrderSystem& system,
                                             const Delays& delays,
                                             const Eigen::VectorXd& k,
                                             std::complex<double> s);

/// The roots of det D in Re s > σ. Validates all inputs (InvalidInput; also when a node count
/// gives a generator of order above kMaxGeneratorOrder). The spectrum never
/// drops a root silently: if the argument-principle count differs from the number found,
/// `note` says so and count_verified() is false.
Spectrum delayed_spectrum(const SecondOrderSystem& system,
                          const Delays& delays,
                          const Eigen::VectorXd& k,
                          const SpectrumSettings& settings = {});

/// The argument-principle count of the zeros of det D inside [re_min, re_max] × [−im, im];
/// nullopt if det D vanishes (numerically) on the contour.
std::optional<int> count_roots_in_rectangle(const SecondOrderSystem& system,
                                            const Delays& delays,
                                            const Eigen::VectorXd& k,
                                            double re_min,
                                            double re_max,
                                            double im,
                                            int samples_per_side);

}  // namespace delaylmi::analysis::receptance
