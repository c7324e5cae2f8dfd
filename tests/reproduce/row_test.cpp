// The row type of `delaylmi reproduce`: the status words, the label the JSON output carries,
// the counts and the group table.
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <reproduce/groups.hpp>
#include <reproduce/row.hpp>

namespace rp = delaylmi::reproduce;

TEST(ReproduceRow, StatusWords) {
  EXPECT_EQ(rp::to_string(rp::Status::kOk), "ok");
  EXPECT_EQ(rp::to_string(rp::Status::kDiffers), "differs");
  EXPECT_EQ(rp::to_string(rp::Status::kFailed), "failed");
  EXPECT_EQ(rp::to_string(rp::Status::kNotReproducible), "not reproducible");
  EXPECT_EQ(rp::to_string(rp::Status::kNotCompared), "not compared");
}

TEST(ReproduceRow, LabelIsTheStatusWithItsReason) {
  rp::Row r;
  r.status = rp::Status::kOk;
  EXPECT_EQ(rp::status_label(r), "ok");
  r.reason = "(paper mode)";
  EXPECT_EQ(rp::status_label(r), "ok (paper mode)");
  r.status = rp::Status::kNotReproducible;
  r.reason = "from the printed theorem (docs/teleoperation.md §6)";
  EXPECT_EQ(rp::status_label(r), "not reproducible from the printed theorem (docs/teleoperation.md §6)");
}

TEST(ReproduceRow, TallyCountsEachStatus) {
  std::vector<rp::Row> rows(7);
  rows[0].status = rp::Status::kOk;
  rows[1].status = rp::Status::kOk;
  rows[2].status = rp::Status::kDiffers;
  rows[3].status = rp::Status::kFailed;
  rows[4].status = rp::Status::kNotReproducible;
  rows[5].status = rp::Status::kNotCompared;
  rows[6].status = rp::Status::kOk;
  const rp::Tally t = rp::tally(rows);
  EXPECT_EQ(t.ok, 3);
  EXPECT_EQ(t.differs, 1);
  EXPECT_EQ(t.failed, 1);
  EXPECT_EQ(t.not_reproducible, 1);
  EXPECT_EQ(t.not_compared, 1);
}

TEST(ReproduceRow, GroupsHaveDistinctNamesAndProducers) {
  std::set<std::string> names;
  for (const auto& g : rp::groups()) {
    EXPECT_TRUE(names.insert(g.name).second) << g.name;
    EXPECT_NE(g.rows, nullptr) << g.name;
  }
  EXPECT_EQ(names, (std::set<std::string>{"teleop", "sdplib", "receptance", "placement",
                                          "statespace", "delay"}));
}

TEST(ReproduceRow, PublishedRootsBothMembersOfEachPair) {
  const auto roots = rp::parse_published_roots("-2.5±36.25j, -5 (unstable)");
  ASSERT_EQ(roots.size(), 3u);
  EXPECT_DOUBLE_EQ(roots[0].real(), -2.5);
  EXPECT_DOUBLE_EQ(roots[0].imag(), 36.25);
  EXPECT_DOUBLE_EQ(roots[1].imag(), -36.25);
  EXPECT_DOUBLE_EQ(roots[2].real(), -5);
  EXPECT_DOUBLE_EQ(roots[2].imag(), 0);
}
