// `delaylmi teleop max-delay|doa|simulate [FILE]`: the bilateral teleoperation case of
// docs/teleoperation.md. Without FILE the built-in paper case is used.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <sdp/definiteness.hpp>

#include <analysis/delay/teleoperation_lk.hpp>
#include <problems/teleoperation/lmi_data.hpp>
#include <problems/teleoperation/teleoperation_problem.hpp>

#include "commands/commands.hpp"
#include "commands/json_file.hpp"
#include "commands/run_command.hpp"
#include "commands/plot.hpp"

namespace delaylmi::cli {
namespace {

namespace tp = problems::teleoperation;
namespace dl = analysis::delay;

constexpr double kPaperModeEpsilon = 1e-6;  // docs/teleoperation.md §6
constexpr const char* kArtifactNote =
    "paper mode (epsilon = 1e-6) is an artifact of the strictness margin, not a property of the "
    "delay system (docs/teleoperation.md §6); epsilon = 0 certifies more";
constexpr const char* kLmi9Gap =
    "LMI (9) bounds only H·[dqm, dqs, e] and omits the delayed velocity integrals in the "
    "saturation argument (docs/teleoperation.md §6): the bound is certified for the LMIs as printed";

struct Common {
  std::string file;
  std::string lemma = "improved";
  std::string convention;  // empty: the file's
  std::optional<double> epsilon;
  bool paper_mode = false;
  bool no_lmi9 = false;
  bool independent_vertices = false;
  bool no_margin_on_X = false;
  std::string solver = "delaylmi";
  std::string verdict = "proved";
  std::string json;
  bool quiet = false;
};

void add_common(CLI::App* cmd, Common& c) {
  cmd->add_option("FILE", c.file, "TOML problem file (default: the built-in paper case)");
  cmd->add_option("--lemma", c.lemma, "improved (Theorem 1) or classical (Hua-style baseline)")
      ->check(CLI::IsMember({"improved", "classical"}));
  cmd->add_option(
         "--convention", c.convention, "total (d2) or per-channel (dm2 = ds2); default: the file's")
      ->check(CLI::IsMember({"total", "per-channel"}));
  cmd->add_option(
      "--epsilon", c.epsilon, "feasible iff verified margin ≥ E (default 0: margin > 0)");
  cmd->add_flag(
      "--paper-mode", c.paper_mode, "epsilon = 1e-6 as in docs/teleoperation.md §6 (an artifact, labelled)");
  cmd->add_flag("--no-lmi9", c.no_lmi9, "drop LMI (9) (variant G)");
  cmd->add_flag("--independent-vertices",
                c.independent_vertices,
                "separate saturation vertex for master and slave (variant E, 4^n pairs)");
  cmd->add_flag("--no-margin-on-X", c.no_margin_on_X, "impose X1, X2 ⪰ 0 without the margin");
  cmd->add_option("--solver", c.solver, "delaylmi (default), csdp or sdpa")
      ->check(CLI::IsMember({"delaylmi", "csdp", "sdpa"}));
  cmd->add_option("--verdict",
                  c.verdict,
                  "what decides a delay: proved (default; exact statements about the matrices "
                  "at the returned point) or numeric (λmin in double precision)")
      ->check(CLI::IsMember({"proved", "numeric"}));
  add_json_option(cmd, c.json, "the results");
  cmd->add_flag("--quiet", c.quiet, "Print nothing but errors (and --json -)");
}

struct Loaded {
  tp::TeleoperationProblem problem;
  tp::LmiDataWithBounds lmi;
  dl::LkOptions options;
};

Loaded load(const Common& c) {
  Loaded l;
  l.problem = c.file.empty() ? tp::paper_teleoperation() : tp::load_teleoperation(c.file);
  l.lmi = tp::lmi_data(l.problem);
  l.options.lemma = c.lemma == "classical" ? dl::Lemma::kClassical : dl::Lemma::kImproved;
  l.options.convention = c.convention.empty()      ? tp::lmi_convention(l.problem.convention)
                         : c.convention == "total" ? dl::DelayConvention::kTotal
                                                   : dl::DelayConvention::kPerChannel;
  if (c.paper_mode && c.epsilon && *c.epsilon != kPaperModeEpsilon) {
    throw std::invalid_argument("--paper-mode sets epsilon = 1e-6; do not also give --epsilon");
  }
  l.options.strictness.epsilon = c.paper_mode ? kPaperModeEpsilon : c.epsilon.value_or(0.0);
  if (!(l.options.strictness.epsilon >= 0))
    throw std::invalid_argument("--epsilon: expected a value ≥ 0");
  l.options.strictness.margin_on_X = !c.no_margin_on_X;
  l.options.include_lmi9 = !c.no_lmi9;
  l.options.independent_vertices = c.independent_vertices;
  l.options.solve.backend = lmi::parse_backend(c.solver);
  l.options.decide_on = c.verdict == "numeric" ? dl::Evidence::kNumeric : dl::Evidence::kProved;
  return l;
}

nlohmann::json opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json checks_json(const std::vector<lmi::ConstraintCheck>& checks) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : checks) {
    a.push_back({{"name", c.name},
                 {"size", c.size},
                 {"min_eigenvalue", c.min_eigenvalue},
                 {"satisfied", c.satisfied},
                 {"proof", sdp::to_string(c.proof)},
                 {"proved_lower_bound",
                  c.proof == sdp::Verdict::kProved ? nlohmann::json(c.proved_lower_bound)
                                                   : nlohmann::json(nullptr)}});
  }
  return a;
}

