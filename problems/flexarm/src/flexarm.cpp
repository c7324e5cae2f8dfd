#include "problems/flexarm/flexarm.hpp"

#include <fmt/core.h>
#include <toml++/toml.h>

#include "analysis/receptance/invalid_input.hpp"

namespace delaylmi::problems::flexarm {
namespace {

using analysis::receptance::InvalidInput;

Parameter parameter(const toml::node_view<const toml::node>& node, const std::string& where) {
  const auto* t = node.as_table();
  if (t == nullptr)
    throw InvalidInput(
        fmt::format("{}: expected a table {{ value = ..., printed = \"...\" }}", where));
  Parameter p;
  const auto v = (*t)["value"].value<double>();
  if (!v) throw InvalidInput(fmt::format("{}.value: expected a number", where));
  p.value = *v;
  p.printed = (*t)["printed"].value_or(std::string{});
  p.unit = (*t)["unit"].value_or(std::string{});
  p.recovered = (*t)["recovered"].value_or(std::string{});
  if (p.printed.empty())
    throw InvalidInput(fmt::format("{}.printed: expected the published text", where));
  return p;
}

std::vector<double> numbers(const toml::node_view<const toml::node>& node,
                            const std::string& where) {
  const auto* a = node.as_array();
  if (a == nullptr) throw InvalidInput(fmt::format("{}: expected an array of numbers", where));
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto v = (*a)[i].value<double>();
    if (!v) throw InvalidInput(fmt::format("{}[{}]: expected a number", where, i));
    out.push_back(*v);
  }
  return out;
}

}  // namespace

double FlexArmData::value(const std::string& name) const {
  const auto it = parameters.find(name);
  if (it == parameters.end())
    throw InvalidInput(fmt::format("flexarm: parameter '{}' is missing", name));
  return it->second.value;
}

const TestCase& FlexArmData::test_case(int number) const {
  for (const auto& tc : test_cases) {
    if (tc.number == number) return tc;
  }
  throw InvalidInput(fmt::format("flexarm: test case {} does not exist (1 or 2)", number));
}

std::filesystem::path data_file() {
  return std::filesystem::path(DELAYLMI_PROBLEMS_DATA_DIR) / "flexarm" / "data" / "flexarm.toml";
}

FlexArmData builtin_data() {
  FlexArmData d;
  const auto add = [&](const char* name,
                       double v,
                       const char* printed,
                       const char* unit,
                       const char* recovered = "") {
    d.parameters[name] = Parameter{v, printed, unit, recovered};
  };
  add("ks", 0.1772, "0.1772", "N m/rad");
  add("Jm", 2.70e-5, "2.70e-5", "kg m^2");
  add("Jd", 1.08e-5, "1.08e-5", "kg m^2");
  add("J1", 4.82e-4, "4.82e-4", "kg m^2");
  add("J2", 1.68e-4, "1.68e-4", "kg m^2");
  add("m1",
      0.030,
      "0.050",
      "kg",
      "OCR reads 0.050; 0.030 reproduces k0 of both test cases to the 4th decimal and |p1| = 7.21 "
      "(0.050 gives 7.42 vs the published 7.22): a 5/3 OCR swap");
  add("m2", 0.021, "0.021", "kg");
  add("menc", 0.100, "0.100", "kg");
  add("mb", 0.025, "0.025", "kg");
  add("l1", 0.170, "0.170", "m");
  add("l2", 0.155, "0.155", "m");
  add("g", 9.81, "9.81", "m/s^2");
  add("c11", 1.20e-2, "1.20e-2", "N m s/rad");
  add("c12", 4.00e-4, "4.00e-4", "N m s/rad");
  add("c21",
      4.00e-4,
      "4.003e-4",
      "N m s/rad",
      "OCR reads 4.003e-4; symmetric 4.00e-4 used, no visible effect");
  add("c22",
      3.00e-4,
      "(missing)",
      "N m s/rad",
      "missing in the OCR; a least-squares fit to the published poles and k0 gives 2.99e-4 to "
      "3.00e-4");
  d.tau_f = Parameter{0.04, "0.04", "s", ""};
  d.tau_g = Parameter{0.05, "0.05", "s", ""};
  d.open_loop_poles = "-1.197±7.122j, -1.037±38.177j";
  d.open_loop_modes = "1.15 Hz / 0.166, 6.08 Hz / 0.027";
  TestCase t1;
  t1.number = 1;
  t1.poles = {{-5.0, 38.177}};
  t1.ms = 1.75;
  t1.k0 = {-0.1346, -0.0129, 0.0060, -0.0422};
  t1.k0_printed = "[-0.1346, -0.0129, 0.0060, -0.0422]";
  t1.roots_k0 = "-2.461±36.167j, -5±38.177j";
  t1.k = {-0.0388, -0.0071, 0.2311, -0.3180};
  t1.k_printed = "f = [-0.0388, -0.0071], g = [0.2311, -0.3180]";
  t1.roots_k = "-13.635±11.480j, -5±38.177j";
  t1.modes_k = "2.84 Hz / 0.770, 6.13 Hz / 0.130";
  TestCase t2;
  t2.number = 2;
  t2.poles = {{-10.0, 20.0}};
  t2.ms = 2.0;
  t2.k0 = {-0.0883, 0.0114, -0.0011, -0.0098};
  t2.k0_printed = "[-0.0883, 0.0114, -0.0011, -0.0098]";
  t2.roots_k0 = "-10±20j, 1.370±45.847j (unstable)";
  t2.k = {-0.0641, -0.0049, 0.0056, -0.2473};
  t2.k_printed = "f = [-0.0641, -0.0049], g garbled";
  t2.k_recovered =
      "g = [0.0056, -0.2473] from G k = y with the published f (docs/receptance.md §7)";
  t2.roots_k = "-10±20j, -3.930±40.452j";
  t2.modes_k = "3.55 Hz / 0.440, 6.48 Hz / 0.097";
  d.test_cases = {t1, t2};
  d.delay_neglecting_poles = {{-5.0, 38.177}, {-13.635, 11.480}};
  d.delay_neglecting_published = "destabilises the delayed closed loop";
  return d;
}

