// Rows of `delaylmi reproduce` for the teleoperation case (issue 4): the published numbers of
// de Lima & Souza next to what the printed theorem gives (docs/teleoperation.md §6).
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/core.h>

#include <analysis/delay/teleoperation_lk.hpp>
#include <problems/teleoperation/lmi_data.hpp>
#include <problems/teleoperation/teleoperation_problem.hpp>

#include "reproduce/groups.hpp"

namespace delaylmi::reproduce {
namespace {

namespace dl = analysis::delay;
namespace tp = problems::teleoperation;

constexpr const char* kNotReproducibleReason =
    "from the printed theorem (docs/teleoperation.md §6)";

// Which kind of certificate a number rests on.
std::string evidence(const dl::DelayTest& t) {
  if (t.proved_margin)
    return fmt::format("proved, margin >= {:.1e} at the bound", *t.proved_margin);
  return fmt::format("numerically verified only, margin {:.1e} at the bound",
                     t.verified_margin.value_or(NAN));
}

}  // namespace

std::vector<Row> teleop_rows(const Options& options) {
  std::vector<Row> rows;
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
    Row row;
    row.group = "teleoperation";
    row.quantity = quantity;
    row.published = published;
    row.computed = r.found ? fmt::format("{:.4f} s", r.max_delay) : "failed";
    row.seconds = seconds_since(t0);
    if (!r.found) {
      row.status = Status::kFailed;
      row.note = r.message;
    } else if (paper_mode && lemma == dl::Lemma::kClassical) {
      // The paper-matching mode: 1.3990 ± 0.0010 s (the bound is defined to ±1e-3 s).
      const bool ok = std::abs(r.max_delay - 1.3990) <= 1e-3 + b.tolerance;
      row.status = ok ? Status::kOk : Status::kDiffers;
      if (ok) row.reason = "(paper mode)";
      row.note = "epsilon = 1e-6 strictness boundary: an artifact of the margin "
                 "(docs/teleoperation.md §6); " + evidence(r.at_bound);
    } else {
      row.status = Status::kNotReproducible;
      row.reason = kNotReproducibleReason;
      row.note =
          paper_mode
              ? "paper mode (epsilon = 1e-6) gives the same bound for both lemmas; " +
                    evidence(r.at_bound)
              : fmt::format("epsilon = 0, {}; LMI (9) gap (docs/teleoperation.md §6); the "
                            "printed theorem gives 4.00 s",
                            evidence(r.at_bound));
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
    Row row;
    row.group = "teleoperation";
    row.quantity = quantity;
    row.published = published;
    row.computed = r.certified ? fmt::format("{:.4f}", r.delta_max) : "failed";
    row.status = r.certified ? Status::kNotReproducible : Status::kFailed;
    if (r.certified) row.reason = kNotReproducibleReason;
    row.note = !r.certified ? r.message
               : r.delta_max_proved
                   ? fmt::format("proved: delta_max >= {:.6f} (every LMI proved at the point); the "
                                 "printed theorem gives 1.7495 / 1.7381",
                                 *r.delta_max_proved)
                   : std::string("numerically verified only (every LMI re-checked in double); "
                                 "the printed theorem gives 1.7495 / 1.7381");
    row.seconds = seconds_since(t0);
    rows.push_back(row);
  };
  doa(dl::Lemma::kImproved, 1.3997, "delta_max at 1.3997 s, Theorem 1", "1.0551");
  doa(dl::Lemma::kClassical, 1.3997, "delta_max at 1.3997 s, baseline", "1.0161");
  doa(dl::Lemma::kImproved, 1.4690, "delta_max, cyclic ramp 1.4690 s", "0.9194");
  return rows;
}

}  // namespace delaylmi::reproduce
