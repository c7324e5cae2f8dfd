// `delaylmi sweep --plot`: a heat map over two axes, a line over one (commands/sweep_plot.hpp).
#include "commands/sweep_plot.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <utility>

#include <fmt/core.h>

namespace delaylmi::cli {
namespace {

namespace fs = std::filesystem;

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : "NaN"; }

/// The cell of value i of an axis: from the midpoint with the value before to the midpoint with
/// the one after (half the neighbouring step beyond the ends; ±0.5 for a one-value axis).
std::pair<double, double> cell(const std::vector<double>& v, std::size_t i) {
  if (v.size() == 1) {
    const double h = v[0] == 0 ? 0.5 : 0.5 * std::abs(v[0]);
    return {v[0] - h, v[0] + h};
  }
  const double lo = i > 0 ? 0.5 * (v[i - 1] + v[i]) : v[0] - 0.5 * (v[1] - v[0]);
  const double hi = i + 1 < v.size() ? 0.5 * (v[i] + v[i + 1]) : v[i] + 0.5 * (v[i] - v[i - 1]);
  return {std::min(lo, hi), std::max(lo, hi)};
}

std::pair<double, double> range(const std::vector<double>& v) {
  double lo = cell(v, 0).first, hi = cell(v, 0).second;
  for (std::size_t i = 0; i < v.size(); ++i) {
    lo = std::min(lo, cell(v, i).first);
    hi = std::max(hi, cell(v, i).second);
  }
  return {lo, hi};
}

/// The state of every grid point: not computed, computed without the headline number, or the
/// number.
struct Grid {
  std::vector<bool> known;
  std::vector<std::optional<double>> value;
  bool any_value = false;
  bool any_missing = false;
  double low = 0, high = 0;  // the smallest and largest value (when any_value)
  /// A logarithmic colour scale: every value > 0 and more than a decade between them (a max
  /// delay grows like 1/K: on a linear scale the small gains would take all the colours).
  [[nodiscard]] bool log_scale() const { return any_value && low > 0 && high > 10 * low; }
};

Grid grid_of(const sweep::SweepSpec& spec, const std::vector<sweep::PointResult>& points) {
  const std::size_t column = sweep::headline(spec.command).column;
  Grid g;
  g.known.assign(spec.num_points(), false);
  g.value.assign(spec.num_points(), std::nullopt);
  for (const sweep::PointResult& r : points) {
    if (r.index >= spec.num_points()) continue;
    g.known[r.index] = true;
    if (r.status == sweep::PointStatus::kOk && column < r.values.size()) g.value[r.index] = r.values[column];
    if (const auto& v = g.value[r.index]) {
      g.low = g.any_value ? std::min(g.low, *v) : *v;
      g.high = g.any_value ? std::max(g.high, *v) : *v;
      g.any_value = true;
    }
    g.any_missing = g.any_missing || !g.value[r.index];
  }
  return g;
}

/// The tics 1, 2, 5 × 10^k between the smallest and the largest value, as a gnuplot list
/// (gnuplot's own logarithmic tics are the decades only).
std::string log_tics(const Grid& g) {
  std::string list;
  for (int k = static_cast<int>(std::floor(std::log10(g.low))); k <= std::ceil(std::log10(g.high)); ++k) {
    for (const double m : {1.0, 2.0, 5.0}) {
      const double t = m * std::pow(10.0, k);
      if (t < g.low || t > g.high) continue;
      if (!list.empty()) list += ", ";
      list += fmt::format("{:g}", t);
    }
  }
  return "(" + list + ")";
}

std::string title(const sweep::SweepSpec& spec, const Grid& g) {
  std::size_t known = 0;
  for (const bool k : g.known) known += k ? 1 : 0;
  return fmt::format("{}: {} ({} of {} points)", sweep::to_string(spec.command),
                     sweep::headline(spec.command).label, known, spec.num_points());
}

std::string quote(const std::string& s) {  // a gnuplot '…' string
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// gnuplot's `plot a, b, …` line; with nothing known an empty frame (gnuplot needs one element).
std::string plot_command(const std::vector<std::string>& parts) {
  if (parts.empty()) return "plot NaN notitle\n";
  std::string s = "plot ";
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) s += ", ";
    s += parts[i];
  }
  return s + "\n";
}

