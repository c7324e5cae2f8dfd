// Memory needed by a solve, and the limit it must fit (memory_estimate.hpp).
#include "memory_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/core.h>

namespace delaylmi::sdp::detail {
namespace {

/// "1.8 TB", "24 GB", "960 bytes": three significant digits, powers of 1000.
std::string readable_bytes(double bytes) {
  constexpr std::array<const char*, 5> kUnits{"bytes", "kB", "MB", "GB", "TB"};
  std::size_t u = 0;
  while (u + 1 < kUnits.size() && bytes >= 1000) {
    bytes /= 1000;
    ++u;
  }
  return fmt::format("{:.3g} {}", bytes, kUnits[u]);
}

// Below this estimate a solve is not checked against the machine's available memory.
constexpr double kAlwaysFits = 64e6;

}  // namespace

MemoryEstimate estimate_memory(const Problem& p, double schur_density) {
  MemoryEstimate e;
  double entries = 0;
  for (const auto& b : p.blocks) {
    const auto n = static_cast<double>(b.size);
    entries += b.kind == BlockKind::kDiagonal ? n : n * n;
    e.largest_block = std::max(e.largest_block, b.size);
  }
  e.block_bytes = kBlockSizedMatrices * entries * sizeof(double);
  const auto m = static_cast<double>(p.num_constraints());
  const double density = std::isfinite(schur_density) ? std::clamp(schur_density, 0.0, 1.0) : 1.0;
  e.schur_bytes = kSchurSizedMatrices * m * m * density * sizeof(double);
  return e;
}

std::optional<double> available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream fields(line.substr(13));
      double kib = 0;
      if (fields >> kib && kib > 0) return kib * 1024.0;
    }
  }
  const long pages = sysconf(_SC_AVPHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0) return static_cast<double>(pages) * static_cast<double>(page_size);
  return std::nullopt;
}

std::optional<std::string> refuse_memory(const Problem& p, double schur_density,
                                         const Settings& settings) {
  const MemoryEstimate e = estimate_memory(p, schur_density);
  double limit = settings.max_memory_bytes;
  std::string what = "the limit Settings::max_memory_bytes (--max-memory)";
  if (!(limit > 0)) {
    // Small solves do not read /proc/meminfo (the lmi layer runs thousands of them).
    if (e.total() < kAlwaysFits) return std::nullopt;
    const std::optional<double> available = available_memory_bytes();
    if (!available) return std::nullopt;
    limit = *available;
    what = "the memory available on this machine (MemAvailable)";
  }
  if (e.total() <= limit) return std::nullopt;
  return fmt::format(
      "out of memory: the solve needs an estimated {} ({} for {} block(s), the largest of order "
      "{}, each kept as ≈ {:g} dense matrices; {} for the Schur matrix of m = {} constraints), "
      "over {} of {}; nothing was allocated",
      readable_bytes(e.total()), readable_bytes(e.block_bytes), p.blocks.size(),
      e.largest_block, kBlockSizedMatrices, readable_bytes(e.schur_bytes), p.num_constraints(),
      what, readable_bytes(limit));
}

}  // namespace delaylmi::sdp::detail
