// `delaylmi sdp solve FILE.dat-s`: solve an SDPA sparse file with the in-house solver.
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <sdp/rigorous_bounds.hpp>
#include <sdp/sdpa_io.hpp>
#include <sdp/solver.hpp>

#include "blas_threads.hpp"
#include "commands/commands.hpp"
#include "commands/json_file.hpp"
#include "commands/run_command.hpp"

namespace delaylmi::cli {
namespace {

struct SolveOptions {
  std::string file;
  double tol = 1e-8;
  int max_iter = 100;
  double time_limit = std::numeric_limits<double>::infinity();
  std::string max_memory;  // bytes, with an optional suffix K, M, G, T (powers of 1000)
  std::string json;
  std::string schur = "auto";
  std::string direction = "hkm";
  int threads = 1;
  double extended_max_work = sdp::Settings{}.extended_max_work;
  bool quiet = false;
  bool verify = false;
};

/// "8G", "500M", "1e10": bytes (suffixes K, M, G, T are powers of 1000, an optional B
/// follows), or nullopt with the text not understood.
std::optional<double> parse_bytes(const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::string suffix = text.substr(used);
  if (!suffix.empty() && (suffix.back() == 'B' || suffix.back() == 'b')) suffix.pop_back();
  double unit = 1;
  if (suffix == "K" || suffix == "k") {
    unit = 1e3;
  } else if (suffix == "M") {
    unit = 1e6;
  } else if (suffix == "G") {
    unit = 1e9;
  } else if (suffix == "T") {
    unit = 1e12;
  } else if (!suffix.empty()) {
    return std::nullopt;
  }
  if (!(std::isfinite(v) && v > 0)) return std::nullopt;
  return v * unit;
}

/// A number in (lo, hi] (lo_open) or [lo, hi], with the bounds printed as a person reads them.
CLI::Validator number_in(double lo, double hi, bool lo_open, const std::string& hint) {
  return CLI::Validator(
      [lo, hi, lo_open, hint](std::string& text) -> std::string {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size()) return fmt::format("'{}' is not a number", text);
        const bool ok = (lo_open ? v > lo : v >= lo) && v <= hi;  // NaN fails
        if (ok) return {};
        return fmt::format("{} is outside {}{:g}, {:g}] ({})", text, lo_open ? "(" : "[", lo, hi,
                           hint);
      },
      fmt::format("NUMBER in {}{:g}, {:g}]", lo_open ? "(" : "[", lo, hi));
}

/// A rigorous bound for JSON: null when infinite.
nlohmann::json bound_json(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

/// The --verify block: the bounds (file convention) with how each was obtained or why it is
/// infinite, and the proof of an infeasibility certificate.
void print_bounds(const sdp::RigorousBounds& b, double solve_seconds) {
  if (b.infeasibility != sdp::InfeasibilityProof::kNotClaimed) {
    fmt::print("verify: infeasibility certificate {}: {}\n", sdp::to_string(b.infeasibility),
               b.infeasibility_reason);
  } else {
    fmt::print("verify: rigorous bounds on the SDPA-D optimal value max <F0,Y> "
               "(= min c'x when there is no duality gap)\n");
    fmt::print("  lower {:.15e}  ({}: {})\n", b.lower, sdp::to_string(b.lower_status),
               b.lower_reason);
    fmt::print("  upper {:.15e}  ({}: {})\n", b.upper, sdp::to_string(b.upper_status),
               b.upper_reason);
    if (std::isfinite(b.lower) && std::isfinite(b.upper)) {
      fmt::print("  upper - lower = {:.3e}, relative {:.3e}\n", b.upper - b.lower,
                 (b.upper - b.lower) / std::max(1.0, std::max(std::abs(b.lower), std::abs(b.upper))));
    }
  }
  fmt::print("  verify time {:.3f} s ({:.2f} x the solve)\n", b.verify_seconds,
             solve_seconds > 0 ? b.verify_seconds / solve_seconds : 0.0);
}

int run_solve(const SolveOptions& o, nlohmann::json& out) {
  sdp::Problem problem;
  try {
    problem = sdp::read_sdpa(o.file);
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "error: {}: out of memory while reading the file\n", o.file);
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitInvalidInput;
  }
  sdp::Settings settings;
  if (!o.max_memory.empty()) {
    const std::optional<double> bytes = parse_bytes(o.max_memory);
    if (!bytes) {
      fmt::print(stderr,
                 "error: --max-memory {}: expected a positive number of bytes, with an optional "
                 "suffix K, M, G or T (powers of 1000), e.g. 8G\n",
                 o.max_memory);
      return kExitInvalidInput;
    }
    settings.max_memory_bytes = *bytes;
  }
  settings.tol_gap_rel = o.tol;
  settings.tol_feas_rel = o.tol;
  settings.tol_infeas = o.tol;
  settings.max_iterations = o.max_iter;
  settings.time_limit_seconds = o.time_limit;
  if (const std::string error = set_blas_threads(o.threads); !error.empty()) {
    fmt::print(stderr, "error: {}\n", error);
    return kExitInvalidInput;
  }
  settings.schur_solver = o.schur == "dense"     ? sdp::SchurSolverKind::kDense
                          : o.schur == "cholmod" ? sdp::SchurSolverKind::kCholmod
                                                 : sdp::SchurSolverKind::kAuto;
  settings.direction = o.direction == "nt" ? sdp::Direction::kNt : sdp::Direction::kHkm;
  settings.extended_max_work = o.extended_max_work;
  // The log is in the file's (SDPA) convention: SDPA-P objective cᵀx = −bᵀy, SDPA-D
  // objective <F0,Y> = −<C,X>; SDPA-P infeasibility = internal dual infeasibility.
  if (!o.quiet) {
    fmt::print("delaylmi sdp solve {}: m = {}, blocks = {}, n = {}\n", o.file,
               problem.num_constraints(), problem.blocks.size(), problem.total_dimension());
    fmt::print("{:>4} {:>16} {:>16} {:>9} {:>9} {:>9} {:>6} {:>6} {:>9}\n", "iter", "primal obj",
               "dual obj", "rel gap", "p infeas", "d infeas", "a_p", "a_d", "mu");
    settings.on_iteration = [](const sdp::IterationRecord& r) {
      fmt::print("{:>4} {:>16.9e} {:>16.9e} {:>9.2e} {:>9.2e} {:>9.2e} {:>6.3f} {:>6.3f} {:>9.2e}\n",
                 r.iteration, -r.dual_objective, -r.primal_objective, r.gap_rel,
                 r.dual_infeasibility, r.primal_infeasibility, r.dual_step, r.primal_step, r.mu);
    };
  }
  const sdp::Result result = sdp::solve(problem, settings);
  const sdp::SdpaReport rep = sdp::to_sdpa_convention(result);
  // Refused before any work: the status and the reason (on stderr, below) are all there is.
  const bool refused =
      result.status == sdp::Status::kInvalidInput || result.status == sdp::Status::kOutOfMemory;
  if (!o.quiet && refused) fmt::print("status: {}\n", rep.status);
  if (!o.quiet && !refused) {
    fmt::print("status: {}\n", rep.status);
    // rep.message names primal and dual as the file does (SDPA-P, SDPA-D), like the status.
    fmt::print("solver: {}\n", rep.message);
    fmt::print("primal objective (SDPA-P, c'x): {:.12e}\n", rep.primal_objective);
    fmt::print("dual objective (SDPA-D, <F0,Y>): {:.12e}\n", rep.dual_objective);
    fmt::print("relative gap {:.3e}, complementarity <X,Z> {:.3e}, primal infeasibility {:.3e}, "
               "dual infeasibility {:.3e}\n",
               rep.relative_gap, rep.relative_complementarity, rep.primal_infeasibility,
               rep.dual_infeasibility);
    fmt::print("iterations {}, time {:.3f} s (Schur assembly {:.3f} s, factorisation {:.3f} s), "
               "backend {}\n",
               result.info.iterations, result.info.solve_seconds, result.info.schur_seconds,
               result.info.factor_seconds, result.info.schur_backend);
    if (result.info.extended_iterations > 0) {
      fmt::print("end game: {} iterations with the Newton system in double-double and the NT "
                 "direction (from the best iterate on, after the double one stalled)\n",
                 result.info.extended_iterations);
    } else if (result.info.extended_work > settings.extended_max_work) {
      fmt::print("end game not taken: one iteration in double-double would cost ≈ {:.2g} "
                 "operations, over --extended-max-work {:.2g}\n",
                 result.info.extended_work, settings.extended_max_work);
    }
  }
  std::optional<sdp::RigorousBounds> bounds;
  if (o.verify && !refused) {
    sdp::VerifyOptions verify_options;  // shifted re-solves with the solve's own settings
    verify_options.settings = settings;
    bounds = sdp::to_sdpa_convention(sdp::verify_bounds(problem, result, verify_options));
    if (!o.quiet) print_bounds(*bounds, result.info.solve_seconds);
  }
  if (!o.json.empty()) {
    const auto& d = result.info.dimacs;
    nlohmann::json j = {
        {"file", o.file},
        {"status", rep.status},
        {"primal_objective", rep.primal_objective},
        {"dual_objective", rep.dual_objective},
        {"relative_gap", rep.relative_gap},
        {"relative_complementarity", rep.relative_complementarity},
        {"primal_infeasibility", rep.primal_infeasibility},
        {"dual_infeasibility", rep.dual_infeasibility},
        {"iterations", result.info.iterations},
        {"solve_seconds", result.info.solve_seconds},
        {"schur_seconds", result.info.schur_seconds},
        {"factor_seconds", result.info.factor_seconds},
        {"cone_seconds", result.info.cone_seconds},
        {"direction_seconds", result.info.direction_seconds},
        {"step_seconds", result.info.step_seconds},
        {"threads", blas_threads()},
        {"process_threads", process_threads()},
        {"direction", o.direction},
        {"schur_backend", result.info.schur_backend},
        {"schur_shifts", result.info.schur_shifts},
        {"extended_iterations", result.info.extended_iterations},
        {"extended_work", result.info.extended_work},
        {"message", rep.message},
        {"dimacs", {d.err1, d.err2, d.err3, d.err4, d.err5, d.err6}},
        {"convention", "SDPA: primal = min c'x s.t. sum x_i F_i - F_0 >= 0"},
    };
    if (result.certificate) j["certificate_violation"] = result.certificate->violation;
    if (bounds) {
      j["rigorous_lower"] = bound_json(bounds->lower);
      j["rigorous_upper"] = bound_json(bounds->upper);
      j["rigorous_lower_status"] = sdp::to_string(bounds->lower_status);
      j["rigorous_upper_status"] = sdp::to_string(bounds->upper_status);
      j["rigorous_lower_reason"] = bounds->lower_reason;
      j["rigorous_upper_reason"] = bounds->upper_reason;
      j["infeasibility_proof"] = sdp::to_string(bounds->infeasibility);
      j["infeasibility_proof_reason"] = bounds->infeasibility_reason;
      j["verify_seconds"] = bounds->verify_seconds;
    }
    out = std::move(j);
  }
  switch (result.status) {
    case sdp::Status::kOptimal:
    case sdp::Status::kPrimalInfeasible:
    case sdp::Status::kDualInfeasible:
      return kExitOk;
    case sdp::Status::kInvalidInput:
    case sdp::Status::kOutOfMemory:
      fmt::print(stderr, "error: {}: {}\n", o.file, rep.message);
      return kExitInvalidInput;
    default:
      // Without the summary (--quiet) the failure is still named, on stderr (stdout may be
      // carrying --json -).
      if (o.quiet) {
        fmt::print(stderr, "error: {}: not solved ({}); solver: {}\n", o.file, rep.status,
                   rep.message);
      }
      return kExitFailure;
  }
}

}  // namespace

