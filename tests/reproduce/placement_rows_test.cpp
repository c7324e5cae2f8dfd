// The LMI placement rows of `delaylmi reproduce` (quick: the analysis LMI of the published
// robust gains at orders (2,1), against the spec's margins μ = 0.1283 (TC2) and 0.1022 (TC1)).
#include <string>

#include <gtest/gtest.h>

#include <reproduce/groups.hpp>

#include "reproduce/support.hpp"

namespace rp = delaylmi::reproduce;

TEST(ReproducePlacement, QuickRowsAndStatuses) {
  const auto rows = rp::placement_rows({.quick = true});
  ASSERT_EQ(rows.size(), 2u);
  rp::test::expect_complete(rows);
  EXPECT_EQ(rows[0].group, "LMI placement TC2");
  EXPECT_EQ(rows[1].group, "LMI placement TC1");
  const double spec_mu[] = {0.1283, 0.1022};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const rp::Row& r = rows[i];
    EXPECT_EQ(r.quantity, "margin mu of the published robust k, orders (2,1)");
    EXPECT_EQ(r.status, rp::Status::kOk) << r.group << ": " << r.computed << "; " << r.note;
    EXPECT_NEAR(std::stod(r.computed), spec_mu[i], 2e-4) << r.group;
    EXPECT_NE(r.note.find("certified: true"), std::string::npos) << r.note;
    EXPECT_NE(r.note.find("proved: true"), std::string::npos) << r.note;
  }
}