double worst_lambda(const std::vector<lmi::ConstraintCheck>& checks) {
  double w = HUGE_VAL;
  for (const auto& c : checks) w = std::min(w, c.min_eigenvalue);
  return w;
}

void print_data(const Loaded& l) {
  fmt::print("teleoperation case: {} ({})\n", l.problem.title, l.problem.origin);
  fmt::print(
      "  inertia bounds from the arm models: master rho1 = {:.10f}, rho2 = {:.10f}; slave rho1 = "
      "{:.10f}, "
      "rho2 = {:.10f}\n",
      l.lmi.master.rho1,
      l.lmi.master.rho2,
      l.lmi.slave.rho1,
      l.lmi.slave.rho2);
  fmt::print("  lemma {}, convention {}, epsilon {:g}{}, LMI (9) {}, solver {}\n",
             dl::to_string(l.options.lemma),
             dl::to_string(l.options.convention),
             l.options.strictness.epsilon,
             l.options.strictness.epsilon == kPaperModeEpsilon ? " (PAPER MODE: artifact)" : "",
             l.options.include_lmi9 ? "on" : "off",
             lmi::to_string(l.options.solve.backend));
}

int run_max_delay(const Common& c, double tolerance, dl::SearchMethod method,
                  nlohmann::json& out) {
  const Loaded l = load(c);
  if (!c.quiet) print_data(l);
  dl::BisectionSettings b;
  b.tolerance = tolerance;
  b.method = method;
  if (!c.quiet)
    fmt::print("{:>4} {:>7} {:>10} {:>12} {:>9} {:>7}\n",
               "step",
               "phase",
               "delay [s]",
               "margin",
               "verdict",
               "time");
  const dl::MaxDelayResult r =
      dl::max_delay(l.lmi.data, l.options, b, [&](const dl::BisectionStep& s) {
        if (c.quiet) return;
        fmt::print("{:>4} {:>7} {:>10.5f} {:>12} {:>9} {:>6.3f}s\n",
                   s.step,
                   s.phase,
                   s.delay,
                   s.margin ? fmt::format("{:.3e}", *s.margin) : "-",
                   s.feasible ? (s.proved ? "proved" : "numeric") : "not",
                   s.seconds);
        std::fflush(stdout);
      });
  const bool paper = l.options.strictness.epsilon == kPaperModeEpsilon;
  if (!c.quiet) {
    fmt::print("\nmax delay = {:.5f} s ({}): {}\n",
               r.max_delay,
               dl::to_string(l.options.convention),
               r.message);
    if (r.found) {
      fmt::print(
          "  certificate at {:.5f} s: verified margin {:.4e} (solver t* {:.4e}), smallest "
          "eigenvalue over "
          "all LMIs {:.3e}; {}\n",
          r.max_delay,
          r.at_bound.verified_margin.value_or(NAN),
          r.at_bound.margin.value_or(NAN),
          worst_lambda(r.at_bound.checks),
          lmi::to_string(r.at_bound.status));
      fmt::print("  proved: {}; largest delay tested with a proved certificate {}, with a "
                 "numerically verified one {} (decided on: {})\n",
                 r.at_bound.proved_margin
                     ? fmt::format("λmin ≥ {:.4e} over the strict LMIs at {:.5f} s, for the exact "
                                   "matrices",
                                   *r.at_bound.proved_margin,
                                   r.max_delay)
                     : "the certificate at the bound is only numerically verified",
                 r.max_delay_proved ? fmt::format("{:.5f} s", *r.max_delay_proved) : "none",
                 r.max_delay_numeric ? fmt::format("{:.5f} s", *r.max_delay_numeric) : "none",
                 c.verdict);
      fmt::print("  just above, at {:.5f} s: not feasible (verified margin {:.4e}{})\n",
                 r.infeasible_above,
                 r.above_bound.verified_margin.value_or(NAN),
                 r.above_bound.margin_upper_bound
                     ? fmt::format(", dual bound on t* {:.3e}", *r.above_bound.margin_upper_bound)
                     : "");
    }
    fmt::print("  problem: {} scalars, blocks {}; {} SDPs in {:.3f} s\n",
               r.at_bound.scalar_variables,
               r.at_bound.blocks,
               r.steps.size(),
               r.solve_seconds);
    fmt::print("  note: {}\n", kLmi9Gap);
    if (paper) fmt::print("  note: {}\n", kArtifactNote);
  }
  nlohmann::json j;
  j["max_delay"] = r.max_delay;
  j["infeasible_above"] = r.infeasible_above;
  j["found"] = r.found;
  j["margin_at_bound"] = opt(r.at_bound.verified_margin);
  j["verdict"] = c.verdict;
  j["proved"] = r.at_bound.proved_feasible;
  j["proved_margin"] = opt(r.at_bound.proved_margin);
  j["max_delay_proved"] = opt(r.max_delay_proved);
  j["max_delay_numeric"] = opt(r.max_delay_numeric);
  j["solver_margin_at_bound"] = opt(r.at_bound.margin);
  j["margin_above_bound"] = opt(r.above_bound.verified_margin);
  j["lemma"] = dl::to_string(l.options.lemma);
  j["convention"] = dl::to_string(l.options.convention);
  j["epsilon"] = l.options.strictness.epsilon;
  j["paper_mode"] = paper;
  if (paper) j["artifact"] = kArtifactNote;
  j["lmi9"] = l.options.include_lmi9;
  j["lmi9_soundness_note"] = kLmi9Gap;
  j["iterations"] = r.steps.size();
  j["tolerance"] = tolerance;
  j["search"] = dl::to_string(method);
  j["solve_seconds"] = r.solve_seconds;
  j["solver"] = lmi::to_string(l.options.solve.backend);
  j["scalar_variables"] = r.at_bound.scalar_variables;
  j["blocks"] = r.at_bound.blocks;
  j["certificate"] = checks_json(r.at_bound.checks);
  j["rho"] = {{"master", {l.lmi.master.rho1, l.lmi.master.rho2}},
              {"slave", {l.lmi.slave.rho1, l.lmi.slave.rho2}}};
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : r.steps) {
    steps.push_back({{"delay", s.delay},
                     {"margin", opt(s.margin)},
                     {"feasible", s.feasible},
                     {"proved", s.proved},
                     {"proved_margin", opt(s.proved_margin)},
                     {"seconds", s.seconds},
                     {"phase", s.phase}});
  }
  j["steps"] = steps;
  out = std::move(j);
  return r.found ? kExitOk : kExitFailure;
}

