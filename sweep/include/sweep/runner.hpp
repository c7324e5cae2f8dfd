#pragma once
/// \file
/// Running a sweep: points handed out one at a time to worker threads (their costs differ by
/// 10×), each finished point appended to the results file and flushed; a rerun with the same
/// file skips the points already in it.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <sweep/sweep.hpp>

namespace delaylmi::sweep {

struct Progress {
  std::size_t done = 0;     // points finished in this run
  std::size_t pending = 0;  // points this run computes
  std::size_t total = 0;    // points of the sweep
  double seconds = 0;       // since this run began
};

struct RunOptions {
  int jobs = 1;                         // worker threads (≥ 1)
  std::filesystem::path out;            // CSV results file (empty: none)
  std::function<void(const Progress&)> progress;  // after every point (from one thread at a time)
  /// Stop handing out points after this many (0: all); the rest stay for a rerun.
  std::size_t max_points = 0;
};

struct RunSummary {
  std::vector<PointResult> points;  // every point known after the run (file and new), by index
  std::size_t skipped = 0;          // already in the results file
  std::size_t computed = 0;         // computed in this run
  double seconds = 0;
};

/// Runs the sweep. An existing results file must have this sweep's header (else
/// std::invalid_argument, and the file is left as it is); its rows are kept and skipped.
[[nodiscard]] RunSummary run_sweep(const SweepSpec& spec, const RunOptions& options);

/// The header of the results file: index, the axis keys, status, certificate, the value
/// columns, sdps, seconds, error.
[[nodiscard]] std::vector<std::string> csv_header(const SweepSpec& spec);
/// The header as the file's first line.
[[nodiscard]] std::string csv_header_line(const SweepSpec& spec);
/// One row of the results file (numbers with 17 significant digits: they read back exactly).
[[nodiscard]] std::string csv_row(const PointResult& r);
/// One row read back (nullopt if it is not a row of this sweep; `why` says why).
[[nodiscard]] std::optional<PointResult> parse_row(const SweepSpec& spec, const std::string& line,
                                                   std::string* why = nullptr);
/// Reads the rows of a results file written for `spec` (std::invalid_argument naming the line
/// if the file is not one).
[[nodiscard]] std::vector<PointResult> read_results(const SweepSpec& spec,
                                                    const std::filesystem::path& path);

}  // namespace delaylmi::sweep
