// `delaylmi statespace FILE.toml`: classical state-space analysis and design of one model.
//
// The file holds A, B, C (arrays of rows), optionally D, and the requested designs:
//   [place]     poles = [[re, im], ...]            (conjugates listed explicitly)
//   [lqr]       Q = ..., R = ...                   (a matrix, or a number q meaning q·I)
//   [observer]  poles = [[re, im], ...]  or  Q = ..., R = ...
//   [simulate]  x0 = [...], t_final = 10.0, sample_time = 0.01   (for --plot)
// Unknown keys and tables are errors (a misspelt [observer] would silently skip the design).
#include "commands/statespace.hpp"

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <memory>
#include <new>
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
#include "commands/run_command.hpp"
#include "commands/plot.hpp"

namespace delaylmi::cli {
namespace {

namespace ss = analysis::statespace;
using Complex = std::complex<double>;
using statespace_file::load_model;
using statespace_file::Model;
using statespace_file::ModelFileError;
using statespace_file::sample_count;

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

nlohmann::json number_or_inf(double v) {
  return std::isinf(v) ? nlohmann::json("inf") : nlohmann::json(v);
}

// The sensitivity of computed poles, for JSON: condition numbers and error bounds, in order.
void add_conditions(nlohmann::json& j,
                    const std::string& prefix,
                    const std::vector<ss::Eigenvalue>& e) {
  nlohmann::json cond = nlohmann::json::array(), bound = nlohmann::json::array();
  bool ill = false;
  for (const auto& x : e) {
    cond.push_back(number_or_inf(x.condition));
    bound.push_back(number_or_inf(x.error_bound));
    ill = ill || !(x.condition <= ss::kIllConditioned);
  }
  j[prefix + "_condition"] = cond;
  j[prefix + "_error_bound"] = bound;
  j[prefix + "_ill_conditioned"] = ill;
}

// A warning and (unless the caller's table shows the condition numbers) a table of the poles
// whose condition number exceeds kIllConditioned; nothing if none does.
void print_ill_conditioned(const std::vector<ss::Eigenvalue>& e, bool table = true) {
  std::size_t count = 0;
  for (const auto& x : e) count += x.condition <= ss::kIllConditioned ? 0 : 1;
  if (count == 0) return;
  fmt::print(
      "  WARNING: {} of {} poles are ill-conditioned (condition number > {:g}): rounding errors "
      "of the size of the data's last digit may move them by up to the error bound "
      "eps * |M| * condition{}\n",
      count,
      e.size(),
      ss::kIllConditioned,
      table ? "" : " (see the JSON)");
  if (!table) return;
  fmt::print("  {:>26} {:>12} {:>12}\n", "pole", "condition", "error bound");
  for (const auto& x : e) {
    if (x.condition <= ss::kIllConditioned) continue;
    fmt::print("  {:>26} {:>12.3g} {:>12.3g}\n", fmt_pole(x.value), x.condition, x.error_bound);
  }
}

// Initial-condition response x(k+1) = Φ x(k) with Φ = e^{(A − BK) T}, written sample by sample
// into the plot's data file and plotted with gnuplot (svg or png by the extension of `plot`).
PlotResult plot_response(const Model& m,
                         const Eigen::MatrixXd& Acl,
                         const std::string& title,
                         const std::string& plot,
                         const std::string& plot_data) {
  const ss::Discretization d = ss::zoh(Acl, Eigen::MatrixXd::Zero(Acl.rows(), 1), m.sample_time);
  const auto samples = static_cast<long>(sample_count(m.t_final, m.sample_time));
  const PlotData data{"response.dat", [&](std::ostream& out) {
                        Eigen::VectorXd x = m.x0, next(x.size());
                        for (long k = 0; k < samples; ++k) {
                          out << m.sample_time * static_cast<double>(k);
                          for (Eigen::Index i = 0; i < x.size(); ++i) out << ' ' << x(i);
                          out << '\n';
                          next.noalias() = d.Phi * x;
                          x.swap(next);
                        }
                      }};
  const PlotTerminal term = plot_terminal(plot);
  return run_gnuplot(
      {data},
      [&](const std::filesystem::path& dir) {
        std::string script = fmt::format(
            "set terminal {} noenhanced size 900,600\nset output {}\nset title '{}'\nset xlabel 't [s]'\n"
            "set grid\nplot ",
            term.terminal,
            gnuplot_path(term.output),
            title);
        for (Eigen::Index i = 0; i < m.x0.size(); ++i) {
          script += fmt::format("{}{} using 1:{} with lines title 'x{}'",
                                i ? ", " : "",
                                gnuplot_path(dir / data.name),
                                i + 2,
                                i + 1);
        }
        return script + "\n";
      },
      plot_data);
}

struct Options {
  std::string file;
  std::string json;
  std::string plot;
  std::string plot_data;
  bool quiet = false;
};

void print_open_loop(const Options& o,
                     const ss::StateSpace& s,
                     const std::vector<ss::Eigenvalue>& poles,
                     const ss::RankReport& rc,
                     const ss::RankReport& ro,
                     const nlohmann::json& tfs) {
  fmt::print("delaylmi statespace {}: n = {}, m = {}, p = {}\n",
             o.file,
             s.states(),
             s.inputs(),
             s.outputs());
  fmt::print("open-loop poles (sorted by real, imaginary part):\n");
  fmt::print("  {:>26} {:>12} {:>12} {:>12} {:>12}\n",
             "pole",
             "damping",
             "omega_n",
             "tau [s]",
             "condition");
  for (const auto& e : poles) {
    const ss::PoleInfo p = ss::pole_info(e.value);
    fmt::print("  {:>26} {:>12.4g} {:>12.4g} {:>12.4g} {:>12.3g}\n",
               fmt_pole(p.pole),
               p.damping,
               p.natural_frequency,
               p.time_constant,
               e.condition);
  }
  print_ill_conditioned(poles, /*table=*/false);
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

// Everything but loading; `stage` names the part being computed, for error messages.
void analyse(const Options& o, const Model& m, nlohmann::json& j, std::string& stage) {
  std::optional<Eigen::MatrixXd> K, L;
  std::string k_from;
  const ss::StateSpace& s = m.sys;
  stage = "open-loop poles";
  const auto poles = ss::eigenvalues_with_condition(s.A);
  stage = "controllability and observability";
  const ss::RankReport rc = ss::numerical_rank(ss::controllability_matrix(s.A, s.B));
  const ss::RankReport ro = ss::numerical_rank(ss::observability_matrix(s.A, s.C));
  j["file"] = o.file;
  j["states"] = s.states();
  j["inputs"] = s.inputs();
  j["outputs"] = s.outputs();
  j["open_loop_poles"] = to_json(ss::values(poles));
  add_conditions(j, "open_loop_pole", poles);
  nlohmann::json damp = nlohmann::json::array();
  for (const auto& e : poles) {
    const ss::PoleInfo p = ss::pole_info(e.value);
    damp.push_back({{"pole", {p.pole.real(), p.pole.imag()}},
                    {"damping", p.damping},
                    {"natural_frequency", p.natural_frequency},
                    {"time_constant", number_or_inf(p.time_constant)},
                    {"condition", number_or_inf(e.condition)}});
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
      stage = "transfer functions";
      const ss::TransferFunction tf = ss::transfer_function(s, in, out);
      tfs.push_back({{"input", in + 1},
                     {"output", out + 1},
                     {"numerator", to_json(tf.numerator)},
                     {"denominator", to_json(tf.denominator)},
                     {"zeros", to_json(ss::transfer_zeros(tf))}});
    }
  }
  j["transfer_functions"] = tfs;
  if (!o.quiet) print_open_loop(o, s, poles, rc, ro, tfs);
  if (m.place_poles) {
    stage = "[place]";
    const ss::PlacementResult p = ss::place(s.A, s.B, *m.place_poles);
    j["place"] = {{"K", to_json(p.K)},
                  {"closed_loop_poles", to_json(p.closed_loop)},
                  {"requested_poles", to_json(p.requested)},
                  {"max_pole_error", p.max_pole_error},
                  {"method", p.method}};
    add_conditions(j["place"], "closed_loop", p.closed_loop_detail);
    K = p.K;
    k_from = "place";
    if (!o.quiet) {
      print_matrix("place: K (u = -Kx)", p.K);
      fmt::print("  method {}, eig(A - BK): {}\n  max relative pole error {:.2e}\n",
                 p.method,
                 fmt_poles(p.closed_loop),
                 p.max_pole_error);
      print_ill_conditioned(p.closed_loop_detail);
    }
  }
  if (m.lqr_weights) {
    stage = "[lqr]";
    const ss::LqrResult l = ss::lqr(s.A, s.B, m.lqr_weights->first, m.lqr_weights->second);
    j["lqr"] = {{"K", to_json(l.K)},
                {"P", to_json(l.P)},
                {"closed_loop_poles", to_json(l.closed_loop)},
                {"riccati_residual_rel", l.riccati_residual_rel}};
    add_conditions(j["lqr"], "closed_loop", l.closed_loop_detail);
    K = l.K;
    k_from = "lqr";
    if (!o.quiet) {
      print_matrix("lqr: K (u = -Kx)", l.K);
      fmt::print("  eig(A - BK): {}\n  Riccati residual (relative) {:.2e}\n",
                 fmt_poles(l.closed_loop),
                 l.riccati_residual_rel);
      print_ill_conditioned(l.closed_loop_detail);
    }
  }
  if (m.observer_poles || m.observer_weights) {
    stage = "[observer]";
    const ss::ObserverResult ob =
        m.observer_poles
            ? ss::place_observer(s.A, s.C, *m.observer_poles)
            : ss::lq_observer(s.A, s.C, m.observer_weights->first, m.observer_weights->second);
    j["observer"] = {{"L", to_json(ob.L)},
                     {"error_poles", to_json(ob.error_poles)},
                     {"method", m.observer_poles ? "place(A', C', poles)'" : "lqr(A', C', Q, R)'"}};
    add_conditions(j["observer"], "error_pole", ob.error_pole_detail);
    L = ob.L;
    if (!o.quiet) {
      print_matrix("observer: L (error dynamics A - LC)", ob.L);
      fmt::print("  eig(A - LC): {}\n", fmt_poles(ob.error_poles));
      print_ill_conditioned(ob.error_pole_detail);
    }
  }
  if (K && L) {
    stage = "controller + observer";
    const auto cl = ss::eigenvalues_with_condition(ss::observer_closed_loop(s.A, s.B, s.C, *K, *L));
    j["observer_closed_loop"] = {{"controller", k_from}, {"poles", to_json(ss::values(cl))}};
    add_conditions(j["observer_closed_loop"], "pole", cl);
    if (!o.quiet) {
      fmt::print(
          "controller ({}) + observer, 2n closed loop: {}\n", k_from, fmt_poles(ss::values(cl)));
      print_ill_conditioned(cl);
    }
  }
  if (!o.plot.empty()) {
    stage = "--plot";
    const Eigen::MatrixXd Acl = K ? Eigen::MatrixXd(s.A - s.B * *K) : s.A;
    const PlotResult r = plot_response(m,
                                       Acl,
                                       K ? "initial-condition response, u = -Kx (" + k_from + ")"
                                         : "open-loop initial-condition response",
                                       o.plot,
                                       o.plot_data);
    if (r.outcome != PlotOutcome::kWritten) {
      throw std::runtime_error(fmt::format("--plot {}: {}", o.plot, r.message));
    }
    j["plot"] = o.plot;
    if (!r.data_dir.empty()) j["plot_data"] = r.data_dir.string();
    if (!o.quiet) {
      fmt::print("plot written to {}{}\n",
                 o.plot,
                 r.data_dir.empty()
                     ? std::string()
                     : fmt::format(" (data and plot.gp in {})", r.data_dir.string()));
    }
  }
}

int run(const Options& o, nlohmann::json& out) {
  nlohmann::json j;
  std::string stage = "reading the model";
  try {
    const Model m = load_model(o.file);
    analyse(o, m, j, stage);
  } catch (const ModelFileError& e) {  // names the file (and key) itself
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitInvalidInput;
  } catch (const std::invalid_argument& e) {  // StateSpaceError of an analysis
    fmt::print(stderr, "error: {}: {}: {}\n", o.file, stage, e.what());
    return kExitInvalidInput;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "error: {}: {}: out of memory\n", o.file, stage);
    return kExitFailure;
  } catch (const std::runtime_error& e) {  // the plot could not be written
    fmt::print(stderr, "error: {}: {}: {}\n", o.file, stage, e.what());
    return kExitFailure;
  }
  out = std::move(j);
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
  add_plot_data_option(cmd, opts->plot_data)->needs(cmd->get_option("--plot"));
  cmd->add_flag("--quiet", opts->quiet, "Print nothing but errors (and --json -)");
  cmd->callback([opts] {
    run_command("statespace " + opts->file, opts->json,
                [&](nlohmann::json& out) { return run(*opts, out); });
  });
}

}  // namespace delaylmi::cli
