// `delaylmi teleop simulate [FILE]`: the nonlinear closed-loop simulation of the bilateral
// teleoperator (docs/teleoperation.md §5). Without FILE it runs the built-in paper case
// (problems/teleoperation/data/paper.toml). The `teleop` group itself lives in teleop.cpp.
#include <chrono>
#include <fstream>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <problems/teleoperation/simulation.hpp>
#include <problems/teleoperation/teleoperation_problem.hpp>

#include "commands/commands.hpp"
#include "commands/json_file.hpp"
#include "commands/run_command.hpp"
#include "commands/plot.hpp"

namespace delaylmi::cli {
namespace {

namespace tp = problems::teleoperation;

struct SimulateOptions {
  std::string file;
  std::optional<double> duration;
  std::string csv;
  std::string plot;
  std::string plot_data;
  std::string json;
  bool quiet = false;
};

// The times at which docs/teleoperation.md §5 lists ‖qm − qs‖, and more for longer runs.
const std::vector<double> kReportTimes = {0, 5, 10, 15, 20, 25, 30, 35, 40, 50, 65, 80};

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

int run_simulate(const SimulateOptions& o, nlohmann::json& result) {
  tp::TeleoperationProblem p;
  try {
    p = o.file.empty() ? tp::paper_teleoperation() : tp::load_teleoperation(o.file);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitInvalidInput;
  }
  if (o.duration) {
    p.simulation.duration_seconds = *o.duration;
    try {
      p.simulation.validate(p.dof());
    } catch (const std::invalid_argument& e) {
      fmt::print(stderr, "error: --duration {:g}: {}\n", *o.duration, e.what());
      return kExitInvalidInput;
    }
  }
  const tp::SimulationSettings& s = p.simulation;
  nlohmann::json j;
  try {
    const auto start = std::chrono::steady_clock::now();
    const tp::SimulationResult r = tp::simulate(p);
    const double runtime =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const tp::TimeSeries& ts = r.series;

    j["file"] = o.file.empty() ? p.origin : o.file;
    j["dof"] = p.dof();
    j["duration_seconds"] = s.duration_seconds;
    j["step_seconds"] = s.step_seconds;
    j["steps"] = r.steps;
    j["delay_max_seconds"] = s.delay_max_seconds;
    j["delay_period_seconds"] = s.delay_period_seconds;
    j["human_force"] = {s.human_force.x(), s.human_force.y()};
    j["force_start_seconds"] = s.force_start_seconds;
    j["force_end_seconds"] = s.force_end_seconds;
    j["wall_y"] = s.wall_y;
    j["wall_stiffness"] = s.wall_stiffness;
    j["first_contact_seconds"] = optional_json(r.first_contact_seconds);
    j["max_slave_y"] = r.max_slave_y;
    j["max_penetration"] = r.max_penetration;
    j["saturated_fraction"] = r.saturated_fraction;
    j["final_master_y"] = ts.tip_m.back().y();
    j["final_slave_y"] = ts.tip_s.back().y();
    j["final_error_norm"] = (ts.qm.back() - ts.qs.back()).norm();
    nlohmann::json errors = nlohmann::json::array();
    for (const double t : kReportTimes) {
      if (const auto e = ts.error_norm_at(t)) errors.push_back({{"t", t}, {"error_norm", *e}});
    }
    j["error_norm"] = errors;
    j["runtime_seconds"] = runtime;

    if (!o.quiet) {
      fmt::print("delaylmi teleop simulate {}: n = {}, {} s, RK4 h = {} s ({} steps)\n",
                 o.file.empty() ? p.origin : o.file,
                 p.dof(),
                 s.duration_seconds,
                 s.step_seconds,
                 r.steps);
      fmt::print(
          "  delay d(t) = {}·(t mod {})/{} s per channel; human force ({}, {}) N on [{}, {}) s; "
          "wall y = {} m, k = {} N/m\n",
          s.delay_max_seconds,
          s.delay_period_seconds,
          s.delay_period_seconds,
          s.human_force.x(),
          s.human_force.y(),
          s.force_start_seconds,
          s.force_end_seconds,
          s.wall_y,
          s.wall_stiffness);
      if (r.first_contact_seconds) {
        fmt::print(
            "  slave reaches the wall at t = {:.3f} s; max slave y = {:.5f} m "
            "(penetration {:.2e} m)\n",
            *r.first_contact_seconds,
            r.max_slave_y,
            r.max_penetration);
      } else {
        fmt::print("  the slave never reaches the wall (max y = {:.5f} m)\n", r.max_slave_y);
      }
      fmt::print("  |qm - qs|:");
      for (const auto& e : errors) {
        fmt::print(" {:g} s: {:.3g};", e["t"].get<double>(), e["error_norm"].get<double>());
      }
      fmt::print(
          "\n  at the end: master y = {:.4f} m, slave y = {:.4f} m; torque saturated in "
          "{:.1f}% of the steps\n",
          ts.tip_m.back().y(),
          ts.tip_s.back().y(),
          100 * r.saturated_fraction);
      fmt::print("  runtime {:.2f} s\n", runtime);
    }
    if (!o.csv.empty()) {
      tp::write_csv(ts, std::filesystem::path(o.csv));
      j["csv"] = o.csv;
      if (!o.quiet) fmt::print("  CSV written to {}\n", o.csv);
    }
    if (!o.plot.empty()) {
      // The plot reads its own copy of the CSV (temporary unless --plot-data).
      const PlotData data{"simulation.csv", [&](std::ostream& out) { tp::write_csv(ts, out); }};
      const PlotTerminal term = plot_terminal(o.plot);
      const PlotResult rep = run_gnuplot(
          {data},
          [&](const std::filesystem::path& dir) {
            return tp::simulation_plot_script(gnuplot_path(dir / data.name),
                                              gnuplot_path(term.output),
                                              term.terminal,
                                              p.dof(),
                                              s.wall_y);
          },
          o.plot_data);
      if (rep.outcome == PlotOutcome::kGnuplotFailed) {
        throw std::runtime_error(fmt::format("--plot {}: {}", o.plot, rep.message));
      }
      const bool written = rep.outcome == PlotOutcome::kWritten;
      j["plot"] = written ? nlohmann::json(term.output.string()) : nlohmann::json(nullptr);
      if (!rep.data_dir.empty()) j["plot_data"] = rep.data_dir.string();
      if (!o.quiet) {
        if (written) fmt::print("  plot written to {} ({})\n", term.output.string(), term.terminal);
        if (!term.note.empty()) fmt::print("  note: {}\n", term.note);
        if (!written) fmt::print("  note: {}: no plot\n", rep.message);
        if (!rep.data_dir.empty())
          fmt::print("  plot data and plot.gp kept in {}\n", rep.data_dir.string());
      }
    }
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitInvalidInput;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "error: teleop simulate: out of memory ({} s at step {} s)\n",
               s.duration_seconds,
               s.step_seconds);
    return kExitFailure;
  } catch (const std::runtime_error& e) {  // divergence, or an output file could not be written
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitFailure;
  }
  result = std::move(j);
  return kExitOk;
}

}  // namespace

void add_teleop_simulate(CLI::App& teleop) {
  auto* cmd = teleop.add_subcommand(
      "simulate",
      "Nonlinear closed-loop simulation of the bilateral teleoperator (docs/teleoperation.md §5); without FILE "
      "the built-in paper case");
  auto opts = std::make_shared<SimulateOptions>();
  cmd->add_option("FILE", opts->file, "Teleoperation problem (.toml, format of paper.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--duration", opts->duration, "Override simulation.duration [s]")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--csv", opts->csv, "Write the time series as CSV to this file");
  cmd->add_option(
      "--plot", opts->plot, "Plot positions, error and forces to this .png or .svg (gnuplot)");
  add_plot_data_option(cmd, opts->plot_data)->needs(cmd->get_option("--plot"));
  add_json_option(cmd, opts->json, "the summary");
  cmd->add_flag("--quiet", opts->quiet, "Print nothing but errors (and --json -)");
  cmd->callback([opts] {
    run_command("teleop simulate", opts->json,
                [&](nlohmann::json& out) { return run_simulate(*opts, out); });
  });
}

}  // namespace delaylmi::cli
