// Reading and checking the model file of `delaylmi statespace` (see statespace.hpp).
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <string_view>
#include <system_error>

#include <fmt/core.h>
#include <toml++/toml.h>

#include <analysis/statespace/error.hpp>

#include "commands/statespace.hpp"

namespace delaylmi::cli::statespace_file {
namespace {

namespace ss = analysis::statespace;
using Complex = std::complex<double>;

std::string at(const std::string& file, const toml::node& n, std::string_view key) {
  return fmt::format("{}:{}:{}: '{}'", file, n.source().begin.line, n.source().begin.column, key);
}

// Entries beyond this are no physical model: a product of two of them overflows (1e154² is
// above the largest double, 1.8e308), so every analysis would end in inf or NaN.
constexpr double kMaxEntry = 1e150;

// A finite number of moderate magnitude, or an error naming the entry.
double entry(const std::string& where, std::optional<double> v, const std::string& which) {
  if (!v || !std::isfinite(*v))
    throw ModelFileError(where + ": " + which + " is not a finite number");
  if (!(std::abs(*v) <= kMaxEntry)) {
    throw ModelFileError(fmt::format(
        "{}: {} = {:g} is too large in magnitude (at most {:g}: products of such entries "
        "overflow double precision); rescale the units of the model",
        where,
        which,
        *v,
        kMaxEntry));
  }
  return *v;
}

// The keys of a table (or the top level) that the format allows; any other is an error.
void reject_unknown(const std::string& file,
                    const toml::table& t,
                    std::string_view table,
                    std::initializer_list<std::string_view> known) {
  for (const auto& [k, v] : t) {
    bool ok = false;
    for (const auto name : known) ok = ok || k.str() == name;
    if (ok) continue;
    std::string list;
    for (const auto name : known) list += (list.empty() ? "" : ", ") + std::string(name);
    throw ModelFileError(table.empty()
                             ? fmt::format("{}:{}:{}: unknown key or table '{}' (expected {})",
                                           file,
                                           v.source().begin.line,
                                           v.source().begin.column,
                                           k.str(),
                                           list)
                             : fmt::format("{}:{}:{}: unknown key '{}' in [{}] (expected {})",
                                           file,
                                           v.source().begin.line,
                                           v.source().begin.column,
                                           k.str(),
                                           table,
                                           list));
  }
}

// [name] as a table (nullptr if absent); an error if the key is not a table.
const toml::table* table_of(const std::string& file,
                            const toml::table& root,
                            std::string_view name) {
  const toml::node* n = root.get(name);
  if (n == nullptr) return nullptr;
  if (const toml::table* t = n->as_table()) return t;
  throw ModelFileError(at(file, *n, name) + fmt::format(": expected a table [{}]", name));
}

// A matrix as an array of rows; `square_scalar` > 0 also accepts a number q as q·I of that size.
Eigen::MatrixXd read_matrix(const std::string& file,
                            const toml::node& n,
                            std::string_view key,
                            Eigen::Index square_scalar = 0) {
  if (square_scalar > 0) {
    if (const auto q = n.value<double>()) {
      return entry(at(file, n, key), q, "the value") *
             Eigen::MatrixXd::Identity(square_scalar, square_scalar);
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
      M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = entry(
          at(file, n, key), (*r)[j].value<double>(), fmt::format("entry ({},{})", i + 1, j + 1));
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
    if (p == nullptr || p->size() != 2) {
      throw ModelFileError(fmt::format(
          "{}: entry {} is not a pair [re, im] of finite numbers", at(file, n, key), i + 1));
    }
    const double re =
        entry(at(file, n, key), (*p)[0].value<double>(), fmt::format("entry {} re", i + 1));
    const double im =
        entry(at(file, n, key), (*p)[1].value<double>(), fmt::format("entry {} im", i + 1));
    out.emplace_back(re, im);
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

// At most this many numbers (samples × (states + 1)) go into the plot of [simulate]: ≈ 150 MB
// of text, and far more than a picture shows.
constexpr double kMaxPlotValues = 1e7;

void check_simulation_size(const std::string& file, const Model& m) {
  const double n = static_cast<double>(m.sys.states());
  const double samples = sample_count(m.t_final, m.sample_time);
  if (samples * (n + 1) <= kMaxPlotValues) return;
  const double max_samples = std::floor(kMaxPlotValues / (n + 1));
  throw ModelFileError(fmt::format(
      "{}: [simulate] t_final = {:g} s at sample_time = {:g} s gives {:.4g} samples of {} "
      "states ({:.3g} numbers to plot); at most {:g} numbers ({:g} samples) are allowed: use "
      "sample_time >= {:.3g} s or t_final <= {:.4g} s",
      file,
      m.t_final,
      m.sample_time,
      samples,
      m.sys.states(),
      samples * (n + 1),
      kMaxPlotValues,
      max_samples,
      m.t_final / (max_samples - 1),
      m.sample_time * (max_samples - 1)));
}

}  // namespace

double sample_count(double t_final, double sample_time) {
  return std::ceil(t_final / sample_time) + 1;
}

Model load_model(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw ModelFileError(fmt::format("{}: is a directory (expected a TOML model file)", file));
  }
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw ModelFileError(fmt::format(
        "{}:{}:{}: {}", file, e.source().begin.line, e.source().begin.column, e.description()));
  }
  reject_unknown(file, root, "", {"A", "B", "C", "D", "place", "lqr", "observer", "simulate"});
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
  if (const toml::table* t = table_of(file, root, "place")) {
    reject_unknown(file, *t, "place", {"poles"});
    m.place_poles = read_poles(file, require(file, *t, "place", "poles"), "place.poles");
  }
  if (const toml::table* t = table_of(file, root, "lqr")) {
    reject_unknown(file, *t, "lqr", {"Q", "R"});
    m.lqr_weights.emplace(read_matrix(file, require(file, *t, "lqr", "Q"), "lqr.Q", n),
                          read_matrix(file, require(file, *t, "lqr", "R"), "lqr.R", nu));
  }
  if (const toml::table* t = table_of(file, root, "observer")) {
    reject_unknown(file, *t, "observer", {"poles", "Q", "R"});
    if (const toml::node* p = t->get("poles")) {
      if (t->get("Q") != nullptr || t->get("R") != nullptr)
        throw ModelFileError(
            fmt::format("{}: [observer] give either 'poles' or 'Q' and 'R'", file));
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
  if (const toml::table* t = table_of(file, root, "simulate")) {
    reject_unknown(file, *t, "simulate", {"x0", "t_final", "sample_time"});
    if (const toml::node* x = t->get("x0")) {
      const toml::array* a = x->as_array();
      if (a == nullptr || static_cast<Eigen::Index>(a->size()) != n) {
        throw ModelFileError(at(file, *x, "simulate.x0") +
                             fmt::format(": expected an array of {} numbers", n));
      }
      for (std::size_t i = 0; i < a->size(); ++i) {
        m.x0(static_cast<Eigen::Index>(i)) = entry(
            at(file, *x, "simulate.x0"), (*a)[i].value<double>(), fmt::format("entry {}", i + 1));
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
  check_simulation_size(file, m);
  return m;
}

}  // namespace delaylmi::cli::statespace_file
