// `delaylmi delay FILE.toml`: a linear system with one or several delays of the user's own — the
// exact crossing delays and stability intervals (one delay, or commensurate delays along the
// ray), and the certified delay range (the delay scale c of h_i = c·nominal_i for several
// delays) of each order of the Bessel–Legendre hierarchy (docs/delay-systems.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <analysis/delay/delay_system_analysis.hpp>
#include <problems/delay_system/delay_system_problem.hpp>

#include "commands/commands.hpp"
#include "commands/json_file.hpp"
#include "commands/plot.hpp"
#include "commands/run_command.hpp"

namespace delaylmi::cli {
namespace {

namespace dl = analysis::delay;
namespace ds = problems::delay_system;

struct Options {
  std::string file;
  std::vector<int> orders;  // empty: the file's
  std::optional<double> tolerance;
  std::string method = "power-law";
  std::string solver = "delaylmi";
  bool interval = false;  // search the lower end too, whatever A + Ad
  bool compare = false;
  bool cold = false;  // every order from the start delay
  bool time_varying = false;  // also the time-varying row (implied by --rate, --h-min)
  std::vector<double> rate;   // MU_MAX, or MU_MIN,MU_MAX
  std::optional<double> h_min;
  std::string json;
  std::string plot;
  std::string plot_data;
  bool verbose = false;
  bool quiet = false;
};

nlohmann::json opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string fmt_opt(const std::optional<double>& v, const char* none = "-") {
  return v ? fmt::format("{:.5f}", *v) : std::string(none);
}

const char* evidence(const dl::HierarchyTest& t) {
  return t.proved_feasible ? "proved" : t.numerically_feasible ? "numerically verified"
                                                               : "not verified";
}

// The certified range of one row: "6.05922" (from 0) or "[0.10017, 1.71223]".
std::string range(const dl::HierarchyBound& b) {
  if (!b.certified_at_start) return "not certified";
  std::string up = b.upper.at_limit ? fmt::format("≥ {:.5f}", *b.upper.certified)
                                    : fmt_opt(b.upper.certified);
  if (!b.lower) return up;
  std::string lo = b.lower->at_limit ? fmt::format("≤ {:.5f}", *b.lower->certified)
                                     : fmt_opt(b.lower->certified);
  return fmt::format("[{}, {}]", lo, up);
}

nlohmann::json end_json(const dl::SearchEnd& e) {
  return {{"certified", opt(e.certified)},
          {"failed", opt(e.failed)},
          {"converged", e.converged},
          {"at_limit", e.at_limit}};
}

// [lower, upper] of the certified delays: lower is 0 when the lower end was not searched (the
// certificate of every delay below the upper end then rests on the stability at h = 0), null
// when not certified at the start delay.
nlohmann::json interval_json(const dl::HierarchyBound& b) {
  if (!b.certified_at_start || !b.upper.certified) return nullptr;
  const nlohmann::json lower =
      b.lower ? opt(b.lower->certified) : nlohmann::json(0.0);
  return nlohmann::json::array({lower, *b.upper.certified});
}

nlohmann::json certificate_json(const dl::HierarchyTest& t) {
  return {{"delay", t.delay},
          {"evidence", evidence(t)},
          {"proved", t.proved_feasible},
          {"verified_margin", opt(t.verified_margin)},
          {"proved_margin", opt(t.proved_margin)},
          {"solver_margin", opt(t.margin)},
          {"status", lmi::to_string(t.status)}};
}

void plot_bounds(const Options& o, const ds::DelaySystemProblem& p,
                 const dl::DelaySystemReport& r) {
  std::filesystem::create_directories(o.plot);
  const std::filesystem::path out = std::filesystem::path(o.plot) / "delay_bounds.svg";
  const PlotData bounds{"bounds.dat", [&](std::ostream& s) {
                          for (const dl::HierarchyRow& row : r.rows) {
                            if (row.bound.upper.certified && row.bound.certified_at_start)
                              s << fmt::format("{} {:.10g}\n", row.bound.order,
                                               *row.bound.upper.certified);
                          }
                        }};
  const std::optional<double> exact =
      r.explored_interval ? r.explored_interval->upper : std::nullopt;
  const PlotTerminal term = plot_terminal(out);
  const PlotResult res = run_gnuplot(
      {bounds},
      [&](const std::filesystem::path& dir) {
        std::string s = fmt::format(
            "set terminal {} noenhanced size 800,500\nset output {}\nset title '{}'\nset xlabel 'order N'\n"
            "set ylabel 'certified max delay'\nset grid\nset key bottom right\n",
            term.terminal, gnuplot_path(term.output),
            p.title.empty() ? std::string("Bessel-Legendre hierarchy") : p.title);
        s += fmt::format("plot {} using 1:2 with linespoints title 'certified (LMI)'",
                         gnuplot_path(dir / bounds.name));
        if (exact) s += fmt::format(", {:.10g} with lines dashtype 2 title 'exact'", *exact);
        return s + "\n";
      },
      o.plot_data);
  if (!o.quiet) {
    fmt::print("{}\n", res.outcome == PlotOutcome::kWritten
                           ? fmt::format("plot written to {}", term.output.string())
                           : fmt::format("no plot: {}", res.message));
  }
}

// "h1 = 2.50000, h2 = 5.00000": the delays at the scale c (several delays).
std::string delays_text(const dl::LinearDelaySystem& s, double c) {
  std::string out;
  const std::vector<double> h = s.delays_at(c);
  for (std::size_t i = 0; i < h.size(); ++i) {
    out += fmt::format("{}h{} = {:.5f}", i == 0 ? "" : ", ", i + 1, h[i]);
  }
  return out;
}

double tv_h_min(const Options& o) { return o.h_min.value_or(0.0); }

int run(const Options& o, nlohmann::json& j) {
  ds::DelaySystemProblem p;
  dl::DelaySystemReport r;
  std::optional<dl::DelaySystemReport> bisection;
  try {
    p = ds::load_delay_system(o.file);
    dl::DelaySystemOptions opts;
    opts.orders = o.orders.empty() ? p.orders : o.orders;
    opts.search.start_delay = p.start_delay;
    opts.search.tolerance = o.tolerance.value_or(p.tolerance);
    opts.search.method =
        o.method == "bisection" ? dl::SearchMethod::kBisection : dl::SearchMethod::kPowerLaw;
    opts.search.lower_end = o.interval;
    opts.warm_start = !o.cold;
    opts.hierarchy.solve.backend = lmi::parse_backend(o.solver);
    if (o.time_varying || !o.rate.empty() || o.h_min) {
      dl::TimeVaryingQuestion q;
      q.h_min = o.h_min.value_or(0.0);
      if (o.rate.size() > 2 || (o.rate.size() == 2 && !(o.rate[0] <= o.rate[1]))) {
        throw std::invalid_argument(
            "--rate: expected MU_MAX or MU_MIN,MU_MAX with MU_MIN ≤ MU_MAX");
      }
      if (!o.rate.empty()) q.rate_max = o.rate.back();
      opts.time_varying = q;
    }
    const auto progress = [&](int N, const dl::SearchStep& s) {
      if (o.verbose) {
        fmt::print(stderr, "{} SDP {:>3} {:<6} {} = {:.6f}  margin {:>11}  {}\n",
                   N == dl::kTimeVaryingRow ? std::string("TV") : fmt::format("N={}", N), s.sdp,
                   dl::to_string(s.phase), p.system.delays.size() > 1 ? "c" : "h", s.delay,
                   s.margin ? fmt::format("{:.3e}", *s.margin) : std::string("none"),
                   s.feasible ? (s.proved ? "proved" : "numerically verified") : "not certified");
      }
    };
    r = dl::analyse_delay_system(p.system, opts, progress);
    if (o.compare) {
      opts.search.method = opts.search.method == dl::SearchMethod::kBisection
                               ? dl::SearchMethod::kPowerLaw
                               : dl::SearchMethod::kBisection;
      bisection = dl::analyse_delay_system(p.system, opts);
    }
  } catch (const std::invalid_argument& e) {  // DelaySystemDataError, InvalidDelaySystem
    throw std::invalid_argument(fmt::format("{}: {}", o.file, e.what()));
  }
  const dl::ExactReport& ex = r.exact;
  const bool scaled = p.system.delays.size() > 1;
  if (!o.quiet) {
    fmt::print("{}\n", p.title.empty() ? o.file : p.title);
    if (scaled) {
      std::string nominal;
      for (std::size_t i = 0; i < p.system.delays.size(); ++i) {
        nominal += fmt::format("{}{:g}", i == 0 ? "" : ", ", p.system.delays[i].nominal);
      }
      fmt::print("{} delays h_i = c·nominal_i, nominal = ({}): the bounds below are scales c\n",
                 p.system.delays.size(), nominal);
    }
    const char* var = scaled ? "c" : "h";
    if (ex.outcome == dl::ExactOutcome::kIncommensurateDelays ||
        ex.outcome == dl::ExactOutcome::kPencilTooLarge) {
      fmt::print("exact ({}): not computed\n", dl::to_string(ex.outcome));
    } else {
      fmt::print("exact ({}): unstable roots at {} = 0+: {}; {}\n", dl::to_string(ex.outcome),
                 var, ex.unstable_at_zero,
                 ex.delay_independent
                     ? std::string("no crossing: stable for every delay")
                     : fmt::format("{} {}", scaled ? "margin of the scale" : "delay margin",
                                   fmt_opt(ex.delay_margin, "none")));
    }
    for (const dl::StabilityInterval& iv : ex.stability_intervals) {
      fmt::print("  stable for {} in ({:.6f}, {})\n", var, iv.lower,
                 iv.upper ? fmt::format("{:.6f}", *iv.upper) : std::string("inf"));
    }
    std::size_t shown = 0;
    for (const dl::Crossing& c : ex.crossings) {
      if (c.delay > 3 * (ex.crossings.front().delay + 1) || ++shown > 6) break;
      fmt::print("  crossing {} = {:.6f}  omega = {:.6f}  {}\n", var, c.delay, c.omega,
                 dl::to_string(c.direction));
    }
    if (!ex.note.empty()) fmt::print("  note: {}\n", ex.note);
    if (r.delay_independent_lmi) {
      const dl::DelayIndependentTest& di = *r.delay_independent_lmi;
      fmt::print("delay-independent LMI: {}\n",
                 di.proved_feasible        ? "proved (stable for every delay)"
                 : di.numerically_feasible ? "numerically verified (stable for every delay)"
                                           : "not certified");
    }
    const std::string exact_col =
        r.explored_interval && r.explored_interval->upper
            ? fmt::format("{:.5f}", *r.explored_interval->upper) : std::string("-");
    fmt::print("\n{:>2}  {:<22} {:<21} {:>7} {:<27} {:>4}{} {:>8} {:>9} {:>7}\n", "N",
               scaled ? "certified scale c" : "certified delay", "evidence", "scalars", "blocks",
               "SDPs",
               bisection ? fmt::format(" {:>6}", o.method == "bisection" ? "model" : "bisect")
                         : std::string(),
               "seconds", "exact", "gap %");
    for (std::size_t i = 0; i < r.rows.size(); ++i) {
      const dl::HierarchyRow& row = r.rows[i];
      const dl::HierarchyBound& b = row.bound;
      fmt::print("{:>2}  {:<22} {:<21} {:>7} {:<27} {:>4}{} {:>8.3f} {:>9} {:>7}{}\n", b.order,
                 range(b), b.certified_at_start ? evidence(b.upper.at_certified) : "-", b.scalars,
                 b.blocks, b.sdps,
                 bisection ? fmt::format(" {:>6}", bisection->rows[i].bound.sdps) : std::string(),
                 b.seconds, exact_col,
                 row.gap_percent ? fmt::format("{:.3f}", *row.gap_percent) : std::string("-"),
                 row.outside_exact ? "  OUTSIDE THE EXACT INTERVAL" : "");
    }
    if (r.time_varying) {
      const dl::HierarchyBound& b = r.time_varying->bound;
      fmt::print("{:>2}  {:<22} {:<21} {:>7} {:<27} {:>4}{} {:>8.3f} {:>9} {:>7}{}\n", "TV",
                 range(b), b.certified_at_start ? evidence(b.upper.at_certified) : "-", b.scalars,
                 b.blocks, b.sdps, bisection ? fmt::format(" {:>6}", "") : std::string(),
                 b.seconds, exact_col,
                 r.time_varying->gap_percent ? fmt::format("{:.3f}", *r.time_varying->gap_percent)
                                             : std::string("-"),
                 r.time_varying->outside_exact ? "  OUTSIDE THE EXACT INTERVAL" : "");
      fmt::print("TV: time-varying delay h(t) in [{:g}, h], dh/dt {} (Wirtinger on each "
                 "subinterval, reciprocally convex combination); the exact column is the "
                 "constant delay's\n",
                 tv_h_min(o), o.rate.empty() ? std::string("unbounded")
                                                  : fmt::format("<= {:g}", o.rate.back()));
    }
    if (scaled) {
      for (const dl::HierarchyRow& row : r.rows) {
        const dl::HierarchyBound& b = row.bound;
        if (b.certified_at_start && b.upper.certified) {
          fmt::print("N={}: at c = {:.5f}: {}\n", b.order, *b.upper.certified,
                     delays_text(p.system, *b.upper.certified));
        }
      }
    }
    fmt::print("(search: {}, tolerance {:g} relative, solver {}; each SDP certifies its own "
               "delay)\n",
               o.method, o.tolerance.value_or(p.tolerance), o.solver);
  }
  int code = kExitOk;
  if (!o.plot.empty()) {
    try {
      plot_bounds(o, p, r);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: --plot {}: {}\n", o.plot, e.what());
      code = kExitFailure;
    }
  }
  j["file"] = o.file;
  j["delay_scale"] = scaled;  // several delays: the bounds are scales c of h_i = c·nominal_i
  j["nominal_delays"] = nlohmann::json::array();
  if (scaled) {
    for (const dl::DelayTerm& d : p.system.delays) j["nominal_delays"].push_back(d.nominal);
  }
  j["title"] = p.title;
  j["exact_outcome"] = dl::to_string(ex.outcome);
  j["exact_note"] = ex.note;
  j["unstable_at_zero"] = ex.unstable_at_zero;
  j["stable_at_zero"] = ex.stable_at_zero;
  j["delay_margin"] = opt(ex.delay_margin);
  j["delay_independent"] = ex.delay_independent;
  j["delay_cap"] = ex.delay_cap;
  if (scaled) {
    j["base_delay"] = ex.base_delay;  // nominal_i = multiples_i·base_delay
    j["multiples"] = ex.multiples;
  }
  j["crossings"] = nlohmann::json::array();
  for (const dl::Crossing& c : ex.crossings) {
    j["crossings"].push_back({{"delay", c.delay},
                              {"omega", c.omega},
                              {"direction", dl::to_string(c.direction)},
                              {"rate", c.rate},
                              {"multiplicity", c.multiplicity},
                              {"residual", c.residual}});
  }
  j["stability_intervals"] = nlohmann::json::array();
  for (const dl::StabilityInterval& iv : ex.stability_intervals)
    j["stability_intervals"].push_back({{"lower", iv.lower}, {"upper", opt(iv.upper)}});
  if (r.delay_independent_lmi) {
    const dl::DelayIndependentTest& di = *r.delay_independent_lmi;
    j["delay_independent_lmi"] = {{"feasible", di.feasible},
                                  {"proved", di.proved_feasible},
                                  {"numerically_feasible", di.numerically_feasible},
                                  {"verified_margin", opt(di.verified_margin)},
                                  {"proved_margin", opt(di.proved_margin)},
                                  {"status", lmi::to_string(di.status)},
                                  {"scalars", di.scalars}};
  } else {
    j["delay_independent_lmi"] = nullptr;
  }
  j["solver"] = o.solver;
  j["search"] = {{"method", o.method}, {"tolerance", o.tolerance.value_or(p.tolerance)},
                 {"start_delay", p.start_delay}, {"lower_end", r.lower_end_searched},
                 {"warm_start", !o.cold}};
  j["hierarchy"] = nlohmann::json::array();
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const dl::HierarchyRow& row = r.rows[i];
    const dl::HierarchyBound& b = row.bound;
    nlohmann::json h{{"order", b.order},
                     {"certified_at_start", b.certified_at_start},
                     {"max_delay", b.certified_at_start ? opt(b.upper.certified) : nullptr},
                     {"interval", interval_json(b)},
                     {"upper", end_json(b.upper)},
                     {"lower", b.lower ? end_json(*b.lower) : nlohmann::json(nullptr)},
                     {"proved", b.certified_at_start && b.upper.at_certified.proved_feasible},
                     {"scalars", b.scalars},
                     {"blocks", b.blocks},
                     {"phi_order", b.phi_order},
                     {"sdps", b.sdps},
                     {"seconds", b.seconds},
                     {"gap_percent", opt(row.gap_percent)},
                     {"outside_exact", row.outside_exact},
                     {"message", b.message}};
    if (b.certified_at_start) h["certificate"] = certificate_json(b.upper.at_certified);
    if (b.lower && b.lower->certified) h["lower_certificate"] = certificate_json(b.lower->at_certified);
    if (bisection) h["comparison_sdps"] = bisection->rows[i].bound.sdps;
    h["delays_at_bound"] = b.certified_at_start && b.upper.certified
                               ? nlohmann::json(p.system.delays_at(*b.upper.certified))
                               : nlohmann::json(nullptr);
    j["hierarchy"].push_back(h);
  }
  if (r.time_varying) {
    const dl::HierarchyRow& row = *r.time_varying;
    const dl::HierarchyBound& b = row.bound;
    nlohmann::json tv{{"h_min", tv_h_min(o)},
                      {"rate_max", o.rate.empty() ? nlohmann::json(nullptr)
                                                  : nlohmann::json(o.rate.back())},
                      {"certified_at_start", b.certified_at_start},
                      {"max_delay", b.certified_at_start ? opt(b.upper.certified) : nullptr},
                      {"upper", end_json(b.upper)},
                      {"proved", b.certified_at_start && b.upper.at_certified.proved_feasible},
                      {"scalars", b.scalars},
                      {"blocks", b.blocks},
                      {"sdps", b.sdps},
                      {"seconds", b.seconds},
                      {"gap_percent", opt(row.gap_percent)},
                      {"outside_exact", row.outside_exact},
                      {"message", b.message}};
    if (b.certified_at_start) tv["certificate"] = certificate_json(b.upper.at_certified);
    j["time_varying"] = tv;
  } else {
    j["time_varying"] = nullptr;
  }
  j["seconds"] = r.seconds;
  return code;
}

}  // namespace

