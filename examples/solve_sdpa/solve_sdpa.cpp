// Solve an SDPA sparse file with delaylmi's interior-point solver, as a library.
//
// Usage: solve_sdpa FILE.dat-s [EXPECTED_OPTIMUM]
// Prints the status and both objectives in the file's (SDPA) convention; with an expected
// optimum, the exit code says whether the primal objective matches it to 1e-6 (relative).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include <sdp/sdpa_io.hpp>
#include <sdp/solver.hpp>

namespace sdp = delaylmi::sdp;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: solve_sdpa FILE.dat-s [EXPECTED_OPTIMUM]\n");
    return 2;
  }
  sdp::Problem problem;
  try {
    problem = sdp::read_sdpa(argv[1]);
  } catch (const std::exception& e) {  // the message names the file, line and rule
    std::fprintf(stderr, "solve_sdpa: %s\n", e.what());
    return 2;
  }
  sdp::Settings settings;  // tolerances 1e-8; the BLAS's thread count is the process's own
  const sdp::Result result = sdp::solve(problem, settings);
  const sdp::SdpaReport report = sdp::to_sdpa_convention(result);
  std::printf("%s: %s, primal objective %.10e, dual objective %.10e, %d iterations\n",
              argv[1],
              report.status.c_str(),
              report.primal_objective,
              report.dual_objective,
              result.info.iterations);
  if (argc > 2) {
    const double expected = std::atof(argv[2]);
    const bool match = report.status == "optimal" && std::abs(report.primal_objective - expected) <=
                                                         1e-6 * (1 + std::abs(expected));
    std::printf("expected %.10e: %s\n", expected, match ? "match" : "MISMATCH");
    return match ? 0 : 1;
  }
  return report.status == "optimal" ? 0 : 1;
}