// gnuplot of (x, y) pairs to a PNG (data and script temporary, or kept in `plot_data`/`stem`);
// returns false when gnuplot is absent or fails.
bool plot_xy(const std::filesystem::path& png,
             const std::string& title,
             const std::string& xlabel,
             const std::string& ylabel,
             const std::vector<std::pair<double, double>>& xy,
             bool logy,
             const std::string& plot_data) {
  const PlotData data{png.stem().string() + ".dat", [&](std::ostream& out) {
                        for (const auto& [x, y] : xy) out << fmt::format("{:.10g} {:.10g}\n", x, y);
                      }};
  const PlotTerminal term = plot_terminal(png);
  const PlotResult r = run_gnuplot(
      {data},
      [&](const std::filesystem::path& dir) {
        return fmt::format(
            "set terminal {} noenhanced size 800,500\nset output {}\nset title '{}'\nset xlabel '{}'\n"
            "set ylabel '{}'\nset grid\n{}plot {} using 1:2 with linespoints notitle\n",
            term.terminal,
            gnuplot_path(term.output),
            title,
            xlabel,
            ylabel,
            logy ? "set logscale y\n" : "",
            gnuplot_path(dir / data.name));
      },
      plot_data.empty() ? std::string() : (std::filesystem::path(plot_data) / png.stem()).string());
  return r.outcome == PlotOutcome::kWritten && term.output == png;
}

