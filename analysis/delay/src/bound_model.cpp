// The model step of a certified-delay search (bound_model.hpp).
#include <algorithm>
#include <cmath>
#include <optional>

#include "bound_model.hpp"

namespace delaylmi::analysis::delay {
namespace {

// The bound H predicted from the last certified delays h_i (moving towards the failed delay b)
// and margins t_i > 0 by the model t = c·|H − h|^p: with three points, H makes the two slopes
// p_12, p_23 of log t against log|H − h| equal (found by bisection between h_3 and b), and the
// prediction is the midpoint of that H and the chord's zero; with two points (or no such H before
// b), the chord's zero (p = 1). nullopt when the margins do not decrease.
std::optional<double> predicted_bound(const std::vector<std::pair<double, double>>& history,
                                      double b) {
  const std::size_t k = history.size();
  if (k < 2) return std::nullopt;
  const double u = b > history.back().first ? 1.0 : -1.0;  // direction of the search
  const auto [h2, t2] = history[k - 2];
  const auto [h3, t3] = history[k - 1];
  if (!(t2 > t3) || !(t3 > 0)) return std::nullopt;
  const double chord = h3 + t3 * (h3 - h2) / (t2 - t3);
  if (k < 3) return chord;
  const auto [h1, t1] = history[k - 3];
  if (!(t1 > t2)) return chord;
  const auto g = [&](double H) {
    const double p12 = std::log(t1 / t2) / std::log((u * (H - h1)) / (u * (H - h2)));
    const double p23 = std::log(t2 / t3) / std::log((u * (H - h2)) / (u * (H - h3)));
    return p12 - p23;
  };
  // g > 0 just past h3 (p_23 → 0); a root exists before b when g(b) < 0. Otherwise the data
  // fit no power law before b: the chord (which falls short of a convex margin's zero).
  if (!(g(b) < 0)) return chord;
  double lo = h3, hi = b;
  for (int it = 0; it < 100 && std::abs(hi - lo) > 1e-14 * std::abs(hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? lo : hi) = mid;
  }
  // The chord falls short of the bound and the fitted law tends to overshoot it (p grows near
  // the bound on the benchmarks): their midpoint.
  return 0.5 * (chord + 0.5 * (lo + hi));
}

}  // namespace

Bracket::Bracket(SearchMethod method, double certified, double margin)
    : method_(method), history_{{certified, margin}}, a_(certified), fa_(margin) {}

void Bracket::moved(int end) {
  const double width = std::abs(b_ - a_);
  if (refining_) {
    // Illinois: the end that stays twice in a row has its margin halved.
    if (end == last_end_) {
      if (end > 0 && fb_) *fb_ *= 0.5;
      if (end < 0) fa_ *= 0.5;
    }
    model_failed_ = width > 0.5 * width_;
  }
  last_end_ = end;
  width_ = width;
}

void Bracket::certify(double h, double margin) {
  a_ = h;
  fa_ = margin;
  history_.emplace_back(h, margin);
  moved(+1);
}

void Bracket::fail(double h, std::optional<double> margin) {
  b_ = h;
  fb_.reset();
  if (margin && *margin < -1e-3 * fa_ && *margin > -10 * fa_) fb_ = margin;
  moved(-1);
}

void Bracket::start_refining() {
  refining_ = true;
  width_ = std::abs(b_ - a_);
}

double Bracket::next(double delta) const {
  const double a = a_, b = b_;
  double x = 0.5 * (a + b);
  const double lo = std::min(a, b) + delta, hi = std::max(a, b) - delta;
  if (method_ != SearchMethod::kPowerLaw || !(lo < hi) || model_failed_) return x;
  const double towards_b = b > a ? delta : -delta;
  if (fb_) {
    // The zero of the chord through (a, t*(a)) and (b, t*(b)), both possibly halved.
    const double r = a - fa_ * (b - a) / (*fb_ - fa_);
    x = r + (last_end_ > 0 ? towards_b : -towards_b);
  } else if (last_end_ < 0) {
    return x;  // the model's last prediction failed: it cannot be trusted before new data
  } else if (const std::optional<double> r = predicted_bound(history_, b)) {
    x = *r + towards_b;
  }
  return std::clamp(x, lo, hi);
}

}  // namespace delaylmi::analysis::delay
