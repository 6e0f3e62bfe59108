// Google Benchmark version of `intent bench solver`, for profiling and for
// comparing builds: one MaxEnt gradient and one HVP on the reference gridworld.

#include <benchmark/benchmark.h>

#include "intent/common/rng.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/worlds/reference_grid.hpp"

namespace {

struct Fixture {
  explicit Fixture(int n, int threads = 1) : mdp(intent::worlds::reference_gridworld(n, 64, 0)) {
    intent::irl::DemoStatistics demos;
    demos.start = mdp.start;
    demos.visitation = Eigen::VectorXd::Zero(mdp.n_states);
    intent::irl::SolverOptions options;
    options.threads = threads;
    objective =
        std::make_unique<intent::irl::MaxEntObjective>(mdp, std::vector<intent::irl::DemoStatistics>{demos}, options);
    tangent = Eigen::VectorXd::Ones(mdp.n_states);
  }
  intent::worlds::TabularMdp mdp;
  std::unique_ptr<intent::irl::MaxEntObjective> objective;
  Eigen::VectorXd gradient, tangent;
};

void BM_Gradient(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(f.objective->evaluate(f.mdp.reward, &f.gradient));
  state.counters["SA-updates/s"] =
      benchmark::Counter(static_cast<double>(f.mdp.n_states) * f.mdp.n_actions * f.mdp.horizon,
                         benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Hvp(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  f.objective->evaluate(f.mdp.reward, &f.gradient);
  for (auto _ : state) benchmark::DoNotOptimize(f.objective->hvp(f.tangent));
}

}  // namespace

BENCHMARK(BM_Gradient)->ArgsProduct({{16, 32, 64, 128}, {1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hvp)->ArgsProduct({{16, 32, 64, 128}, {1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
