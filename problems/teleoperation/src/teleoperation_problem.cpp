#include "problems/teleoperation/teleoperation_problem.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <system_error>

#include <Eigen/Eigenvalues>
#include <fmt/core.h>
#include <toml++/toml.h>

#include "../../common/src/toml_reader.hpp"

namespace delaylmi::problems::teleoperation {
namespace {

using Error = TeleoperationDataError;

// Typed reads from one parsed file, with messages "<origin>:<line>:<col>: key 'table.key': …".
class Reader : public common::TomlReader<Error> {
 public:
  using TomlReader::TomlReader;
  using TomlReader::number;
  using TomlReader::string;
  using TomlReader::where;

  std::string where(const toml::node& n, std::string_view table, std::string_view key) const {
    return where(n, fmt::format("{}.{}", table, key));
  }

  const toml::table* table(std::string_view name, bool required) const {
    const toml::node* n = root().get(name);
    if (n == nullptr) {
      if (required) throw Error(fmt::format("{}: missing table [{}]", origin(), name));
      return nullptr;
    }
    const toml::table* t = n->as_table();
    if (t == nullptr) {
      throw Error(fmt::format("{}:{}:{}: '{}' must be a table [{}]",
                              origin(),
                              n->source().begin.line,
                              n->source().begin.column,
                              name,
                              name));
    }
    return t;
  }

  // Rejects keys of `t` not in `allowed` (a misspelt key would otherwise be silently ignored).
  void only(const toml::table& t,
            std::string_view table,
            std::initializer_list<std::string_view> allowed) const {
    for (const auto& [k, n] : t) {
      if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
      std::string list;
      for (const auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw Error(fmt::format(
          "{}: unknown key (the keys of [{}] are {})", where(n, table, k.str()), table, list));
    }
  }

  void only_tables(std::initializer_list<std::string_view> allowed) const {
    for (const auto& [k, n] : root()) {
      if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
      std::string list;
      for (const auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw Error(fmt::format("{}:{}:{}: unknown table or key '{}' (expected the tables {})",
                              origin(),
                              n.source().begin.line,
                              n.source().begin.column,
                              k.str(),
                              list));
    }
  }

  const toml::node& require(const toml::table& t,
                            std::string_view table,
                            std::string_view key) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) throw Error(fmt::format("{}: [{}] needs the key '{}'", origin(), table, key));
    return *n;
  }

  double number(const toml::node& n, std::string_view table, std::string_view key) const {
    return number(n, fmt::format("{}.{}", table, key));
  }

  std::string string(const toml::node& n, std::string_view table, std::string_view key) const {
    return string(n, fmt::format("{}.{}", table, key));
  }

  Eigen::VectorXd numbers(const toml::node& n, std::string_view table, std::string_view key) const {
    const toml::array* a = n.as_array();
    if (a == nullptr || a->empty())
      throw Error(where(n, table, key) + ": expected a non-empty array of numbers");
    Eigen::VectorXd out(static_cast<Eigen::Index>(a->size()));
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto v = (*a)[i].value<double>();
      if (!v || !std::isfinite(*v)) {
        throw Error(
            fmt::format("{}: entry {} is not a finite number", where(n, table, key), i + 1));
      }
      out(static_cast<Eigen::Index>(i)) = *v;
    }
    return out;
  }

  Eigen::VectorXd numbers_of_size(const toml::node& n,
                                  std::string_view table,
                                  std::string_view key,
                                  Eigen::Index size) const {
    Eigen::VectorXd v = numbers(n, table, key);
    if (v.size() != size) {
      throw Error(fmt::format(
          "{}: has {} entries, expected {} (one per joint)", where(n, table, key), v.size(), size));
    }
    return v;
  }

