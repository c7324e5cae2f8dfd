#pragma once
/// \file
/// The bilateral teleoperation case of de Lima & Souza (UFMG): two planar arms (master,
/// slave) under saturated P+d control with gravity compensation and time-varying delays
/// (docs/teleoperation.md §1, §5). The paper case is data/paper.toml, with a
/// built-in copy (`paper_teleoperation()`, tested to equal the file) so nothing needs the
/// source tree.
///
/// File format (every table but [source] and [simulation] is required; unknown tables and
/// keys are errors):
///   [source]      title, spec                         (strings, informative)
///   [master]      m1, m2, l1, l2 (2R arm)  or  masses = [...], lengths = [...] (n links)
///   [slave]       the same
///   [controller]  alpha_m, alpha_s, K_m, K_s: a number a (meaning a·I) or an n×n array of rows,
///                 symmetric positive definite; saturation: a number or n numbers, > 0 [N·m]
///   [delay]       mu = [mu1, mu2] (bounds on the rate of the round-trip delay, mu1 ≤ mu2),
///                 convention = "total" | "per-channel" (what a reported max delay means)
///   [simulation]  see SimulationSettings (each key optional; defaults = docs/teleoperation.md §5)

#include <filesystem>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "problems/teleoperation/arm.hpp"

namespace delaylmi::problems::teleoperation {

/// What a delay bound refers to (docs/teleoperation.md §3): "total" = the round trip
/// d2 = dm2 + ds2 with dm2 = ds2 = d2/2; "per-channel" = dm2 = ds2, d2 = 2·value.
enum class DelayConvention { kTotal, kPerChannel };
/// "total" or "per-channel".
std::string_view to_string(DelayConvention c);

/// The nonlinear closed-loop simulation of docs/teleoperation.md §5. Keys of [simulation] in
/// brackets. The paper gives the human force profile and the initial conditions only in outline;
/// the defaults are a reconstruction (see data/paper.toml): a constant +Y force on the master
/// tip from `force_start` to `force_end`, zero otherwise, and arms at rest.
struct SimulationSettings {
  double duration_seconds = 40;           // [duration]
  double step_seconds = 2e-4;             // [step] RK4 step h
  double sample_interval_seconds = 0.01;  // [sample_interval] spacing of the stored samples
  double delay_max_seconds = 1.469;       // [Dmax] per channel: dm(t) = ds(t) = Dmax·(t mod P)/P
  double delay_period_seconds = 2;        // [delay_period] P of the sawtooth
  double gravity = 9.81;                  // [gravity] m/s², along −Y (compensated exactly)
  double wall_y = 0.5;                    // [wall_y] m: the wall is y = wall_y, slave only
  double wall_stiffness = 20000;  // [wall_stiffness] N/m: f = (0, −k(y − wall_y)), y > wall_y
  Eigen::Vector2d human_force{0, 1};     // [force] N, on the master tip
  double force_start_seconds = 0;        // [force_start]
  double force_end_seconds = 25;         // [force_end]
  Eigen::VectorXd qm0, qs0, dqm0, dqs0;  // [qm0], [qs0], [dqm0], [dqs0]; the past is q(0)

  /// Throws TeleoperationDataError naming the key unless every value is finite, step,
  /// duration, sample_interval, delay_period > 0, Dmax, wall_stiffness ≥ 0,
  /// force_start ≤ force_end, the initial conditions given have n entries, and the run fits
  /// in kMaxSimulationBytes (the message gives the duration and step that fit).
  void validate(Eigen::Index n) const;
  /// Throws TeleoperationDataError naming the first of qm0, qs0, dqm0, dqs0 without n entries
  /// (positions have defaults only for n = 2; the analyses do not need them).
  void require_initial_state(Eigen::Index n) const;
};

/// The size of a simulation run, computed before any allocation.
struct SimulationSize {
  double steps = 0;    // RK4 steps
  double samples = 0;  // stored samples
  double bytes = 0;    // memory of the delay history and the samples (estimate)
};
SimulationSize simulation_size(const SimulationSettings& s, Eigen::Index n);

/// The memory a simulation may take (delay history and samples): 1 GB, ≈ 3e7 RK4 steps of the
/// 2-joint case (the paper's 40 s at h = 2e-4 s take 2e5 steps and 8 MB).
inline constexpr double kMaxSimulationBytes = 1e9;

/// Everything the analysis and the simulation need.
struct TeleoperationProblem {
  std::string origin;  // file name or "<built-in paper.toml>"
  std::string title;
  PlanarArm master, slave;
  Eigen::MatrixXd alpha_m, alpha_s;  // αm, αs: damping gains, n×n
  Eigen::MatrixXd K_m, K_s;          // Km, Ks: position gains, n×n
  Eigen::VectorXd saturation;        // S_j [N·m], sat clips joint j to ±S_j
  double mu1 = 0, mu2 = 0;           // μ1 ≤ ḋ(t) ≤ μ2
  DelayConvention convention = DelayConvention::kTotal;
  SimulationSettings simulation;

  [[nodiscard]] Eigen::Index dof() const { return master.dof(); }
  /// All the rules of the file format; throws TeleoperationDataError naming the key.
  void validate() const;
};

/// Parses the format above; `origin` prefixes the messages. Throws TeleoperationDataError.
TeleoperationProblem parse_teleoperation(std::string_view toml_text, std::string_view origin);
/// Reads and parses a file. Throws TeleoperationDataError (also if it cannot be opened).
TeleoperationProblem load_teleoperation(const std::filesystem::path& path);
/// The paper case (the built-in copy of data/paper.toml).
TeleoperationProblem paper_teleoperation();
/// The text of the built-in copy.
std::string_view embedded_paper_toml();
/// problems/teleoperation/data/paper.toml in the source tree (may not exist in an install).
std::filesystem::path paper_data_file();

}  // namespace delaylmi::problems::teleoperation
