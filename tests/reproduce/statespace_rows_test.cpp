// The state-space rows of `delaylmi reproduce` (table-tennis arm and DC-motor joint; the same
// rows quick or not): every published number reached with the digits printed, except the
// transition matrices (not in the data) and a value read off a figure (docs/statespace.md §3).
#include <string>

#include <gtest/gtest.h>

#include <reproduce/groups.hpp>

#include "reproduce/support.hpp"

namespace rp = delaylmi::reproduce;
using rp::test::row;

TEST(ReproduceStatespace, RowsAndStatuses) {
  const auto rows = rp::statespace_rows({.quick = true});
  rp::test::expect_complete(rows);
  int arm = 0, joint = 0;
  for (const auto& r : rows) {
    if (r.group == "arm (statespace)") ++arm;
    if (r.group == "joint (statespace)") ++joint;
  }
  EXPECT_EQ(arm, 31);
  EXPECT_EQ(joint, 22);
  EXPECT_EQ(arm + joint, static_cast<int>(rows.size()));

  const rp::Row phi = row(rows, "Phi_open, Phi_alocacao, Phi_LQ (36 entries each)");
  EXPECT_EQ(phi.status, rp::Status::kNotCompared);
  EXPECT_EQ(rp::status_label(phi), "not compared");
  const rp::Row sizing = row(rows, "sizing: 1.18 m/s within 0.018 s, < 30 cm");
  EXPECT_EQ(sizing.status, rp::Status::kNotReproducible);
  EXPECT_EQ(sizing.reason, "(docs/statespace.md §3)");

  const rp::Row den = row(rows, "den(s) (eq. 6.1)");
  EXPECT_EQ(den.status, rp::Status::kOk);
  EXPECT_EQ(den.published, "1, 0.001017, 68.78, 0.05918, 1168, 0.8315, 0");
  EXPECT_EQ(den.computed, den.published);  // printed with the published digits
  const rp::Tally t = rp::tally(rows);
  EXPECT_EQ(t.ok, 51);
  EXPECT_EQ(t.differs, 0);
  EXPECT_EQ(t.not_reproducible, 1);
  EXPECT_EQ(t.not_compared, 1);
  EXPECT_EQ(t.failed, 0);
}
