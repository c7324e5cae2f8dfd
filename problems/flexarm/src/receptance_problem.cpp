#include "problems/flexarm/receptance_problem.hpp"

#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include <fmt/core.h>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "analysis/receptance/invalid_input.hpp"
#include "problems/flexarm/flexarm.hpp"

namespace delaylmi::problems::flexarm {
namespace {

namespace rc = analysis::receptance;
using rc::InvalidInput;
using View = toml::node_view<const toml::node>;

struct Reader {
  std::string source;

  [[noreturn]] void fail(std::string_view key, std::string_view rule) const {
    throw InvalidInput(fmt::format("{}: {}: {}", source, key, rule));
  }
  double number(View v, std::string_view key) const {
    if (!v) fail(key, "missing (expected a number)");
    if (const auto d = v.value<double>()) {
      if (!std::isfinite(*d)) fail(key, "expected a finite number");
      return *d;
    }
    fail(key, "expected a number");
  }
  std::optional<double> optional_number(View v, std::string_view key) const {
    if (!v) return std::nullopt;
    return number(v, key);
  }
  std::vector<double> vector(View v, std::string_view key) const {
    const auto* a = v.as_array();
    if (a == nullptr) fail(key, "expected an array of numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i)
      out.push_back(number(View(a->get(i)), fmt::format("{}[{}]", key, i)));
    return out;
  }
  Eigen::MatrixXd matrix(View v, std::string_view key) const {
    const auto* a = v.as_array();
    if (a == nullptr || a->empty()) fail(key, "expected an array of rows, e.g. [[1, 0], [0, 1]]");
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < a->size(); ++i)
      rows.push_back(vector(View(a->get(i)), fmt::format("{}[{}]", key, i)));
    const std::size_t cols = rows[0].size();
    Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].size() != cols) {
        fail(fmt::format("{}[{}]", key, i),
             fmt::format("row has {} entries but row 0 has {}", rows[i].size(), cols));
      }
      for (std::size_t j = 0; j < cols; ++j)
        m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
    return m;
  }
  std::complex<double> complex(View v, std::string_view key) const {
    const auto p = vector(v, key);
    if (p.size() != 2) fail(key, "expected [re, im]");
    return {p[0], p[1]};
  }
  int integer(View v, std::string_view key, int lo) const {
    const auto i = v.value<std::int64_t>();
    if (!i || *i < lo || *i > 100000000) fail(key, fmt::format("expected an integer ≥ {}", lo));
    return static_cast<int>(*i);
  }
};

void reject_unknown(const Reader& r,
                    const toml::table& t,
                    std::string_view where,
                    std::initializer_list<std::string_view> known) {
  for (const auto& [k, v] : t) {
    bool ok = false;
    for (const auto name : known) ok = ok || k.str() == name;
    if (!ok)
      r.fail(fmt::format("{}{}", where, k.str()),
             fmt::format("unknown key (expected one of: {})", fmt::join(known, ", ")));
  }
}

}  // namespace