int run_doa(const Common& c,
            std::optional<double> delay,
            bool ramp,
            bool with_rho2,
            const std::string& report,
            const std::string& plot_data,
            nlohmann::json& out) {
  Loaded l = load(c);
  l.options.include_rho2 = with_rho2;
  const double d = delay.value_or(ramp ? 1.4690 : 1.3997);
  if (!c.quiet) print_data(l);
  const dl::DoaResult r = dl::domain_of_attraction(l.lmi.data, d, l.options);
  const char* names[5] = {"omega1 (W)",
                          "d2·omega2 (Z)",
                          "dm2²/2·omega3 (Rm)",
                          "ds2²/2·omega4 (Rs)",
                          "d2³/2·omega5 (R)"};
  if (!c.quiet) {
    fmt::print(
        "\ndomain of attraction at delay {:.4f} s{} ({}): delta_max = {:.6f}, omega_bar = {:.6g}\n",
        d,
        ramp ? " (cyclic ramp amplitude)" : "",
        dl::to_string(l.options.convention),
        r.delta_max,
        r.omega_bar);
    for (int k = 0; k < 5; ++k) {
      fmt::print("  {:<22} omega = {:.6g}, weight {:.6g}, contribution {:.6g}\n",
                 names[k],
                 r.omega[k],
                 r.weights[k],
                 r.contributions[k]);
    }
    if (with_rho2) fmt::print("  rho_m2 + rho_s2 = {:.6g} (included)\n", r.rho2_term);
    fmt::print("  {}\n",
               r.delta_max_proved
                   ? fmt::format("proved: every LMI holds for the exact matrices at the point, so "
                                 "delta_max >= {:.6f} (omega_bar rounded up)",
                                 *r.delta_max_proved)
                   : std::string("not proved: the LMIs are only numerically verified at the point"));
    fmt::print("  {}; solver status {} ({}; {:.3f} s)\n",
               r.certified ? "numerically verified (every LMI re-checked at the point)"
                           : "NOT verified",
               lmi::to_string(r.status), r.message, r.solve_seconds);
    if (r.certified && r.status != lmi::Status::kOptimal) {
      fmt::print("  the solver stopped before its tolerance: the bound holds at the point it "
                 "returned, which may fall short of the SDP's optimum\n");
    }
  }
  nlohmann::json j;
  j["delay"] = d;
  j["ramp"] = ramp;
  j["delta_max"] = r.delta_max;
  j["omega_bar"] = r.omega_bar;
  j["omega"] = r.omega;
  j["weights"] = r.weights;
  j["contributions"] = r.contributions;
  j["rho2_included"] = with_rho2;
  j["certified"] = r.certified;
  j["proved"] = r.proved;
  j["delta_max_proved"] = opt(r.delta_max_proved);
  j["optimal"] = r.optimal;
  j["status"] = lmi::to_string(r.status);
  j["lemma"] = dl::to_string(l.options.lemma);
  j["convention"] = dl::to_string(l.options.convention);
  j["solve_seconds"] = r.solve_seconds;
  j["certificate"] = checks_json(r.checks);
  out = j;

  if (!report.empty()) {
    const std::filesystem::path md(report);
    const std::filesystem::path dir =
        md.has_parent_path() ? md.parent_path() : std::filesystem::path(".");
    std::filesystem::create_directories(dir);
    const std::string stem = md.stem().string();
    dl::LkOptions margin_opts = l.options;
    const dl::MaxDelayResult bound = dl::max_delay(l.lmi.data, margin_opts);
    std::vector<std::pair<double, double>> dcurve;
    std::vector<std::pair<double, double>> mcurve;
    const double top = bound.found ? bound.max_delay : 2 * d;
    for (int i = 1; i <= 12; ++i) {
      const double x = top * i / 12.0;
      const dl::DoaResult ri = dl::domain_of_attraction(l.lmi.data, x, l.options);
      if (ri.certified) dcurve.emplace_back(x, ri.delta_max);
      const dl::DelayTest ti = dl::test_delay(l.lmi.data, x, l.options);
      if (ti.verified_margin && *ti.verified_margin > 0)
        mcurve.emplace_back(x, *ti.verified_margin);
    }
    const auto dpng = dir / (stem + "_delta_max.png");
    const auto mpng = dir / (stem + "_margin.png");
    const bool p1 =
        plot_xy(dpng, "delta_max vs delay", "delay [s]", "delta_max", dcurve, false, plot_data);
    const bool p2 =
        plot_xy(mpng, "verified margin vs delay", "delay [s]", "margin t", mcurve, true, plot_data);
    std::ofstream f(md);
    f << "# Domain-of-attraction estimate: bilateral teleoperation under delay and saturation\n\n"
      << "Computed by `delaylmi teleop doa` from " << l.problem.origin << " (" << l.problem.title
      << ").\n\n"
      << "## Problem data\n\n| quantity | value |\n|---|---|\n"
      << fmt::format(
             "| joints n | {} |\n| alpha_m, alpha_s (diag) | {:g}, {:g} |\n| K_m, K_s (diag) | "
             "{:g}, {:g} |\n",
             l.problem.dof(),
             l.problem.alpha_m(0, 0),
             l.problem.alpha_s(0, 0),
             l.problem.K_m(0, 0),
             l.problem.K_s(0, 0))
      << fmt::format(
             "| saturation S | {:g} |\n| delay rate mu | [{:g}, {:g}] |\n| convention | {} |\n| "
             "lemma | {} |\n\n",
             l.problem.saturation[0],
             l.problem.mu1,
             l.problem.mu2,
             dl::to_string(l.options.convention),
             dl::to_string(l.options.lemma))
      << "## Inertia bounds (computed from the arm models)\n\n| arm | rho1 | rho2 "
         "|\n|---|---|---|\n"
      << fmt::format("| master | {:.10f} | {:.10f} |\n| slave | {:.10f} | {:.10f} |\n\n",
                     l.lmi.master.rho1,
                     l.lmi.master.rho2,
                     l.lmi.slave.rho1,
                     l.lmi.slave.rho2)
      << "## Certified delay\n\n"
      << fmt::format(
             "Maximum delay (epsilon = {:g}): **{:.5f} s**, verified margin at the bound {:.3e}; "
             "not feasible at "
             "{:.5f} s. {} SDPs, {:.2f} s.\n\n",
             l.options.strictness.epsilon,
             bound.max_delay,
             bound.at_bound.verified_margin.value_or(NAN),
             bound.infeasible_above,
             bound.steps.size(),
             bound.solve_seconds)
      << "Soundness: " << kLmi9Gap << ".\n\n"
      << fmt::format("## delta_max at {:.4f} s{}\n\n", d, ramp ? " (cyclic ramp)" : "")
      << fmt::format(
             "**delta_max = {:.6f}** (omega_bar = {:.6g}{}), {}.\n\n| term | omega | weight | "
             "contribution |\n|---|---|---|---|\n",
             r.delta_max,
             r.omega_bar,
             with_rho2 ? " + rho_m2 + rho_s2" : "",
             r.certified ? "certified: every LMI re-verified at the returned point"
                         : "NOT certified");
    for (int k = 0; k < 5; ++k) {
      f << fmt::format("| {} | {:.6g} | {:.6g} | {:.6g} |\n",
                       names[k],
                       r.omega[k],
                       r.weights[k],
                       r.contributions[k]);
    }
    f << "\n## Curves\n\n"
      << (p1 ? "![delta_max vs delay](" + dpng.filename().string() + ")\n\n"
             : "(gnuplot unavailable: no plot)\n\n")
      << (p2 ? "![margin vs delay](" + mpng.filename().string() + ")\n\n" : "")
      << "| delay [s] | delta_max |\n|---|---|\n";
    for (const auto& [x, y] : dcurve) f << fmt::format("| {:.4f} | {:.6f} |\n", x, y);
    f << "\n| delay [s] | verified margin |\n|---|---|\n";
    for (const auto& [x, y] : mcurve) f << fmt::format("| {:.4f} | {:.3e} |\n", x, y);
    f << "\n## Solver statistics\n\n"
      << fmt::format("{} scalar variables; blocks {}; solver {}; delta_max SDP {:.3f} s ({}).\n\n",
                     bound.at_bound.scalar_variables,
                     bound.at_bound.blocks,
                     lmi::to_string(l.options.solve.backend),
                     r.solve_seconds,
                     r.message)
      << "## Published vs computed\n\n| quantity | published | computed | note "
         "|\n|---|---|---|---|\n"
      << fmt::format(
             "| max delay, Theorem 1 | 1.4690 s | {:.4f} s (epsilon = {:g}) | published value not "
             "reproducible from the printed theorem (docs/teleoperation.md §6) |\n",
             bound.max_delay,
             l.options.strictness.epsilon)
      << fmt::format("| delta_max at {:.4f} s | {} | {:.4f} | {} |\n",
                     d,
                     ramp ? "0.9194 (ramp)"
                          : (l.options.lemma == dl::Lemma::kImproved ? "1.0551" : "1.0161"),
                     r.delta_max,
                     "published value not reproducible from the printed theorem (docs/teleoperation.md §6)");
  }
  return r.certified ? kExitOk : kExitFailure;
}

}  // namespace

