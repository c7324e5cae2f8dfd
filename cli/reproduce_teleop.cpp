// Rows of `delaylmi reproduce` for the teleoperation case (issue 4): the published numbers of
// de Lima & Souza next to what the printed theorem gives (spec lk_teleoperation.md §6, §11).
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/core.h>

#include <analysis/delay/teleoperation_lk.hpp>
#include <problems/teleoperation/lmi_data.hpp>
#include <problems/teleoperation/teleoperation_problem.hpp>

#include "reproduce_rows.hpp"

namespace delaylmi::cli {
namespace {

namespace dl = analysis::delay;
namespace tp = problems::teleoperation;

constexpr const char* kNotReproducible = "not reproducible from the printed theorem (spec §11)";

}  // namespace

std::vector<ReproRow> teleop_rows(const ReproOptions& options) {
  std::vector<ReproRow> rows;
  const auto t_data = std::chrono::steady_clock::now();
  const tp::LmiDataWithBounds lmi = tp::lmi_data(tp::paper_teleoperation());
  (void)seconds_since(t_data);
  dl::BisectionSettings b;
  b.tolerance = options.quick ? 1e-2 : 1e-4;

  auto bound = [&](dl::Lemma lemma,
                   double eps,
                   const std::string& quantity,
                   const std::string& published,
                   bool paper_mode) {
    dl::LkOptions o;
    o.lemma = lemma;
    o.strictness.epsilon = eps;
    const auto t0 = std::chrono::steady_clock::now();
    const dl::MaxDelayResult r = dl::max_delay(lmi.data, o, b);
    ReproRow row;
    row.group = "teleoperation";
    row.quantity = quantity;
    row.published = published;
    row.computed = r.found ? fmt::format("{:.4f} s", r.max_delay) : "failed";
    row.seconds = seconds_since(t0);
    if (!r.found) {
      row.status = "failed";
      row.note = r.message;
    } else if (paper_mode && lemma == dl::Lemma::kClassical) {
      // The spec's paper-matching mode: 1.3990 ± 0.0010 s (the bound is defined to ±1e-3 s).
      row.status =
          std::abs(r.max_delay - 1.3990) <= 1e-3 + b.tolerance ? "ok (paper mode)" : "differs";
      row.note = "epsilon = 1e-6 strictness boundary: an artifact of the margin (spec §11)";
    } else {
      row.status = kNotReproducible;
      row.note =
          paper_mode
              ? "paper mode (epsilon = 1e-6) gives the same bound for both lemmas"
              : fmt::format(
                    "certified (epsilon = 0, margin {:.1e} at the bound; LMI (9) gap, spec §11); "
                    "spec reconstruction 4.00 s",
                    r.at_bound.verified_margin.value_or(NAN));
    }
    rows.push_back(row);
  };
  bound(dl::Lemma::kImproved, 0, "max delay, Theorem 1 (epsilon = 0)", "1.4690 s", false);
  bound(dl::Lemma::kClassical, 0, "max delay, baseline (epsilon = 0)", "1.3997 s", false);
  bound(dl::Lemma::kClassical, 1e-6, "max delay, baseline (paper mode)", "1.3997 s", true);
  bound(dl::Lemma::kImproved, 1e-6, "max delay, Theorem 1 (paper mode)", "1.4690 s", true);

  auto doa = [&](dl::Lemma lemma,
                 double delay,
                 const std::string& quantity,
                 const std::string& published) {
    dl::LkOptions o;
    o.lemma = lemma;
    const auto t0 = std::chrono::steady_clock::now();
    const dl::DoaResult r = dl::domain_of_attraction(lmi.data, delay, o);
    ReproRow row;
    row.group = "teleoperation";
    row.quantity = quantity;
    row.published = published;
    row.computed = r.certified ? fmt::format("{:.4f}", r.delta_max) : "failed";
    row.status = r.certified ? kNotReproducible : "failed";
    row.note =
        r.certified
            ? "certified (epsilon = 0; every LMI re-verified); spec reconstruction 1.7495 / 1.7381"
            : r.message;
    row.seconds = seconds_since(t0);
    rows.push_back(row);
  };
  doa(dl::Lemma::kImproved, 1.3997, "delta_max at 1.3997 s, Theorem 1", "1.0551");
  doa(dl::Lemma::kClassical, 1.3997, "delta_max at 1.3997 s, baseline", "1.0161");
  doa(dl::Lemma::kImproved, 1.4690, "delta_max, cyclic ramp 1.4690 s", "0.9194");
  return rows;
}

}  // namespace delaylmi::cli