ReceptanceProblem parse_receptance_problem(std::string_view toml_text,
                                           std::string_view source,
                                           const std::filesystem::path& base) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw InvalidInput(fmt::format(
        "{}:{}:{}: {}", source, e.source().begin.line, e.source().begin.column, e.description()));
  }
  const Reader r{std::string(source)};
  reject_unknown(
      r, root, "", {"name", "plant", "receptance", "feedback", "design", "spectrum", "check", "placement"});
  const View top(&root);
  ReceptanceProblem p;
  p.name = top["name"].value_or(std::string(source));
  const bool has_plant = top["plant"].is_table(), has_rec = top["receptance"].is_table();
  if (has_plant == has_rec) r.fail("[plant] / [receptance]", "give exactly one of them");
  if (has_plant) {
    const View pl = top["plant"];
    reject_unknown(r, *pl.as_table(), "plant.", {"model", "M", "C", "K", "B"});
    if (const auto model = pl["model"].value<std::string>()) {
      if (*model != "flexarm")
        r.fail("plant.model", fmt::format("unknown model '{}' (built in: flexarm)", *model));
      if (pl["M"] || pl["C"] || pl["K"] || pl["B"])
        r.fail("plant", "give either model or M, C, K, B");
      p.model = *model;
      const FlexArmData data = builtin_data();
      p.plant = flexarm::model(data);
      p.delays = flexarm::delays(data);
    } else {
      rc::SecondOrderSystem s;
      for (const char* key : {"M", "C", "K", "B"}) {
        if (!pl[key]) r.fail(fmt::format("plant.{}", key), "missing (or give model = \"flexarm\")");
      }
      s.M = r.matrix(pl["M"], "plant.M");
      s.C = r.matrix(pl["C"], "plant.C");
      s.K = r.matrix(pl["K"], "plant.K");
      const auto b = r.vector(pl["B"], "plant.B");
      s.B = Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size()));
      s.validate(fmt::format("{}: plant", source));
      p.plant = std::move(s);
    }
  } else {
    const View rv = top["receptance"];
    reject_unknown(r, *rv.as_table(), "receptance.", {"csv", "at_pole"});
    const auto csv = rv["csv"].value<std::string>();
    if (!csv) r.fail("receptance.csv", "expected the path of the receptance table (CSV)");
    const std::filesystem::path path =
        std::filesystem::path(*csv).is_absolute() ? std::filesystem::path(*csv) : base / *csv;
    rc::MeasuredReceptance m = read_receptance_csv(path);
    if (const auto* at = rv["at_pole"].as_array()) {
      for (std::size_t i = 0; i < at->size(); ++i) {
        const View e(at->get(i));
        const std::string key = fmt::format("receptance.at_pole[{}]", i);
        m.poles.push_back(r.complex(e["pole"], key + ".pole"));
        const auto* vals = e["r"].as_array();
        if (vals == nullptr)
          r.fail(key + ".r", "expected an array of [re, im], one per coordinate");
        Eigen::VectorXcd v(static_cast<Eigen::Index>(vals->size()));
        for (std::size_t j = 0; j < vals->size(); ++j)
          v(static_cast<Eigen::Index>(j)) =
              r.complex(View(vals->get(j)), fmt::format("{}.r[{}]", key, j));
        m.r_at_poles.push_back(v);
      }
    }
    m.validate(fmt::format("{}: receptance", source));
    p.measured = std::move(m);
  }
  if (const View fb = top["feedback"]; fb) {
    if (!fb.is_table()) r.fail("feedback", "expected a table");
    reject_unknown(r, *fb.as_table(), "feedback.", {"tau_f", "tau_g"});
    p.delays.tau_f = r.optional_number(fb["tau_f"], "feedback.tau_f").value_or(p.delays.tau_f);
    p.delays.tau_g = r.optional_number(fb["tau_g"], "feedback.tau_g").value_or(p.delays.tau_g);
  } else if (p.model.empty()) {
    r.fail("feedback", "missing: give tau_f and tau_g in seconds");
  }
  p.delays.validate(fmt::format("{}: feedback", source));

  const View de = top["design"];
  if (!de.is_table())
    r.fail("design", "missing: give at least the poles (and Ms for a robust design)");
  reject_unknown(r,
                 *de.as_table(),
                 "design.",
                 {"poles",
                  "Ms",
                  "optimizer",
                  "objective",
                  "seed",
                  "compare",
                  "kr_bound",
                  "penalty_weight",
                  "generations",
                  "population",
                  "fitness_tolerance",
                  "nlopt_evaluations",
                  "ipopt_starts"});
  const auto* poles = de["poles"].as_array();
  if (poles == nullptr || poles->empty())
    r.fail("design.poles", "expected an array of [re, im] (a complex entry implies its conjugate)");
  for (std::size_t i = 0; i < poles->size(); ++i)
    p.poles.push_back(r.complex(View(poles->get(i)), fmt::format("design.poles[{}]", i)));
  if (de["Ms"]) {  // optional: only the robust design and the Ms constraint use it
    p.design.target_ms = r.number(de["Ms"], "design.Ms");
    p.ms_given = true;
  }
  if (const auto o = de["optimizer"].value<std::string>()) {
    const auto k = rc::parse_optimizer(*o);
    if (!k) r.fail("design.optimizer", fmt::format("'{}': expected ga, ipopt or nlopt", *o));
    p.optimizer = *k;
  } else if (de["optimizer"]) {
    r.fail("design.optimizer", "expected a string: ga, ipopt or nlopt");
  }
  if (const auto o = de["objective"].value<std::string>()) {
    const auto k = rc::parse_objective(*o);
    if (!k)
      r.fail("design.objective",
             fmt::format("'{}': expected match_ms (paper) or min_gain_norm (design)", *o));
    p.design.objective = *k;
  }
  if (de["seed"])
    p.design.seed = static_cast<std::uint64_t>(r.integer(de["seed"], "design.seed", 0));
  if (de["compare"]) {
    const auto c = de["compare"].value<bool>();
    if (!c) r.fail("design.compare", "expected true or false");
    p.compare = *c;
  }
  p.design.kr_bound =
      r.optional_number(de["kr_bound"], "design.kr_bound").value_or(p.design.kr_bound);
  p.design.penalty_weight = r.optional_number(de["penalty_weight"], "design.penalty_weight")
                                .value_or(p.design.penalty_weight);
  if (de["generations"])
    p.design.ga.generations = r.integer(de["generations"], "design.generations", 0);
  if (de["population"])
    p.design.ga.population = r.integer(de["population"], "design.population", 2);
  p.design.ga.fitness_tolerance =
      r.optional_number(de["fitness_tolerance"], "design.fitness_tolerance")
          .value_or(p.design.ga.fitness_tolerance);
  if (de["nlopt_evaluations"])
    p.design.nlopt_global_evaluations =
        r.integer(de["nlopt_evaluations"], "design.nlopt_evaluations", 1);
  if (de["ipopt_starts"])
    p.design.ipopt_starts = r.integer(de["ipopt_starts"], "design.ipopt_starts", 1);
  p.design.validate(fmt::format("{}: design", source));

  if (const View sp = top["spectrum"]; sp) {
    if (!sp.is_table()) r.fail("spectrum", "expected a table");
    reject_unknown(
        r, *sp.as_table(), "spectrum.", {"sigma", "nodes", "check_nodes", "report_step"});
    p.spectrum.sigma = r.optional_number(sp["sigma"], "spectrum.sigma").value_or(p.spectrum.sigma);
    if (sp["nodes"]) p.spectrum.collocation_nodes = r.integer(sp["nodes"], "spectrum.nodes", 2);
    if (sp["check_nodes"])
      p.spectrum.check_nodes = r.integer(sp["check_nodes"], "spectrum.check_nodes", 0);
    p.report_grid.step =
        r.optional_number(sp["report_step"], "spectrum.report_step").value_or(p.report_grid.step);
  }
  p.spectrum.validate(fmt::format("{}: spectrum", source));
  if (p.plant) {
    for (const auto& [key, nodes] : {std::pair{"spectrum.nodes", p.spectrum.collocation_nodes},
                                     std::pair{"spectrum.check_nodes", p.spectrum.check_nodes}}) {
      const double order = rc::generator_order(p.plant->dofs(), nodes);
      if (order > rc::kMaxGeneratorOrder) {
        r.fail(key,
               fmt::format("{} nodes give a collocated generator of order 2N(nodes + 1) = {:g} "
                           "({:.3g} GB dense); at most order {} is allowed: nodes <= {} for N = {}",
                           nodes,
                           order,
                           order * order * 8 / 1e9,
                           rc::kMaxGeneratorOrder,
                           rc::max_collocation_nodes(p.plant->dofs()),
                           p.plant->dofs()));
      }
    }
  }
  p.report_grid.validate(fmt::format("{}: spectrum.report_step", source));
  if (const View ch = top["check"]; ch) {
    if (!ch.is_table()) r.fail("check", "expected a table");
    reject_unknown(r, *ch.as_table(), "check.", {"k"});
    const auto* ks = ch["k"].as_array();
    if (ks == nullptr) r.fail("check.k", "expected an array of gains [f..., g...]");
    const Eigen::Index n = p.plant ? p.plant->dofs() : p.measured->r.cols();
    for (std::size_t i = 0; i < ks->size(); ++i) {
      auto k = r.vector(View(ks->get(i)), fmt::format("check.k[{}]", i));
      if (static_cast<Eigen::Index>(k.size()) != 2 * n)
        r.fail(fmt::format("check.k[{}]", i),
               fmt::format("expected 2N = {} entries [f..., g...]", 2 * n));
      p.check_gains.push_back(std::move(k));
    }
  }
  if (const View pc = top["placement"]; pc) {
    if (!pc.is_table()) r.fail("placement", "expected a table");
    reject_unknown(r,
                   *pc.as_table(),
                   "placement.",
                   {"method",
                    "orders",
                    "sharpen",
                    "max_iterations",
                    "wall_seconds",
                    "alpha_goal",
                    "ms_constraint",
                    "y_box",
                    "solver"});
    auto& s = p.placement;
    if (pc["method"]) {
      const auto m = pc["method"].value<std::string>();
      if (!m || *m != "lmi") r.fail("placement.method", "expected \"lmi\"");
      s.method = *m;
    }
    const auto orders = [&](View v, std::string_view key) {
      const auto x = r.vector(v, key);
      if (x.size() != 2 || x[0] != std::floor(x[0]) || x[1] != std::floor(x[1]) || x[0] < 0 ||
          x[1] < 0 || x[0] > 8 || x[1] > 8) {
        r.fail(key, "expected [N1, N2], integers 0..8 (e.g. [2, 1])");
      }
      return std::array<int, 2>{static_cast<int>(x[0]), static_cast<int>(x[1])};
    };
    if (const View o = pc["orders"]; o) {
      if (o.value<std::string>()) {
        if (*o.value<std::string>() != "auto") r.fail("placement.orders", "expected \"auto\" or [N1, N2]");
        s.orders.reset();
      } else {
        s.orders = orders(o, "placement.orders");
      }
    }
    if (const View o = pc["sharpen"]; o) {
      if (const auto b = o.value<bool>()) {
        if (*b) r.fail("placement.sharpen", "expected false or [N1, N2]");
        s.sharpen.reset();
      } else {
        s.sharpen = orders(o, "placement.sharpen");
      }
    }
    if (pc["max_iterations"])
      s.max_iterations = r.integer(pc["max_iterations"], "placement.max_iterations", 0);
    if (pc["wall_seconds"]) {
      s.wall_seconds = r.number(pc["wall_seconds"], "placement.wall_seconds");
      if (!(s.wall_seconds > 0)) r.fail("placement.wall_seconds", "expected a number > 0");
    }
    s.alpha_goal = r.optional_number(pc["alpha_goal"], "placement.alpha_goal");
    if (pc["ms_constraint"]) {
      const auto b = pc["ms_constraint"].value<bool>();
      if (!b) r.fail("placement.ms_constraint", "expected true or false");
      s.ms_constraint = *b;
    }
    if (pc["solver"]) {
      const auto v = pc["solver"].value<std::string>();
      if (!v || (*v != "delaylmi" && *v != "csdp" && *v != "sdpa"))
        r.fail("placement.solver", "expected \"delaylmi\", \"csdp\" or \"sdpa\"");
      s.solver = *v;
    }
    if (pc["y_box"]) {
      s.y_box = r.number(pc["y_box"], "placement.y_box");
      if (!(s.y_box > 0)) r.fail("placement.y_box", "expected a number > 0");
    }
  }
  return p;
}