void register_delay(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "delay",
      "A linear system x' = A x + sum_i A_i x(t-h_i) from a TOML file: exact crossing delays "
      "and stability intervals (one delay, or commensurate delays), certified delays (or delay "
      "scales) of the Bessel-Legendre hierarchy");
  auto o = std::make_shared<Options>();
  cmd->add_option("FILE", o->file, "Problem file (.toml; [system], [analysis])")->required();
  cmd->add_option("--orders", o->orders, "Legendre orders N, e.g. 0,1,2 (default: the file's)")
      ->delimiter(',')
      ->check(CLI::Range(0, dl::kMaxLegendreOrder));
  cmd->add_option("--tol", o->tolerance, "Relative tolerance of the delay search (default 1e-4)")
      ->check(CLI::Range(1e-12, 0.5));
  cmd->add_option("--method", o->method, "power-law (default) or bisection")
      ->check(CLI::IsMember({"power-law", "bisection"}));
  cmd->add_flag("--compare", o->compare, "Also run the other search and print its SDP counts");
  cmd->add_flag("--cold", o->cold,
                "Search every order from the file's start delay (by default an order starts from "
                "the lower orders' bounds and first tries the exact margin)");
  cmd->add_flag("--interval", o->interval,
                "Also search the smallest certified delay (automatic when A + sum A_i is not "
                "Hurwitz)");
  cmd->add_option("--solver", o->solver, "SDP solver: delaylmi (default), csdp or sdpa")
      ->check(CLI::IsMember({"delaylmi", "csdp", "sdpa"}));
  cmd->add_flag("--time-varying", o->time_varying,
                "Also the bound for a time-varying delay h(t) in [h_min, h] (one delay)");
  cmd->add_option("--rate", o->rate,
                  "Bound on dh/dt for --time-varying: MU_MAX or MU_MIN,MU_MAX (only MU_MAX "
                  "enters the condition); implies --time-varying")
      ->delimiter(',')
      ->expected(1, 2);
  cmd->add_option("--h-min", o->h_min,
                  "Lower end of the time-varying delay's range (default 0); implies "
                  "--time-varying")
      ->check(CLI::NonNegativeNumber);
  add_json_option(cmd, o->json, "the results");
  cmd->add_option("--plot", o->plot, "Write DIR/delay_bounds.svg: bound against N (gnuplot)");
  add_plot_data_option(cmd, o->plot_data)->needs(cmd->get_option("--plot"));
  cmd->add_flag("--verbose", o->verbose, "One line per SDP on stderr");
  cmd->add_flag("--quiet", o->quiet, "Print nothing but errors (and --json -)");
  cmd->callback([o] {
    run_command(o->file, o->json, [&](nlohmann::json& j) { return run(*o, j); });
  });
}

}  // namespace delaylmi::cli
