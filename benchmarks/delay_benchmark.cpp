// The Bessel–Legendre hierarchy (docs/delay-systems.md §3): per order N the size of the SDP and
// its solve time for random systems with n = 2, 4, 8, 16 states (A + Ad Hurwitz), with the
// in-house solver and with the csdp program on the same SDP (lmi exports .dat-s), in one run;
// the counter `csdp_over_delaylmi` is the ratio of the two times, t_delaylmi and t_csdp the two
// optimal margins t* (equal up to the solvers' tolerances). The delay is h = 0.2. csdp's time
// includes writing the .dat-s file and starting the program (about 12 ms on the build machine).
//
//   cmake -DDELAYLMI_BUILD_BENCHMARKS=ON build/release
//   cmake --build build/release --target delay_benchmark
//   build/release/benchmarks/delay_benchmark
#include <chrono>
#include <random>

#include <Eigen/SVD>
#include <benchmark/benchmark.h>

#include "analysis/delay/bessel_legendre_hierarchy.hpp"
#include "lmi/solve.hpp"

namespace {

namespace dl = delaylmi::analysis::delay;
namespace lmi = delaylmi::lmi;
using Eigen::MatrixXd;

// A random system with A + Ad Hurwitz and delay-dependent: A = X − (‖X‖₂ + 1)·I,
// Ad = 0.5·Y/‖Y‖₂ (seeded by n, so every run solves the same SDPs).
dl::LinearDelaySystem random_system(Eigen::Index n) {
  std::mt19937 gen(static_cast<unsigned>(1000 + n));
  std::normal_distribution<double> d(0.0, 1.0);
  MatrixXd X(n, n), Y(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      X(i, j) = d(gen);
      Y(i, j) = d(gen);
    }
  }
  const double nx = X.jacobiSvd().singularValues()(0);
  const double ny = Y.jacobiSvd().singularValues()(0);
  return {X - (nx + 1) * MatrixXd::Identity(n, n), {{0.5 * Y / ny, 1.0}}};
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// range(0): n; range(1): N.
void BM_HierarchySdp(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  const int N = static_cast<int>(state.range(1));
  const lmi::Problem p = dl::hierarchy_problem(random_system(n), 0.2, N);
  const lmi::CompiledProblem compiled = lmi::compile(p);
  lmi::SolveOptions own = dl::HierarchyOptions::default_solve_options();
  lmi::SolveOptions csdp = own;
  csdp.backend = lmi::Backend::kCsdp;
  double own_s = 0, csdp_s = 0;
  lmi::Result ro, rc;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    ro = lmi::solve(p, compiled, own);
    own_s = seconds(t0);
    t0 = std::chrono::steady_clock::now();
    rc = lmi::solve(p, compiled, csdp);
    csdp_s = seconds(t0);
    if (rc.status == lmi::Status::kBackendUnavailable) {
      state.SkipWithError("csdp not installed");
      return;
    }
    state.SetIterationTime(own_s);
  }
  state.counters["scalars"] = static_cast<double>(compiled.size.used_scalar_variables);
  state.counters["phi_order"] = static_cast<double>(p.constraints()[0].expr.rows());
  state.counters["delaylmi_ms"] = 1e3 * own_s;
  state.counters["csdp_ms"] = 1e3 * csdp_s;
  state.counters["csdp_over_delaylmi"] = csdp_s / own_s;
  state.counters["t_delaylmi"] = ro.objective.value_or(0);  // t*: the same SDP, the same optimum
  state.counters["t_csdp"] = rc.objective.value_or(0);
  state.SetLabel(compiled.size.block_summary());
}
// Every (n, N) but n = 16 at N = 8: 10 712 scalars, minutes per solve for either solver.
void sizes(benchmark::internal::Benchmark* b) {
  for (const int N : {0, 1, 2, 4, 8}) {
    for (const int n : {2, 4, 8, 16}) {
      if (n * (N + 1) <= 80) b->Args({n, N});
    }
  }
}
BENCHMARK(BM_HierarchySdp)
    ->Apply(sizes)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
