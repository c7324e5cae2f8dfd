#pragma once
/// \file
/// The report of one gain k = [f; g] of the two-link-arm commands (`delaylmi receptance`,
/// `delaylmi place`): Ms, crossings, Nyquist winding, the delayed spectrum and the residual of
/// the assigned poles; printed and as JSON.

#include <complex>
#include <optional>
#include <string>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "analysis/receptance/assignment.hpp"
#include "analysis/receptance/loop_gain.hpp"
#include "analysis/receptance/spectrum.hpp"
#include "problems/flexarm/receptance_problem.hpp"

namespace delaylmi::cli {

std::string show(std::complex<double> s);
std::string show_vector(const Eigen::VectorXd& v);
nlohmann::json to_json(const Eigen::VectorXd& v);

// Everything computed for one gain.
struct GainReport {
  std::string label;
  Eigen::VectorXd k;
  analysis::receptance::Robustness robustness;
  std::optional<analysis::receptance::Spectrum> spectrum;  // only with a model
  double max_assigned_residual = 0;  // max |1 − a(p) k| over the assigned poles
  [[nodiscard]] bool stable() const {
    return spectrum ? spectrum->stable() : robustness.nyquist_stable();
  }
};

GainReport analyse(const std::string& label,
                   const Eigen::VectorXd& k,
                   const analysis::receptance::Receptance& rec,
                   const analysis::receptance::Delays& delays,
                   const analysis::receptance::Assignment& a,
                   const analysis::receptance::LoopGainGrid& report,
                   const problems::flexarm::ReceptanceProblem& p);

nlohmann::json gain_json(const GainReport& g);

/// Prints the report; `target_ms` is the file's design.Ms (nullopt: not given, and the crossing
/// limit shown is that of the default target).
void print_gain(const GainReport& g, std::optional<double> target_ms);

/// The file's design.Ms, if it gives one.
std::optional<double> ms_target(const problems::flexarm::ReceptanceProblem& p);

}  // namespace delaylmi::cli
