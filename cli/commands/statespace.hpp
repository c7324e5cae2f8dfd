#pragma once
/// \file
/// The model file of `delaylmi statespace` (format: see statespace.cpp): read and checked.
#include <complex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include <analysis/statespace/state_space.hpp>

namespace delaylmi::cli::statespace_file {

/// Bad model file: the CLI's own invalid-input error (exit code 2); the message starts with the
/// file (and line:column and key where known).
class ModelFileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The model and the requested designs.
struct Model {
  analysis::statespace::StateSpace sys;
  std::optional<std::vector<std::complex<double>>> place_poles;
  std::optional<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> lqr_weights;
  std::optional<std::vector<std::complex<double>>> observer_poles;
  std::optional<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> observer_weights;
  Eigen::VectorXd x0;
  double t_final = 10;
  double sample_time = 0.01;
};

/// Reads `file`. Throws ModelFileError for a directory, a TOML error, an unknown key or table, a
/// missing key, a non-finite entry or one above 1e150 in magnitude, wrong shapes, and a
/// [simulate] run of more than 1e7 plotted numbers (the message says what fits).
Model load_model(const std::string& file);

/// Samples of the initial-condition response: k = 0 … ceil(t_final / sample_time).
double sample_count(double t_final, double sample_time);

}  // namespace delaylmi::cli::statespace_file
