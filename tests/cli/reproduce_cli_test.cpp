// `delaylmi reproduce`: group selection and the JSON table (the numbers of each group are
// tested with their analysis; here only the state-space group runs, it takes milliseconds).
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

class ReproduceCliTest : public delaylmi::test::CliTest {};

TEST_F(ReproduceCliTest, UnknownGroupIsNamedNotSilentlyEmpty) {
  // A misspelt group used to select nothing and exit 0 with an empty table.
  EXPECT_EQ(run("reproduce --only teleoperation"), 2);
  const std::string err = read(dir_ / "stderr");
  EXPECT_NE(err.find("teleoperation"), std::string::npos) << err;
  EXPECT_NE(err.find("teleop"), std::string::npos) << err;  // the valid names are listed
}

TEST_F(ReproduceCliTest, OnlyTheSelectedGroupRuns) {
  const auto out = dir_ / "rows.json";
  ASSERT_EQ(run("reproduce --only statespace --json '" + out.string() + "'"), 0)
      << read(dir_ / "stderr");
  std::ifstream in(out);
  const nlohmann::json rows = nlohmann::json::parse(in);
  ASSERT_TRUE(rows.is_array());
  ASSERT_FALSE(rows.empty());
  for (const auto& r : rows) {
    EXPECT_NE(r["group"].get<std::string>().find("statespace"), std::string::npos) << r.dump();
    for (const char* key : {"quantity", "published", "computed", "status", "seconds", "note"}) {
      EXPECT_TRUE(r.contains(key)) << key;
    }
  }
}

}  // namespace