  // A number a (meaning a·I) or an n×n array of rows.
  Eigen::MatrixXd gain(const toml::node& n,
                       std::string_view table,
                       std::string_view key,
                       Eigen::Index size) const {
    if (n.is_number()) {
      return number(n, table, key) * Eigen::MatrixXd::Identity(size, size);
    }
    const toml::array* rows = n.as_array();
    const std::string shape =
        fmt::format(": expected a number (a multiple of I) or a {}x{} array of rows", size, size);
    if (rows == nullptr) throw Error(where(n, table, key) + shape);
    if (static_cast<Eigen::Index>(rows->size()) != size) {
      throw Error(where(n, table, key) + fmt::format(": has {} rows", rows->size()) + shape);
    }
    Eigen::MatrixXd M(size, size);
    for (std::size_t i = 0; i < rows->size(); ++i) {
      const toml::array* r = (*rows)[i].as_array();
      if (r == nullptr || static_cast<Eigen::Index>(r->size()) != size) {
        throw Error(where(n, table, key) + fmt::format(": row {} is not {} numbers", i + 1, size) +
                    shape);
      }
      for (std::size_t j = 0; j < r->size(); ++j) {
        const auto v = (*r)[j].value<double>();
        if (!v || !std::isfinite(*v)) {
          throw Error(fmt::format(
              "{}: entry ({},{}) is not a finite number", where(n, table, key), i + 1, j + 1));
        }
        M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = *v;
      }
    }
    return M;
  }
};

PlanarArm read_arm(const Reader& r, std::string_view name) {
  const toml::table& t = *r.table(name, true);
  r.only(t, name, {"m1", "m2", "l1", "l2", "masses", "lengths"});
  const bool scalar = t.contains("m1") || t.contains("m2") || t.contains("l1") || t.contains("l2");
  const bool arrays = t.contains("masses") || t.contains("lengths");
  if (scalar && arrays) {
    throw Error(fmt::format(
        "{}: [{}] mixes m1, m2, l1, l2 (2R arm) with masses, lengths (n links); use one form",
        r.origin(),
        name));
  }
  PlanarArm arm;
  if (arrays) {
    arm.masses = r.numbers(r.require(t, name, "masses"), name, "masses");
    arm.lengths = r.numbers(r.require(t, name, "lengths"), name, "lengths");
  } else {
    arm = make_2r_arm(r.number(r.require(t, name, "m1"), name, "m1"),
                      r.number(r.require(t, name, "m2"), name, "m2"),
                      r.number(r.require(t, name, "l1"), name, "l1"),
                      r.number(r.require(t, name, "l2"), name, "l2"));
  }
  try {
    arm.validate(name);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", r.origin(), e.what()));
  }
  return arm;
}

void check_gain(const Eigen::MatrixXd& G, std::string_view key) {
  for (Eigen::Index i = 0; i < G.rows(); ++i) {
    for (Eigen::Index j = 0; j < i; ++j) {
      if (!(G(i, j) == G(j, i))) {  // NaN fails
        throw Error(fmt::format(
            "controller.{}: not symmetric: entry ({},{}) = {} but ({},{}) = {} (the analysis "
            "needs symmetric gains)",
            key,
            i + 1,
            j + 1,
            G(i, j),
            j + 1,
            i + 1,
            G(j, i)));
      }
    }
  }
  if (!G.allFinite()) throw Error(fmt::format("controller.{}: has a non-finite entry", key));
  const double lmin =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (!(lmin > 0)) {
    throw Error(fmt::format(
        "controller.{}: smallest eigenvalue {}: expected a positive definite gain", key, lmin));
  }
}

}  // namespace

std::string_view to_string(DelayConvention c) {
  return c == DelayConvention::kTotal ? "total" : "per-channel";
}

void SimulationSettings::validate(Eigen::Index n) const {
  const auto positive = [](double v, const char* key, const char* unit) {
    if (!(std::isfinite(v) && v > 0))
      throw Error(
          fmt::format("simulation.{} = {}: expected a finite value > 0 [{}]", key, v, unit));
  };
  const auto non_negative = [](double v, const char* key, const char* unit) {
    if (!(std::isfinite(v) && v >= 0))
      throw Error(
          fmt::format("simulation.{} = {}: expected a finite value >= 0 [{}]", key, v, unit));
  };
  positive(duration_seconds, "duration", "s");
  positive(step_seconds, "step", "s");
  positive(sample_interval_seconds, "sample_interval", "s");
  positive(delay_period_seconds, "delay_period", "s");
  non_negative(delay_max_seconds, "Dmax", "s; a delay cannot be negative");
  non_negative(wall_stiffness, "wall_stiffness", "N/m");
  if (!std::isfinite(gravity)) throw Error("simulation.gravity: expected a finite number");
  if (!std::isfinite(wall_y)) throw Error("simulation.wall_y: expected a finite number");
  if (!human_force.allFinite()) throw Error("simulation.force: expected finite numbers");
  if (!(std::isfinite(force_start_seconds) && std::isfinite(force_end_seconds) &&
        force_start_seconds <= force_end_seconds)) {
    throw Error(
        fmt::format("simulation.force_start = {} and force_end = {}: expected finite "
                    "times with force_start <= force_end",
                    force_start_seconds,
                    force_end_seconds));
  }
  if (step_seconds > duration_seconds) {
    throw Error(fmt::format("simulation.step = {} is longer than simulation.duration = {}",
                            step_seconds,
                            duration_seconds));
  }
  for (const auto& [v, key] :
       {std::pair{&qm0, "qm0"}, {&qs0, "qs0"}, {&dqm0, "dqm0"}, {&dqs0, "dqs0"}}) {
    if (v->size() == 0) continue;  // no default (n != 2): only `simulate` needs them
    if (v->size() != n) {
      throw Error(fmt::format(
          "simulation.{}: has {} entries, expected {} (one per joint)", key, v->size(), n));
    }
    if (!v->allFinite()) throw Error(fmt::format("simulation.{}: has a non-finite entry", key));
  }
  const SimulationSize size = simulation_size(*this, n);
  if (!(size.bytes <= kMaxSimulationBytes)) {
    // The memory grows linearly with the duration: the longest one that fits at this step.
    const double max_duration = duration_seconds * kMaxSimulationBytes / size.bytes;
    throw Error(fmt::format(
        "simulation.duration = {:g} s at step = {:g} s and sample_interval = {:g} s is {:.3g} RK4 "
        "steps and {:.3g} samples, ≈ {:.3g} GB of delay history and samples; at most {:g} GB are "
        "allowed: use duration <= {:.4g} s, or a longer step or sample_interval",
        duration_seconds,
        step_seconds,
        sample_interval_seconds,
        size.steps,
        size.samples,
        size.bytes / 1e9,
        kMaxSimulationBytes / 1e9,
        max_duration));
  }
}

