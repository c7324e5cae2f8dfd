#pragma once
/// \file
/// `delaylmi sweep --plot`: the headline number of a sweep (sweep::headline) as a heat map over
/// two axes (x the first axis, y the second) or a line over one, through run_gnuplot. Points
/// computed without the number (invalid data, no certificate) are grey cells (crosses on a
/// line), points not computed yet are left blank; the [sweep] marks are drawn on top.
///
/// Data files (kept with --plot-data DIR, with plot.gp):
///  - two axes: map.dat, one line `x y x_low x_high y_low y_high value` per grid point (value
///    NaN when there is none), one block per value of x; missing.dat, the cells of the points
///    without the number; marks.dat, `x y` per mark;
///  - one axis: line.dat, `x value`; missing.dat, `x` of the points without the number.
#include <string>
#include <vector>

#include <sweep/sweep.hpp>

#include "commands/plot.hpp"

namespace delaylmi::cli {

/// Checks before the sweep runs that `spec` can be plotted (one or two axes); throws
/// std::invalid_argument naming the file otherwise.
void check_plottable(const sweep::SweepSpec& spec);

struct SweepPlot {
  PlotResult result;
  PlotTerminal terminal;  // the file written (an .svg if gnuplot has no PNG terminal: note)
};

/// Plots `points` (every point known, any order) of `spec` to `output` (.png or .svg).
SweepPlot plot_sweep(const sweep::SweepSpec& spec, const std::vector<sweep::PointResult>& points,
                     const std::string& output, const std::string& keep_dir);

}  // namespace delaylmi::cli
