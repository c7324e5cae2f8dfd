// LMI placement (docs/lmi-placement.md) on the two-link flexible arm: time per analysis
// SDP (orders (1,1), (2,1), (3,1); Finsler form) and per full synthesis, with the in-house solver
// and with the csdp program on the same SDPs (lmi exports .dat-s), in one run. The target is
// the C++ peer, not a Python/cvxopt implementation. Counters: margin (analysis), certified α
// and SDPs (synthesis), so a faster but wrong run is visible.
//
//   cmake --build build/release --target placement_benchmark
//   build/release/benchmarks/placement_benchmark --benchmark_repetitions=3
#include <algorithm>

#include <benchmark/benchmark.h>

#include "analysis/placement/bessel_legendre_analysis.hpp"
#include "analysis/placement/synthesis.hpp"
#include "analysis/receptance/assignment.hpp"
#include "problems/flexarm/flexarm.hpp"

namespace {

namespace pl = delaylmi::analysis::placement;
namespace rc = delaylmi::analysis::receptance;
namespace flexarm = delaylmi::problems::flexarm;
using delaylmi::lmi::Backend;

const pl::ScaledModel& arm() {
  static const pl::ScaledModel m = [] {
    const auto data = flexarm::builtin_data();
    return pl::ScaledModel::build(flexarm::model(data), flexarm::delays(data));
  }();
  return m;
}

Eigen::VectorXd published_gain(int tc) {
  const auto data = flexarm::builtin_data();
  const auto& k = data.test_case(tc).k;
  return Eigen::Map<const Eigen::VectorXd>(k.data(), static_cast<Eigen::Index>(k.size()));
}

const char* backend_name(Backend b) { return b == Backend::kCsdp ? "csdp" : "delaylmi"; }

// range(0): backend; range(1), range(2): orders; range(3): 1 = Finsler form. TC2 published k.
void BM_AnalysisSdp(benchmark::State& state) {
  const auto backend = static_cast<Backend>(state.range(0));
  pl::AnalysisOptions o;
  o.orders = {static_cast<int>(state.range(1)), static_cast<int>(state.range(2))};
  o.solve.backend = backend;
  const bool finsler = state.range(3) == 1;
  const Eigen::VectorXd k = published_gain(2);
  double margin = 0;
  bool certified = false;
  for (auto _ : state) {
    const pl::AnalysisReport r = finsler ? pl::finsler_analyse(arm(), k, o).analysis
                                         : pl::analyse(arm(), k, o);
    if (r.status == delaylmi::lmi::Status::kBackendUnavailable) {
      state.SkipWithError("csdp not installed");
      return;
    }
    margin = r.margin.value_or(0);
    certified = r.certified();
  }
  state.counters["margin"] = margin;
  state.counters["certified"] = certified ? 1 : 0;
  state.SetLabel(backend_name(backend));
}
BENCHMARK(BM_AnalysisSdp)
    ->ArgsProduct({{static_cast<int>(Backend::kDelaylmi), static_cast<int>(Backend::kCsdp)},
                   {1, 2, 3},
                   {1},
                   {0, 1}})
    ->Unit(benchmark::kMillisecond);

// range(0): backend; range(1): test case (2: orders (1,1), 1: orders (2,1), as the order rule
// of docs/lmi-placement.md §4.3 picks them).
void BM_Synthesis(benchmark::State& state) {
  const auto backend = static_cast<Backend>(state.range(0));
  const int tc = static_cast<int>(state.range(1));
  const auto data = flexarm::builtin_data();
  const rc::Receptance rec(flexarm::model(data));
  const rc::Assignment a = rc::assign(rec, flexarm::delays(data), data.test_case(tc).poles);
  pl::SynthesisOptions o;
  o.orders = tc == 2 ? pl::LegendreOrders{1, 1} : pl::LegendreOrders{2, 1};
  o.sharpen_orders.reset();
  o.analysis.solve.backend = backend;
  pl::SynthesisReport r;
  for (auto _ : state) {
    r = pl::synthesise(arm(), a.k0, a.V, o);
    if (r.final_analysis.status == delaylmi::lmi::Status::kBackendUnavailable) {
      state.SkipWithError("csdp not installed");
      return;
    }
  }
  state.counters["alpha"] = r.alpha;
  state.counters["certified"] = r.certified ? 1 : 0;
  state.counters["sdps"] = r.sdps;
  state.counters["iterations"] = r.iterations;
  state.counters["ms_per_sdp"] = 1e3 * r.seconds / std::max(1, r.sdps);
  state.SetLabel(backend_name(backend));
}
BENCHMARK(BM_Synthesis)
    ->ArgsProduct({{static_cast<int>(Backend::kDelaylmi), static_cast<int>(Backend::kCsdp)}, {2, 1}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