void register_sdp(CLI::App& app) {
  auto* sdp_cmd = app.add_subcommand("sdp", "The in-house SDP solver");
  sdp_cmd->require_subcommand(1);
  auto* solve = sdp_cmd->add_subcommand("solve", "Solve an SDPA sparse (.dat-s[.gz]) file");
  auto o = std::make_shared<SolveOptions>();
  solve->add_option("file", o->file, "SDPA sparse file")->required();
  solve->add_option("--tol", o->tol, "Relative gap and infeasibility tolerance")
      ->check(number_in(0, 1e-2, true, "a relative tolerance; 1e-8 works well"));
  solve->add_option("--max-iter", o->max_iter, "Iteration limit")->check(CLI::PositiveNumber);
  solve->add_option("--time-limit", o->time_limit,
                    "Wall-clock limit in seconds (> 0); a run stopped by it ends time_limit")
      ->check(number_in(0, std::numeric_limits<double>::infinity(), true,
                        "seconds > 0; leave the option out for no limit"));
  solve->add_option("--max-memory", o->max_memory,
                    "Memory the solve may use, e.g. 8G (K, M, G, T: powers of 1000); default: "
                    "what the machine has available. Larger estimates are refused before "
                    "allocating (exit 2)");
  add_json_option(solve, o->json, "the result");
  solve->add_option("--schur", o->schur, "Schur backend: auto, dense, cholmod")
      ->check(CLI::IsMember({"auto", "dense", "cholmod"}));
  solve->add_option("--direction", o->direction,
                    "Search direction: hkm (default, as CSDP/SDPA) or nt (Nesterov-Todd, as "
                    "SDPT3/SeDuMi)")
      ->check(CLI::IsMember({"hkm", "nt"}));
  solve->add_option("--threads", o->threads,
                    "BLAS threads, at most the CPUs this process may run on (0: "
                    "OPENBLAS_NUM_THREADS, else one per CPU)");
  solve->add_option("--extended-max-work", o->extended_max_work,
                    "Largest estimated operation count per iteration of the double-double "
                    "Newton system (NT direction) the end game may switch to when it stalls "
                    "(0: never)")
      ->check(number_in(0, std::numeric_limits<double>::infinity(), false,
                        "an operation count; 0 disables the end game"))
      ->capture_default_str();
  solve->add_flag("--verify", o->verify,
                  "Rigorous lower and upper bounds of the optimal value from the solution, or "
                  "the proof of an infeasibility certificate (docs/sdp-solver.md section 8)");
  solve->add_flag("--quiet", o->quiet,
                  "No iteration log and no summary: nothing but errors (and --json -)");
  // Out of memory is the input's size against this machine: exit 2, as Status::kOutOfMemory.
  solve->callback([o] {
    run_command(
        "sdp solve " + o->file, o->json,
        [&](nlohmann::json& out) { return run_solve(*o, out); }, kExitInvalidInput);
  });
}

}  // namespace delaylmi::cli