FlexArmData load_data(const std::filesystem::path& path) {
  toml::table root;
  try {
    root = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw InvalidInput(fmt::format("{}:{}:{}: {}",
                                   path.string(),
                                   e.source().begin.line,
                                   e.source().begin.column,
                                   e.description()));
  }
  const std::string file = path.string();
  FlexArmData d;
  const auto* params = root["parameters"].as_table();
  if (params == nullptr) throw InvalidInput(fmt::format("{}: [parameters] is missing", file));
  for (const auto& [key, node] : *params) {
    const std::string name(key.str());
    d.parameters[name] = parameter(toml::node_view<const toml::node>(&node),
                                   fmt::format("{}: parameters.{}", file, name));
  }
  for (const char* name : {"ks",
                           "Jm",
                           "Jd",
                           "J1",
                           "J2",
                           "m1",
                           "m2",
                           "menc",
                           "mb",
                           "l1",
                           "l2",
                           "g",
                           "c11",
                           "c12",
                           "c21",
                           "c22"}) {
    if (d.parameters.count(name) == 0)
      throw InvalidInput(fmt::format("{}: parameters.{} is missing", file, name));
  }
  const toml::node_view<const toml::node> croot(&root);
  d.tau_f = parameter(croot["delays"]["tau_f"], file + ": delays.tau_f");
  d.tau_g = parameter(croot["delays"]["tau_g"], file + ": delays.tau_g");
  d.open_loop_poles = croot["published"]["open_loop_poles"].value_or(std::string{});
  d.open_loop_modes = croot["published"]["open_loop_modes"].value_or(std::string{});
  for (int n = 1; n <= 2; ++n) {
    const auto tc = croot["test_case"][std::to_string(n)];
    const std::string where = fmt::format("{}: test_case.{}", file, n);
    if (!tc.is_table()) throw InvalidInput(where + " is missing");
    TestCase t;
    t.number = n;
    const auto* poles = tc["poles"].as_array();
    if (poles == nullptr) throw InvalidInput(where + ".poles: expected an array of [re, im]");
    for (std::size_t i = 0; i < poles->size(); ++i) {
      const auto p = numbers(toml::node_view<const toml::node>(poles->get(i)),
                             fmt::format("{}.poles[{}]", where, i));
      if (p.size() != 2)
        throw InvalidInput(fmt::format("{}.poles[{}]: expected [re, im]", where, i));
      t.poles.emplace_back(p[0], p[1]);
    }
    const auto ms = tc["Ms"].value<double>();
    if (!ms) throw InvalidInput(where + ".Ms: expected a number");
    t.ms = *ms;
    t.k0 = numbers(tc["k0"]["values"], where + ".k0.values");
    t.k0_printed = tc["k0"]["printed"].value_or(std::string{});
    t.k = numbers(tc["k"]["values"], where + ".k.values");
    t.k_printed = tc["k"]["printed"].value_or(std::string{});
    t.k_recovered = tc["k"]["recovered"].value_or(std::string{});
    t.roots_k0 = tc["roots_k0"].value_or(std::string{});
    t.roots_k = tc["roots_k"].value_or(std::string{});
    t.modes_k = tc["modes_k"].value_or(std::string{});
    d.test_cases.push_back(std::move(t));
  }
  const auto* dn = croot["delay_neglecting"]["poles"].as_array();
  if (dn == nullptr)
    throw InvalidInput(file + ": delay_neglecting.poles: expected an array of [re, im]");
  for (std::size_t i = 0; i < dn->size(); ++i) {
    const auto p = numbers(toml::node_view<const toml::node>(dn->get(i)),
                           fmt::format("{}: delay_neglecting.poles[{}]", file, i));
    if (p.size() != 2)
      throw InvalidInput(fmt::format("{}: delay_neglecting.poles[{}]: expected [re, im]", file, i));
    d.delay_neglecting_poles.emplace_back(p[0], p[1]);
  }
  d.delay_neglecting_published = croot["delay_neglecting"]["published"].value_or(std::string{});
  return d;
}

analysis::receptance::SecondOrderSystem model(const FlexArmData& d) {
  const double m2eq = d.value("m2") + d.value("menc") + d.value("mb");
  const double l1 = d.value("l1"), l2 = d.value("l2"), g = d.value("g"), ks = d.value("ks");
  const double m12 = 0.5 * d.value("m2") * l1 * l2;
  analysis::receptance::SecondOrderSystem s;
  s.M.resize(2, 2);
  s.M << d.value("Jm") + d.value("Jd") + d.value("J1") + m2eq * l1 * l1, m12, m12, d.value("J2");
  s.K.resize(2, 2);
  s.K << ks + (0.5 * d.value("m1") + m2eq) * g * l1, -ks, -ks, ks + 0.5 * d.value("m2") * g * l2;
  s.C.resize(2, 2);
  s.C << d.value("c11"), d.value("c12"), d.value("c21"), d.value("c22");
  s.B = Eigen::Vector2d(1, 0);
  return s;
}

analysis::receptance::Delays delays(const FlexArmData& d) { return {d.tau_f.value, d.tau_g.value}; }

}  // namespace delaylmi::problems::flexarm
