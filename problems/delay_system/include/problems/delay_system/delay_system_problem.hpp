#pragma once
/// \file
/// A linear delay system of the user's own, ẋ = A x(t) + Σ_i A_i x(t − h_i), read from a TOML
/// file, and the two benchmark systems of Seuret & Gouaisbaut (2015) with their published
/// values (data/*.toml, with built-in copies so nothing needs the source tree).
///
/// File format (unknown tables and keys are errors):
///   [source]     title, reference                          (strings, optional, informative)
///   [system]     A = n×n array of rows (required);
///                Ad = n×n (one delay)  or  [[system.delay]] tables, each with matrix = n×n and
///                nominal = h_i ≥ 0 (h_i = c·nominal_i) — not both
///   [analysis]   orders = [N, …] (Legendre orders, 0 ≤ N ≤ 8, default [0, 1, 2, 3]),
///                start_delay (> 0, default 1: where the certified-delay search starts),
///                tolerance (relative, 0 < tol < 1, default 1e-4)
///   [published]  delay_margin = "6.1725", stability_interval = ["0.10017", "1.71785"],
///                max_delay = { N0 = "4.472", N1 = "6.059" }  (strings: the printed digits)

#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <analysis/delay/linear_delay_system.hpp>
#include <problems/arm_joint/printed_number.hpp>

namespace delaylmi::problems::delay_system {

using arm_joint::PrintedNumber;

/// A file that cannot be read or breaks a rule: the message starts with "<file>:<line>:<col>:"
/// where known and names the key.
class DelaySystemDataError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct PublishedValues {
  std::optional<PrintedNumber> delay_margin;
  std::optional<std::pair<PrintedNumber, PrintedNumber>> stability_interval;
  std::map<int, PrintedNumber> max_delay;  // by Legendre order
};

struct DelaySystemProblem {
  std::string origin;  // file name or "<built-in …>"
  std::string title;
  std::string reference;
  analysis::delay::LinearDelaySystem system;
  std::vector<int> orders{0, 1, 2, 3};
  double start_delay = 1;
  double tolerance = 1e-4;
  PublishedValues published;
};

/// Parses the format above; `origin` prefixes the messages. Throws DelaySystemDataError.
[[nodiscard]] DelaySystemProblem parse_delay_system(std::string_view toml_text,
                                                    std::string_view origin);
/// Reads and parses a file. Throws DelaySystemDataError (also if it cannot be opened).
[[nodiscard]] DelaySystemProblem load_delay_system(const std::filesystem::path& path);

/// The benchmark systems: "seuret2015_example1" (A = [[−2, 0], [0, −0.9]],
/// Ad = [[−1, 0], [−1, −1]]) and "seuret2015_example2" (A = [[0, 1], [−2, 0.1]],
/// Ad = [[0, 0], [1, 0]]).
[[nodiscard]] std::vector<std::string> benchmark_names();
/// The built-in copy of data/<name>.toml. Throws DelaySystemDataError for an unknown name.
[[nodiscard]] std::string_view embedded_benchmark_toml(std::string_view name);
[[nodiscard]] DelaySystemProblem benchmark_problem(std::string_view name);
/// problems/delay_system/data/<name>.toml in the source tree (may not exist in an install).
[[nodiscard]] std::filesystem::path benchmark_data_file(std::string_view name);

}  // namespace delaylmi::problems::delay_system