PlotResult plot_map(const sweep::SweepSpec& spec, const Grid& g, const PlotTerminal& term,
                    const std::string& keep_dir) {
  const std::vector<double>& xs = spec.axes[0].values;
  const std::vector<double>& ys = spec.axes[1].values;
  const auto cells = [&](std::ostream& out, bool missing_only) {
    out << (missing_only ? "# x y x_low x_high y_low y_high (points without a value)\n"
                         : "# x y x_low x_high y_low y_high value (NaN: none)\n");
    for (std::size_t i = 0; i < xs.size(); ++i) {
      for (std::size_t j = 0; j < ys.size(); ++j) {
        const std::size_t k = i * ys.size() + j;
        if (missing_only && (!g.known[k] || g.value[k])) continue;
        const auto [xl, xh] = cell(xs, i);
        const auto [yl, yh] = cell(ys, j);
        out << number(xs[i]) << ' ' << number(ys[j]) << ' ' << number(xl) << ' ' << number(xh)
            << ' ' << number(yl) << ' ' << number(yh);
        if (!missing_only) out << ' ' << number(g.value[k] ? *g.value[k] : std::nan(""));
        out << '\n';
      }
      if (!missing_only) out << '\n';
    }
  };
  std::vector<PlotData> data = {{"map.dat", [&](std::ostream& o) { cells(o, false); }},
                                {"missing.dat", [&](std::ostream& o) { cells(o, true); }},
                                {"marks.dat", [&](std::ostream& o) {
                                   for (const auto& m : spec.marks) o << number(m[0]) << ' ' << number(m[1]) << '\n';
                                 }}};
  const auto [x0, x1] = range(xs);
  const auto [y0, y1] = range(ys);
  return run_gnuplot(
      data,
      [&](const fs::path& dir) {
        std::string s = fmt::format(
            "set terminal {} noenhanced size 800,640\nset output {}\nset title {}\n"
            "set xlabel {}\nset ylabel {}\nset cblabel {}\nset xrange [{}:{}]\nset yrange [{}:{}]\n"
            "set style fill solid 1.0 noborder\nset key outside below\n"
            "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n",
            term.terminal, gnuplot_path(term.output), quote(title(spec, g)), quote(spec.axes[0].key),
            quote(spec.axes[1].key), quote(sweep::headline(spec.command).label), number(x0),
            number(x1), number(y0), number(y1));
        if (!g.any_value) s += "set cbrange [0:1]\n";
        if (g.log_scale()) s += "set logscale cb\nset cbtics " + log_tics(g) + "\n";
        std::vector<std::string> parts;
        if (g.any_value) {
          parts.push_back(fmt::format("{} using 1:2:3:4:5:6:7 with boxxyerror fc palette notitle",
                                      gnuplot_path(dir / "map.dat")));
        }
        if (g.any_missing) {
          parts.push_back(fmt::format(
              "{} using 1:2:3:4:5:6 with boxxyerror fc rgb 'gray70' title 'no certificate or error'",
              gnuplot_path(dir / "missing.dat")));
        }
        if (!spec.marks.empty()) {
          parts.push_back(fmt::format(
              "{0} using 1:2 with points pt 7 ps 2 lc rgb 'red' title 'marked', {0} using 1:2 "
              "with points pt 6 ps 2 lc rgb 'black' notitle",
              gnuplot_path(dir / "marks.dat")));
        }
        return s + plot_command(parts);
      },
      keep_dir);
}

PlotResult plot_line(const sweep::SweepSpec& spec, const Grid& g, const PlotTerminal& term,
                     const std::string& keep_dir) {
  const std::vector<double>& xs = spec.axes[0].values;
  std::vector<PlotData> data = {
      {"line.dat",
       [&](std::ostream& out) {
         out << "# x value (NaN: none)\n";
         for (std::size_t i = 0; i < xs.size(); ++i) {
           out << number(xs[i]) << ' ' << number(g.value[i] ? *g.value[i] : std::nan("")) << '\n';
         }
       }},
      {"missing.dat", [&](std::ostream& out) {
         out << "# x (points without a value)\n";
         for (std::size_t i = 0; i < xs.size(); ++i) {
           if (g.known[i] && !g.value[i]) out << number(xs[i]) << '\n';
         }
       }}};
  const auto [x0, x1] = range(xs);
  return run_gnuplot(
      data,
      [&](const fs::path& dir) {
        std::string s = fmt::format(
            "set terminal {} noenhanced size 800,500\nset output {}\nset title {}\nset xlabel {}\n"
            "set ylabel {}\nset xrange [{}:{}]\nset grid\nset key outside below\n",
            term.terminal, gnuplot_path(term.output), quote(title(spec, g)), quote(spec.axes[0].key),
            quote(sweep::headline(spec.command).label), number(x0), number(x1));
        for (const auto& m : spec.marks) {
          s += fmt::format("set arrow from {0}, graph 0 to {0}, graph 1 nohead dashtype 2 lc rgb 'red'\n",
                           number(m[0]));
        }
        if (!g.any_value) s += "set yrange [0:1]\n";
        if (g.log_scale()) s += "set logscale y\nset ytics " + log_tics(g) + "\n";
        std::vector<std::string> parts;
        if (g.any_value) {
          parts.push_back(fmt::format("{} using 1:2 with linespoints pt 7 title {}",
                                      gnuplot_path(dir / "line.dat"),
                                      quote(sweep::headline(spec.command).label)));
        }
        if (g.any_missing) {
          // At the bottom of the plot: 0, or the smallest value on a logarithmic scale.
          parts.push_back(fmt::format(
              "{} using 1:({}) with points pt 2 ps 1.5 lc rgb 'gray40' title 'no certificate or error'",
              gnuplot_path(dir / "missing.dat"), number(g.log_scale() ? g.low : std::min(0.0, g.low))));
        }
        return s + plot_command(parts);
      },
      keep_dir);
}

}  // namespace

void check_plottable(const sweep::SweepSpec& spec) {
  if (spec.axes.size() > 2) {
    throw std::invalid_argument(fmt::format(
        "{}: --plot draws a map of two axes or a line of one; this sweep has {} axes", spec.origin,
        spec.axes.size()));
  }
}

SweepPlot plot_sweep(const sweep::SweepSpec& spec, const std::vector<sweep::PointResult>& points,
                     const std::string& output, const std::string& keep_dir) {
  check_plottable(spec);
  const Grid g = grid_of(spec, points);
  SweepPlot p;
  p.terminal = plot_terminal(output);
  p.result = spec.axes.size() == 2 ? plot_map(spec, g, p.terminal, keep_dir)
                                   : plot_line(spec, g, p.terminal, keep_dir);
  return p;
}

}  // namespace delaylmi::cli
