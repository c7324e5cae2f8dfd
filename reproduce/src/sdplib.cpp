// Rows of `delaylmi reproduce` for bundled SDPLIB instances: known optimum vs computed.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <fmt/core.h>
#include <sdp/sdpa_io.hpp>
#include <sdp/solver.hpp>

#include "reproduce/groups.hpp"

namespace delaylmi::reproduce {
namespace {

std::filesystem::path sdplib_dir() {
  return std::filesystem::path(DELAYLMI_SOURCE_DIR) / "tests" / "data" / "sdplib";
}

// optimal.tsv: name, m, n_total, blocks, optimal_obj, infeasible, ... (tab separated).
struct Known {
  std::string optimal;     // as printed (may be empty for infeasible problems)
  std::string infeasible;  // "no", "primal_infeasible", "dual_infeasible" (SDPA's naming)
  // The solver's status for an infeasible instance, in its internal convention (SDPA-P is the
  // internal dual, sdpa_io.hpp), or nullopt for a feasible one.
  std::optional<sdp::Status> expected;
};

std::optional<sdp::Status> expected_status(const std::string& infeasible) {
  if (infeasible == "no") return std::nullopt;
  if (infeasible == "primal_infeasible") return sdp::Status::kDualInfeasible;
  if (infeasible == "dual_infeasible") return sdp::Status::kPrimalInfeasible;
  throw std::invalid_argument(fmt::format(
      "tests/data/sdplib/optimal.tsv: infeasible = \"{}\": expected no, primal_infeasible or "
      "dual_infeasible",
      infeasible));
}

std::map<std::string, Known> read_optimal_table() {
  std::map<std::string, Known> out;
  std::ifstream in(sdplib_dir() / "optimal.tsv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t')) f.push_back(cell);
    if (f.size() >= 6) out[f[0]] = Known{f[4], f[5], expected_status(f[5])};
  }
  return out;
}

// One unit in the last printed digit of a value like "2.53e+01", relative to the value (some
// SDPLIB table values are truncated, e.g. gpp100).
double printed_precision(const std::string& s) {
  const auto e = s.find_first_of("eE");
  const std::string mantissa = s.substr(0, e);
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  const double m = std::abs(std::stod(mantissa));
  return m > 0 ? std::pow(10.0, -decimals) / m : 0.0;
}

}  // namespace

std::vector<Row> sdplib_rows(const Options& options) {
  const std::vector<std::string> quick = {"truss1", "control1", "hinf1", "theta1", "infp1"};
  const std::vector<std::string> full = {"truss1", "truss4", "control1", "control2", "hinf1",
                                         "hinf4", "theta1", "theta2", "mcp100", "gpp100",
                                         "qap5", "arch0", "infp1", "infd1"};
  const auto& names = options.quick ? quick : full;
  const auto known = read_optimal_table();
  std::vector<Row> rows;
  for (const auto& name : names) {
    Row row;
    row.group = "SDPLIB";
    row.quantity = name + " optimal value";
    const auto it = known.find(name);
    if (it == known.end()) continue;
    const bool infeasible_expected = it->second.expected.has_value();
    row.published = infeasible_expected ? it->second.infeasible : it->second.optimal;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const sdp::Problem p = sdp::read_sdpa(sdplib_dir() / (name + ".dat-s"));
      const sdp::Result r = sdp::solve(p);
      const sdp::SdpaReport rep = sdp::to_sdpa_convention(r);
      row.seconds = seconds_since(t0);
      if (infeasible_expected) {
        row.computed = rep.status;
        row.status = r.status == *it->second.expected ? Status::kOk : Status::kFailed;
        if (r.certificate) row.note = fmt::format("certificate violation {:.1e}", r.certificate->violation);
      } else {
        row.computed = fmt::format("{:.9g}", rep.primal_objective);
        const double ref = std::stod(it->second.optimal);
        const double err = std::abs(rep.primal_objective - ref) / std::max(1.0, std::abs(ref));
        const double tol = std::max(1e-6, printed_precision(it->second.optimal));
        const bool optimal = r.status == sdp::Status::kOptimal;
        row.status = optimal && err <= tol ? Status::kOk : Status::kFailed;
        row.note = fmt::format("{}; rel. error {:.1e} (tolerance {:.0e}), {} iterations",
                               rep.status, err, tol, r.info.iterations);
        if (!optimal) {
          // Why it is not certified: the best iterate's residuals against the 1e-8 tolerances.
          row.note += fmt::format("; best iterate: relative gap {:.1e}, infeasibility {:.1e} / "
                                  "{:.1e} (tolerance 1e-8)",
                                  r.info.gap_rel, r.info.primal_infeasibility,
                                  r.info.dual_infeasibility);
        }
      }
    } catch (const std::exception& e) {
      row.computed = "-";
      row.status = Status::kFailed;
      row.note = e.what();
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace delaylmi::reproduce
