// The cost of the proofs (sdp/definiteness.hpp, docs/lmi-layer.md §4) against the cost of the
// solve they verify, and the floating-point method against the exact rational one by order.
//
//   cmake --build build/release --target verification_benchmark
//   OPENBLAS_NUM_THREADS=1 build/release/benchmarks/verification_benchmark
//
// 1. BM_ProofMethod/n/method: λmin(F(x)) ≥ 0 for F(x) = Σ_k x_k l_k l_kᵀ with n/2 random rank-one
//    terms (x_k > 0 random doubles, l_k small integers), so F(x) is exactly PSD and singular.
//    The floating-point method cannot prove a singular matrix PSD (its rounding bound needs a
//    margin), so method 1 times its attempt on F(x) + I·1e-3·‖F‖ (proved) and method 2 the
//    exact elimination of the singular F(x) (proved exactly). Their ratio by n gives the
//    crossover that sets ProofOptions::exact_max_order.
// 2. BM_TeleoperationSdp / BM_HierarchySdp/N: one SDP of an analysis: solve time and the time
//    of the checks with every proof (lmi::Result::check_seconds), ratio from the same run.
// 3. BM_PlacementSdp/orders/alpha: the analysis SDP of docs/lmi-placement.md §3.4 for the
//    published TC2 gain of the flexible arm: solve time, the LMI layer's checks, and the proof of
//    §3.5 at the returned point (analysis::placement::prove_certificate, Proof::seconds: the
//    proofs alone, not the assembly of the problem).
#include <chrono>
#include <random>

#include <benchmark/benchmark.h>
#include <fmt/core.h>

#include "analysis/delay/bessel_legendre_hierarchy.hpp"
#include "analysis/delay/teleoperation_lk.hpp"
#include "analysis/placement/bessel_legendre_analysis.hpp"
#include "lmi/solve.hpp"
#include "problems/flexarm/flexarm.hpp"
#include "problems/teleoperation/lmi_data.hpp"
#include "problems/teleoperation/teleoperation_problem.hpp"
#include "sdp/definiteness.hpp"