void register_teleop(CLI::App& app) {
  auto* teleop = app.add_subcommand("teleop",
                                    "Bilateral teleoperation under delay and saturation: max "
                                    "delay, domain of attraction, simulation");
  teleop->require_subcommand(1);

  auto* md =
      teleop->add_subcommand("max-delay", "Maximum admissible delay by bisection on the LK LMIs");
  auto mc = std::make_shared<Common>();
  auto tol = std::make_shared<double>(1e-4);
  add_common(md, *mc);
  md->add_option("--tol", *tol, "search tolerance on the delay [s]")->check(CLI::PositiveNumber);
  auto search = std::make_shared<std::string>("bisection");
  md->add_option("--search", *search, "how the bracket is narrowed: bisection (default) or power-law")
      ->check(CLI::IsMember({"bisection", "power-law"}));
  md->callback([mc, tol, search] {
    run_command("teleop max-delay", mc->json,
                [&](nlohmann::json& out) {
                  const auto method = *search == "power-law" ? dl::SearchMethod::kPowerLaw
                                                             : dl::SearchMethod::kBisection;
                  return run_max_delay(*mc, *tol, method, out);
                });
  });

  auto* doa =
      teleop->add_subcommand("doa", "Domain-of-attraction estimate delta_max (Observation 2)");
  auto dc = std::make_shared<Common>();
  auto delay = std::make_shared<std::optional<double>>();
  auto ramp = std::make_shared<bool>(false);
  auto rho2 = std::make_shared<bool>(false);
  auto report = std::make_shared<std::string>();
  auto plot_data = std::make_shared<std::string>();
  add_common(doa, *dc);
  doa->add_option("--delay", *delay, "delay [s] (default 1.3997, or 1.4690 with --ramp)")
      ->check(CLI::PositiveNumber);
  doa->add_flag("--ramp", *ramp, "the cyclic ramp delay case (amplitude 1.4690 s by default)");
  doa->add_flag(
      "--with-rho2", *rho2, "include rho_m2 + rho_s2 in the bound (consistent Gamma_delta)");
  doa->add_option("--report", *report, "write a Markdown report (plots beside it)");
  add_plot_data_option(doa, *plot_data)->needs(doa->get_option("--report"));
  doa->callback([dc, delay, ramp, rho2, report, plot_data] {
    run_command("teleop doa", dc->json, [&](nlohmann::json& out) {
      return run_doa(*dc, *delay, *ramp, *rho2, *report, *plot_data, out);
    });
  });

  add_teleop_simulate(*teleop);
}

}  // namespace delaylmi::cli
