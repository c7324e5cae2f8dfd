#pragma once
// SDPLIB checks shared by the fast (CI) and slow (benchmark-sized) test binaries.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <sdp/sdpa_io.hpp>
#include <sdp/solver.hpp>

#include "support/certify.hpp"

namespace delaylmi::test::sdplib {

inline std::filesystem::path dir() {
  return std::filesystem::path(DELAYLMI_TEST_DATA_DIR) / "sdplib";
}

inline std::filesystem::path file(const std::string& name) {
  const auto plain = dir() / (name + ".dat-s");
  if (std::filesystem::exists(plain)) return plain;
  return dir() / (name + ".dat-s.gz");
}

struct Known {
  std::string optimal;     // as printed in the SDPLIB table
  std::string infeasible;  // "no", "primal_infeasible", "dual_infeasible" (SDPA convention)
};

inline std::map<std::string, Known> table() {
  std::map<std::string, Known> out;
  std::ifstream in(dir() / "optimal.tsv");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t')) f.push_back(cell);
    if (f.size() >= 6) out[f[0]] = Known{f[4], f[5]};
  }
  return out;
}

/// One unit in the last printed digit, relative ("2.53e+01" → 0.01/2.53): some table values
/// are truncated, not rounded (gpp100: every solver gives −44.94355 against −44.9435).
inline double printed_precision(const std::string& s) {
  const auto e = s.find_first_of("eE");
  const std::string mantissa = s.substr(0, e);
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return std::pow(10.0, -decimals) / std::abs(std::stod(mantissa));
}

// Documented errata of the SDPLIB table (tests/data/sdplib/README.md): maxG51's printed value
// is wrong (csdp, sdpa and dsdp agree on 4006.2555); hinf12's value is untrusted.
inline const std::map<std::string, std::string>& reference_overrides() {
  static const std::map<std::string, std::string> o = {{"maxG51", "4.0062555e+03"}};
  return o;
}
inline const std::set<std::string>& untrusted() {
  static const std::set<std::string> u = {"hinf12"};
  return u;
}

/// Problems on which delaylmi does not reach the 1e-8 tolerances with the default settings
/// (stated in the issue note; hinf1, hinf4, control5 and qap8 left this list when the end game
/// learnt the double-double Newton system, qap10 and control7 when its default budget
/// Settings::extended_max_work grew to 1e9 with the AVX2+FMA kernels).
/// For these the test demands honesty instead: never a false "optimal", and a best iterate
/// whose objective is still within 1e-3 of the reference.
inline const std::set<std::string>& known_hard() {
  static const std::set<std::string> h = {"hinf12", "hinf15"};
  return h;
}

inline void check_problem(const std::string& name, const sdp::Settings& settings = {}) {
  const auto known = table();
  ASSERT_TRUE(known.count(name)) << name << " missing from optimal.tsv";
  const Known& k = known.at(name);
  const sdp::Problem p = sdp::read_sdpa(file(name));
  const sdp::Result r = sdp::solve(p, settings);
  const sdp::SdpaReport rep = sdp::to_sdpa_convention(r);
  SCOPED_TRACE(name + ": " + r.info.message);
  if (k.infeasible != "no") {
    ASSERT_EQ(rep.status, k.infeasible);
    ASSERT_TRUE(r.certificate.has_value());
    ASSERT_FALSE(r.solution.has_value());
    if (r.certificate->kind == sdp::Certificate::Kind::kPrimalInfeasible) {
      const auto c = certify::primal_infeasibility(p, r.certificate->y);
      EXPECT_NEAR(c.b_dot_y, 1.0, 1e-9);
      EXPECT_LE(c.lambda_max, 1e-8);
    } else {
      const auto c = certify::dual_infeasibility(p, r.certificate->X);
      EXPECT_NEAR(c.c_dot_x, -1.0, 1e-9);
      EXPECT_LE(c.norm_AX, 1e-8);
      EXPECT_GE(c.min_eig_X, 0.0);
    }
    return;
  }
  const auto ov = reference_overrides().find(name);
  const std::string printed = ov != reference_overrides().end() ? ov->second : k.optimal;
  const double reference = std::stod(printed);
  const double tol = std::max(1e-6, printed_precision(printed));
  if (r.status == sdp::Status::kOptimal) {
    // An "optimal" verdict is proven from the data, whatever the problem.
    const auto c = certify::optimality(p, *r.solution);
    EXPECT_LE(c.primal_infeasibility_rel, 1e-8);
    EXPECT_LE(c.dual_infeasibility_rel, 1e-8);
    EXPECT_LE(c.gap_rel, 1e-8);
    // ⟨X, Z⟩ too: with a huge X or y the objective gap can be small while the point is not
    // (hinf4 and qap10 were once called optimal with ⟨X, Z⟩ ≈ 5e-7 relative).
    EXPECT_LE(c.complementarity_rel, 1e-8);
    // λmin is computed to about n·eps·‖X‖ (gpp250-1: −2.9e-11 with ‖X‖ ≈ 250 on one CPU).
    EXPECT_GE(c.min_eig_X, -1e-12 * (1 + c.norm_X));
    EXPECT_GE(c.min_eig_Z, -1e-12 * (1 + c.norm_Z));
    if (!untrusted().count(name)) {
      EXPECT_LE(certify::rel_error(rep.primal_objective, reference), tol);
    }
    return;
  }
  ASSERT_TRUE(known_hard().count(name))
      << name << ": expected optimal, got " << rep.status;
  EXPECT_EQ(r.status, sdp::Status::kNumericalProblems);
  EXPECT_FALSE(r.solution.has_value());
  if (!untrusted().count(name)) {
    // hinf15's reference has two printed digits (2.5e+01): compare to that precision.
    EXPECT_LE(certify::rel_error(-r.last_iterate.dual_objective, reference),
              std::max(1e-3, tol));
  }
}

}  // namespace delaylmi::test::sdplib
