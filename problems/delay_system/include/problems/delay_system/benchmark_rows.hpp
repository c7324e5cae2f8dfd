#pragma once
/// \file
/// The published numbers of the two benchmark systems (data/seuret2015_example{1,2}.toml) next
/// to the values delaylmi computes in this run: the exact delay margin and stability interval,
/// and the certified max delay of each Legendre order with a published value. For a future
/// `delay` group of `delaylmi reproduce`.

#include <string>
#include <vector>

namespace delaylmi::problems::delay_system {

enum class RowStatus {
  kOk,       // the computed value rounds or truncates to the printed digits (LMI rows: within
             // the search tolerance of them as well)
  kDiffers,  // it does not
  kFailed,   // nothing was computed (the message says why)
};
[[nodiscard]] std::string to_string(RowStatus s);  // "ok", "differs", "failed"

struct BenchmarkRow {
  std::string system;     // "seuret2015_example1"
  std::string quantity;   // "exact delay margin", "max delay N = 0", ...
  std::string published;  // as printed
  double computed = 0;
  RowStatus status = RowStatus::kFailed;
  double seconds = 0;
  std::string note;       // "proved", "numerically verified", the reason of a failure
};

/// Runs the exact analysis of both systems and the hierarchy for the orders with a published
/// max delay (tolerance 1e-4 relative).
[[nodiscard]] std::vector<BenchmarkRow> delay_benchmark_rows();

}  // namespace delaylmi::problems::delay_system
