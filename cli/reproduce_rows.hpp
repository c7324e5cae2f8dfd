#pragma once
/// \file
/// Rows of the `delaylmi reproduce` table: a published value next to the value delaylmi
/// computes now. Each analysis area contributes one function returning its rows; the values
/// in `published` come from problems/ data with their printed digits, `computed` is always
/// computed in this run.

#include <chrono>
#include <complex>
#include <string>
#include <vector>

namespace delaylmi::cli {

/// Wall seconds since t0 (the `seconds` column).
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct ReproRow {
  std::string group;      // "SDPLIB", "teleoperation", ...
  std::string quantity;   // what is compared
  std::string published;  // as printed in the source, or "-" when there is none
  std::string computed;   // what delaylmi computed in this run
  std::string status;     // "ok", "differs", "failed", "not reproducible (spec §..)"
  double seconds = 0;
  std::string note;
};

struct ReproOptions {
  bool quick = false;  // a smaller set, for smoke tests
};

/// SDPLIB instances bundled in tests/data/sdplib against their known optimal values.
std::vector<ReproRow> sdplib_rows(const ReproOptions& options);

/// Two-link flexible arm, receptance-based robust pole placement with time delay (issue 5).
std::vector<ReproRow> receptance_rows(const ReproOptions& options);

/// Table-tennis arm and DC-motor joint, state-space design (issue 7).
std::vector<ReproRow> statespace_rows(const ReproOptions& options);
/// Two-link flexible arm, LMI pole placement with certified unassigned roots (issue 6).
std::vector<ReproRow> placement_rows(const ReproOptions& options);

/// Parses published roots such as "−2.461±36.167j, −5±38.177j (unstable)" (both members of
/// each pair; parenthesised remarks skipped).
std::vector<std::complex<double>> parse_published_roots(const std::string& text);

/// Bilateral teleoperation under delay and saturation, LK max delay and δmax (issue 4).
std::vector<ReproRow> teleop_rows(const ReproOptions& options);

}  // namespace delaylmi::cli
