#pragma once
/// \file
/// gnuplot for every command that plots (`statespace --plot`, `teleop simulate --plot`,
/// `teleop doa --report`, `receptance --plots`): the data files and the script go to a private
/// temporary directory that is removed when gnuplot has finished, so only the pictures asked
/// for are written; `--plot-data DIR` keeps the data and the script (plot.gp, runnable as
/// `gnuplot DIR/plot.gp`) in DIR instead.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace delaylmi::cli {

/// One data file of a plot: its file name (no directories) and a writer of its contents.
struct PlotData {
  std::string name;
  std::function<void(std::ostream&)> write;
};

enum class PlotOutcome {
  kWritten,        // gnuplot ran and succeeded
  kNoGnuplot,      // gnuplot is not installed (the data are still kept with --plot-data)
  kGnuplotFailed,  // gnuplot ran and failed; `message` holds its first error line
};

struct PlotResult {
  PlotOutcome outcome = PlotOutcome::kGnuplotFailed;
  std::string message;             // why nothing was written (empty for kWritten)
  std::filesystem::path data_dir;  // where the data and plot.gp were kept; empty if not kept
};

/// The gnuplot terminal for an output file: pngcairo (or png) for ".png", else svg. If gnuplot
/// has no PNG terminal the output becomes the same name with ".svg" and `note` says so.
struct PlotTerminal {
  std::string terminal;
  std::filesystem::path output;
  std::string note;
};
PlotTerminal plot_terminal(const std::filesystem::path& output);

/// Writes `data` into a fresh temporary directory (or into `keep_dir`, created if needed, when
/// it is not empty), writes `script(dir)` there as plot.gp and runs gnuplot on it. The script
/// refers to the data as `gnuplot_path(dir / name)`. The temporary directory is removed before
/// returning, whatever happened. Throws std::runtime_error if a file cannot be written.
PlotResult run_gnuplot(const std::vector<PlotData>& data,
                       const std::function<std::string(const std::filesystem::path& dir)>& script,
                       const std::string& keep_dir);

/// A path as a gnuplot string literal ('…', quotes doubled).
std::string gnuplot_path(const std::filesystem::path& p);

/// Adds `--plot-data DIR` to `cmd` (checked when parsed: DIR must be a directory or not exist).
CLI::Option* add_plot_data_option(CLI::App* cmd, std::string& dir);

}  // namespace delaylmi::cli
