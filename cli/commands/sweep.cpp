// `delaylmi sweep FILE.toml`: one analysis over a grid of problem-file values (sweep/).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <sweep/distributed.hpp>
#include <sweep/runner.hpp>
#include <sweep/sweep.hpp>

#include "blas_threads.hpp"
#include "commands/commands.hpp"
#include "commands/json_file.hpp"
#include "commands/run_command.hpp"
#include "commands/sweep_plot.hpp"

namespace delaylmi::cli {
namespace {

struct SweepOptions {
  std::string file;
  int jobs = 0;
  std::string out;
  std::string json;
  std::size_t limit = 0;
  std::string plot;
  std::string plot_data;
  bool quiet = false;
};

std::string duration(double s) {
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

nlohmann::json point_json(const sweep::SweepSpec& spec, const sweep::PointResult& r) {
  nlohmann::json p;
  p["index"] = r.index;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) p[spec.axes[a].key] = r.coordinates[a];
  p["status"] = std::string(sweep::to_string(r.status));
  p["certificate"] = r.certificate;
  const auto columns = sweep::value_columns(spec.command);
  for (std::size_t v = 0; v < columns.size(); ++v) {
    p[columns[v]] = r.values[v] ? nlohmann::json(*r.values[v]) : nlohmann::json(nullptr);
  }
  p["sdps"] = r.sdps;
  p["seconds"] = r.seconds;
  p["error"] = r.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.error);
  return p;
}

void print_table(const sweep::SweepSpec& spec, const sweep::RunSummary& s) {
  const auto columns = sweep::value_columns(spec.command);
  std::string head = fmt::format("{:>6}", "point");
  for (const auto& a : spec.axes) {
    std::string name;  // the last part of each key: "K_m=K_s"
    for (const std::string& k : a.keys) {
      if (!name.empty()) name += '=';
      name.append(k, k.rfind('.') + 1);
    }
    head += fmt::format(" {:>14}", name);
  }
  head += fmt::format(" {:>13} {:>11} {:>13}", columns[0], "certificate", columns[1]);
  fmt::print("{}\n", head);
  for (const auto& r : s.points) {
    std::string line = fmt::format("{:>6}", r.index);
    for (const double c : r.coordinates) line += fmt::format(" {:>14.6g}", c);
    if (r.status != sweep::PointStatus::kOk) {
      line += fmt::format(" {}: {}", sweep::to_string(r.status), r.error);
    } else {
      const auto show = [](const std::optional<double>& v) {
        return v ? fmt::format("{:.6g}", *v) : std::string("-");
      };
      line += fmt::format(" {:>13} {:>11} {:>13}", show(r.values[0]), r.certificate, show(r.values[1]));
    }
    fmt::print("{}\n", line);
  }
}

int run(const SweepOptions& o, nlohmann::json& j) {
  const sweep::SweepSpec spec = sweep::load_sweep(o.file);
  if (!o.plot.empty()) check_plottable(spec);
  // One OpenBLAS thread per worker: the workers are the parallelism.
  if (const std::string why = set_blas_threads(1); !why.empty()) {
    throw std::invalid_argument("sweep: " + why);
  }
  sweep::RunOptions ro;
  ro.jobs = o.jobs > 0 ? o.jobs : available_cpus();
  ro.out = o.out;
  ro.max_points = o.limit;
  const sweep::Launch launch = sweep::detect_launch();
  if (launch.distributed() && !sweep::built_with_mpi()) {
    throw std::invalid_argument(fmt::format(
        "sweep: started as one of {} ranks ({}), but {}", launch.size, launch.launcher_variable,
        "this delaylmi was built without MPI: install libopenmpi-dev and build again, or run "
        "it without mpirun (it uses the cores of this machine, --jobs)"));
  }
  bool coordinator = true;
  const bool quiet = o.quiet;
  if (!quiet) {
    const std::string workers =
        launch.distributed()
            ? fmt::format("{} MPI ranks (rank 0 hands out the points, {} compute)", launch.size,
                          launch.size - 1)
            : fmt::format("{} worker{}", ro.jobs, ro.jobs == 1 ? "" : "s");
    ro.progress = [](const sweep::Progress& p) {
      const double rate = p.done / std::max(p.seconds, 1e-9);
      fmt::print(stderr, "sweep: {}/{} points done in this run ({} of the sweep), {:.2f} points/s, "
                 "about {} left\n",
                 p.done, p.pending, p.total, rate, duration((p.pending - p.done) / rate));
      std::fflush(stderr);
    };
    if (launch.rank == 0) {  // only rank 0 prints
      fmt::print("sweep of {} over {} points ({} axes), {}\n", sweep::to_string(spec.command),
                 spec.num_points(), spec.axes.size(), workers);
    }
  }
  const sweep::RunSummary s = launch.distributed()
                                  ? sweep::run_sweep_distributed(spec, ro, &coordinator)
                                  : sweep::run_sweep(spec, ro);
  if (!coordinator) return kExitOk;
  if (!o.quiet) {
    if (s.skipped > 0) {
      fmt::print("{} points were already in {}; {} computed now, {} remain\n", s.skipped, o.out,
                 s.computed, spec.num_points() - s.points.size());
    }
    if (s.points.size() <= 200) print_table(spec, s);
    std::size_t bad = 0;
    for (const auto& r : s.points) bad += r.status != sweep::PointStatus::kOk ? 1 : 0;
    fmt::print("{} points in {:.1f} s ({} with invalid data or failed){}\n", s.computed, s.seconds,
               bad, o.out.empty() ? "" : fmt::format("; results in {}", o.out));
  }
  int code = kExitOk;
  if (!o.plot.empty()) {  // every known point: the file's and this run's
    const SweepPlot p = plot_sweep(spec, s.points, o.plot, o.plot_data);
    if (p.result.outcome != PlotOutcome::kWritten) {
      fmt::print(stderr, "error: sweep --plot {}: {}\n", o.plot, p.result.message);
      code = kExitFailure;
    } else {
      if (!o.json.empty()) j["plot"] = p.terminal.output.string();
      if (!o.quiet) {
        fmt::print("plot written to {}{}{}\n", p.terminal.output.string(),
                   p.terminal.note.empty() ? "" : " (" + p.terminal.note + ")",
                   p.result.data_dir.empty()
                       ? std::string()
                       : fmt::format(" (data and plot.gp in {})", p.result.data_dir.string()));
      }
    }
  }
  if (!o.json.empty()) {
    j["command"] = std::string(sweep::to_string(spec.command));
    j["file"] = o.file;
    nlohmann::json axes = nlohmann::json::array();
    for (const auto& a : spec.axes) axes.push_back({{"key", a.key}, {"keys", a.keys}, {"values", a.values}});
    j["axes"] = axes;
    j["total_points"] = spec.num_points();
    j["computed"] = s.computed;
    j["skipped"] = s.skipped;
    j["jobs"] = ro.jobs;
    nlohmann::json points = nlohmann::json::array();
    for (const auto& r : s.points) points.push_back(point_json(spec, r));
    j["points"] = points;
  }
  return code;
}

}  // namespace

void register_sweep(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "sweep", "One analysis (teleop max-delay, teleop doa, delay) over a grid of problem-file values");
  auto o = std::make_shared<SweepOptions>();
  cmd->add_option("file", o->file, "Problem file with a [sweep] table (docs/sweep.md)")->required();
  cmd->add_option("--jobs", o->jobs, "Worker threads (default: the CPUs this process may use)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--out", o->out,
                  "CSV results file, one row per point as it finishes; rerun with the same file "
                  "to resume (its points are skipped)");
  cmd->add_option("--limit", o->limit, "Compute at most this many points in this run")
      ->check(CLI::PositiveNumber);
  add_json_option(cmd, o->json, "every point of the sweep");
  cmd->add_option("--plot", o->plot,
                  "Plot the headline number of every known point to this .png or .svg (gnuplot): "
                  "a heat map over two axes, a line over one");
  add_plot_data_option(cmd, o->plot_data)->needs(cmd->get_option("--plot"));
  cmd->add_flag("--quiet", o->quiet, "Print nothing but errors (and --json -)");
  cmd->callback([o] { run_command("sweep", o->json, [o](nlohmann::json& j) { return run(*o, j); }); });
}

}  // namespace delaylmi::cli
