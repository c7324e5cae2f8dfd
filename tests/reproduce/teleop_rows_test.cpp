// The teleoperation rows of `delaylmi reproduce` (quick: bisection to 1e-2 s): the paper-mode
// baseline bound is the one published number reached; the others are not reproducible from the
// printed theorem (docs/teleoperation.md §6), each with that reason.
#include <string>

#include <gtest/gtest.h>

#include <reproduce/groups.hpp>

#include "reproduce/support.hpp"

namespace rp = delaylmi::reproduce;
using rp::test::row;

TEST(ReproduceTeleop, QuickRowsAndStatuses) {
  const auto rows = rp::teleop_rows({.quick = true});
  ASSERT_EQ(rows.size(), 7u);
  rp::test::expect_complete(rows);
  for (const auto& r : rows) EXPECT_EQ(r.group, "teleoperation");

  const rp::Row paper = row(rows, "max delay, baseline (paper mode)");
  EXPECT_EQ(paper.status, rp::Status::kOk) << paper.computed << "; " << paper.note;
  EXPECT_EQ(paper.reason, "(paper mode)");
  EXPECT_EQ(paper.published, "1.3997 s");
  EXPECT_NEAR(std::stod(paper.computed), 1.3990, 1e-3 + 1e-2);  // within the quick bisection

  const std::string why = "from the printed theorem (docs/teleoperation.md §6)";
  for (const char* q : {"max delay, Theorem 1 (epsilon = 0)", "max delay, baseline (epsilon = 0)",
                        "max delay, Theorem 1 (paper mode)", "delta_max at 1.3997 s, Theorem 1",
                        "delta_max at 1.3997 s, baseline", "delta_max, cyclic ramp 1.4690 s"}) {
    const rp::Row r = row(rows, q);
    EXPECT_EQ(r.status, rp::Status::kNotReproducible) << q << ": " << r.note;
    EXPECT_EQ(r.reason, why) << q;
    EXPECT_EQ(rp::status_label(r), "not reproducible " + why) << q;
  }
  // The printed theorem's bound (4.00 s) with ε = 0, far from the published 1.4690 s.
  EXPECT_NEAR(std::stod(row(rows, "max delay, Theorem 1 (epsilon = 0)").computed), 4.0, 0.02);
  EXPECT_EQ(rp::tally(rows).failed, 0);
}
