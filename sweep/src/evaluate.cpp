// One point of a sweep: the command's analysis of the problem file at that point
// (sweep/sweep.hpp).
#include <sweep/sweep.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <new>
#include <stdexcept>

#include <fmt/format.h>

#include <analysis/delay/delay_system_analysis.hpp>
#include <analysis/delay/teleoperation_lk.hpp>
#include <analysis/placement/bessel_legendre_analysis.hpp>
#include <lmi/solve.hpp>
#include <problems/delay_system/delay_system_problem.hpp>
#include <problems/flexarm/receptance_problem.hpp>
#include <problems/teleoperation/lmi_data.hpp>
#include <problems/teleoperation/teleoperation_problem.hpp>

namespace delaylmi::sweep {
namespace {

namespace dl = analysis::delay;
namespace tp = problems::teleoperation;
namespace ds = problems::delay_system;

/// The options `delaylmi teleop` uses for a file with its defaults: the improved lemma, the
/// file's delay convention, ε = 0 with the margin on X1, X2, LMI (9) on, the in-house solver.
dl::LkOptions teleop_options(const tp::TeleoperationProblem& problem, const SweepSpec& spec) {
  dl::LkOptions o;
  o.convention = tp::lmi_convention(problem.convention);
  o.decide_on = spec.numeric_verdict ? dl::Evidence::kNumeric : dl::Evidence::kProved;
  return o;
}

void max_delay_point(const SweepSpec& spec, const tp::TeleoperationProblem& problem,
                     PointResult& r) {
  const tp::LmiDataWithBounds lmi = tp::lmi_data(problem);
  dl::BisectionSettings b;
  b.tolerance = spec.tolerance;
  const dl::MaxDelayResult m = dl::max_delay(lmi.data, teleop_options(problem, spec), b);
  r.sdps = static_cast<int>(m.steps.size());
  const auto opt = [&](bool engaged, double v) {
    return engaged ? std::optional<double>(v) : std::nullopt;
  };
  r.values = {opt(m.found, m.max_delay),
              m.max_delay_proved,
              m.max_delay_numeric,
              opt(m.found, m.infeasible_above),
              m.found ? m.at_bound.verified_margin : std::nullopt,
              m.found ? m.at_bound.proved_margin : std::nullopt};
  r.certificate = !m.found                        ? "none"
                  : m.at_bound.proved_feasible    ? "proved"
                  : m.at_bound.numerically_feasible ? "numeric"
                                                    : "none";
  if (!m.found) r.error = m.message;
}

void doa_point(const SweepSpec& spec, const tp::TeleoperationProblem& problem, PointResult& r) {
  const tp::LmiDataWithBounds lmi = tp::lmi_data(problem);
  const dl::DoaResult d =
      dl::domain_of_attraction(lmi.data, spec.delay, teleop_options(problem, spec));
  r.sdps = 1;
  r.values = {d.certified ? std::optional<double>(d.delta_max) : std::nullopt,
              d.delta_max_proved,
              d.certified ? std::optional<double>(d.omega_bar) : std::nullopt};
  r.certificate = d.proved ? "proved" : d.certified ? "numeric" : "none";
  if (!d.certified) r.error = d.message;
}

/// `delaylmi delay` with the file's orders, start delay and tolerance (the power-law search):
/// the certified range of the highest order, with the exact delay margin beside it.
void delay_point(const std::string& text, const std::string& origin, PointResult& r) {
  const ds::DelaySystemProblem problem = ds::parse_delay_system(text, origin);
  dl::DelaySystemOptions o;
  o.orders = problem.orders;
  o.search.start_delay = problem.start_delay;
  o.search.tolerance = problem.tolerance;
  const dl::DelaySystemReport report = dl::analyse_delay_system(problem.system, o);
  r.sdps = report.delay_independent_lmi ? 1 : 0;
  const dl::HierarchyRow* top = nullptr;
  for (const dl::HierarchyRow& row : report.rows) {
    r.sdps += row.bound.sdps;
    if (top == nullptr || row.bound.order > top->bound.order) top = &row;
  }
  r.values[3] = report.exact.delay_margin;
  if (top == nullptr) return;
  const dl::HierarchyBound& b = top->bound;
  r.values[2] = static_cast<double>(b.order);
  if (b.certified_at_start) {
    r.values[0] = b.upper.certified;
    if (b.lower) r.values[1] = b.lower->certified;
    r.values[4] = top->gap_percent;
  }
  const dl::HierarchyTest& t = b.upper.at_certified;
  r.certificate = !b.certified_at_start || !b.upper.certified ? "none"
                  : t.proved_feasible                         ? "proved"
                  : t.numerically_feasible                    ? "numeric"
                                                              : "none";
  if (r.certificate == "none") {
    r.error = b.message.empty() ? fmt::format("order {}: no delay certified", b.order) : b.message;
  }
}

/// `delaylmi place`'s analysis of a fixed gain: the largest decay rate α certified by the
/// Bessel–Legendre LMIs for the file's first [check] gain, at the file's [placement] orders
/// ((2,1) for "auto") and with its solver. The search decides on the proof of
/// docs/lmi-placement.md §3.5 ("proved"), or with verdict = "numeric" on its floating-point
/// check ("numeric").
void place_point(const SweepSpec& spec, const std::string& text, const std::string& origin,
                 const std::filesystem::path& base, PointResult& r) {
  namespace pl = analysis::placement;
  const problems::flexarm::ReceptanceProblem p =
      problems::flexarm::parse_receptance_problem(text, origin, base);
  if (!p.plant) {
    throw std::invalid_argument(fmt::format(
        "{}: place sweeps need a modal [plant] model (a measured receptance has none)", origin));
  }
  if (p.check_gains.empty()) {
    throw std::invalid_argument(fmt::format(
        "{}: place sweeps analyse the first gain of [check] k, and the file has none", origin));
  }
  const std::vector<double>& gain = p.check_gains.front();
  const Eigen::VectorXd k =
      Eigen::Map<const Eigen::VectorXd>(gain.data(), static_cast<Eigen::Index>(gain.size()));
  const pl::ScaledModel model = pl::ScaledModel::build(*p.plant, p.delays);
  pl::AnalysisOptions o;
  if (p.placement.orders) o.orders = {(*p.placement.orders)[0], (*p.placement.orders)[1]};
  o.solve.backend = lmi::parse_backend(p.placement.solver);
  pl::DecayRateOptions search;
  search.decide_on = spec.numeric_verdict ? pl::Evidence::kNumeric : pl::Evidence::kProved;
  const pl::DecayRateReport d = pl::max_certified_decay_rate(model, k, o, search);
  r.sdps = d.sdps;
  r.values = {d.alpha,
              d.alpha_proved,
              d.alpha_numeric,
              d.upper,
              static_cast<double>(o.orders.n1),
              static_cast<double>(o.orders.n2),
              d.alpha ? d.at_alpha.proof.margin : std::nullopt};
  r.certificate = !d.alpha                ? "none"
                  : d.at_alpha.proved()   ? "proved"
                  : d.at_alpha.certified() ? "numeric"
                                           : "none";
  if (!d.alpha) r.error = "no decay rate certified down to the search's limit";
}

}  // namespace

std::string_view to_string(PointStatus s) {
  switch (s) {
    case PointStatus::kOk: return "ok";
    case PointStatus::kInvalidInput: return "invalid_input";
    case PointStatus::kFailed: return "failed";
  }
  return "?";
}

std::optional<PointStatus> point_status_from_string(std::string_view s) {
  for (const PointStatus p : {PointStatus::kOk, PointStatus::kInvalidInput, PointStatus::kFailed}) {
    if (to_string(p) == s) return p;
  }
  return std::nullopt;
}

std::vector<std::string> value_columns(Command c) {
  switch (c) {
    case Command::kTeleopMaxDelay:
      return {"max_delay", "max_delay_proved", "max_delay_numeric", "infeasible_above",
              "margin_at_bound", "proved_margin"};
    case Command::kTeleopDoa: return {"delta_max", "delta_max_proved", "omega_bar"};
    case Command::kDelay:
      return {"max_delay", "min_delay", "order", "exact_delay_margin", "gap_percent"};
    case Command::kPlace:
      return {"certified_alpha", "alpha_proved", "alpha_numeric", "alpha_not_certified",
              "order_1", "order_2", "proved_margin"};
  }
  return {};
}

Headline headline(Command c) {
  switch (c) {
    case Command::kTeleopMaxDelay: return {0, "max delay [s]"};
    case Command::kTeleopDoa: return {0, "delta_max"};
    case Command::kDelay: return {0, "certified max delay (highest order)"};
    case Command::kPlace: return {0, "certified decay rate alpha [1/s]"};
  }
  return {};
}

PointResult evaluate_point(const SweepSpec& spec, std::size_t index) {
  const auto t0 = std::chrono::steady_clock::now();
  PointResult r;
  r.index = index;
  r.coordinates = spec.coordinates(index);
  r.values.assign(value_columns(spec.command).size(), std::nullopt);
  try {
    const std::string text = point_problem_text(spec, r.coordinates);
    const std::string origin = fmt::format("{} (point {})", spec.origin, index);
    if (spec.command == Command::kDelay) {
      delay_point(text, origin, r);
    } else if (spec.command == Command::kPlace) {
      place_point(spec, text, origin, std::filesystem::path(spec.origin).parent_path(), r);
    } else {
      const tp::TeleoperationProblem problem = tp::parse_teleoperation(text, origin);
      if (spec.command == Command::kTeleopMaxDelay) {
        max_delay_point(spec, problem, r);
      } else {
        doa_point(spec, problem, r);
      }
    }
  } catch (const std::invalid_argument& e) {
    r.status = PointStatus::kInvalidInput;
    r.error = e.what();
  } catch (const std::bad_alloc&) {
    r.status = PointStatus::kFailed;
    r.error = "out of memory";
  } catch (const std::exception& e) {
    r.status = PointStatus::kFailed;
    r.error = e.what();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace delaylmi::sweep
