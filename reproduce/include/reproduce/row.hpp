#pragma once
/// \file
/// One row of `delaylmi reproduce`: a published value next to the value delaylmi computes in
/// this run. The values in `published` come from problems/ data with their printed digits (or
/// from a bundled reference table); `computed` is always computed in this run.

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

namespace delaylmi::reproduce {

/// The outcome of one comparison.
enum class Status {
  kOk,               // the computed value agrees with the published one (within its digits)
  kDiffers,          // computed, and it does not agree
  kFailed,           // the computation itself failed (the only outcome that fails the run)
  kNotReproducible,  // the published value cannot be reached from what the source prints
  kNotCompared,      // computable, but the published values are not in the data
};

/// "ok", "differs", "failed", "not reproducible", "not compared".
std::string_view to_string(Status s);

struct Row {
  std::string group;      // "SDPLIB", "teleoperation", ...
  std::string quantity;   // what is compared
  std::string published;  // as printed in the source, or "-" when there is none
  std::string computed;   // what delaylmi computed in this run
  Status status = Status::kFailed;
  /// Why, in the words that follow the status in its label: "(paper mode)", "(lower bound)",
  /// "from the printed theorem (docs/teleoperation.md §6)"; empty when the status says it all.
  std::string reason;
  double seconds = 0;
  std::string note;
};

/// The status with its reason, as the JSON output's `status`: "ok (paper mode)", "differs".
std::string status_label(const Row& row);

/// How many rows of each status.
struct Tally {
  int ok = 0;
  int differs = 0;
  int failed = 0;
  int not_reproducible = 0;
  int not_compared = 0;
};
Tally tally(const std::vector<Row>& rows);

struct Options {
  bool quick = false;  // a smaller set, for smoke tests
};

/// Wall seconds since t0 (the `seconds` of a row).
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace delaylmi::reproduce
