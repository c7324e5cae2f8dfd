#pragma once
// The narrowing of a certified-delay search's bracket (analysis/delay/search_method.hpp), shared
// by the hierarchy search (hierarchy_search.cpp) and the teleoperation search
// (teleoperation_lk.cpp).
#include <optional>
#include <utility>
#include <vector>

#include <analysis/delay/search_method.hpp>

namespace delaylmi::analysis::delay {

/// The bracket between the last certified delay a (margin t*(a) > 0) and the failed delay b
/// (either side of a), and the rule for the next trial delay:
///  - kBisection: the midpoint;
///  - kPowerLaw, when the margin at b is negative (below −10⁻³·t*(a); a margin of 0 or a hair
///    below it carries no slope, see search_method.hpp): the Illinois variant of regula falsi on
///    the margins at a and b, one `delta` towards the end that did not move last (so that an
///    accurate root closes the bracket with one SDP on each side);
///  - kPowerLaw otherwise: the power-law model of the certified margins, one `delta` past it;
///  - always kept `delta` inside the bracket, and the midpoint after a step that did not halve it.
class Bracket {
 public:
  Bracket(SearchMethod method, double certified, double margin);

  /// A certified delay h with verified margin t* > 0; it becomes a.
  void certify(double h, double margin);
  /// A delay h that failed, with its verified margin when the solver returned a point.
  void fail(double h, std::optional<double> margin);
  /// Ends the expansion: from now on each move is judged by how much it shrank the bracket.
  void start_refining();

  [[nodiscard]] double certified() const { return a_; }
  [[nodiscard]] double failed() const { return b_; }
  [[nodiscard]] double next(double delta) const;

 private:
  void moved(int end);

  SearchMethod method_;
  std::vector<std::pair<double, double>> history_;  // certified (h, t*), in order
  double a_;
  double fa_;  // t*(a), halved by the Illinois rule while a stays
  double b_ = 0;
  std::optional<double> fb_;  // t*(b) when negative enough, halved while b stays
  int last_end_ = 0;          // +1: a moved last, −1: b moved last
  bool refining_ = false;
  double width_ = 0;          // the bracket before the last move
  bool model_failed_ = false;
};

}  // namespace delaylmi::analysis::delay
