#pragma once
/// \file
/// A real-coded genetic algorithm on a box: rank-roulette selection, BLX-α crossover, Gaussian
/// mutation and elitism (Eshelman, Schaffer, "Real-coded genetic algorithms and
/// interval-schemata", FOGA 2 (1993) for BLX-α). Deterministic for a given seed.

#include <cstdint>
#include <functional>
#include <string_view>

#include <Eigen/Dense>

namespace delaylmi::analysis::receptance {

/// GA settings; the defaults are the paper's (100 generations, fitness tolerance 1e-12) and
/// delaylmi's choice for the rest (docs/receptance.md §3).
struct GaSettings {
  int population = 60;
  int generations = 100;
  double fitness_tolerance = 1e-12;   // stop once the best fitness ≤ this
  double blx_alpha = 0.5;             // BLX-α
  double mutation_probability = 0.1;  // per gene
  double mutation_sigma = 0.05;       // standard deviation, as a fraction of the box width
  int elites = 1;

  /// Throws InvalidInput naming the first bad field.
  void validate(std::string_view where = "ga") const;
};

/// Result of ga_minimize().
struct GaOutcome {
  Eigen::VectorXd x;
  double fitness = 0;
  int generations = 0;  // generations run after the initial population
  int evaluations = 0;
  bool converged = false;  // fitness ≤ fitness_tolerance
};

/// Minimises `fitness` (+∞ marks an infeasible point) over [lower, upper].
GaOutcome ga_minimize(const std::function<double(const Eigen::VectorXd&)>& fitness,
                      const Eigen::VectorXd& lower,
                      const Eigen::VectorXd& upper,
                      const GaSettings& settings,
                      std::uint64_t seed);

}  // namespace delaylmi::analysis::receptance
