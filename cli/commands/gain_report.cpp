// The report of one gain of the two-link-arm commands (see gain_report.hpp).
#include "commands/gain_report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "commands/commands.hpp"

namespace delaylmi::cli {

namespace rc = analysis::receptance;
using cd = std::complex<double>;
using nlohmann::json;

std::string show(cd s) {
  if (s.imag() == 0) return fmt::format("{:.4f}", s.real());
  return fmt::format("{:.4f}{}{:.4f}j", s.real(), s.imag() < 0 ? "-" : "+", std::abs(s.imag()));
}

std::string show_vector(const Eigen::VectorXd& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += fmt::format("{}{:.6f}", i ? ", " : "", v(i));
  return out + "]";
}

json to_json(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

GainReport analyse(const std::string& label,
                   const Eigen::VectorXd& k,
                   const rc::Receptance& rec,
                   const rc::Delays& delays,
                   const rc::Assignment& a,
                   const rc::LoopGainGrid& report,
                   const problems::flexarm::ReceptanceProblem& p) {
  GainReport g;
  g.label = label;
  g.k = k;
  g.robustness = rc::robustness(report, k, p.design.target_ms);
  if (rec.model() != nullptr)
    g.spectrum = rc::delayed_spectrum(*rec.model(), delays, k, p.spectrum);
  for (const cd s : a.system.poles) {
    const cd v = 1.0 - (rc::assignment_row(rec, delays, s) * k.cast<cd>())(0);
    g.max_assigned_residual = std::max(g.max_assigned_residual, std::abs(v));
  }
  return g;
}

namespace {

json crossings_json(const rc::Robustness& r) {
  json c = json::array();
  for (const auto& x : r.crossings) c.push_back({x.omega, x.re_L});
  return c;
}

}  // namespace

json gain_json(const GainReport& g) {
  json j{{"k", to_json(g.k)},
         {"Ms", g.robustness.ms},
         {"omega_at_Ms", g.robustness.omega_at_ms},
         {"winding", g.robustness.winding},
         {"winding_reliable", g.robustness.winding_reliable},
         {"crossings", crossings_json(g.robustness)},
         {"crossings_ok", g.robustness.crossings_ok},
         {"stable", g.stable()},
         {"max_assigned_residual", g.max_assigned_residual}};
  json roots = json::array();
  if (g.spectrum) {
    for (const auto& r : g.spectrum->roots) roots.push_back({r.s.real(), r.s.imag()});
    j["root_count_verified"] = g.spectrum->count_verified();
    j["argument_principle_count"] = g.spectrum->argument_principle_count
                                        ? json(*g.spectrum->argument_principle_count)
                                        : json(nullptr);
    if (!g.spectrum->note.empty()) j["spectrum_note"] = g.spectrum->note;
  } else {
    j["spectrum_note"] =
        "no model: the delayed spectrum needs M, C, K; stability from the Nyquist winding";
  }
  j["roots"] = roots;
  return j;
}

std::optional<double> ms_target(const problems::flexarm::ReceptanceProblem& p) {
  return p.ms_given ? std::optional<double>(p.design.target_ms) : std::nullopt;
}

void print_gain(const GainReport& g, std::optional<double> target_ms) {
  const auto& r = g.robustness;
  fmt::print("{}: k = {}\n", g.label, show_vector(g.k));
  fmt::print("  assigned-pole residual max |1 - a(p)k| = {:.2e}\n", g.max_assigned_residual);
  const auto left = std::min_element(
      r.crossings.begin(), r.crossings.end(), [](const rc::Crossing& a, const rc::Crossing& b) {
        return a.re_L < b.re_L;
      });
  fmt::print(
      "  Ms = {:.5f} at {:.3f} rad/s ({}), {} real-axis crossings, leftmost Re L = {:.4f} "
      "at {:.3f} rad/s "
      "(limit {:.4f}: {}), Nyquist winding {}{}\n",
      r.ms,
      r.omega_at_ms,
      target_ms ? fmt::format("target {}", *target_ms) : std::string("no Ms target given"),
      r.crossings.size(),
      left->re_L,
      left->omega,
      r.crossing_limit,
      r.crossings_ok ? "ok" : "violated",
      r.winding,
      r.winding_reliable ? "" : " (unreliable: |L| not small at the grid's end)");
  if (g.spectrum) {
    const auto& s = *g.spectrum;
    fmt::print("  roots in Re s > {} ({}, argument principle {}): ",
               s.sigma,
               s.count(),
               s.argument_principle_count ? std::to_string(*s.argument_principle_count) : "n/a");
    for (std::size_t i = 0; i < s.roots.size(); ++i)
      fmt::print("{}{}", i ? ", " : "", show(s.roots[i].s));
    fmt::print(
        "\n  {}{}\n", g.stable() ? "stable" : "UNSTABLE", s.note.empty() ? "" : "; " + s.note);
  } else {
    fmt::print("  no model: stability from the Nyquist winding only: {}\n",
               g.stable() ? "stable" : "UNSTABLE");
  }
}

}  // namespace delaylmi::cli