namespace {

namespace delay = delaylmi::analysis::delay;
namespace lmi = delaylmi::lmi;
namespace sdp = delaylmi::sdp;
namespace tp = delaylmi::problems::teleoperation;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Affine {
  MatrixXd constant;
  Eigen::SparseMatrix<double> coefficients;  // n² × K
  VectorXd x;
};

// Σ_k x_k l_k l_kᵀ (+ shift·I in the constant), K = n/2 terms.
Affine singular_psd(Index n, double shift) {
  std::mt19937 rng(static_cast<unsigned>(n));
  std::uniform_int_distribution<int> entry(-3, 3);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  const Index K = std::max<Index>(1, n / 2);
  Affine a;
  a.coefficients.resize(n * n, K);
  std::vector<Eigen::Triplet<double>> t;
  a.x.resize(K);
  for (Index k = 0; k < K; ++k) {
    VectorXd l(n);
    for (Index i = 0; i < n; ++i) l(i) = entry(rng);
    l(k % n) += 4;  // never zero
    const MatrixXd F = l * l.transpose();
    for (Index j = 0; j < n; ++j)
      for (Index i = 0; i < n; ++i)
        if (F(i, j) != 0) t.emplace_back(i + j * n, k, F(i, j));
    a.x(k) = weight(rng);
  }
  a.coefficients.setFromTriplets(t.begin(), t.end());
  a.constant = MatrixXd::Zero(n, n);
  if (shift > 0) {
    MatrixXd F = MatrixXd::Zero(n, n);
    for (Index k = 0; k < K; ++k) {
      F += a.x(k) * MatrixXd(a.coefficients.col(k)).reshaped(n, n);
    }
    a.constant = shift * F.norm() * MatrixXd::Identity(n, n);
  }
  return a;
}

void BM_ProofMethod(benchmark::State& state) {
  const Index n = state.range(0);
  const bool exact = state.range(1) == 2;
  const Affine a = singular_psd(n, exact ? 0.0 : 1e-3);
  sdp::ProofOptions o;
  o.exact_max_order = exact ? n : 0;
  sdp::DefinitenessProof p;
  for (auto _ : state) {
    p = sdp::prove_eigenvalue_bound(a.constant, a.coefficients, a.x, 0.0, false, o);
    benchmark::DoNotOptimize(&p);
  }
  const bool right = p.verdict == sdp::Verdict::kProved &&
                     p.method == (exact ? sdp::ProofMethod::kExact : sdp::ProofMethod::kFloatingPoint);
  state.counters["proved"] = right ? 1 : 0;
  state.SetLabel(fmt::format("{} {}", exact ? "exact" : "floating-point", sdp::to_string(p.verdict)));
}
BENCHMARK(BM_ProofMethod)
    ->ArgsProduct({{5, 10, 20, 30, 40, 60, 80}, {1, 2}})
    ->Unit(benchmark::kMillisecond);

void report_sdp(benchmark::State& state, const lmi::Problem& p, const lmi::SolveOptions& o) {
  double solve = 0, check = 0;
  int proved = 0, constraints = 0;
  for (auto _ : state) {
    const lmi::Result r = lmi::solve(p, o);
    solve += r.solve_seconds;
    check += r.check_seconds;
    proved = 0;
    for (const auto& c : r.checks) proved += c.proof == sdp::Verdict::kProved ? 1 : 0;
    constraints = static_cast<int>(r.checks.size());
  }
  const double k = static_cast<double>(state.iterations());
  state.counters["solve_ms"] = 1e3 * solve / k;
  state.counters["verify_ms"] = 1e3 * check / k;
  state.counters["verify/solve"] = check / solve;
  state.counters["proved"] = proved;
  state.counters["constraints"] = constraints;
}

void BM_TeleoperationSdp(benchmark::State& state) {
  const auto data = tp::lmi_data(tp::paper_teleoperation()).data;
  delay::LkOptions o;
  const lmi::Problem p = delay::margin_problem(data, delay::delays_for(1.0, o.convention), o);
  lmi::SolveOptions s = o.solve;
  s.proof.exact_max_order = 40;
  report_sdp(state, p, s);
  state.SetLabel("margin SDP at 1.0 s (total convention)");
}
BENCHMARK(BM_TeleoperationSdp)->Unit(benchmark::kMillisecond);

void BM_HierarchySdp(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  MatrixXd A(2, 2), Ad(2, 2);
  A << -2, 0, 0, -0.9;
  Ad << -1, 0, -1, -1;
  const delay::LinearDelaySystem system{A, {{Ad, 1.0}}};
  const lmi::Problem p = delay::hierarchy_problem(system, 4.0, N);
  lmi::SolveOptions s = delay::HierarchyOptions::default_solve_options();
  s.proof.exact_max_order = 40;
  report_sdp(state, p, s);
  state.SetLabel(fmt::format("Seuret-Gouaisbaut example 1, N = {}, h = 4", N));
}
BENCHMARK(BM_HierarchySdp)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

void BM_PlacementSdp(benchmark::State& state) {
  namespace pl = delaylmi::analysis::placement;
  namespace flexarm = delaylmi::problems::flexarm;
  const auto data = flexarm::builtin_data();
  const pl::ScaledModel model = pl::ScaledModel::build(flexarm::model(data), flexarm::delays(data));
  const std::vector<double>& kv = data.test_case(2).k;
  const VectorXd k = Eigen::Map<const VectorXd>(kv.data(), static_cast<Index>(kv.size()));
  pl::AnalysisOptions o;
  o.orders = state.range(0) == 11 ? pl::LegendreOrders{1, 1} : pl::LegendreOrders{2, 1};
  o.alpha = 0.1 * static_cast<double>(state.range(1));
  const lmi::Problem p = pl::analysis_problem(model, k, o);
  double solve = 0, check = 0, proof = 0;
  bool proved = false;
  for (auto _ : state) {
    const lmi::Result r = lmi::solve(p, o.solve);
    solve += r.solve_seconds;
    check += r.check_seconds;
    const pl::Proof pr = r.y ? pl::prove_certificate(model, k, o, *r.y) : pl::Proof{};
    proof += pr.seconds;
    proved = pr.proved();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["solve_ms"] = 1e3 * solve / n;
  state.counters["check_ms"] = 1e3 * check / n;
  state.counters["proof_ms"] = 1e3 * proof / n;
  state.counters["proof/solve"] = proof / solve;
  state.counters["proved"] = proved ? 1 : 0;
  state.SetLabel(fmt::format("flexarm TC2 published k, orders ({},{}), alpha = {:g}",
                             o.orders.n1, o.orders.n2, o.alpha));
}
// α = 0, and α near the certified bound of each order (2.641 at (1,1), 3.836 at (2,1)).
BENCHMARK(BM_PlacementSdp)
    ->Args({11, 0})
    ->Args({11, 26})
    ->Args({21, 0})
    ->Args({21, 38})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