ReceptanceProblem load_receptance_problem(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InvalidInput(
        fmt::format("{}: is a directory (expected a .toml problem file)", path.string()));
  std::ifstream in(path);
  if (!in) throw InvalidInput(fmt::format("{}: cannot open the file", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_receptance_problem(ss.str(), path.string(), path.parent_path());
}

rc::MeasuredReceptance read_receptance_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(fmt::format("{}: cannot open the receptance table", path.string()));
  std::vector<double> omega;
  std::vector<std::vector<std::complex<double>>> rows;
  std::string line;
  int line_no = 0;
  std::size_t width = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (std::isalpha(static_cast<unsigned char>(line[first])) != 0 && !header_seen &&
        rows.empty()) {
      header_seen = true;
      continue;
    }
    std::vector<double> cells;
    std::stringstream ls(line);
    std::string cell;
    int col = 0;
    while (std::getline(ls, cell, ',')) {
      ++col;
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(cell, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || cell.find_first_not_of(" \t\r", used) != std::string::npos ||
          !std::isfinite(v)) {
        throw InvalidInput(fmt::format(
            "{}:{}: column {} = '{}' is not a finite number", path.string(), line_no, col, cell));
      }
      cells.push_back(v);
    }
    if (cells.size() < 3 || cells.size() % 2 == 0) {
      throw InvalidInput(
          fmt::format("{}:{}: {} columns; expected omega, then Re and Im per coordinate (1 + 2N)",
                      path.string(),
                      line_no,
                      cells.size()));
    }
    if (width == 0) width = cells.size();
    if (cells.size() != width) {
      throw InvalidInput(fmt::format("{}:{}: {} columns but the first data row has {}",
                                     path.string(),
                                     line_no,
                                     cells.size(),
                                     width));
    }
    if (!omega.empty() && !(cells[0] > omega.back())) {
      throw InvalidInput(fmt::format("{}:{}: omega = {} does not increase (previous {})",
                                     path.string(),
                                     line_no,
                                     cells[0],
                                     omega.back()));
    }
    if (cells[0] < 0)
      throw InvalidInput(
          fmt::format("{}:{}: omega = {} is negative", path.string(), line_no, cells[0]));
    omega.push_back(cells[0]);
    std::vector<std::complex<double>> r;
    for (std::size_t j = 1; j + 1 < cells.size(); j += 2) r.emplace_back(cells[j], cells[j + 1]);
    rows.push_back(std::move(r));
  }
  if (omega.size() < 2)
    throw InvalidInput(
        fmt::format("{}: {} data rows; expected at least 2", path.string(), omega.size()));
  rc::MeasuredReceptance m;
  m.omega =
      Eigen::Map<const Eigen::VectorXd>(omega.data(), static_cast<Eigen::Index>(omega.size()));
  m.r.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows[0].size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < rows[i].size(); ++j)
      m.r(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
  }
  return m;
}

}  // namespace delaylmi::problems::flexarm
