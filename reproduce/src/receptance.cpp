// Rows of `delaylmi reproduce` for the receptance method on the two-link flexible arm (Araújo
// et al., Appl. Sci. 11 (2021) 9907): published values from problems/flexarm next to the values
// computed in this run. Tolerances: gains ±1 unit of the 4th printed decimal; roots 0.2 % of
// |p| + 0.002 (the model reproduces the paper's frequencies to ≈0.05 %, docs/receptance.md §7).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "analysis/receptance/assignment.hpp"
#include "analysis/receptance/loop_gain.hpp"
#include "analysis/receptance/robust_design.hpp"
#include "analysis/receptance/spectrum.hpp"
#include "problems/flexarm/flexarm.hpp"
#include "reproduce/groups.hpp"

namespace delaylmi::reproduce {
namespace {

namespace rc = analysis::receptance;
namespace flexarm = problems::flexarm;
using cd = std::complex<double>;

// (Three decimals and ±: the table's format; gain_report.hpp's show() prints four and the sign.)
std::string show_root(cd s) {
  if (s.imag() == 0) return fmt::format("{:.3f}", s.real());
  return fmt::format("{:.3f}±{:.3f}j", s.real(), std::abs(s.imag()));
}

// Roots listed once per conjugate pair (upper half plane), in the spectrum's order.
std::string show_roots(const rc::Spectrum& s) {
  std::string out;
  for (const auto& r : s.roots) {
    if (r.s.imag() < 0) continue;
    out += (out.empty() ? "" : ", ") + show_root(r.s);
  }
  return out;
}

std::string show_gain(const Eigen::VectorXd& k, int decimals) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < k.size(); ++i)
    out += fmt::format("{}{:.{}f}", i ? ", " : "", k(i), decimals);
  return out + "]";
}

// Max distance from each published root to the nearest computed root, relative to the
// tolerance 0.2 % |p| + 0.002; and the computed roots the publication does not list.
struct RootMatch {
  double worst = 0;  // max |Δ| / tolerance
  double max_abs = 0;
  std::vector<cd> extra;
};
RootMatch match(const std::vector<cd>& published, const rc::Spectrum& s) {
  RootMatch m;
  std::vector<bool> used(s.roots.size(), false);
  for (const cd p : published) {
    double best = 1e300;
    std::size_t arg = 0;
    for (std::size_t i = 0; i < s.roots.size(); ++i) {
      const double d = std::abs(s.roots[i].s - p);
      if (d < best) {
        best = d;
        arg = i;
      }
    }
    if (!s.roots.empty()) used[arg] = true;
    m.max_abs = std::max(m.max_abs, best);
    m.worst = std::max(m.worst, best / (2e-3 * std::abs(p) + 2e-3));
  }
  for (std::size_t i = 0; i < s.roots.size(); ++i) {
    if (!used[i] && s.roots[i].s.imag() >= 0) m.extra.push_back(s.roots[i].s);
  }
  return m;
}

std::string modes(const rc::Spectrum& s) {
  std::string out;
  std::vector<rc::Root> roots = s.roots;
  std::sort(roots.begin(), roots.end(), [](const rc::Root& a, const rc::Root& b) {
    return std::abs(a.s) < std::abs(b.s);
  });
  for (const auto& r : roots) {
    if (r.s.imag() <= 0) continue;
    const double w = std::abs(r.s);
    out += fmt::format(
        "{}{:.3f} Hz/{:.3f}", out.empty() ? "" : ", ", w / (2 * std::numbers::pi), -r.s.real() / w);
  }
  return out;
}

struct Context {
  flexarm::FlexArmData data = flexarm::builtin_data();
  rc::SecondOrderSystem system = flexarm::model(data);
  rc::Delays delays = flexarm::delays(data);
  rc::Receptance receptance{system};
  rc::LoopGainGrid report{receptance, delays, rc::FrequencyGrid{.step = 0.01}};
};

}  // namespace

// Parses "−2.461±36.167j, −5±38.177j (unstable)" into roots (both members of each pair).
std::vector<std::complex<double>> parse_published_roots(const std::string& text) {
  std::vector<cd> out;
  std::string clean;
  int depth = 0;
  for (const char c : text) {
    depth += c == '(' ? 1 : (c == ')' ? -1 : 0);
    if (depth == 0 && c != ')') clean += c;
  }
  std::stringstream ss(clean);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    const auto pm = tok.find("±");
    if (pm == std::string::npos) {
      out.emplace_back(std::stod(tok), 0);
    } else {
      const double re = std::stod(tok.substr(0, pm));
      const double im = std::stod(tok.substr(pm + std::string("±").size()));
      out.emplace_back(re, im);
      out.emplace_back(re, -im);
    }
  }
  return out;
}

