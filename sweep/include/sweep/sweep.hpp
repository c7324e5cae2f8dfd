#pragma once
/// \file
/// Parameter sweeps: one analysis of a problem file — `teleop max-delay`, `teleop doa` or `delay` — at
/// every point of the Cartesian product of value lists for dotted keys of the file. The
/// problem file carries a [sweep] table:
///
///     [sweep]
///     command = "teleop max-delay"        # or "teleop doa", "delay", "place"
///     tol = 1e-4                          # max-delay: bisection tolerance [s]
///     delay = 1.3997                      # doa: the delay [s]
///     verdict = "proved"                  # or "numeric": what decides a delay (teleop) or a
///                                         # decay rate (place)
///     mark = [[0.3, 3.0]]                 # points marked on a plot (one value per axis)
///     [[sweep.axis]]
///     key = "controller.K_m"              # a dotted key of the file (a number; array
///                                         # entries as "system.A[1][0]"), or
///     # keys = ["controller.K_m", "controller.K_s"]   # several keys set to the same value
///     values = { linspace = [0.1, 1.0, 20] }   # or logspace = [a, b, n], or a list
///
/// Each point is the command's normal analysis of the file with the axis keys set; a point
/// whose data are invalid gets its error message, and the sweep goes on. Points are numbered
/// with the last axis varying fastest. The results of a point depend on the point only, not on
/// the number of workers or the order in which points finish.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace delaylmi::sweep {

enum class Command {
  kTeleopMaxDelay,  // teleoperation problem file: the certified max delay of Theorem 1
  kTeleopDoa,       // teleoperation problem file: δmax at sweep.delay
  kDelay,           // linear delay-system file (`delaylmi delay`): the Bessel–Legendre hierarchy
  kPlace,           // placement file (`delaylmi place`): the certified decay rate of its first
                    // [check] gain
};
[[nodiscard]] std::string_view to_string(Command c);

struct Axis {
  /// The axis' name (its CSV column): the dotted key, e.g. "controller.K_m", or for an axis
  /// that sets several keys to one value (`keys = [...]`) those keys joined by " = ".
  std::string key;
  std::vector<std::string> keys;  // the dotted keys of the problem file the axis sets
  std::vector<double> values;
};

struct SweepSpec {
  Command command = Command::kTeleopMaxDelay;
  std::vector<Axis> axes;
  double tolerance = 1e-4;       // teleop max-delay: on the reported delay [s]
  double delay = 1.3997;         // teleop doa: the delay [s]
  bool numeric_verdict = false;  // verdict = "numeric" (teleop commands and place)
  /// Points to mark on a plot (`mark = [[x, y], ...]`): one coordinate per axis each.
  std::vector<std::vector<double>> marks;
  std::string base_text;         // the problem file without its [sweep] table
  std::string origin;            // where it came from (messages)
  [[nodiscard]] std::size_t num_points() const;
  /// The coordinates of point `index` (one per axis; the last axis varies fastest).
  [[nodiscard]] std::vector<double> coordinates(std::size_t index) const;
};

/// Reads a problem file with a [sweep] table; unknown keys, empty or non-finite value lists,
/// a key that names no number of the file and more than 10⁷ points are errors
/// (std::invalid_argument naming the place).
[[nodiscard]] SweepSpec parse_sweep(std::string_view toml_text, std::string_view origin);
[[nodiscard]] SweepSpec load_sweep(const std::filesystem::path& path);

/// The problem file at point `coordinates`: the base file with each axis key set.
[[nodiscard]] std::string point_problem_text(const SweepSpec& spec,
                                             const std::vector<double>& coordinates);

enum class PointStatus {
  kOk,            // the analysis ran (whatever its verdict)
  kInvalidInput,  // the point's data were rejected
  kFailed,        // the analysis could not run (out of memory, an internal error)
};
[[nodiscard]] std::string_view to_string(PointStatus s);
[[nodiscard]] std::optional<PointStatus> point_status_from_string(std::string_view s);

struct PointResult {
  std::size_t index = 0;
  std::vector<double> coordinates;
  PointStatus status = PointStatus::kOk;
  /// "proved", "numeric" (only numerically verified) or "none" (no certificate).
  std::string certificate = "none";
  std::vector<std::optional<double>> values;  // value_columns(command), in order
  int sdps = 0;
  double seconds = 0;
  std::string error;  // the message when status is not kOk
};

/// The command's headline numbers, the columns of PointResult::values: teleop max-delay
/// max_delay, max_delay_proved, max_delay_numeric, infeasible_above, margin_at_bound,
/// proved_margin; teleop doa delta_max, delta_max_proved, omega_bar; delay max_delay and
/// min_delay (the certified range of the highest Legendre order of the file), order,
/// exact_delay_margin, gap_percent; place certified_alpha, alpha_proved, alpha_numeric,
/// alpha_not_certified, order_1, order_2, proved_margin.
[[nodiscard]] std::vector<std::string> value_columns(Command c);

/// The headline number of a command (what a map shows): the index in value_columns and its
/// label with its unit, e.g. {0, "max delay [s]"}.
struct Headline {
  std::size_t column = 0;
  std::string label;
};
[[nodiscard]] Headline headline(Command c);

/// The command's analysis at one point (never throws for bad data: status and error say it).
[[nodiscard]] PointResult evaluate_point(const SweepSpec& spec, std::size_t index);

}  // namespace delaylmi::sweep
