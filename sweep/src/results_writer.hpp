#pragma once
// The results of a sweep run as they arrive: the results file opened for appending (resumed
// if it exists), the points still to compute, each finished point written and flushed, the
// progress callback. Used by the worker threads (runner.cpp) and by MPI's rank 0
// (distributed.cpp); not thread-safe itself (the callers serialise add()).

#include <chrono>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <sweep/runner.hpp>

namespace delaylmi::sweep {

class ResultsWriter {
 public:
  /// Opens options.out (if any): an existing file of this sweep is read and its last row
  /// removed if a crash cut it off; a new file gets the header. std::invalid_argument if the
  /// file is another sweep's or cannot be written.
  ResultsWriter(const SweepSpec& spec, const RunOptions& options);
  /// The points not in the file, in index order, at most `limit` of them (0: all).
  [[nodiscard]] std::vector<std::size_t> pending(std::size_t limit);
  /// A finished point: written, flushed, counted, reported.
  void add(PointResult r);
  /// Every known point by index; throws std::runtime_error if a write failed.
  RunSummary finish();

 private:
  const SweepSpec& spec_;
  const RunOptions& options_;
  std::chrono::steady_clock::time_point t0_;
  std::map<std::size_t, PointResult> known_;
  std::ofstream out_;
  Progress progress_;
  std::size_t skipped_ = 0;
  std::string write_error_;
};

}  // namespace delaylmi::sweep
