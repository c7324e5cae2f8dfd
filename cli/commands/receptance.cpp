// `delaylmi receptance FILE`: receptance-based robust partial pole placement with time delay.
// Loads the problem, assigns the poles (k0, V), runs the optimiser(s), and prints k0, k, the
// assigned-pole residuals, Ms, crossings, the rightmost roots and the optimiser comparison.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "analysis/receptance/assignment.hpp"
#include "analysis/receptance/invalid_input.hpp"
#include "analysis/receptance/loop_gain.hpp"
#include "analysis/receptance/robust_design.hpp"
#include "analysis/receptance/spectrum.hpp"
#include "commands/commands.hpp"
#include "commands/gain_report.hpp"
#include "commands/json_file.hpp"
#include "commands/run_command.hpp"
#include "commands/plot.hpp"
#include "problems/flexarm/receptance_problem.hpp"

namespace delaylmi::cli {
namespace {

namespace rc = analysis::receptance;
using cd = std::complex<double>;
using nlohmann::json;

// gnuplot (a well-kept plotting program) writes SVG into `dir`: Nyquist curves with the Ms
// circle, and the root map of k0 vs the designed k. The data are temporary unless `plot_data`.
std::string write_plots(const std::filesystem::path& dir,
                        const rc::Receptance& rec,
                        const rc::Delays& delays,
                        const std::vector<GainReport>& gains,
                        std::optional<double> target_ms,
                        const std::string& plot_data) {
  std::filesystem::create_directories(dir);
  std::vector<PlotData> data;
  for (std::size_t i = 0; i < gains.size(); ++i) {
    data.push_back({fmt::format("nyquist_{}.dat", i), [&, i](std::ostream& nyq) {
                      for (double w = 0; w <= 300; w += 0.02) {
                        const cd L = rc::loop_gain(rec, delays, gains[i].k, w);
                        nyq << L.real() << ' ' << L.imag() << '\n';
                      }
                    }});
    data.push_back({fmt::format("roots_{}.dat", i), [&, i](std::ostream& roots) {
                      if (!gains[i].spectrum) return;
                      for (const auto& r : gains[i].spectrum->roots)
                        roots << r.s.real() << ' ' << r.s.imag() << '\n';
                    }});
  }
  const auto script = [&](const std::filesystem::path& d) {
    std::string gp = "set terminal svg noenhanced size 800,700 dynamic\nset grid\nset size ratio -1\n";
    gp += fmt::format("set output {}\n", gnuplot_path(dir / "nyquist.svg"));
    gp += fmt::format(
        "set title 'Nyquist curves of L(jw){}'\nset xrange [-2.5:1.5]\nset yrange [-2:2]\n",
        target_ms ? fmt::format(" and the Ms = {} circle", *target_ms) : std::string());
    gp += "set parametric\nset trange [0:2*pi]\nplot ";
    gp += target_ms ? fmt::format("-1 + cos(t)/{0}, sin(t)/{0} title 'Ms circle' lw 2 lc rgb 'red'",
                                  *target_ms)
                    : std::string("-1 + 0*t, 0*t title '-1' with points pt 2");
    for (std::size_t i = 0; i < gains.size(); ++i) {
      gp += fmt::format(", {} using 1:2 with lines title '{}'",
                        gnuplot_path(d / fmt::format("nyquist_{}.dat", i)),
                        gains[i].label);
    }
    gp += "\nunset parametric\nset size noratio\nset autoscale\n";
    gp += fmt::format(
        "set output {}\nset title 'Closed-loop roots (Re s > sigma)'\nset xlabel 'Re s'\nset "
        "ylabel 'Im s'\nplot ",
        gnuplot_path(dir / "roots.svg"));
    for (std::size_t i = 0; i < gains.size(); ++i) {
      gp += fmt::format("{}{} using 1:2 with points pt {} ps 1.5 title '{}'",
                        i ? ", " : "",
                        gnuplot_path(d / fmt::format("roots_{}.dat", i)),
                        6 + static_cast<int>(i),
                        gains[i].label);
    }
    return gp + "\n";
  };
  const PlotResult r = run_gnuplot(data, script, plot_data);
  const std::string kept = r.data_dir.empty()
                               ? std::string()
                               : fmt::format(" (data and plot.gp in {})", r.data_dir.string());
  if (r.outcome != PlotOutcome::kWritten)
    return fmt::format("plots skipped: {}{}", r.message, kept);
  return fmt::format("plots written: {}, {}{}",
                     (dir / "nyquist.svg").string(),
                     (dir / "roots.svg").string(),
                     kept);
}

int run(const std::string& file,
        const std::string& json_path,
        const std::string& plot_dir,
        const std::string& plot_data,
        const std::string& optimizer_override,
        std::optional<std::uint64_t> seed,
        bool no_compare,
        json& result) {
  auto p = problems::flexarm::load_receptance_problem(file);
  if (!optimizer_override.empty()) {
    const auto k = rc::parse_optimizer(optimizer_override);
    if (!k)
      throw rc::InvalidInput(
          fmt::format("--optimizer {}: expected ga, ipopt or nlopt", optimizer_override));
    p.optimizer = *k;
  }
  if (seed) p.design.seed = *seed;
  if (no_compare) p.compare = false;
  const rc::Receptance rec = p.plant ? rc::Receptance(*p.plant) : rc::Receptance(*p.measured);
  const rc::Assignment a = rc::assign(rec, p.delays, p.poles);
  if (a.V.cols() > 0 && !p.ms_given) {
    throw rc::InvalidInput(fmt::format(
        "{}: design.Ms: missing: {} assigned poles leave {} free gain parameters, and the robust "
        "design that chooses them needs the Ms target (e.g. Ms = 1.75)",
        file,
        a.system.poles.size(),
        a.V.cols()));
  }
  const rc::LoopGainGrid report(rec, p.delays, p.report_grid);
  const bool print = json_path != "-";
  const std::optional<double> target = ms_target(p);

  if (print) {
    fmt::print("problem: {}\n", p.name);
    fmt::print("plant: {}, N = {}; tau_f = {} s, tau_g = {} s\n",
               p.model.empty() ? (p.plant ? "matrices" : "measured receptances") : p.model,
               rec.dofs(),
               p.delays.tau_f,
               p.delays.tau_g);
    if (p.plant) {
      fmt::print("open-loop poles: ");
      const auto ol = rc::open_loop_poles(*p.plant);
      for (std::size_t i = 0; i < ol.size(); ++i) fmt::print("{}{}", i ? ", " : "", show(ol[i]));
      fmt::print("\n");
    }
    fmt::print("targets ({} poles): ", a.system.poles.size());
    for (std::size_t i = 0; i < a.system.poles.size(); ++i)
      fmt::print("{}{}", i ? ", " : "", show(a.system.poles[i]));
    fmt::print("; Ms target {}; objective {}\n",
               target ? fmt::format("{}", *target) : std::string("none"),
               rc::to_string(p.design.objective));
    fmt::print("G: {}x{}, rank {}, ||G k0 - y|| = {:.2e}; free parameters kr: {}\n\n",
               a.system.G.rows(),
               a.system.G.cols(),
               a.rank,
               a.residual,
               a.V.cols());
  }
  std::vector<GainReport> gains{analyse("k0", a.k0, rec, p.delays, a, report, p)};
  if (print) print_gain(gains[0], target);

  json out{{"name", p.name}, {"k0", to_json(a.k0)}, {"V", json::array()}};
  for (Eigen::Index j = 0; j < a.V.cols(); ++j) out["V"].push_back(to_json(a.V.col(j)));
  out["k0_analysis"] = gain_json(gains[0]);
  out["targets"] = json::array();
  for (const cd s : a.system.poles) out["targets"].push_back({s.real(), s.imag()});

  int exit_code = kExitOk;
  if (a.V.cols() == 0) {
    if (print) fmt::print("\nNp = 2N: k = k0 is fully determined; no robust design.\n");
    out["k"] = out["k0"];
    out["Ms"] = gains[0].robustness.ms;
    out["stable"] = gains[0].stable();
    out["roots"] = out["k0_analysis"]["roots"];
  } else {
    std::vector<rc::OptimizerKind> kinds{p.optimizer};
    if (p.compare) {
      for (const auto k : {rc::OptimizerKind::kGeneticAlgorithm,
                           rc::OptimizerKind::kIpopt,
                           rc::OptimizerKind::kNlopt}) {
        if (k != p.optimizer) kinds.push_back(k);
      }
    }
    json comparison = json::array();
    std::optional<GainReport> chosen;
    std::vector<std::string> rows;
    for (const auto kind : kinds) {
      const auto t0 = std::chrono::steady_clock::now();
      const rc::Design d = rc::design_robust_gain(rec, p.delays, a, kind, p.design, p.report_grid);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      GainReport g =
          analyse(fmt::format("k ({})", rc::to_string(kind)), d.k, rec, p.delays, a, report, p);
      const std::string rightmost =
          g.spectrum && !g.spectrum->roots.empty() ? show(g.spectrum->roots[0].s) : "-";
      comparison.push_back(
          {{"optimizer", rc::to_string(kind)},
           {"Ms", g.robustness.ms},
           {"target_met", d.target_met},
           {"stable", g.stable()},
           {"rightmost_root",
            g.spectrum && !g.spectrum->roots.empty()
                ? json({g.spectrum->roots[0].s.real(), g.spectrum->roots[0].s.imag()})
                : json(nullptr)},
           {"evaluations", d.outcome.evaluations},
           {"iterations", d.outcome.iterations},
           {"seconds", seconds},
           {"k", to_json(d.k)},
           {"message", d.outcome.message}});
      rows.push_back(
          fmt::format("  {:<6} {:>9.5f}  {:<10} {:<8} {:>22}  {:>8}  {:>6}  {:>8.2f}  {}",
                      rc::to_string(kind),
                      g.robustness.ms,
                      d.target_met ? "yes" : "NO",
                      g.stable() ? "yes" : "NO",
                      rightmost,
                      d.outcome.evaluations,
                      d.outcome.iterations,
                      seconds,
                      d.outcome.message));
      if (!chosen) {
        chosen = g;
        if (!d.target_met || !g.stable()) exit_code = kExitFailure;
      }
      gains.push_back(std::move(g));
    }
    if (print) {
      fmt::print("\n");
      print_gain(*chosen, target);
      fmt::print(
          "\noptimiser comparison (seed {}):\n  {:<6} {:>9}  {:<10} {:<8} {:>22}  {:>8}  {:>6}  "
          "{:>8}  {}\n",
          p.design.seed,
          "name",
          "Ms",
          "target met",
          "stable",
          "rightmost root",
          "evals",
          "iters",
          "time [s]",
          "message");
      for (const auto& r : rows) fmt::print("{}\n", r);
    }
    out["optimizer"] = rc::to_string(p.optimizer);
    out["k"] = to_json(chosen->k);
    out["Ms"] = chosen->robustness.ms;
    out["stable"] = chosen->stable();
    out["target_met"] = comparison[0]["target_met"];
    out["design"] = gain_json(*chosen);
    out["roots"] = out["design"]["roots"];
    out["comparison"] = comparison;
  }
  json checks = json::array();
  for (std::size_t i = 0; i < p.check_gains.size(); ++i) {
    const Eigen::VectorXd k = Eigen::Map<const Eigen::VectorXd>(
        p.check_gains[i].data(), static_cast<Eigen::Index>(p.check_gains[i].size()));
    GainReport g = analyse(fmt::format("check {}", i + 1), k, rec, p.delays, a, report, p);
    if (print) {
      fmt::print("\n");
      print_gain(g, target);
    }
    checks.push_back(gain_json(g));
    gains.push_back(std::move(g));
  }
  out["checks"] = checks;
  if (!plot_dir.empty()) {
    const std::string note = write_plots(plot_dir, rec, p.delays, gains, target, plot_data);
    if (print) fmt::print("\n{}\n", note);
    out["plots"] = note;
  }
  result = std::move(out);
  return exit_code;
}

}  // namespace

void register_receptance(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "receptance",
      "Receptance-based robust partial pole placement with time delay (GA, Ipopt, NLopt) and the "
      "spectrum of the delayed closed loop");
  struct Options {
    std::string file, json, plots, plot_data, optimizer;
    std::optional<std::uint64_t> seed;
    bool no_compare = false;
  };
  auto opts = std::make_shared<Options>();
  cmd->add_option("FILE", opts->file, "TOML problem file (see README: delaylmi receptance)")
      ->required();
  add_json_option(cmd, opts->json, "the results");
  cmd->add_option(
      "--plots", opts->plots, "Write Nyquist and root-map SVGs (gnuplot) into this directory");
  add_plot_data_option(cmd, opts->plot_data)->needs(cmd->get_option("--plots"));
  cmd->add_option("--optimizer", opts->optimizer, "Override design.optimizer: ga, ipopt or nlopt");
  cmd->add_option("--seed", opts->seed, "Override design.seed");
  cmd->add_flag("--no-compare", opts->no_compare, "Run only the chosen optimiser");
  cmd->callback([opts] {
    run_command("receptance " + opts->file, opts->json, [&](json& result) {
      return run(opts->file,
                 opts->json,
                 opts->plots,
                 opts->plot_data,
                 opts->optimizer,
                 opts->seed,
                 opts->no_compare,
                 result);
    });
  });
}

}  // namespace delaylmi::cli
