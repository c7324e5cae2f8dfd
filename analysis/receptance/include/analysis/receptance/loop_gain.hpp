#pragma once
/// \file
/// The loop gain L(jω) = −(g e^{−jωτg} + jω f e^{−jωτf})ᵀ H(jω)B = −a(jω) k, whose closed loop
/// has the characteristic equation 1 + L = 0, and the robustness measures of the design:
/// Ms = 1 / min_ω |1 + L(jω)|, the real-axis crossings of L and the Nyquist winding number.

#include <complex>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "analysis/receptance/receptance.hpp"

namespace delaylmi::analysis::receptance {

/// A frequency grid: 0..linear_max with `step`, then `log_points` log-spaced points up to
/// log_max (all rad/s). The optimisers' grid (docs/receptance.md §3) is the default; reports
/// use step = 0.01.
struct FrequencyGrid {
  double step = 0.05;
  double linear_max = 300;
  double log_max = 1e4;
  int log_points = 400;

  /// Throws InvalidInput unless 0 < step ≤ linear_max < log_max and log_points ≥ 0.
  void validate(std::string_view where = "grid") const;
  [[nodiscard]] std::vector<double> points() const;
};

/// L(jω) for the gain k = [f; g].
std::complex<double> loop_gain(const Receptance& receptance,
                               const Delays& delays,
                               const Eigen::VectorXd& k,
                               double omega);

/// A point where the Nyquist curve meets the real axis (Im L = 0), ω ≥ 0; ω = 0 is included.
struct Crossing {
  double omega = 0;  // rad/s
  double re_L = 0;   // Re L(jω)
};

/// Robustness of one gain.
struct Robustness {
  double ms = 0;                    // 1 / min|1 + L| (∞ if 1 + L vanishes on the grid)
  double omega_at_ms = 0;           // where the minimum is attained [rad/s]
  double min_distance = 0;          // min_ω |1 + L(jω)|
  std::vector<Crossing> crossings;  // sorted by ω
  double crossing_limit = 0;        // −1 + 1/Ms_target
  bool crossings_ok = true;         // every crossing has Re L > crossing_limit
  int winding = 0;  // clockwise encirclements of −1 by the closed curve (ω ∈ ℝ);
                    // with a stable open loop this is the number of RHP roots
  bool winding_reliable = true;  // false if |L| ≥ 0.5 at the top of the grid
  double tail_abs_L = 0;         // |L(jω_max)|
  [[nodiscard]] bool nyquist_stable() const { return winding == 0 && winding_reliable; }
  /// Ms ≤ target (to 1e-9 relative), crossings right of the circle, Nyquist-stable.
  [[nodiscard]] bool robust(double target_ms) const;
};

/// Precomputed rows a(jωᵢ) on a grid, so that 1 + L(jωᵢ) = 1 − a(jωᵢ) k costs one product.
/// Used by every optimiser and by the report.
class LoopGainGrid {
 public:
  /// For a model the grid is `grid.points()`; for measured data it is the table's frequencies.
  LoopGainGrid(const Receptance& receptance, const Delays& delays, const FrequencyGrid& grid);

  [[nodiscard]] const std::vector<double>& omegas() const { return omegas_; }
  [[nodiscard]] const Eigen::MatrixXcd& rows() const { return rows_; }  // nω × 2N
  [[nodiscard]] const Receptance& receptance() const { return *receptance_; }
  [[nodiscard]] const Delays& delays() const { return delays_; }

  /// 1 + L(jωᵢ) at every grid point.
  [[nodiscard]] Eigen::VectorXcd one_plus_L(const Eigen::VectorXd& k) const {
    return Eigen::VectorXcd::Ones(rows_.rows()) - rows_ * k.cast<std::complex<double>>();
  }

 private:
  const Receptance* receptance_;
  Delays delays_;
  std::vector<double> omegas_;
  Eigen::MatrixXcd rows_;
};

/// Options of robustness().
struct RobustnessOptions {
  bool refine = true;     // refine the minimum of |1 + L| (golden section) and the
                          // crossings (Brent) with exact evaluations of r(jω)
  int refine_minima = 3;  // how many of the smallest grid minima are refined
};

/// Ms, crossings and winding of 1 + L(jω; k) on `grid`. `target_ms` (> 1) sets the crossing
/// limit −1 + 1/target_ms. Throws InvalidInput for a non-finite k or target_ms ≤ 1.
Robustness robustness(const LoopGainGrid& grid,
                      const Eigen::VectorXd& k,
                      double target_ms,
                      const RobustnessOptions& options = {});

/// The winding number (clockwise encirclements of the origin by 1 + L over ω ∈ ℝ) from samples
/// of 1 + L at increasing ω ≥ 0 starting at ω = 0. Returns nullopt if a sample is zero.
std::optional<int> nyquist_winding(const Eigen::VectorXcd& one_plus_L);

}  // namespace delaylmi::analysis::receptance
