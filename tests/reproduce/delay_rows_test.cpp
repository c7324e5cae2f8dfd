// The `delay` rows of `delaylmi reproduce`: the exact margin 6.1725 and interval
// (0.10017, 1.71785) of the two benchmark systems, and the Jensen (4.472) and Wirtinger (6.059)
// bounds of the hierarchy, computed in this run.
#include <gtest/gtest.h>

#include <reproduce/groups.hpp>

#include "reproduce/support.hpp"

namespace rp = delaylmi::reproduce;

TEST(ReproduceDelay, RowsAndStatuses) {
  const auto rows = rp::delay_rows({.quick = true});
  rp::test::expect_complete(rows);
  ASSERT_GE(rows.size(), 4U);
  const rp::Tally t = rp::tally(rows);
  EXPECT_EQ(t.failed, 0);
  EXPECT_EQ(t.differs, 0);
  EXPECT_EQ(t.ok, static_cast<int>(rows.size()));
  bool margin = false;
  for (const auto& r : rows) margin = margin || r.published == "6.1725";
  EXPECT_TRUE(margin);
}
