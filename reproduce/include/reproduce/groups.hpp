#pragma once
/// \file
/// The groups of `delaylmi reproduce`: each analysis area contributes one function returning
/// its rows, listed in groups() (which also gives `--only` its choices).

#include <complex>
#include <string>
#include <vector>

#include "reproduce/row.hpp"

namespace delaylmi::reproduce {

using RowProducer = std::vector<Row> (*)(const Options&);

struct Group {
  std::string name;  // the `--only` name: "teleop", "sdplib", ...
  RowProducer rows;
};

/// Every group, in the order of the table.
const std::vector<Group>& groups();

/// Bilateral teleoperation under delay and saturation, LK max delay and δmax (issue 4).
std::vector<Row> teleop_rows(const Options& options);

/// SDPLIB instances bundled in tests/data/sdplib against their known optimal values.
std::vector<Row> sdplib_rows(const Options& options);

/// Two-link flexible arm, receptance-based robust pole placement with time delay (issue 5).
std::vector<Row> receptance_rows(const Options& options);

/// Two-link flexible arm, LMI pole placement with certified unassigned roots (issue 6).
std::vector<Row> placement_rows(const Options& options);

/// Table-tennis arm and DC-motor joint, state-space design (issue 7).
std::vector<Row> statespace_rows(const Options& options);

/// Linear delay systems of the literature: exact delay margin and intervals, the Bessel–Legendre
/// hierarchy (issue 32).
std::vector<Row> delay_rows(const Options& options);

/// Parses published roots such as "−2.461±36.167j, −5±38.177j (unstable)" (both members of
/// each pair; parenthesised remarks skipped).
std::vector<std::complex<double>> parse_published_roots(const std::string& text);

}  // namespace delaylmi::reproduce
