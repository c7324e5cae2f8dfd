#pragma once
/// \file
/// The input of `delaylmi receptance FILE`: a TOML problem file describing a second-order
/// system (matrices M, C, K, B, the built-in flexible arm, or measured receptances), the feedback
/// delays, the target poles and the robust design. Every key is documented in README.md.
///
/// With measured receptances the method needs r(jω) = H(jω)B on a frequency table (CSV: ω, then
/// Re and Im of each coordinate) and r(p̃ᵢ) = H(p̃ᵢ)B at every target pole, which cannot be
/// measured and must be supplied (e.g. from a modal fit). The delayed spectrum needs M, C, K and
/// is not available from measurements; stability is then judged by the Nyquist winding alone.

#include <array>
#include <complex>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/receptance/receptance.hpp"
#include "analysis/receptance/robust_design.hpp"
#include "analysis/receptance/spectrum.hpp"

namespace delaylmi::problems::flexarm {

/// The `[placement]` table, read by `delaylmi place` (the LMI design of
/// docs/lmi-placement.md). Orders are Legendre orders (N1, N2) per delay segment.
struct PlacementSettings {
  std::string method = "lmi";                // the only method
  // nullopt ("auto"): the order rule of docs/lmi-placement.md §4.3.
  std::optional<std::array<int, 2>> orders;
  std::optional<std::array<int, 2>> sharpen = std::array<int, 2>{2, 1};  // false: none
  int max_iterations = 100;
  double wall_seconds = 600;
  std::optional<double> alpha_goal;
  bool ms_constraint = false;  // impose design.Ms in the synthesis steps
  double y_box = 1e3;
  std::string solver = "delaylmi";  // SDP backend: delaylmi, csdp or sdpa
};

/// A parsed problem file.
struct ReceptanceProblem {
  std::string name;
  std::string model;  // "flexarm" for the built-in arm, else empty
  std::optional<analysis::receptance::SecondOrderSystem> plant;
  std::optional<analysis::receptance::MeasuredReceptance> measured;
  analysis::receptance::Delays delays;
  std::vector<std::complex<double>> poles;
  analysis::receptance::OptimizerKind optimizer =
      analysis::receptance::OptimizerKind::kGeneticAlgorithm;
  bool compare = true;                          // run all three optimisers
  analysis::receptance::DesignSettings design;  // design.target_ms: the default unless ms_given
  bool ms_given = false;                        // design.Ms is in the file
  analysis::receptance::SpectrumSettings spectrum;
  analysis::receptance::FrequencyGrid report_grid{.step = 0.01};
  std::vector<std::vector<double>> check_gains;  // [check] k: extra gains to analyse
  PlacementSettings placement;                   // [placement] (optional)
};

/// Parses a problem file; relative paths inside (the receptance CSV) are relative to `base`.
/// Throws analysis::receptance::InvalidInput naming `source`, the key and the rule.
ReceptanceProblem parse_receptance_problem(std::string_view toml_text,
                                           std::string_view source,
                                           const std::filesystem::path& base);
/// Reads and parses `path`.
ReceptanceProblem load_receptance_problem(const std::filesystem::path& path);

/// Reads a receptance table: one row per frequency, `omega, re_1, im_1, ..., re_N, im_N`
/// (comma-separated; lines starting with '#' and one header line starting with a letter are
/// skipped). Throws InvalidInput naming the file, line and column.
analysis::receptance::MeasuredReceptance read_receptance_csv(const std::filesystem::path& path);

}  // namespace delaylmi::problems::flexarm
