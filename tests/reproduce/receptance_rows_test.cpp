// The receptance rows of `delaylmi reproduce` (quick: the genetic algorithm only): the flexible
// arm's poles, k0 and roots reproduced; the damping ratios differ (rounded differently in the
// paper) and the garbled g is not reproducible (docs/receptance.md §7).
#include <string>

#include <gtest/gtest.h>

#include <reproduce/groups.hpp>

#include "reproduce/support.hpp"

namespace rp = delaylmi::reproduce;
using rp::test::row;

TEST(ReproduceReceptance, QuickRowsAndStatuses) {
  const auto rows = rp::receptance_rows({.quick = true});
  ASSERT_EQ(rows.size(), 15u);
  rp::test::expect_complete(rows);
  for (const auto& r : rows) EXPECT_EQ(r.group, "receptance");

  for (const char* q :
       {"open-loop poles", "TC1 k0 = [f0; g0]", "TC1 roots with k0", "TC1 Ms of the published k",
        "TC1 roots with the published k", "TC1 robust design (ga, seed 1)", "TC2 k0 = [f0; g0]",
        "TC2 roots with k0", "TC2 Ms of the published k", "TC2 roots with the published k",
        "TC2 robust design (ga, seed 1)", "delay-neglecting full design (TC1 poles, tau = 0)"}) {
    const rp::Row r = row(rows, q);
    EXPECT_EQ(r.status, rp::Status::kOk) << q << ": " << r.computed << "; " << r.note;
  }
  for (const char* q : {"TC1 closed-loop modes with k", "TC2 closed-loop modes with k"}) {
    EXPECT_EQ(row(rows, q).status, rp::Status::kDiffers) << q;
  }
  const rp::Row g = row(rows, "TC2 robust g (from G k = y)");
  EXPECT_EQ(g.status, rp::Status::kNotReproducible);
  EXPECT_EQ(rp::status_label(g), "not reproducible (docs/receptance.md §7: g garbled)");
  const rp::Tally t = rp::tally(rows);
  EXPECT_EQ(t.ok, 12);
  EXPECT_EQ(t.differs, 2);
  EXPECT_EQ(t.not_reproducible, 1);
  EXPECT_EQ(t.failed, 0);
}
