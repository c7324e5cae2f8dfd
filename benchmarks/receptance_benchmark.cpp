// Receptance method on the two-link flexible arm: time to design with each optimiser, time of
// the delayed spectrum against the discretisation size N, and a reference: NLopt's GN_ISRES alone
// with the GA's budget (population × generations = 6000 evaluations) on the same fitness.
//
// The benchmarks link sdp and analysis only, so the arm's M, C, K are built here from Table 1 with
// the formulas of problems/flexarm (m1 = 0.030 and c22 = 3.0e-4 as recovered in
// docs/receptance.md §7).
#include <complex>
#include <vector>

#include <benchmark/benchmark.h>

#include "analysis/nlp/derivative_free.hpp"
#include "analysis/receptance/assignment.hpp"
#include "analysis/receptance/loop_gain.hpp"
#include "analysis/receptance/robust_design.hpp"
#include "analysis/receptance/spectrum.hpp"

namespace {

using namespace delaylmi::analysis::receptance;
using cd = std::complex<double>;

SecondOrderSystem arm() {
  const double ks = 0.1772, Jm = 2.70e-5, Jd = 1.08e-5, J1 = 4.82e-4, J2 = 1.68e-4, m1 = 0.030,
               m2 = 0.021, menc = 0.100, mb = 0.025, l1 = 0.170, l2 = 0.155, g = 9.81;
  const double m2eq = m2 + menc + mb, m12 = 0.5 * m2 * l1 * l2;
  SecondOrderSystem s;
  s.M = Eigen::Matrix2d{{Jm + Jd + J1 + m2eq * l1 * l1, m12}, {m12, J2}};
  s.K = Eigen::Matrix2d{{ks + (0.5 * m1 + m2eq) * g * l1, -ks}, {-ks, ks + 0.5 * m2 * g * l2}};
  s.C = Eigen::Matrix2d{{1.2e-2, 4.0e-4}, {4.0e-4, 3.0e-4}};
  s.B = Eigen::Vector2d(1, 0);
  return s;
}

struct TestCase {
  std::vector<cd> poles;
  double ms;
};
const TestCase kCases[] = {{{{-5.0, 38.177}}, 1.75}, {{{-10.0, 20.0}}, 2.0}};
const Delays kDelays{0.04, 0.05};

void BM_Design(benchmark::State& state) {
  const auto kind = static_cast<OptimizerKind>(state.range(0));
  const TestCase& tc = kCases[state.range(1)];
  const Receptance r(arm());
  const Assignment a = assign(r, kDelays, tc.poles);
  DesignSettings s;  // the paper's settings
  s.target_ms = tc.ms;
  s.seed = 1;
  Design d;
  for (auto _ : state) {
    d = design_robust_gain(r, kDelays, a, kind, s);
    benchmark::DoNotOptimize(d.k.data());
  }
  state.SetLabel(std::string(to_string(kind)) + (state.range(1) == 0 ? " TC1" : " TC2"));
  state.counters["Ms"] = d.robustness.ms;
  state.counters["target_met"] = d.target_met ? 1 : 0;
  state.counters["evaluations"] = d.outcome.evaluations;
}
BENCHMARK(BM_Design)
    ->ArgsProduct({{static_cast<int>(OptimizerKind::kGeneticAlgorithm),
                    static_cast<int>(OptimizerKind::kIpopt),
                    static_cast<int>(OptimizerKind::kNlopt)},
                   {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// Reference: GN_ISRES alone with the GA's evaluation budget on the GA's fitness.
void BM_ReferenceIsresSameBudget(benchmark::State& state) {
  const TestCase& tc = kCases[state.range(0)];
  const Receptance r(arm());
  const Assignment a = assign(r, kDelays, tc.poles);
  DesignSettings s;
  s.target_ms = tc.ms;
  const LoopGainGrid grid(r, kDelays, s.grid);
  const RobustDesignProblem problem(grid, a, s);
  delaylmi::analysis::nlp::NloptOutcome out;
  for (auto _ : state) {
    delaylmi::analysis::nlp::NloptSettings ns;
    ns.max_evaluations = s.ga.population * s.ga.generations;
    ns.stop_value = s.ga.fitness_tolerance;
    ns.seed = 1;
    const Eigen::VectorXd ub = Eigen::VectorXd::Constant(problem.dimension(), s.kr_bound);
    out = delaylmi::analysis::nlp::minimize_nlopt(
        [&](const Eigen::VectorXd& kr) { return problem.fitness(kr); },
        -ub,
        ub,
        Eigen::VectorXd::Zero(problem.dimension()),
        delaylmi::analysis::nlp::NloptAlgorithm::kIsres,
        ns);
    benchmark::DoNotOptimize(out.x.data());
  }
  state.SetLabel(state.range(0) == 0 ? "ISRES TC1" : "ISRES TC2");
  state.counters["fitness"] = out.objective;
  state.counters["evaluations"] = out.evaluations;
}
BENCHMARK(BM_ReferenceIsresSameBudget)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// The GA alone on the same fitness (fitness reached, for the reference above).
void BM_GaFitnessOnly(benchmark::State& state) {
  const TestCase& tc = kCases[state.range(0)];
  const Receptance r(arm());
  const Assignment a = assign(r, kDelays, tc.poles);
  DesignSettings s;
  s.target_ms = tc.ms;
  s.seed = 1;
  const LoopGainGrid grid(r, kDelays, s.grid);
  const RobustDesignProblem problem(grid, a, s);
  OptimizerOutcome out;
  for (auto _ : state) {
    out = make_optimizer(OptimizerKind::kGeneticAlgorithm)->minimize(problem);
    benchmark::DoNotOptimize(out.kr.data());
  }
  state.SetLabel(state.range(0) == 0 ? "GA TC1" : "GA TC2");
  state.counters["fitness"] = out.fitness;
  state.counters["evaluations"] = out.evaluations;
}
BENCHMARK(BM_GaFitnessOnly)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

// Collocation + Newton (no argument principle) against N; TC1 with k0.
void BM_SpectrumCollocation(benchmark::State& state) {
  const SecondOrderSystem sys = arm();
  const Assignment a = assign(Receptance(sys), kDelays, kCases[0].poles);
  SpectrumSettings s;
  s.collocation_nodes = static_cast<int>(state.range(0));
  s.argument_principle = false;
  int count = 0;
  for (auto _ : state) {
    const Spectrum sp = delayed_spectrum(sys, kDelays, a.k0, s);
    count = sp.count();
    benchmark::DoNotOptimize(count);
  }
  state.counters["roots"] = count;
}
BENCHMARK(BM_SpectrumCollocation)
    ->Arg(20)
    ->Arg(40)
    ->Arg(60)
    ->Arg(120)
    ->Unit(benchmark::kMillisecond);

// The argument-principle count alone on the region's bounding rectangle.
void BM_ArgumentPrinciple(benchmark::State& state) {
  const SecondOrderSystem sys = arm();
  const Assignment a = assign(Receptance(sys), kDelays, kCases[0].poles);
  const Spectrum sp = delayed_spectrum(sys, kDelays, a.k0, {.argument_principle = false});
  const double R = 1.01 * sp.radius_bound + 1;
  int count = 0;
  for (auto _ : state) {
    count =
        count_roots_in_rectangle(sys, kDelays, a.k0, -20, R, R, static_cast<int>(state.range(0)))
            .value_or(-1);
    benchmark::DoNotOptimize(count);
  }
  state.counters["count"] = count;
}
BENCHMARK(BM_ArgumentPrinciple)->Arg(4000)->Arg(40000)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
