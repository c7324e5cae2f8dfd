// The SDPLIB rows of `delaylmi reproduce` (quick: five small instances): each optimal value
// within its printed digits, the infeasible instance with its certificate.
#include <string>

#include <gtest/gtest.h>

#include <reproduce/groups.hpp>

#include "reproduce/support.hpp"

namespace rp = delaylmi::reproduce;
using rp::test::row;

TEST(ReproduceSdplib, QuickRowsAndStatuses) {
  const auto rows = rp::sdplib_rows({.quick = true});
  ASSERT_EQ(rows.size(), 5u);
  rp::test::expect_complete(rows);
  for (const char* name : {"truss1", "control1", "hinf1", "theta1", "infp1"}) {
    const rp::Row r = row(rows, std::string(name) + " optimal value");
    EXPECT_EQ(r.group, "SDPLIB");
    EXPECT_EQ(r.status, rp::Status::kOk) << name << ": " << r.computed << "; " << r.note;
    EXPECT_TRUE(r.reason.empty()) << name;
  }
  const rp::Row infp1 = row(rows, "infp1 optimal value");
  EXPECT_EQ(infp1.published, "primal_infeasible");
  EXPECT_EQ(infp1.computed, "primal_infeasible");
  EXPECT_NE(infp1.note.find("certificate violation"), std::string::npos) << infp1.note;
  // A computed optimum next to the table's: control1 is 1.778463e+01.
  EXPECT_NEAR(std::stod(row(rows, "control1 optimal value").computed), 17.78463, 1e-4);
}