void SimulationSettings::require_initial_state(Eigen::Index n) const {
  for (const auto& [v, key] :
       {std::pair{&qm0, "qm0"}, {&qs0, "qs0"}, {&dqm0, "dqm0"}, {&dqs0, "dqs0"}}) {
    if (v->size() != n) {
      throw Error(fmt::format(
          "simulation.{}: missing (the simulation needs {} initial values, one per joint; they "
          "have defaults only for n = 2)",
          key,
          n));
    }
  }
}

SimulationSize simulation_size(const SimulationSettings& s, Eigen::Index n) {
  SimulationSize z;
  z.steps = std::round(s.duration_seconds / s.step_seconds);
  const double every = std::max(1.0, std::round(s.sample_interval_seconds / s.step_seconds));
  z.samples = std::floor(z.steps / every) + 2;
  const auto dn = static_cast<double>(n);
  // The history of both arms' positions at every step, and per sample t, the delay, six
  // vectors of n (each with its heap block) and four 2-vectors.
  z.bytes = 16 * dn * (z.steps + 1) + z.samples * (16 + 6 * (8 * dn + 32) + 4 * 16);
  return z;
}

void TeleoperationProblem::validate() const {
  master.validate("master");
  slave.validate("slave");
  const Eigen::Index n = master.dof();
  if (slave.dof() != n) {
    throw Error(fmt::format(
        "slave: has {} links but master has {} (the arms must have the same n)", slave.dof(), n));
  }
  for (const auto& [G, key] :
       {std::pair{&alpha_m, "alpha_m"}, {&alpha_s, "alpha_s"}, {&K_m, "K_m"}, {&K_s, "K_s"}}) {
    if (G->rows() != n || G->cols() != n) {
      throw Error(
          fmt::format("controller.{}: is {}x{}, expected {}x{}", key, G->rows(), G->cols(), n, n));
    }
    check_gain(*G, key);
  }
  if (saturation.size() != n) {
    throw Error(
        fmt::format("controller.saturation: has {} entries, expected {}", saturation.size(), n));
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!(std::isfinite(saturation(j)) && saturation(j) > 0)) {
      throw Error(
          fmt::format("controller.saturation: entry {} = {}: expected a finite level > 0 [N m]",
                      j + 1,
                      saturation(j)));
    }
  }
  if (!(std::isfinite(mu1) && std::isfinite(mu2))) {
    throw Error(fmt::format("delay.mu = [{}, {}]: expected finite numbers", mu1, mu2));
  }
  if (!(mu1 <= mu2)) {
    throw Error(fmt::format(
        "delay.mu = [{}, {}]: expected mu1 <= mu2 (lower, upper bound on the delay rate)",
        mu1,
        mu2));
  }
  simulation.validate(n);
}

