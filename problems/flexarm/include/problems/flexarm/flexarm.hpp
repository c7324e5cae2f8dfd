#pragma once
/// \file
/// The two-link flexible arm of Araújo, Bettega, Dantas, Dórea, Richiedei, Tamellin, Appl. Sci.
/// 11 (2021) 9907 (eq. (14), Table 1), linearised about the hanging equilibrium, and its two
/// test cases. Values are plain data: `value` is what delaylmi uses, `printed` the published
/// text with its digits. The built-in default is tested to agree with data/flexarm.toml.

#include <complex>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "analysis/receptance/second_order_system.hpp"

namespace delaylmi::problems::flexarm {

/// One published quantity.
struct Parameter {
  double value = 0;
  std::string printed;  // as published (OCR), e.g. "0.050"
  std::string unit;
  std::string recovered;  // empty, or how `value` was recovered when it differs from `printed`
};

/// A published test case (Section 4 of the paper).
struct TestCase {
  int number = 0;
  std::vector<std::complex<double>> poles;  // targets; each complex entry implies its conjugate
  double ms = 0;                            // Ms target
  std::vector<double> k0;                   // published k0 = [f0; g0] (printed digits)
  std::string k0_printed;
  std::vector<double> k;  // published robust k = [f; g]
  std::string k_printed;
  std::string k_recovered;  // how a garbled entry of k was completed
  std::string roots_k0;     // published closed-loop poles with k0
  std::string roots_k;      // published closed-loop poles with k
  std::string modes_k;      // published closed-loop modal data with k
};

/// Everything the data file holds.
struct FlexArmData {
  std::map<std::string, Parameter>
      parameters;          // ks, Jm, Jd, J1, J2, m1, m2, menc, mb, l1, l2, g, c11, c12, c21, c22
  Parameter tau_f, tau_g;  // feedback delays [s]
  std::string open_loop_poles;                               // published
  std::string open_loop_modes;                               // published
  std::vector<TestCase> test_cases;                          // 1 and 2
  std::vector<std::complex<double>> delay_neglecting_poles;  // full design with τ = 0 (Sec. 4.2.1)
  std::string delay_neglecting_published;

  /// The parameter `name`; throws InvalidInput if absent.
  [[nodiscard]] double value(const std::string& name) const;
  /// Test case `number` (1 or 2); throws InvalidInput otherwise.
  [[nodiscard]] const TestCase& test_case(int number) const;
};

/// The built-in copy of data/flexarm.toml.
FlexArmData builtin_data();
/// problems/flexarm/data/flexarm.toml in the source tree.
std::filesystem::path data_file();
/// Reads a data file in the format of data/flexarm.toml. Throws
/// analysis::receptance::InvalidInput naming the file and key on any error.
FlexArmData load_data(const std::filesystem::path& path);

/// M, C, K, B of eq. (14) (docs/receptance.md §7): m2eq = m2 + menc + mb,
/// M = [Jm + Jd + J1 + m2eq l1², ½ m2 l1 l2; ½ m2 l1 l2, J2],
/// K = [ks + (½ m1 + m2eq) g l1, −ks; −ks, ks + ½ m2 g l2], C = [c11 c12; c21 c22], B = [1; 0].
analysis::receptance::SecondOrderSystem model(const FlexArmData& data);
/// τf and τg.
analysis::receptance::Delays delays(const FlexArmData& data);

}  // namespace delaylmi::problems::flexarm
