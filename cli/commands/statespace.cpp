// `delaylmi statespace FILE.toml`: classical state-space analysis and design of one model.
//
// The file holds A, B, C (arrays of rows), optionally D, and the requested designs:
//   [place]     poles = [[re, im], ...]            (conjugates listed explicitly)
//   [lqr]       Q = ..., R = ...                   (a matrix, or a number q meaning q·I)
//   [observer]  poles = [[re, im], ...]  or  Q = ..., R = ...
//   [simulate]  x0 = [...], t_final = 10.0, sample_time = 0.01   (for --plot)
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <analysis/statespace/discretization.hpp>
#include <analysis/statespace/error.hpp>
#include <analysis/statespace/lqr.hpp>
#include <analysis/statespace/observer.hpp>
#include <analysis/statespace/placement.hpp>
#include <analysis/statespace/poles.hpp>
#include <analysis/statespace/structure.hpp>
#include <analysis/statespace/transfer_function.hpp>

#include "commands/commands.hpp"
#include "commands/json_file.hpp"

namespace delaylmi::cli {
namespace {

namespace ss = analysis::statespace;
using Complex = std::complex<double>;

// Bad model file: the CLI's own invalid-input error (exit code 2), message with file:line:col.
class ModelFileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

std::string at(const std::string& file, const toml::node& n, std::string_view key) {
  return fmt::format("{}:{}:{}: '{}'", file, n.source().begin.line, n.source().begin.column, key);
}

// A matrix as an array of rows; `square_scalar` > 0 also accepts a number q as q·I of that size.
Eigen::MatrixXd read_matrix(const std::string& file,
                            const toml::node& n,
                            std::string_view key,
                            Eigen::Index square_scalar = 0) {
  if (square_scalar > 0) {
    if (const auto q = n.value<double>()) {
      if (!std::isfinite(*q)) throw ModelFileError(at(file, n, key) + ": value is not finite");
      return *q * Eigen::MatrixXd::Identity(square_scalar, square_scalar);
    }
  }
  const toml::array* rows = n.as_array();
  if (rows == nullptr || rows->empty()) {
    throw ModelFileError(at(file, n, key) +
                         ": expected a non-empty array of rows, e.g. [[1, 0], [0, 1]]");
  }
  Eigen::MatrixXd M;
  for (std::size_t i = 0; i < rows->size(); ++i) {
    const toml::array* r = (*rows)[i].as_array();
    if (r == nullptr || r->empty()) {
      throw ModelFileError(
          fmt::format("{}: row {} is not a non-empty array of numbers", at(file, n, key), i + 1));
    }
    if (i == 0)
      M.resize(static_cast<Eigen::Index>(rows->size()), static_cast<Eigen::Index>(r->size()));
    if (static_cast<Eigen::Index>(r->size()) != M.cols()) {
      throw ModelFileError(fmt::format(
          "{}: row {} has {} entries, row 1 has {}", at(file, n, key), i + 1, r->size(), M.cols()));
    }
    for (std::size_t j = 0; j < r->size(); ++j) {
      const auto v = (*r)[j].value<double>();
      if (!v || !std::isfinite(*v)) {
        throw ModelFileError(fmt::format(
            "{}: entry ({},{}) is not a finite number", at(file, n, key), i + 1, j + 1));
      }
      M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = *v;
    }
  }
  return M;
}

std::vector<Complex> read_poles(const std::string& file,
                                const toml::node& n,
                                std::string_view key) {
  const toml::array* a = n.as_array();
  if (a == nullptr)
    throw ModelFileError(at(file, n, key) + ": expected an array of [re, im] pairs");
  std::vector<Complex> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::array* p = (*a)[i].as_array();
    const auto re = p && p->size() == 2 ? (*p)[0].value<double>() : std::nullopt;
    const auto im = p && p->size() == 2 ? (*p)[1].value<double>() : std::nullopt;
    if (!re || !im || !std::isfinite(*re) || !std::isfinite(*im)) {
      throw ModelFileError(fmt::format(
          "{}: entry {} is not a pair [re, im] of finite numbers", at(file, n, key), i + 1));
    }
    out.emplace_back(*re, *im);
  }
  return out;
}

const toml::node& require(const std::string& file,
                          const toml::table& t,
                          std::string_view table,
                          std::string_view key) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    throw ModelFileError(table.empty()
                             ? fmt::format("{}: missing key '{}'", file, key)
                             : fmt::format("{}: [{}] needs the key '{}'", file, table, key));
  }
  return *n;
}

struct Model {
  ss::StateSpace sys;
  std::optional<std::vector<Complex>> place_poles;
  std::optional<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> lqr_weights;
  std::optional<std::vector<Complex>> observer_poles;
  std::optional<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> observer_weights;
  Eigen::VectorXd x0;
  double t_final = 10;
  double sample_time = 0.01;
};

