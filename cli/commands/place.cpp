// `delaylmi place FILE`: the LMI pole placement of docs/lmi-placement.md on a receptance
// problem file. The receptance stage assigns the poles (k0, V); the LMI synthesis picks kr so
// that every other root of the delayed loop is certified left of −α; the design is checked by
// the spectrum of the delayed closed loop, Ms and the Nyquist winding.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "analysis/placement/bessel_legendre_analysis.hpp"
#include "analysis/placement/synthesis.hpp"
#include "analysis/receptance/assignment.hpp"
#include "analysis/receptance/invalid_input.hpp"
#include "analysis/receptance/loop_gain.hpp"
#include "analysis/receptance/spectrum.hpp"
#include "commands/commands.hpp"
#include "commands/gain_report.hpp"
#include "commands/json_file.hpp"
#include "commands/run_command.hpp"
#include "lmi/solve.hpp"
#include "problems/flexarm/receptance_problem.hpp"

namespace delaylmi::cli {
namespace {

namespace rc = analysis::receptance;
namespace pl = analysis::placement;
using nlohmann::json;

struct Overrides {
  std::string orders;  // "auto" or "N1,N2"
  std::optional<int> max_iterations;
  std::optional<double> wall_seconds;
  bool ms_constraint = false;
  bool delay_scale = true;  // also compute the certified delay-scale interval (docs/lmi-placement.md §3.7)
  std::string solver;  // overrides placement.solver
  std::string verdict = "proved";  // what decides the α and delay-scale searches: proved or numeric
};

std::optional<pl::LegendreOrders> parse_orders(const std::string& text) {
  int a = 0, b = 0;
  char comma = 0;
  std::istringstream in(text);
  if (!(in >> a >> comma >> b) || comma != ',' || !in.eof() || a < 0 || b < 0 || a > 8 || b > 8)
    return std::nullopt;
  return pl::LegendreOrders{a, b};
}

std::string show_orders(const pl::LegendreOrders& o) { return fmt::format("({},{})", o.n1, o.n2); }

std::string show_alpha(const std::optional<double>& a) {
  return a ? fmt::format("{:.4f} 1/s", *a) : std::string("none");
}

json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// The proof of docs/lmi-placement.md §3.5 at an analysis' point, in one line.
std::string proof_line(const pl::AnalysisReport& r) {
  if (r.proved()) {
    return fmt::format("proved: lambda_min(-Phi), lambda_min(Ppos) >= {:.3e} for the exact "
                       "matrices at the solver's point ({:.3f} ms)",
                       *r.proof.margin,
                       1e3 * r.proof.seconds);
  }
  return fmt::format("not proved (only numerically verified): {}", r.proof.reason);
}

json root_json(const GainReport& g) {
  if (!g.spectrum || g.spectrum->roots.empty()) return nullptr;
  const auto s = g.spectrum->roots[0].s;
  return json{s.real(), s.imag()};
}

int run(const std::string& file, const std::string& json_path, const Overrides& ov, json& result) {
  auto p = problems::flexarm::load_receptance_problem(file);
  if (!p.plant) {
    throw rc::InvalidInput(fmt::format(
        "{}: delaylmi place needs the plant matrices (plant.model or M, C, K, B): the LMI "
        "synthesis is built from the system matrices, measured receptances are not enough",
        file));
  }
  const auto& ps = p.placement;
  pl::SynthesisOptions o;
  if (ps.orders) o.orders = pl::LegendreOrders{(*ps.orders)[0], (*ps.orders)[1]};
  if (ps.sharpen) {
    o.sharpen_orders = pl::LegendreOrders{(*ps.sharpen)[0], (*ps.sharpen)[1]};
  } else {
    o.sharpen_orders.reset();
  }
  o.max_iterations = ov.max_iterations.value_or(ps.max_iterations);
  o.wall_seconds = ov.wall_seconds.value_or(ps.wall_seconds);
  o.alpha_goal = ps.alpha_goal;
  o.y_box = ps.y_box;
  o.analysis.solve.backend = lmi::parse_backend(ov.solver.empty() ? ps.solver : ov.solver);
  o.decay.decide_on = ov.verdict == "numeric" ? pl::Evidence::kNumeric : pl::Evidence::kProved;
  if (!ov.orders.empty()) {
    if (ov.orders == "auto") {
      o.orders.reset();
    } else {
      o.orders = parse_orders(ov.orders);
      if (!o.orders)
        throw rc::InvalidInput(
            fmt::format("--orders {}: expected auto or N1,N2 (integers 0..8)", ov.orders));
    }
  }
  const bool use_ms = ov.ms_constraint || ps.ms_constraint;
  if (use_ms && !p.ms_given) {
    throw rc::InvalidInput(fmt::format(
        "{}: design.Ms: missing: the Ms constraint ({}) needs the target (e.g. Ms = 1.75)",
        file,
        ov.ms_constraint ? "--ms-constraint" : "placement.ms_constraint = true"));
  }
  if (ov.delay_scale && !(p.delays.max() > 0)) {
    throw rc::InvalidInput(fmt::format(
        "{}: feedback.tau_f = {} s and tau_g = {} s: the certified delay-scale interval (on by "
        "default) needs a positive delay; give --no-delay-scale to design without it",
        file,
        p.delays.tau_f,
        p.delays.tau_g));
  }
  const rc::Receptance rec(*p.plant);
  const rc::Assignment a = rc::assign(rec, p.delays, p.poles);
  if (a.V.cols() == 0) {
    throw rc::InvalidInput(fmt::format(
        "{}: {} assigned poles fix all 2N = {} gains: nothing is left for the LMI stage",
        file,
        a.system.poles.size(),
        a.k0.size()));
  }
  const rc::LoopGainGrid report(rec, p.delays, p.report_grid);
  if (use_ms) {
    const rc::LoopGainGrid grid(rec, p.delays, rc::FrequencyGrid{});
    o.ms = pl::MsConstraint{.target = p.design.target_ms, .rows = grid.rows()};
  }
  const pl::ScaledModel model = pl::ScaledModel::build(*p.plant, p.delays);
  const bool print = json_path != "-";

  if (print) {
    fmt::print("problem: {}\n", p.name);
    fmt::print("method: LMI placement (Bessel-Legendre LK functional, Finsler synthesis; spec "
               "docs/lmi-placement.md)\n");
    fmt::print("plant N = {}, tau_f = {} s, tau_g = {} s; time scale T = {} s\n",
               p.plant->dofs(),
               p.delays.tau_f,
               p.delays.tau_g,
               model.T);
    fmt::print("targets: ");
    for (std::size_t i = 0; i < a.system.poles.size(); ++i)
      fmt::print("{}{}", i ? ", " : "", show(a.system.poles[i]));
    fmt::print("; free parameters kr: {}; Ms constraint: {}; SDP solver: {}\n\n",
               a.V.cols(),
               use_ms ? fmt::format("Ms <= {}", p.design.target_ms) : std::string("off"),
               lmi::to_string(o.analysis.solve.backend));
  }
  const GainReport g0 = analyse("k0", a.k0, rec, p.delays, a, report, p);
  if (print) print_gain(g0, ms_target(p));

  const pl::SynthesisReport s = pl::synthesise(model, a.k0, a.V, o);
  const GainReport gk = analyse("k (LMI)", s.k, rec, p.delays, a, report, p);
  const double gk_residual = (a.system.G * s.k - a.system.y).norm();
  const auto& fa = s.final_analysis;
  const double abscissa = gk.spectrum ? gk.spectrum->abscissa() : std::nan("");

  if (print) {
    fmt::print("\nsynthesis: orders {} ({}); start alpha*(k0) = {}\n",
               show_orders(s.orders),
               s.orders_rule,
               s.start_alpha ? fmt::format("{:.4f} 1/s", *s.start_alpha) : std::string("none"));
    fmt::print("  {:>4}  {:>9}  {:>7}  {:>11}  {:>11}  {:<14}  {:>5}  {:>6}  {:>8}\n",
               "iter", "alpha", "step", "t_A", "t_B", "B status", "beta", "raises", "time s");
    for (const auto& h : s.history) {
      fmt::print("  {:>4}  {:>9.4f}  {:>7.4f}  {:>11.3e}  {:>11.3e}  {:<14}  {:>5}  {:>6}  {:>8.2f}\n",
                 fmt::format("{}{}", h.ms_phase ? "*" : "", h.iteration),
                 h.alpha,
                 h.step,
                 h.t_a.value_or(std::nan("")),
                 h.t_b.value_or(std::nan("")),
                 h.b_status,
                 h.beta ? fmt::format("{:g}", *h.beta) : std::string("-"),
                 h.raises,
                 h.seconds);
    }
    if (s.ms_phase_alpha) {
      const auto first = std::find_if(s.history.begin(), s.history.end(),
                                      [](const pl::SynthesisIteration& h) { return h.ms_phase; });
      fmt::print("  Ms phase (iterations marked *, at alpha_fix = {:.4f}, maximising the distance "
                 "to -1): {}{}\n",
                 *s.ms_phase_alpha,
                 s.ms_phase_stop ? pl::to_string(*s.ms_phase_stop) : "not run",
                 first == s.history.end()
                     ? std::string()
                     : fmt::format("; min |1 + L| {:.4f} (Ms {:.4f}) after iteration {}",
                                   s.history.back().min_distance.value_or(std::nan("")),
                                   1.0 / s.history.back().min_distance.value_or(std::nan("")),
                                   s.history.back().iteration));
    }
    fmt::print("  stop: {}; {} iterations, {} SDPs, {:.2f} s\n\n",
               pl::to_string(s.stop_reason),
               s.iterations,
               s.sdps,
               s.seconds);
    print_gain(gk, ms_target(p));
    fmt::print("  kr = {}; |G k - y| = {:.2e}\n", show_vector(s.kr), gk_residual);
    fmt::print("  certificate at alpha = {:.4f} 1/s, orders {}: {} (margin mu = {}, lambda_max(Phi) "
               "= {:.3e}, lambda_min(Ppos) = {:.3e})\n",
               s.alpha,
               show_orders(s.orders),
               fa.proved()     ? "PROVED"
               : s.certified   ? "numerically verified (not proved)"
                               : "NOT verified",
               fa.margin ? fmt::format("{:.3e}", *fa.margin) : std::string("-"),
               fa.certificate.max_eig_phi,
               fa.certificate.min_eig_ppos);
    fmt::print("  {}\n", proof_line(fa));
    if (s.sharpened_alpha && s.sharpen_orders)
      fmt::print("  sharpened: alpha*(k) = {:.4f} 1/s at orders {} (decided on: {})\n",
                 *s.sharpened_alpha,
                 show_orders(*s.sharpen_orders),
                 pl::to_string(o.decay.decide_on));
    fmt::print("  certified decay rate {:.4f} vs true -max Re s = {:.4f} (rightmost root {})\n",
               std::max(s.alpha, s.sharpened_alpha.value_or(s.alpha)),
               -abscissa,
               gk.spectrum && !gk.spectrum->roots.empty() ? show(gk.spectrum->roots[0].s)
                                                          : std::string("-"));
  }

  // Certified delay-scale interval of the design (docs/lmi-placement.md §3.7): delays c·τf, c·τg certified
  // stable (α = 0) at the sharpening orders if any, else the design orders.
  json delay_scale = nullptr;
  if (ov.delay_scale) {
    pl::AnalysisOptions ao;
    ao.orders = s.sharpen_orders.value_or(s.orders);
    ao.solve = o.analysis.solve;
    pl::DelayScaleOptions ds;
    ds.decide_on = o.decay.decide_on;
    const pl::DelayScaleReport d = pl::certified_delay_scale(*p.plant, p.delays, s.k, ao, ds);
    delay_scale = json{{"orders", {ao.orders.n1, ao.orders.n2}},
                       {"verdict", pl::to_string(ds.decide_on)},
                       {"certified_at_one", d.certified_at_one},
                       {"lower", opt(d.lower)},
                       {"lower_fail", opt(d.lower_fail)},
                       {"upper", opt(d.upper)},
                       {"upper_fail", opt(d.upper_fail)},
                       {"sdps", d.sdps},
                       {"seconds", d.seconds}};
    if (print) {
      const auto show_c = [](const std::optional<double>& v, const char* none) {
        return v ? fmt::format("{:.4f}", *v) : std::string(none);
      };
      if (!d.certified_at_one) {
        fmt::print("  certified delay scale (orders {}): the design is not certified stable at "
                   "c = 1 ({} SDPs)\n",
                   show_orders(ao.orders), d.sdps);
      } else {
        fmt::print("  certified delay scale (orders {}, delays c*tau_f, c*tau_g, {}): c in [{}, "
                   "{}] (lower end: {}; upper end: {}; {} SDPs, {:.2f} s)\n",
                   show_orders(ao.orders),
                   ds.decide_on == pl::Evidence::kProved ? "proved" : "numerically verified",
                   show_c(d.lower, "?"),
                   show_c(d.upper, "?"),
                   d.lower_fail ? fmt::format("fails at c = {:.4f}", *d.lower_fail)
                                : std::string("the search's limit"),
                   d.upper_fail ? fmt::format("fails at c = {:.4f}", *d.upper_fail)
                                : std::string("the search's limit"),
                   d.sdps,
                   d.seconds);
      }
    }
  }

  // [check] gains (e.g. the published robust gain): certified α at the design order.
  json checks = json::array();
  for (std::size_t i = 0; i < p.check_gains.size(); ++i) {
    const Eigen::VectorXd k = Eigen::Map<const Eigen::VectorXd>(
        p.check_gains[i].data(), static_cast<Eigen::Index>(p.check_gains[i].size()));
    const GainReport g = analyse(fmt::format("check k[{}]", i), k, rec, p.delays, a, report, p);
    pl::AnalysisOptions ao;
    ao.orders = s.orders;
    const pl::DecayRateReport d = pl::max_certified_decay_rate(model, k, ao, o.decay);
    if (print) {
      fmt::print("\n");
      print_gain(g, ms_target(p));
      fmt::print("  certified alpha at orders {}: {} (decided on: {}; largest alpha tested with a "
                 "proved certificate {}, with a numerically verified one {}; {} SDPs)\n",
                 show_orders(s.orders),
                 show_alpha(d.alpha),
                 pl::to_string(d.decided_on),
                 show_alpha(d.alpha_proved),
                 show_alpha(d.alpha_numeric),
                 d.sdps);
      if (d.alpha) fmt::print("  {}\n", proof_line(d.at_alpha));
    }
    json c = gain_json(g);
    c["certified_alpha"] = opt(d.alpha);
    c["verdict"] = pl::to_string(d.decided_on);
    c["proved"] = d.alpha && d.at_alpha.proved();
    c["proved_margin"] = d.alpha ? opt(d.at_alpha.proof.margin) : json(nullptr);
    c["alpha_proved"] = opt(d.alpha_proved);
    c["alpha_numeric"] = opt(d.alpha_numeric);
    c["sdps"] = d.sdps;
    checks.push_back(c);
  }

  // The certificate says every unassigned root has Re s < −α: stability needs α > 0; the
  // spectrum must agree with it whatever the sign of α.
  const bool certified_stable = s.certified && s.alpha > 0;
  const bool contradiction = s.certified && std::isfinite(abscissa) && !(abscissa < -s.alpha);
  const bool ms_ok = !use_ms || gk.robustness.ms <= p.design.target_ms;
  const bool ok = certified_stable && gk.stable() && ms_ok && !contradiction;
  if (print) {
    std::string verdict;
    if (contradiction) {
      verdict = "the certificate contradicts the spectrum: please report this";
    } else if (ok) {
      verdict = "certified stable design, confirmed by the spectrum";
    } else if (certified_stable && !ms_ok) {
      verdict = "certified stable design, but Ms above the target";
    } else if (certified_stable) {
      verdict = "certified, but the spectrum check failed (root count not verified)";
    } else if (s.certified) {
      verdict = fmt::format(
          "no stability certificate: certified only that every root has Re s < {:.4f}", -s.alpha);
    } else {
      verdict = "no certified design";
    }
    if (s.certified) {
      verdict += fa.proved() ? " (the certificate is proved)"
                             : " (the certificate is only numerically verified)";
    }
    fmt::print("\nresult: {}\n", verdict);
  }
  json history = json::array();
  for (const auto& h : s.history) {
    history.push_back({{"iteration", h.iteration},
                       {"alpha", h.alpha},
                       {"step", h.step},
                       {"t_A", h.t_a ? json(*h.t_a) : json(nullptr)},
                       {"t_B", h.t_b ? json(*h.t_b) : json(nullptr)},
                       {"beta", h.beta ? json(*h.beta) : json(nullptr)},
                       {"raises", h.raises},
                       {"b_status", h.b_status},
                       {"b_certified", h.b_certified},
                       {"ms_rows", h.ms_rows},
                       {"min_distance", h.min_distance ? json(*h.min_distance) : json(nullptr)},
                       {"ms_phase", h.ms_phase},
                       {"trust", h.trust},
                       {"kr", to_json(h.kr)},
                       {"seconds", h.seconds}});
  }
  json out{{"name", p.name},
           {"method", "lmi"},
           {"solver", lmi::to_string(o.analysis.solve.backend)},
           {"k0", to_json(a.k0)},
           {"k", to_json(s.k)},
           {"kr", to_json(s.kr)},
           {"certified", s.certified},
           {"certified_stable", certified_stable},
           {"certified_alpha", s.alpha},
           {"verdict", pl::to_string(o.decay.decide_on)},
           {"proved", fa.proved()},
           {"proved_margin", opt(fa.proof.margin)},
           {"sharpened_alpha", s.sharpened_alpha ? json(*s.sharpened_alpha) : json(nullptr)},
           {"margin", fa.margin ? json(*fa.margin) : json(nullptr)},
           {"max_eig_phi", fa.certificate.max_eig_phi},
           {"min_eig_ppos", fa.certificate.min_eig_ppos},
           {"orders", {s.orders.n1, s.orders.n2}},
           {"orders_rule", s.orders_rule},
           {"start_alpha", s.start_alpha ? json(*s.start_alpha) : json(nullptr)},
           {"rightmost_root", root_json(gk)},
           {"abscissa", std::isfinite(abscissa) ? json(abscissa) : json(nullptr)},
           {"stable", gk.stable()},
           {"Ms", gk.robustness.ms},
           {"Ms_target", p.ms_given ? json(p.design.target_ms) : json(nullptr)},
           {"Ms_constraint", use_ms},
           {"winding", gk.robustness.winding},
           {"assigned_residual", gk_residual},
           {"iterations", s.iterations},
           {"sdps", s.sdps},
           {"seconds", s.seconds},
           {"stop_reason", pl::to_string(s.stop_reason)},
           {"ms_phase_alpha", s.ms_phase_alpha ? json(*s.ms_phase_alpha) : json(nullptr)},
           {"ms_phase_stop", s.ms_phase_stop ? pl::to_string(*s.ms_phase_stop) : ""},
           {"history", history},
           {"k0_analysis", gain_json(g0)},
           {"k_analysis", gain_json(gk)},
           {"checks", checks},
           {"delay_scale", delay_scale}};
  result = std::move(out);
  return ok ? kExitOk : kExitFailure;
}

}  // namespace

void register_place(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "place",
      "LMI pole placement with a certificate for every unassigned root of the delayed loop "
      "(receptance stage k = k0 + V kr, then a Bessel-Legendre LK synthesis of kr)");
  struct Options {
    std::string file, json;
    Overrides ov;
  };
  auto opts = std::make_shared<Options>();
  cmd->add_option("FILE", opts->file, "TOML problem file (as for delaylmi receptance, plus an "
                                      "optional [placement] table; see README)")
      ->required();
  add_json_option(cmd, opts->json, "the results");
  cmd->add_option("--orders", opts->ov.orders, "Legendre orders N1,N2 or auto (placement.orders)");
  cmd->add_option("--max-iterations", opts->ov.max_iterations, "placement.max_iterations");
  cmd->add_option("--wall-seconds", opts->ov.wall_seconds, "placement.wall_seconds");
  cmd->add_option("--solver", opts->ov.solver, "SDP backend: delaylmi (default), csdp or sdpa");
  cmd->add_flag("--ms-constraint", opts->ov.ms_constraint, "Impose design.Ms in the synthesis");
  cmd->add_option("--verdict",
                  opts->ov.verdict,
                  "what decides the searches (alpha*(k0), the sharpening, the [check] gains, the "
                  "delay-scale interval): proved (default; exact statements about the matrices at "
                  "the returned point) or numeric (the floating-point certificate)")
      ->check(CLI::IsMember({"proved", "numeric"}));
  cmd->add_flag("--delay-scale,!--no-delay-scale", opts->ov.delay_scale,
                "Certified delay-scale interval of the design (spec section 5; on by default)");
  cmd->callback([opts] {
    run_command("place " + opts->file, opts->json,
                [&](json& result) { return run(opts->file, opts->json, opts->ov, result); });
  });
}

}  // namespace delaylmi::cli
