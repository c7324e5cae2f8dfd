#pragma once
/// \file
/// The table-tennis arm: a cart of mass M carrying a planar double pendulum of two equal links
/// (mass m, length L), state X = [x, ẋ, θ1, θ̇1, θ2, θ̇2], inputs u = [F, T1, T2], output y = x.
/// The model is M_mass Ẋ = Ã X + B̃ u (docs/statespace.md §3; the report's code and eqs.
/// 4.11-4.18), so A = M_mass⁻¹Ã and B = M_mass⁻¹B̃.

#include <complex>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <analysis/statespace/state_space.hpp>

#include "problems/arm_joint/printed_number.hpp"

namespace delaylmi::problems::arm_joint {

struct ArmParameters {
  double Mbase = 0;  // kg
  double m = 0;      // kg
  double L = 0;      // m
  double b = 0;      // N·s/m
  double c = 0;      // N·m·s/rad
  double g = 0;      // m/s²
};

/// The mass matrix, Ã and B̃ (columns F, T1, T2) of the model (docs/statespace.md §3).
struct ArmMatrices {
  Eigen::MatrixXd mass;
  Eigen::MatrixXd Atil;
  Eigen::MatrixXd Btil;
};

/// Throws DataError unless every parameter is finite and > 0.
ArmMatrices arm_matrices(const ArmParameters& p);
/// A = M⁻¹Ã, B = M⁻¹B̃ (3 inputs), C = [1 0 0 0 0 0], D = 0.
analysis::statespace::StateSpace arm_model(const ArmParameters& p);
/// The report's design model: the same with only the F column of B (the code's Btil).
analysis::statespace::StateSpace arm_force_model(const ArmParameters& p);

/// One parameter set with its designs and reference values.
struct ArmDataSet {
  std::string origin;  // file path, or "<built-in table_tennis_arm.toml>"
  std::string title;
  ArmParameters parameters;  // with g = g_code
  double g_code = 0;
  double g_design = 0;
  std::vector<std::complex<double>> place_poles;
  double lqr_Q_scale = 0;  // Q = scale · I
  double lqr_R = 0;
  std::vector<std::complex<double>> observer_ob1_poles;
  std::vector<std::complex<double>> observer_ob2_code_poles;
  std::vector<std::complex<double>> observer_ob2_text_poles;
  double observer_lq_Q_scale = 0;
  double observer_lq_R = 0;
  double sample_time = 0;
  PublishedValues published;  // as printed in the report
  PublishedValues spec;       // the independent recomputation ([spec])

  /// The parameters with g replaced.
  ArmParameters with_g(double g) const;
};

/// Parses the TOML text of a data set; `origin` names it in error messages.
ArmDataSet parse_arm_data(std::string_view toml_text, std::string_view origin);
/// Reads a data file. Throws DataError if it cannot be opened or parsed.
ArmDataSet load_arm_data(const std::filesystem::path& file);
/// The built-in copy of problems/arm_joint/data/table_tennis_arm.toml (tested to be equal).
ArmDataSet default_arm_data();
/// The built-in TOML text.
std::string_view embedded_arm_toml();

/// problems/arm_joint/data in the source tree when the build defines it, else empty.
std::filesystem::path source_data_dir();

}  // namespace delaylmi::problems::arm_joint
