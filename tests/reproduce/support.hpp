#pragma once
/// \file
/// Helpers of the reproduce tests: a row found by its quantity, the statuses of a group.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <reproduce/row.hpp>

namespace delaylmi::reproduce::test {

/// The row whose quantity is `quantity`; fails the test (and returns an empty row) if there is
/// none or more than one.
inline Row row(const std::vector<Row>& rows, const std::string& quantity) {
  const Row* found = nullptr;
  int n = 0;
  for (const Row& r : rows) {
    if (r.quantity == quantity) {
      found = &r;
      ++n;
    }
  }
  EXPECT_EQ(n, 1) << "rows with the quantity \"" << quantity << "\"";
  return found != nullptr ? *found : Row{};
}

/// Every row has a group, a quantity and a computed value, and a non-negative time.
inline void expect_complete(const std::vector<Row>& rows) {
  for (const Row& r : rows) {
    EXPECT_FALSE(r.group.empty()) << r.quantity;
    EXPECT_FALSE(r.quantity.empty()) << r.group;
    EXPECT_FALSE(r.computed.empty()) << r.quantity;
    EXPECT_GE(r.seconds, 0) << r.quantity;
  }
}

}  // namespace delaylmi::reproduce::test
