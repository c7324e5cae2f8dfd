#pragma once
/// \file
/// The nonlinear closed-loop simulation of docs/teleoperation.md §5: master and slave arms under
///   τm = sat(−Km(qm − qs(t − ds(t))) − αm q̇m) + gm(qm),
///   τs = sat(−Ks(qs − qm(t − dm(t))) − αs q̇s) + gs(qs),
///   Mm q̈m + Cm q̇m + gm = τm + Jmᵀ f_h,   Ms q̈s + Cs q̇s + gs = τs + Jsᵀ f_wall,
/// sat clipping joint j to ±S_j, f_h the human force on the master tip and
/// f_wall = (0, −k (ys − y_wall)) for ys > y_wall on the slave tip. Integration: classical RK4
/// with step h; the delayed positions come from history buffers of the step values by linear
/// interpolation, with q(t) = q(0) for t < 0. Both channels have the sawtooth delay
/// dm(t) = ds(t) = Dmax·(t mod P)/P. Where t − d lies inside the current step (d < h), the
/// newest stored value is used (an O(h) error in a window of length h per period).

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "problems/teleoperation/teleoperation_problem.hpp"

namespace delaylmi::problems::teleoperation {

/// Samples every `sample_interval` seconds (and the last step).
struct TimeSeries {
  std::vector<double> t;                          // s
  std::vector<double> delay;                      // dm(t) = ds(t) [s]
  std::vector<Eigen::VectorXd> qm, qs, dqm, dqs;  // rad, rad/s
  std::vector<Eigen::Vector2d> tip_m, tip_s;      // m
  std::vector<Eigen::Vector2d> f_human, f_wall;   // N, on the master and on the slave tip
  std::vector<Eigen::VectorXd> tau_m, tau_s;      // applied joint torques τ [N m]

  [[nodiscard]] std::size_t size() const { return t.size(); }
  /// ‖qm(t) − qs(t)‖₂, linearly interpolated between samples; nullopt outside [t0, t_end].
  [[nodiscard]] std::optional<double> error_norm_at(double time) const;
};

/// What one run gives. Contact quantities are taken over every RK4 step, not only samples.
struct SimulationResult {
  TimeSeries series;
  long steps = 0;
  std::optional<double> first_contact_seconds;  // first step end with ys > y_wall
  double max_slave_y = 0;                       // max ys over all steps [m]
  double max_penetration = 0;                   // max(ys − y_wall, 0) [m]
  double saturated_fraction = 0;  // fraction of steps whose first RK4 stage clips a torque
};

/// Runs the simulation of `problem.simulation` (validated first: throws
/// TeleoperationDataError). A diverging run stops at the first non-finite state and throws
/// std::runtime_error naming the time.
SimulationResult simulate(const TeleoperationProblem& problem);

/// CSV with a header line: t, delay, qm1..qmn, qs1..qsn, dqm1.., dqs1.., xm, ym, xs, ys,
/// fhx, fhy, fwx, fwy, tau_m1.., tau_s1.., e_norm.
void write_csv(const TimeSeries& series, std::ostream& out);
/// Writes the CSV to `path`; throws std::runtime_error if it cannot.
void write_csv(const TimeSeries& series, const std::filesystem::path& path);

/// The gnuplot script that plots the CSV of `write_csv` for an n-joint problem: joint positions,
/// position error ‖qm − qs‖ with the tip heights, and the forces. `csv` and `output` are gnuplot
/// string literals (quoted); `terminal` is e.g. "pngcairo" or "svg".
std::string simulation_plot_script(const std::string& csv,
                                   const std::string& output,
                                   const std::string& terminal,
                                   Eigen::Index n,
                                   double y_wall);

}  // namespace delaylmi::problems::teleoperation
