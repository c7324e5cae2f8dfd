// `delaylmi reproduce`: group selection and the JSON table (the numbers of each group are
// tested with their analysis; here only the state-space group runs, it takes milliseconds).
#include <algorithm>
#include <cstddef>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

class ReproduceCliTest : public delaylmi::test::CliTest {};

// Columns of a line of UTF-8 text: its code points (ω, δ, ±, − are one column each).
std::size_t columns(const std::string& line) {
  return static_cast<std::size_t>(std::count_if(line.begin(), line.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

// Every line of `text` fits 120 columns; returns the number of lines.
int expect_fits(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    EXPECT_LE(columns(line), 120u) << "line " << n << ": " << line;
  }
  return n;
}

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

namespace {

TEST(ReproduceColumns, CountsCodePointsNotBytes) {
  EXPECT_EQ(columns("−2.461±36.167j"), 14u);
  EXPECT_EQ(columns("ωδ"), 2u);
  EXPECT_EQ(columns(std::string(121, 'x')), 121u);
}

TEST_F(ReproduceCliTest, TableAndListingFit120Columns) {
  // statespace: the widest published and computed values (lists of coefficients), ± and −.
  ASSERT_EQ(run("reproduce --only statespace --verbose"), 0) << read(dir_ / "stderr");
  const std::string out = read(dir_ / "stdout");
  EXPECT_GT(expect_fits(out), 40);
  // The header, one count line per group, the listing with each row's status.
  EXPECT_EQ(out.rfind("group", 0), 0u) << out.substr(0, 200);
  EXPECT_NE(out.find("\nstatespace: "), std::string::npos);
  EXPECT_NE(out.find(" ok, "), std::string::npos);
  EXPECT_NE(out.find("\nNotes\n"), std::string::npos);
  EXPECT_NE(out.find("status  not reproducible (docs/statespace.md §3)"), std::string::npos);
  // The notes are not in the table (before the listing).
  const std::string table = out.substr(0, out.find("\nNotes\n"));
  EXPECT_EQ(table.find("MATLAB damp"), std::string::npos);
  EXPECT_NE(out.find("MATLAB damp"), std::string::npos);
}

TEST_F(ReproduceCliTest, QuickGroupsFit120Columns) {
  // The wide rows of the other groups (roots, gains) in their quick form.
  ASSERT_EQ(run("reproduce --quick --only placement receptance --verbose"), 0)
      << read(dir_ / "stderr");
  const std::string out = read(dir_ / "stdout");
  expect_fits(out);
  EXPECT_NE(out.find("\nplacement: "), std::string::npos);
  EXPECT_NE(out.find("\nreceptance: "), std::string::npos);
}

}  // namespace