Model load_model(const std::string& file) {
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw ModelFileError(fmt::format(
        "{}:{}:{}: {}", file, e.source().begin.line, e.source().begin.column, e.description()));
  }
  Model m;
  Eigen::MatrixXd A = read_matrix(file, require(file, root, "", "A"), "A");
  Eigen::MatrixXd B = read_matrix(file, require(file, root, "", "B"), "B");
  Eigen::MatrixXd C = read_matrix(file, require(file, root, "", "C"), "C");
  Eigen::MatrixXd D;
  if (const toml::node* d = root.get("D")) D = read_matrix(file, *d, "D");
  try {
    m.sys = ss::make_state_space(std::move(A), std::move(B), std::move(C), std::move(D));
  } catch (const ss::StateSpaceError& e) {
    throw ModelFileError(fmt::format("{}: {}", file, e.what()));
  }
  const Eigen::Index n = m.sys.states(), nu = m.sys.inputs(), ny = m.sys.outputs();
  if (const toml::table* t = root["place"].as_table()) {
    m.place_poles = read_poles(file, require(file, *t, "place", "poles"), "place.poles");
  }
  if (const toml::table* t = root["lqr"].as_table()) {
    m.lqr_weights.emplace(read_matrix(file, require(file, *t, "lqr", "Q"), "lqr.Q", n),
                          read_matrix(file, require(file, *t, "lqr", "R"), "lqr.R", nu));
  }
  if (const toml::table* t = root["observer"].as_table()) {
    if (const toml::node* p = t->get("poles")) {
      m.observer_poles = read_poles(file, *p, "observer.poles");
    } else if (t->get("Q") != nullptr || t->get("R") != nullptr) {
      m.observer_weights.emplace(
          read_matrix(file, require(file, *t, "observer", "Q"), "observer.Q", n),
          read_matrix(file, require(file, *t, "observer", "R"), "observer.R", ny));
    } else {
      throw ModelFileError(fmt::format("{}: [observer] needs 'poles' or 'Q' and 'R'", file));
    }
  }
  m.x0 = Eigen::VectorXd::Zero(n);
  m.x0(0) = 1;
  if (const toml::table* t = root["simulate"].as_table()) {
    if (const toml::node* x = t->get("x0")) {
      const toml::array* a = x->as_array();
      if (a == nullptr || static_cast<Eigen::Index>(a->size()) != n) {
        throw ModelFileError(at(file, *x, "simulate.x0") +
                             fmt::format(": expected an array of {} numbers", n));
      }
      for (std::size_t i = 0; i < a->size(); ++i) {
        const auto v = (*a)[i].value<double>();
        if (!v || !std::isfinite(*v)) {
          throw ModelFileError(at(file, *x, "simulate.x0") +
                               fmt::format(": entry {} is not a finite number", i + 1));
        }
        m.x0(static_cast<Eigen::Index>(i)) = *v;
      }
    }
    for (const auto& [key, target] : {std::pair<const char*, double*>{"t_final", &m.t_final},
                                      {"sample_time", &m.sample_time}}) {
      if (const toml::node* v = t->get(key)) {
        const auto d = v->value<double>();
        if (!d || !(*d > 0) || !std::isfinite(*d))
          throw ModelFileError(at(file, *v, std::string("simulate.") + key) +
                               ": expected a finite number > 0");
        *target = *d;
      }
    }
  }
  return m;
}

nlohmann::json to_json(const Eigen::MatrixXd& M) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json r = nlohmann::json::array();
    for (Eigen::Index k = 0; k < M.cols(); ++k) r.push_back(M(i, k));
    j.push_back(r);
  }
  return j;
}
nlohmann::json to_json(const std::vector<Complex>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : v) j.push_back({p.real(), p.imag()});
  return j;
}
nlohmann::json to_json(const Eigen::VectorXd& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

std::string fmt_pole(Complex p) {
  if (p.imag() == 0) return fmt::format("{:.6g}", p.real());
  return fmt::format("{:.6g}{:+.6g}i", p.real(), p.imag());
}
std::string fmt_poles(const std::vector<Complex>& v) {
  std::string s;
  for (const auto& p : v) s += (s.empty() ? "" : ", ") + fmt_pole(p);
  return s;
}
void print_matrix(const char* name, const Eigen::MatrixXd& M) {
  fmt::print("{} =\n", name);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    fmt::print(" ");
    for (Eigen::Index k = 0; k < M.cols(); ++k) fmt::print(" {:>14.7g}", M(i, k));
    fmt::print("\n");
  }
}

