#pragma once
/// \file
/// The terminal form of `delaylmi reproduce`: a table that fits 120 columns and, with
/// --verbose, the listing of each row's reason and note after it.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <reproduce/row.hpp>

namespace delaylmi::cli {

/// The rows of one group (`--only` name) as they were produced.
struct GroupRows {
  std::string name;
  std::vector<reproduce::Row> rows;
};

/// The widest line the table and the listing print, in code points.
inline constexpr std::size_t kTableColumns = 120;

/// Display width of UTF-8 text: its code points (ω, δ, ±, − are one column each).
std::size_t display_width(std::string_view text);

/// Columns group, quantity, published, computed, status and time; after each group one line
/// with its counts ("teleop: 5 ok, 1 differs, 0 not reproducible, 0 failed"). A published or
/// computed value too wide for its column is printed in full on its own labelled lines under
/// the row, wrapped at its separators; nothing is cut.
std::string format_table(const std::vector<GroupRows>& groups);

/// Every row's status with its reason and its note, wrapped at spaces to 120 columns.
std::string format_listing(const std::vector<GroupRows>& groups);

}  // namespace delaylmi::cli