TeleoperationProblem parse_teleoperation(std::string_view toml_text, std::string_view origin) {
  const Reader r(toml_text, origin);
  r.only_tables({"source", "master", "slave", "controller", "delay", "simulation"});
  TeleoperationProblem p;
  p.origin = std::string(origin);
  if (const toml::table* s = r.table("source", false)) {
    r.only(*s, "source", {"title", "spec"});
    if (const toml::node* t = s->get("title")) p.title = r.string(*t, "source", "title");
    if (const toml::node* t = s->get("spec")) (void)r.string(*t, "source", "spec");
  }
  p.master = read_arm(r, "master");
  p.slave = read_arm(r, "slave");
  const Eigen::Index n = p.master.dof();
  if (p.slave.dof() != n) {
    throw Error(fmt::format(
        "{}: [slave] has {} links but [master] has {}; they must agree", origin, p.slave.dof(), n));
  }

  const toml::table& c = *r.table("controller", true);
  r.only(c, "controller", {"alpha_m", "alpha_s", "K_m", "K_s", "saturation"});
  p.alpha_m = r.gain(r.require(c, "controller", "alpha_m"), "controller", "alpha_m", n);
  p.alpha_s = r.gain(r.require(c, "controller", "alpha_s"), "controller", "alpha_s", n);
  p.K_m = r.gain(r.require(c, "controller", "K_m"), "controller", "K_m", n);
  p.K_s = r.gain(r.require(c, "controller", "K_s"), "controller", "K_s", n);
  const toml::node& sat = r.require(c, "controller", "saturation");
  p.saturation = sat.is_number()
                     ? Eigen::VectorXd::Constant(n, r.number(sat, "controller", "saturation"))
                     : r.numbers_of_size(sat, "controller", "saturation", n);

  const toml::table& d = *r.table("delay", true);
  r.only(d, "delay", {"mu", "convention"});
  const toml::node& mu_node = r.require(d, "delay", "mu");
  const Eigen::VectorXd mu = r.numbers(mu_node, "delay", "mu");
  if (mu.size() != 2) {
    throw Error(r.where(mu_node, "delay", "mu") +
                fmt::format(": has {} entries, expected [mu1, mu2]", mu.size()));
  }
  p.mu1 = mu(0);
  p.mu2 = mu(1);
  const toml::node& conv = r.require(d, "delay", "convention");
  const std::string cs = r.string(conv, "delay", "convention");
  if (cs == "total") {
    p.convention = DelayConvention::kTotal;
  } else if (cs == "per-channel") {
    p.convention = DelayConvention::kPerChannel;
  } else {
    throw Error(r.where(conv, "delay", "convention") +
                fmt::format(": '{}': expected \"total\" or \"per-channel\"", cs));
  }

  SimulationSettings& s = p.simulation;
  s.dqm0 = s.dqs0 = Eigen::VectorXd::Zero(n);
  if (n == 2) {  // the defaults of data/paper.toml
    s.qm0 = Eigen::Vector2d(0.88, 1.5707963267948966);
    s.qs0 = Eigen::Vector2d(0.0, 1.5707963267948966);
  }
  if (const toml::table* t = r.table("simulation", false)) {
    r.only(*t,
           "simulation",
           {"duration",
            "step",
            "sample_interval",
            "Dmax",
            "delay_period",
            "gravity",
            "wall_y",
            "wall_stiffness",
            "force",
            "force_start",
            "force_end",
            "qm0",
            "qs0",
            "dqm0",
            "dqs0"});
    for (const auto& [key, target] :
         {std::pair<const char*, double*>{"duration", &s.duration_seconds},
          {"step", &s.step_seconds},
          {"sample_interval", &s.sample_interval_seconds},
          {"Dmax", &s.delay_max_seconds},
          {"delay_period", &s.delay_period_seconds},
          {"gravity", &s.gravity},
          {"wall_y", &s.wall_y},
          {"wall_stiffness", &s.wall_stiffness},
          {"force_start", &s.force_start_seconds},
          {"force_end", &s.force_end_seconds}}) {
      if (const toml::node* v = t->get(key)) *target = r.number(*v, "simulation", key);
    }
    if (const toml::node* v = t->get("force"))
      s.human_force = r.numbers_of_size(*v, "simulation", "force", 2);
    for (const auto& [key, target] : {std::pair<const char*, Eigen::VectorXd*>{"qm0", &s.qm0},
                                      {"qs0", &s.qs0},
                                      {"dqm0", &s.dqm0},
                                      {"dqs0", &s.dqs0}}) {
      if (const toml::node* v = t->get(key)) *target = r.numbers_of_size(*v, "simulation", key, n);
    }
  }
  try {
    p.validate();
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", origin, e.what()));
  }
  return p;
}

TeleoperationProblem load_teleoperation(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(
        fmt::format("{}: is a directory (expected a teleoperation .toml file)", path.string()));
  }
  std::ifstream in(path);
  if (!in) {
    throw Error(fmt::format("{}: cannot open the teleoperation data file", path.string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_teleoperation(text.str(), path.string());
}

TeleoperationProblem paper_teleoperation() {
  return parse_teleoperation(embedded_paper_toml(), "<built-in paper.toml>");
}

std::filesystem::path paper_data_file() {
  return std::filesystem::path(DELAYLMI_PROBLEMS_DATA_DIR) / "teleoperation" / "data" /
         "paper.toml";
}

}  // namespace delaylmi::problems::teleoperation