std::vector<Row> receptance_rows(const Options& options) {
  std::vector<Row> rows;
  const auto timed = [&](const std::function<Row()>& f) {
    const auto t0 = std::chrono::steady_clock::now();
    Row r;
    try {
      r = f();
    } catch (const std::exception& e) {
      r.status = Status::kFailed;
      r.computed = "-";
      r.note = e.what();
    }
    r.group = "receptance";
    r.seconds = seconds_since(t0);
    rows.push_back(r);
  };
  const Context ctx;
  const auto spectrum = [&](const Eigen::VectorXd& k) {
    return rc::delayed_spectrum(ctx.system, ctx.delays, k, {.check_nodes = 120});
  };
  const auto roots_row = [&](const std::string& quantity,
                             const std::string& published,
                             const rc::Spectrum& s,
                             const std::string& verdict) {
    Row r;
    r.quantity = quantity;
    r.published = published;
    const RootMatch m = match(parse_published_roots(published), s);
    r.computed = show_roots(s) + "; " + verdict;
    r.status = (m.worst <= 1 && s.count_verified()) ? Status::kOk : Status::kDiffers;
    r.note = fmt::format(
        "{} roots in Re s > -20 (argument principle {}); max |Δ| = {:.3f}",
        s.count(),
        s.argument_principle_count ? std::to_string(*s.argument_principle_count) : "n/a",
        m.max_abs);
    if (!m.extra.empty()) {
      std::string e;
      for (const cd x : m.extra) e += (e.empty() ? "" : ", ") + show_root(x);
      r.note +=
          fmt::format("; not in the paper's table: {} (docs/receptance.md §7: latent roots omitted there)", e);
    }
    return r;
  };

  timed([&] {
    Row r;
    r.quantity = "open-loop poles";
    r.published = ctx.data.open_loop_poles;
    std::vector<cd> p = rc::open_loop_poles(ctx.system);
    std::sort(p.begin(), p.end(), [](cd a, cd b) { return std::abs(a) < std::abs(b); });
    for (const cd q : p) {
      if (q.imag() > 0) r.computed += (r.computed.empty() ? "" : ", ") + show_root(q);
    }
    double worst = 0;
    for (const cd q : parse_published_roots(r.published)) {
      double best = 1e300;
      for (const cd x : p) best = std::min(best, std::abs(x - q));
      worst = std::max(worst, best / (2e-3 * std::abs(q) + 2e-3));
    }
    r.status = worst <= 1 ? Status::kOk : Status::kDiffers;
    r.note = "m1 = 0.030 and c22 = 3.0e-4 recovered (docs/receptance.md §7); mode 2 is 0.05 % off the paper's";
    return r;
  });

  for (const int n : {1, 2}) {
    const auto& tc = ctx.data.test_case(n);
    const std::string tcn = fmt::format("TC{}", n);
    const rc::Assignment a = rc::assign(ctx.receptance, ctx.delays, tc.poles);
    timed([&] {
      Row r;
      r.quantity = tcn + " k0 = [f0; g0]";
      r.published = tc.k0_printed;
      r.computed = show_gain(a.k0, 6);
      const Eigen::VectorXd pub =
          Eigen::Map<const Eigen::VectorXd>(tc.k0.data(), static_cast<Eigen::Index>(tc.k0.size()));
      const double d = (a.k0 - pub).cwiseAbs().maxCoeff();
      r.status = d <= 1e-4 + 1e-12 ? Status::kOk : Status::kDiffers;  // ±1 unit of the 4th decimal
      r.note = fmt::format("max |Δ| = {:.1e} (printed to 4 decimals)", d);
      return r;
    });
    timed([&] {
      const rc::Spectrum s = spectrum(a.k0);
      const rc::Robustness rob = rc::robustness(ctx.report, a.k0, tc.ms);
      double left = 0;
      for (const auto& c : rob.crossings) left = std::min(left, c.re_L);
      const std::string verdict = fmt::format(
          "{}, Ms = {:.2f}, Nyquist winding {}, leftmost crossing {:.3f} vs limit {:.4f}: {}",
          s.stable() ? "stable" : "unstable",
          rob.ms,
          rob.winding,
          left,
          rob.crossing_limit,
          rob.robust(tc.ms) ? "robust" : "not robust");
      return roots_row(tcn + " roots with k0", tc.roots_k0, s, verdict);
    });
    Eigen::VectorXd k =
        Eigen::Map<const Eigen::VectorXd>(tc.k.data(), static_cast<Eigen::Index>(tc.k.size()));
    if (!tc.k_recovered.empty()) {
      timed([&] {
        // The OCR garbled g: complete it from G [f; g] = y with the published f.
        const Eigen::MatrixXd& G = a.system.G;
        const Eigen::Vector2d f(tc.k[0], tc.k[1]);
        const Eigen::VectorXd g = G.rightCols(2).lu().solve(a.system.y - G.leftCols(2) * f);
        k.tail(2) = g;
        Row r;
        r.quantity = tcn + " robust g (from G k = y)";
        r.published = tc.k_printed;
        r.computed = fmt::format("g = {}", show_gain(g, 4));
        r.status = Status::kNotReproducible;
        r.reason = "(docs/receptance.md §7: g garbled)";
        r.note = "g completed from the assignment with the published f";
        return r;
      });
    }
    timed([&] {
      const rc::Robustness rob = rc::robustness(ctx.report, k, tc.ms);
      Row r;
      r.quantity = tcn + " Ms of the published k";
      r.published = fmt::format("{} (target)", tc.ms);
      r.computed = fmt::format("{:.4f}; crossings {}, winding {}",
                               rob.ms,
                               rob.crossings_ok ? "ok" : "violated",
                               rob.winding);
      r.status = std::abs(rob.ms - tc.ms) <= 1e-3 * tc.ms && rob.crossings_ok && rob.winding == 0
                     ? Status::kOk
                     : Status::kDiffers;
      r.note = "k printed to 4 decimals";
      return r;
    });
    timed([&] {
      const rc::Spectrum s = spectrum(k);
      return roots_row(
          tcn + " roots with the published k", tc.roots_k, s, s.stable() ? "stable" : "unstable");
    });
    timed([&] {
      const rc::Spectrum s = spectrum(k);
      Row r;
      r.quantity = tcn + " closed-loop modes with k";
      r.published = tc.modes_k;
      r.computed = modes(s);
      r.status = Status::kDiffers;
      r.note =
          "from the computed roots; the paper's damping ratios are rounded differently (docs/receptance.md §7)";
      return r;
    });
    std::vector<rc::OptimizerKind> kinds{rc::OptimizerKind::kGeneticAlgorithm};
    if (!options.quick) {
      kinds.push_back(rc::OptimizerKind::kIpopt);
      kinds.push_back(rc::OptimizerKind::kNlopt);
    }
    for (const auto kind : kinds) {
      timed([&] {
        rc::DesignSettings ds;
        ds.target_ms = tc.ms;
        ds.seed = 1;
        const rc::Design d = rc::design_robust_gain(ctx.receptance, ctx.delays, a, kind, ds);
        const rc::Spectrum s = spectrum(d.k);
        Row r;
        r.quantity = fmt::format("{} robust design ({}, seed 1)", tcn, rc::to_string(kind));
        r.published = fmt::format("Ms = {}, stable", tc.ms);
        r.computed = fmt::format("Ms = {:.5f}, {}; k = {}; roots {}",
                                 d.robustness.ms,
                                 s.stable() ? "stable" : "unstable",
                                 show_gain(d.k, 4),
                                 show_roots(s));
        r.status = d.target_met && s.stable() ? Status::kOk : Status::kFailed;
        r.note = fmt::format("{} evaluations; k is not unique (a 1-D curve, docs/receptance.md §3)",
                             d.outcome.evaluations);
        return r;
      });
    }
  }
  timed([&] {
    const rc::Assignment a =
        rc::assign(ctx.receptance, rc::Delays{0, 0}, ctx.data.delay_neglecting_poles);
    const rc::Spectrum s = spectrum(a.k0);
    Row r;
    r.quantity = "delay-neglecting full design (TC1 poles, tau = 0)";
    r.published = ctx.data.delay_neglecting_published;
    r.computed = fmt::format("k = {}; rightmost {}: {}",
                             show_gain(a.k0, 4),
                             show_root(s.roots.front().s),
                             s.stable() ? "stable" : "unstable");
    r.status = s.stable() ? Status::kDiffers : Status::kOk;
    r.note = "Sec. 4.2.1 remark";
    return r;
  });
  return rows;
}

}  // namespace delaylmi::reproduce
