#include "problems/arm_joint/table_tennis_arm.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/core.h>

#include "problems/arm_joint/data_error.hpp"
#include "toml_reader.hpp"

namespace delaylmi::problems::arm_joint {

ArmMatrices arm_matrices(const ArmParameters& p) {
  const std::pair<const char*, double> values[] = {
      {"Mbase", p.Mbase}, {"m", p.m}, {"L", p.L}, {"b", p.b}, {"c", p.c}, {"g", p.g}};
  for (const auto& [name, value] : values) {
    if (!(std::isfinite(value) && value > 0)) {
      throw DataError(
          fmt::format("ArmParameters::{} = {}: expected a finite value > 0", name, value));
    }
  }
  const double M = p.Mbase, m = p.m, L = p.L, b = p.b, c = p.c, g = p.g;
  ArmMatrices a;
  a.mass = Eigen::MatrixXd::Zero(6, 6);
  a.mass(0, 0) = 1;
  a.mass(1, 1) = (2 * m + M) * L;
  a.mass(1, 3) = 3 * m * L * L / 2;
  a.mass(1, 5) = m * L * L / 2;
  a.mass(2, 2) = 1;
  a.mass(3, 1) = 2 * m * L;
  a.mass(3, 3) = 3 * m * L * L / 2;
  a.mass(3, 5) = 2 * m * L * L / 3;  // 2mL²/3 as in the code; eq. (4.12)'s 2ml²/2 is a typo
  a.mass(4, 4) = 1;
  a.mass(5, 1) = m * L / 2;
  a.mass(5, 3) = m * L * L / 6;
  a.mass(5, 5) = m * L * L / 3;

  a.Atil = Eigen::MatrixXd::Zero(6, 6);
  a.Atil(0, 1) = 1;
  a.Atil(1, 1) = -b * L;
  a.Atil(2, 3) = 1;
  a.Atil(3, 2) = -3 * m * L * g / 2;
  a.Atil(3, 3) = -c;
  a.Atil(3, 4) = -m * L * g / 2;
  a.Atil(4, 5) = 1;
  a.Atil(5, 3) = c;
  a.Atil(5, 4) = -m * L * g / 2;
  a.Atil(5, 5) = c;  // +c: only this sign gives the printed s⁵ coefficient (docs/statespace.md)

  a.Btil = Eigen::MatrixXd::Zero(6, 3);
  a.Btil(1, 0) = L;
  a.Btil(3, 1) = 1;
  a.Btil(5, 2) = 1;
  return a;
}

analysis::statespace::StateSpace arm_model(const ArmParameters& p) {
  const ArmMatrices a = arm_matrices(p);
  const auto lu = a.mass.partialPivLu();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(1, 6);
  C(0, 0) = 1;
  return analysis::statespace::make_state_space(lu.solve(a.Atil), lu.solve(a.Btil), C);
}

analysis::statespace::StateSpace arm_force_model(const ArmParameters& p) {
  analysis::statespace::StateSpace s = arm_model(p);
  s.B = s.B.col(0).eval();
  s.D = s.D.col(0).eval();
  return s;
}

ArmParameters ArmDataSet::with_g(double g) const {
  ArmParameters p = parameters;
  p.g = g;
  return p;
}

ArmDataSet parse_arm_data(std::string_view toml_text, std::string_view origin) {
  const detail::TomlReader r(toml_text, origin);
  ArmDataSet d;
  d.origin = std::string(origin);
  d.title = r.string("source", "title");
  d.g_code = r.number("parameters", "g_code");
  d.g_design = r.number("parameters", "g_design");
  d.parameters = {r.number("parameters", "Mbase"),
                  r.number("parameters", "m"),
                  r.number("parameters", "L"),
                  r.number("parameters", "b"),
                  r.number("parameters", "c"),
                  d.g_code};
  arm_matrices(d.parameters);  // validates the values
  d.place_poles = r.complex_list("design", "place_poles");
  d.lqr_Q_scale = r.number("design", "lqr_Q_scale");
  d.lqr_R = r.number("design", "lqr_R");
  d.observer_ob1_poles = r.complex_list("design", "observer_ob1_poles");
  d.observer_ob2_code_poles = r.complex_list("design", "observer_ob2_code_poles");
  d.observer_ob2_text_poles = r.complex_list("design", "observer_ob2_text_poles");
  d.observer_lq_Q_scale = r.number("design", "observer_lq_Q_scale");
  d.observer_lq_R = r.number("design", "observer_lq_R");
  d.sample_time = r.number("design", "sample_time");
  d.published = r.published("published");
  d.spec = r.published("spec");
  return d;
}

ArmDataSet load_arm_data(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw DataError(fmt::format("{}: cannot open the arm data file", file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_arm_data(text.str(), file.string());
}

ArmDataSet default_arm_data() {
  return parse_arm_data(embedded_arm_toml(), "<built-in table_tennis_arm.toml>");
}

std::filesystem::path source_data_dir() {
#ifdef DELAYLMI_PROBLEMS_DATA_DIR
  return std::filesystem::path(DELAYLMI_PROBLEMS_DATA_DIR) / "arm_joint" / "data";
#else
  return {};
#endif
}

}  // namespace delaylmi::problems::arm_joint
