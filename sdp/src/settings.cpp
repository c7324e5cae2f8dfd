#include <sdp/problem.hpp>
#include <sdp/settings.hpp>

#include <cmath>

#include <fmt/core.h>

namespace delaylmi::sdp {

namespace {
void require_positive(double v, const char* name, const char* hint) {
  if (!(std::isfinite(v) && v > 0)) {
    throw InvalidInput(
        fmt::format("Settings::{} = {}: expected a finite value > 0 ({})", name, v, hint));
  }
}
}  // namespace

void Settings::validate() const {
  require_positive(tol_gap_rel, "tol_gap_rel", "1e-8 works well");
  require_positive(tol_feas_rel, "tol_feas_rel", "1e-8 works well");
  require_positive(tol_infeas, "tol_infeas", "1e-8 works well");
  if (max_iterations <= 0) {
    throw InvalidInput(fmt::format("Settings::max_iterations = {}: expected > 0 (100 works well)",
                                   max_iterations));
  }
  if (!(time_limit_seconds > 0)) {
    throw InvalidInput(fmt::format(
        "Settings::time_limit_seconds = {}: expected > 0 (infinity for no limit)",
        time_limit_seconds));
  }
  if (direction != Direction::kHkm && direction != Direction::kNt) {
    throw InvalidInput(fmt::format("Settings::direction = {}: expected Direction::kHkm or "
                                   "Direction::kNt",
                                   static_cast<int>(direction)));
  }
  if (!(max_step_fraction > 0 && max_step_fraction < 1)) {
    throw InvalidInput(fmt::format(
        "Settings::max_step_fraction = {}: expected a value in (0, 1) (0.95 works well)",
        max_step_fraction));
  }
  if (!(extended_max_work >= 0)) {
    throw InvalidInput(fmt::format(
        "Settings::extended_max_work = {}: expected ≥ 0 (0 disables the double-double "
        "end game; 1e9 is the default)",
        extended_max_work));
  }
}

}  // namespace delaylmi::sdp
