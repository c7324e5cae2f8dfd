// The built-in copies of problems/delay_system/data/*.toml, so that the benchmarks work without
// the source tree. They must stay byte-identical to the files; delay_system_test checks that.
// After editing a data file, paste its text here between the delimiters.
#include <fmt/core.h>

#include "problems/delay_system/delay_system_problem.hpp"

namespace delaylmi::problems::delay_system {

std::vector<std::string> benchmark_names() {
  return {"seuret2015_example1", "seuret2015_example2"};
}

std::string_view embedded_benchmark_toml(std::string_view name) {
  static constexpr std::string_view kExample1 = R"toml(# Benchmark 1 of the Bessel-Legendre hierarchy: x'(t) = A x(t) + Ad x(t - h), stable for
# 0 <= h < 6.1725 (the exact delay margin). Source: A. Seuret, F. Gouaisbaut, "Hierarchy of LMI
# conditions for the stability analysis of time-delay systems", Systems & Control Letters 81
# (2015) 1-7, Example 1 and its table of maximal delays: N = 0 (Jensen) 4.472, N = 1
# (Wirtinger) 6.059, and the analytical bound 6.1725 printed beside them (truncated: the
# exact margin is 6.17258...).

[source]
title = "Seuret & Gouaisbaut (2015), Example 1"
reference = "Systems & Control Letters 81 (2015) 1-7, Example 1, table of maximal delays"

[system]
A = [[-2.0, 0.0], [0.0, -0.9]]
Ad = [[-1.0, 0.0], [-1.0, -1.0]]

[analysis]
orders = [0, 1, 2, 3, 4]
start_delay = 1.0
tolerance = 1e-4

[published]
delay_margin = "6.1725"
max_delay = { N0 = "4.472", N1 = "6.059" }
)toml";
  static constexpr std::string_view kExample2 = R"toml(# Benchmark 2: a system that is unstable without delay and stabilised by it,
# x'(t) = A x(t) + Ad x(t - h), exactly stable for h in (0.10017, 1.71785) (the upper end is
# printed truncated: 1.717858...). Source: A. Seuret,
# F. Gouaisbaut, "Hierarchy of LMI conditions for the stability analysis of time-delay systems",
# Systems & Control Letters 81 (2015) 1-7, Example 2 (the exact interval printed with its table
# of certified intervals); the system is the classical example of K. Gu, V. L. Kharitonov,
# J. Chen, "Stability of Time-Delay Systems", Birkhauser (2003).

[source]
title = "Seuret & Gouaisbaut (2015), Example 2"
reference = "Systems & Control Letters 81 (2015) 1-7, Example 2"

[system]
A = [[0.0, 1.0], [-2.0, 0.1]]
Ad = [[0.0, 0.0], [1.0, 0.0]]

[analysis]
orders = [0, 1, 2, 3, 4]
start_delay = 1.0
tolerance = 1e-4

[published]
stability_interval = ["0.10017", "1.71785"]
)toml";
  if (name == "seuret2015_example1") return kExample1;
  if (name == "seuret2015_example2") return kExample2;
  throw DelaySystemDataError(fmt::format(
      "unknown benchmark '{}' (expected seuret2015_example1 or seuret2015_example2)", name));
}

DelaySystemProblem benchmark_problem(std::string_view name) {
  return parse_delay_system(embedded_benchmark_toml(name), fmt::format("<built-in {}.toml>", name));
}

std::filesystem::path benchmark_data_file(std::string_view name) {
#ifdef DELAYLMI_PROBLEMS_DATA_DIR
  return std::filesystem::path(DELAYLMI_PROBLEMS_DATA_DIR) / "delay_system" / "data" /
         (std::string(name) + ".toml");
#else
  return std::filesystem::path(std::string(name) + ".toml");
#endif
}

}  // namespace delaylmi::problems::delay_system