// Initial-condition response x(k+1) = Φ x(k) with Φ = e^{(A − BK) T}, written as a data file
// and plotted with gnuplot (svg or png by the extension of `plot`).
void plot_response(const Model& m,
                   const Eigen::MatrixXd& Acl,
                   const std::string& title,
                   const std::string& plot) {
  const ss::Discretization d = ss::zoh(Acl, Eigen::MatrixXd::Zero(Acl.rows(), 1), m.sample_time);
  const int steps = static_cast<int>(std::ceil(m.t_final / m.sample_time));
  const ss::Trajectory t =
      ss::simulate(d.Phi, d.Gamma, m.x0, steps, [](int, const Eigen::VectorXd&) {
        return Eigen::VectorXd::Zero(1);
      });
  const std::string data = plot + ".dat";
  std::ofstream out(data);
  if (!out) throw std::runtime_error("cannot write " + data);
  for (std::size_t k = 0; k < t.states.size(); ++k) {
    out << m.sample_time * static_cast<double>(k);
    for (Eigen::Index i = 0; i < t.states[k].size(); ++i) out << ' ' << t.states[k](i);
    out << '\n';
  }
  out.close();
  const bool png = plot.size() > 4 && plot.substr(plot.size() - 4) == ".png";
  std::string script = fmt::format(
      "set terminal {} size 900,600\nset output '{}'\nset title '{}'\nset xlabel 't [s]'\nset "
      "grid\nplot ",
      png ? "pngcairo" : "svg",
      plot,
      title);
  for (Eigen::Index i = 0; i < m.x0.size(); ++i) {
    script +=
        fmt::format("{}'{}' using 1:{} with lines title 'x{}'", i ? ", " : "", data, i + 2, i + 1);
  }
  script += "\n";
  FILE* gp = popen("gnuplot", "w");
  if (gp == nullptr) throw std::runtime_error("cannot start gnuplot");
  std::fputs(script.c_str(), gp);
  if (pclose(gp) != 0)
    throw std::runtime_error("gnuplot failed writing " + plot + " (is gnuplot installed?)");
}

struct Options {
  std::string file;
  std::string json;
  std::string plot;
  bool quiet = false;
};

