// Rows of `delaylmi reproduce` for the LMI pole placement (issue 6, spec
// docs/lmi-placement.md) on the two test cases of the flexible arm: the paper's robust gain
// (Araújo et al. 2021: decay rate from its published roots, Ms target) next to the LMI design
// computed in this run (certified α, true decay rate from the spectrum, Ms). The spec's own LMI
// reference values (§6.3, cvxopt) are given in the note.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "analysis/placement/bessel_legendre_analysis.hpp"
#include "analysis/placement/synthesis.hpp"
#include "analysis/receptance/assignment.hpp"
#include "analysis/receptance/loop_gain.hpp"
#include "analysis/receptance/spectrum.hpp"
#include "problems/flexarm/flexarm.hpp"
#include "reproduce/groups.hpp"

namespace delaylmi::reproduce {
namespace {

namespace rc = analysis::receptance;
namespace pl = analysis::placement;
namespace flexarm = problems::flexarm;

struct SpecReference {
  double alpha;  // certified α of the spec's LMI design
  double decay;  // its true decay rate
  double ms;
};

std::string show_alpha(const std::optional<double>& a) {
  return a ? fmt::format("{:.4f} 1/s", *a) : std::string("none");
}

}  // namespace

std::vector<Row> placement_rows(const Options& options) {
  std::vector<Row> rows;
  const auto data = flexarm::builtin_data();
  const rc::SecondOrderSystem plant = flexarm::model(data);
  const rc::Delays delays = flexarm::delays(data);
  const rc::Receptance rec(plant);
  const pl::ScaledModel model = pl::ScaledModel::build(plant, delays);
  const rc::LoopGainGrid grid(rec, delays, rc::FrequencyGrid{.step = 0.01});
  rc::SpectrumSettings spectrum;
  spectrum.sigma = -60;

  for (const int tc : {2, 1}) {
    const flexarm::TestCase& t = data.test_case(tc);
    const Eigen::VectorXd k_pub =
        Eigen::Map<const Eigen::VectorXd>(t.k.data(), static_cast<Eigen::Index>(t.k.size()));
    std::vector<std::complex<double>> roots_pub = parse_published_roots(t.roots_k);
    double pub_decay = 1e300;
    for (const auto& s : roots_pub) pub_decay = std::min(pub_decay, -s.real());
    const std::string group = fmt::format("LMI placement TC{}", tc);

    if (options.quick) {
      // Smoke: the analysis LMI of the published gain at (2,1) (docs/lmi-placement.md §6.1: μ = 0.1022 / 0.1283).
      const auto t0 = std::chrono::steady_clock::now();
      const pl::AnalysisReport r = pl::analyse(model, k_pub, {});
      const double spec_mu = tc == 1 ? 0.1022 : 0.1283;
      Row row{group,
                   "margin mu of the published robust k, orders (2,1)",
                   "-",
                   r.margin ? fmt::format("{:.4f}", *r.margin) : "failed",
                   r.certified() && r.margin && std::abs(*r.margin - spec_mu) <= 2e-4
                       ? Status::kOk
                       : Status::kDiffers,
                   "",
                   seconds_since(t0),
                   fmt::format("certified: {}; proved: {}; docs/lmi-placement.md §6.1: {:.4f}",
                               r.certified(),
                               r.proved(),
                               spec_mu)};
      rows.push_back(row);
      continue;
    }

    // The paper's robust gain: its certified α at (2,1).
    const auto t_pub = std::chrono::steady_clock::now();
    const pl::DecayRateReport d_pub = pl::max_certified_decay_rate(model, k_pub, {});
    const rc::Robustness rob_pub = rc::robustness(grid, k_pub, t.ms);
    const bool lower = d_pub.alpha && *d_pub.alpha < pub_decay;
    rows.push_back({group,
                    "certified decay rate of the paper's robust k, (2,1)",
                    fmt::format("decay {:.3f} 1/s (from its roots)", pub_decay),
                    d_pub.alpha ? fmt::format("{:.4f} 1/s {}",
                                              *d_pub.alpha,
                                              d_pub.at_alpha.proved() ? "proved" : "certified")
                                : "none",
                    lower ? Status::kOk : Status::kDiffers,
                    lower ? "(lower bound)" : "",
                    seconds_since(t_pub),
                    fmt::format("docs/lmi-placement.md §6.1: {} 1/s; Ms of this k {:.3f}; largest "
                                "alpha tested with a proved certificate {}, with a numerically "
                                "verified one {} ({} SDPs)",
                                tc == 1 ? "4.737" : "3.835",
                                rob_pub.ms,
                                show_alpha(d_pub.alpha_proved),
                                show_alpha(d_pub.alpha_numeric),
                                d_pub.sdps)});

    // The LMI design from k0 (the spec's orders: (1,1) for TC2, (2,1) for TC1; §6.3).
    const auto t0 = std::chrono::steady_clock::now();
    const rc::Assignment a = rc::assign(rec, delays, t.poles);
    pl::SynthesisOptions o;
    o.orders = tc == 2 ? pl::LegendreOrders{1, 1} : pl::LegendreOrders{2, 1};
    const pl::SynthesisReport s = pl::synthesise(model, a.k0, a.V, o);
    const rc::Spectrum sp = rc::delayed_spectrum(plant, delays, s.k, spectrum);
    const rc::Robustness rob = rc::robustness(grid, s.k, t.ms);
    const double seconds = seconds_since(t0);
    const SpecReference ref = tc == 2 ? SpecReference{3.942, 3.949, 1.840}
                                      : SpecReference{4.621, 5.000, 2.195};
    const double decay = -sp.abscissa();
    const double alpha = std::max(s.alpha, s.sharpened_alpha.value_or(s.alpha));
    const bool confirmed = s.certified && s.alpha > 0 && sp.stable() && alpha < decay;
    rows.push_back(
        {group,
         "LMI design: certified alpha / true decay rate",
         fmt::format("paper's robust k: decay {:.3f} 1/s", pub_decay),
         fmt::format("{:.4f} / {:.4f} 1/s", alpha, decay),
         confirmed ? Status::kOk : Status::kFailed,
         confirmed ? "(certified, spectrum agrees)" : "",
         seconds,
         fmt::format("orders ({},{}), {} iterations, {} SDPs; |Gk - y| = {:.1e}; certificate at "
                     "alpha {:.4f}: {}; docs/lmi-placement.md §6: {:.3f} / {:.3f}",
                     s.orders.n1,
                     s.orders.n2,
                     s.iterations,
                     s.sdps,
                     (a.system.G * s.k - a.system.y).norm(),
                     s.alpha,
                     s.final_analysis.proved()  ? "proved"
                     : s.final_analysis.certified() ? "numerically verified"
                                                    : "none",
                     ref.alpha,
                     ref.decay)});
    rows.push_back({group,
                    "LMI design: Ms (not imposed)",
                    fmt::format("paper's target {:g}", t.ms),
                    fmt::format("{:.3f}", rob.ms),
                    rob.ms <= t.ms ? Status::kOk : Status::kDiffers,
                    rob.ms <= t.ms ? "(meets the target)" : "(above the target)",
                    0,
                    fmt::format("docs/lmi-placement.md §6: {:.3f}; the paper's robust k has Ms {:.3f}",
                                ref.ms,
                                rob_pub.ms)});
    if (rob.ms <= t.ms) continue;
    // Ms above the target: the same synthesis with Ms imposed (linearised rows, then the Ms
    // phase of synthesis.hpp), on the report grid's default spacing.
    const auto t_ms = std::chrono::steady_clock::now();
    pl::SynthesisOptions om = o;
    const rc::LoopGainGrid ms_grid(rec, delays, rc::FrequencyGrid{});
    om.ms = pl::MsConstraint{.target = t.ms, .rows = ms_grid.rows()};
    const pl::SynthesisReport sm = pl::synthesise(model, a.k0, a.V, om);
    const rc::Spectrum spm = rc::delayed_spectrum(plant, delays, sm.k, spectrum);
    const rc::Robustness robm = rc::robustness(grid, sm.k, t.ms);
    const double alpha_m = std::max(sm.alpha, sm.sharpened_alpha.value_or(sm.alpha));
    const bool ok_m = sm.certified && sm.alpha > 0 && spm.stable() && alpha_m < -spm.abscissa() &&
                      robm.ms <= t.ms;
    rows.push_back(
        {group,
         "LMI design with Ms imposed: Ms / certified alpha",
         fmt::format("paper's robust k: Ms {:.3f} / {:.4f} 1/s certified", rob_pub.ms,
                     d_pub.alpha.value_or(std::nan(""))),
         fmt::format("{:.3f} / {:.4f} 1/s", robm.ms, alpha_m),
         ok_m ? Status::kOk : Status::kDiffers,
         ok_m ? "(meets the target, certified)" : "",
         seconds_since(t_ms),
         fmt::format("Ms phase at alpha_fix {:.4f}: {}; true decay {:.4f}; {} iterations, {} SDPs "
                     "(not in the spec's reference runs)",
                     sm.ms_phase_alpha.value_or(std::nan("")),
                     sm.ms_phase_stop ? pl::to_string(*sm.ms_phase_stop) : "not run",
                     -spm.abscissa(),
                     sm.iterations,
                     sm.sdps)});
  }
  return rows;
}

}  // namespace delaylmi::reproduce
