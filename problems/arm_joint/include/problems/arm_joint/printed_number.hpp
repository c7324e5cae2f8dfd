#pragma once
/// \file
/// A published number kept with the digits it was printed with, so that a computed value can
/// be compared "to the printed digits": it matches when it rounds to the printed text, i.e.
/// |computed − value| ≤ half a unit in the last printed place.

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace delaylmi::problems::arm_joint {

struct PrintedNumber {
  std::string text;      // as printed: "686.4", "-7.12e-4", "Inf"
  double value = 0;      // its value (+inf for "Inf")
  double half_unit = 0;  // half a unit of the last printed digit: 0.05 for "686.4"

  /// True when `computed` rounds to the printed digits (NaN never matches).
  bool matches(double computed) const;
};

/// Parses "686.4", "-3.438e-5", "1.40e3", "Inf", "-Inf". Throws DataError naming `where`.
PrintedNumber parse_printed(std::string_view text, std::string_view where);

/// A complex published value printed as re ± im·i (the conjugate implied).
struct PrintedComplex {
  PrintedNumber re;
  PrintedNumber im;
};

/// The published (or independently recomputed) values of one data set, by key.
struct PublishedValues {
  std::map<std::string, std::vector<PrintedNumber>, std::less<>> real;
  std::map<std::string, std::vector<PrintedComplex>, std::less<>> complex;

  /// The list stored under `key`; throws DataError naming the key if there is none.
  const std::vector<PrintedNumber>& at(std::string_view key) const;
  const std::vector<PrintedComplex>& complex_at(std::string_view key) const;
};

}  // namespace delaylmi::problems::arm_joint