int run(const Options& o) {
  Model m;
  nlohmann::json j;
  std::optional<Eigen::MatrixXd> K, L;
  std::string k_from;
  try {
    m = load_model(o.file);
    const ss::StateSpace& s = m.sys;
    const auto poles = ss::eigenvalues(s.A);
    const auto info = ss::damp(s.A);
    const ss::RankReport rc = ss::numerical_rank(ss::controllability_matrix(s.A, s.B));
    const ss::RankReport ro = ss::numerical_rank(ss::observability_matrix(s.A, s.C));
    j["file"] = o.file;
    j["states"] = s.states();
    j["inputs"] = s.inputs();
    j["outputs"] = s.outputs();
    j["open_loop_poles"] = to_json(poles);
    nlohmann::json damp = nlohmann::json::array();
    for (const auto& p : info) {
      damp.push_back({{"pole", {p.pole.real(), p.pole.imag()}},
                      {"damping", p.damping},
                      {"natural_frequency", p.natural_frequency},
                      {"time_constant",
                       std::isinf(p.time_constant) ? nlohmann::json("inf")
                                                   : nlohmann::json(p.time_constant)}});
    }
    j["damp"] = damp;
    j["controllability_rank"] = rc.rank;
    j["controllability_condition"] = rc.condition_number;
    j["observability_rank"] = ro.rank;
    j["observability_condition"] = ro.condition_number;
    j["rank_tolerance"] = "max(rows, cols) * eps * sigma_max";
    nlohmann::json tfs = nlohmann::json::array();
    for (Eigen::Index in = 0; in < s.inputs(); ++in) {
      for (Eigen::Index out = 0; out < s.outputs(); ++out) {
        const ss::TransferFunction tf = ss::transfer_function(s, in, out);
        tfs.push_back({{"input", in + 1},
                       {"output", out + 1},
                       {"numerator", to_json(tf.numerator)},
                       {"denominator", to_json(tf.denominator)},
                       {"zeros", to_json(ss::transfer_zeros(tf))}});
      }
    }
    j["transfer_functions"] = tfs;
    if (!o.quiet) {
      fmt::print("delaylmi statespace {}: n = {}, m = {}, p = {}\n",
                 o.file,
                 s.states(),
                 s.inputs(),
                 s.outputs());
      fmt::print("open-loop poles (sorted by real, imaginary part):\n");
      fmt::print("  {:>26} {:>12} {:>12} {:>12}\n", "pole", "damping", "omega_n", "tau [s]");
      for (const auto& p : info) {
        fmt::print("  {:>26} {:>12.4g} {:>12.4g} {:>12.4g}\n",
                   fmt_pole(p.pole),
                   p.damping,
                   p.natural_frequency,
                   p.time_constant);
      }
      fmt::print(
          "controllability: rank {} of {}, cond {:.4g}; observability: rank {} of {}, cond "
          "{:.4g}\n",
          rc.rank,
          s.states(),
          rc.condition_number,
          ro.rank,
          s.states(),
          ro.condition_number);
      for (const auto& tf : tfs) {
        std::string num, den;
        for (const auto& c : tf["numerator"]) num += fmt::format(" {:.6g}", c.get<double>());
        for (const auto& c : tf["denominator"]) den += fmt::format(" {:.6g}", c.get<double>());
        fmt::print("G(u{} -> y{}): num [{} ] / den [{} ]\n",
                   tf["input"].get<int>(),
                   tf["output"].get<int>(),
                   num,
                   den);
      }
    }
    if (m.place_poles) {
      const ss::PlacementResult p = ss::place(s.A, s.B, *m.place_poles);
      j["place"] = {{"K", to_json(p.K)},
                    {"closed_loop_poles", to_json(p.closed_loop)},
                    {"requested_poles", to_json(p.requested)},
                    {"max_pole_error", p.max_pole_error},
                    {"method", p.method}};
      K = p.K;
      k_from = "place";
      if (!o.quiet) {
        print_matrix("place: K (u = -Kx)", p.K);
        fmt::print("  method {}, eig(A - BK): {}\n  max relative pole error {:.2e}\n",
                   p.method,
                   fmt_poles(p.closed_loop),
                   p.max_pole_error);
      }
    }
    if (m.lqr_weights) {
      const ss::LqrResult l = ss::lqr(s.A, s.B, m.lqr_weights->first, m.lqr_weights->second);
      j["lqr"] = {{"K", to_json(l.K)},
                  {"P", to_json(l.P)},
                  {"closed_loop_poles", to_json(l.closed_loop)},
                  {"riccati_residual_rel", l.riccati_residual_rel}};
      K = l.K;
      k_from = "lqr";
      if (!o.quiet) {
        print_matrix("lqr: K (u = -Kx)", l.K);
        fmt::print("  eig(A - BK): {}\n  Riccati residual (relative) {:.2e}\n",
                   fmt_poles(l.closed_loop),
                   l.riccati_residual_rel);
      }
    }
    if (m.observer_poles || m.observer_weights) {
      const ss::ObserverResult ob =
          m.observer_poles
              ? ss::place_observer(s.A, s.C, *m.observer_poles)
              : ss::lq_observer(s.A, s.C, m.observer_weights->first, m.observer_weights->second);
      j["observer"] = {
          {"L", to_json(ob.L)},
          {"error_poles", to_json(ob.error_poles)},
          {"method", m.observer_poles ? "place(A', C', poles)'" : "lqr(A', C', Q, R)'"}};
      L = ob.L;
      if (!o.quiet) {
        print_matrix("observer: L (error dynamics A - LC)", ob.L);
        fmt::print("  eig(A - LC): {}\n", fmt_poles(ob.error_poles));
      }
    }
    if (K && L) {
      const Eigen::MatrixXd M = ss::observer_closed_loop(s.A, s.B, s.C, *K, *L);
      j["observer_closed_loop"] = {{"controller", k_from}, {"poles", to_json(ss::eigenvalues(M))}};
      if (!o.quiet)
        fmt::print("controller ({}) + observer, 2n closed loop: {}\n",
                   k_from,
                   fmt_poles(ss::eigenvalues(M)));
    }
    if (!o.plot.empty()) {
      const Eigen::MatrixXd Acl = K ? Eigen::MatrixXd(s.A - s.B * *K) : s.A;
      plot_response(m,
                    Acl,
                    K ? "initial-condition response, u = -Kx (" + k_from + ")"
                      : "open-loop initial-condition response",
                    o.plot);
      if (!o.quiet) fmt::print("plot written to {} (data {}.dat)\n", o.plot, o.plot);
    }
  } catch (const std::invalid_argument& e) {  // ModelFileError and StateSpaceError
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitInvalidInput;
  } catch (const std::runtime_error& e) {  // the plot could not be written
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitFailure;
  }
  write_json(o.json, j);
  return kExitOk;
}

}  // namespace

void register_statespace(CLI::App& app) {
  auto* cmd = app.add_subcommand("statespace",
                                 "State-space analysis and design of a TOML model (A, B, C, [D]; "
                                 "[place], [lqr], [observer], [simulate])");
  auto opts = std::make_shared<Options>();
  cmd->add_option("file", opts->file, "Model file (.toml)")->required();
  add_json_option(cmd, opts->json, "the results");
  cmd->add_option(
      "--plot", opts->plot, "Plot the initial-condition response to this .svg or .png (gnuplot)");
  cmd->add_flag("--quiet", opts->quiet, "Print nothing but errors (and --json -)");
  cmd->callback([opts] {
    const int code = run(*opts);
    if (code != kExitOk) throw CLI::RuntimeError(code);
  });
}

}  // namespace delaylmi::cli
