#include <sdp/problem.hpp>
#include <sdp/settings.hpp>

#include <cmath>

#include <fmt/core.h>

namespace delaylmi::sdp {

namespace {
/// Every tolerance is relative: above 1e-2 a verdict means nothing (at 0.9 the zero point
/// "solves" most problems), and below ~1e-14 rounding alone exceeds it.
constexpr double kMaxTolerance = 1e-2;

void require_tolerance(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0 && v <= kMaxTolerance)) {
    throw InvalidInput(fmt::format(
        "Settings::{} = {:g}: expected a relative tolerance in (0, {:g}] (1e-8 works well)",
        name, v, kMaxTolerance));
  }
}
}  // namespace

void Settings::validate() const {
  require_tolerance(tol_gap_rel, "tol_gap_rel");
  require_tolerance(tol_feas_rel, "tol_feas_rel");
  require_tolerance(tol_infeas, "tol_infeas");
  if (max_iterations <= 0) {
    throw InvalidInput(fmt::format("Settings::max_iterations = {}: expected > 0 (100 works well)",
                                   max_iterations));
  }
  if (!(time_limit_seconds > 0)) {  // NaN fails too
    throw InvalidInput(fmt::format(
        "Settings::time_limit_seconds = {:g}: expected > 0 (infinity for no limit)",
        time_limit_seconds));
  }
  if (direction != Direction::kHkm && direction != Direction::kNt) {
    throw InvalidInput(fmt::format("Settings::direction = {}: expected Direction::kHkm or "
                                   "Direction::kNt",
                                   static_cast<int>(direction)));
  }
  if (!(max_step_fraction > 0 && max_step_fraction < 1)) {
    throw InvalidInput(fmt::format(
        "Settings::max_step_fraction = {:g}: expected a value in (0, 1) (0.95 works well)",
        max_step_fraction));
  }
  if (!(extended_max_work >= 0)) {
    throw InvalidInput(fmt::format(
        "Settings::extended_max_work = {:g}: expected ≥ 0 (0 disables the double-double "
        "end game; 1e9 is the default)",
        extended_max_work));
  }
  if (!(max_memory_bytes >= 0)) {
    throw InvalidInput(fmt::format(
        "Settings::max_memory_bytes = {:g}: expected ≥ 0 (0: the memory the machine has "
        "available; infinity: no limit)",
        max_memory_bytes));
  }
}

}  // namespace delaylmi::sdp
