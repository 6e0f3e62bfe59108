// Google Benchmark version of `intent bench solver` and of `intent bench meta`'s
// IRL part, for profiling and for comparing builds (native, portable) without
// the CLI: one MaxEnt gradient and one HVP on the reference gridworld (slip),
// and a meta-iteration's batched solves on a deterministic grid-family MDP.

#include <benchmark/benchmark.h>

#include "bench/irl_part.hpp"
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

// `intent bench meta`'s IRL part (bench/irl_part.hpp) on 1 thread: state.range(0) the grid, (1) the batch.
void BM_IrlPart(benchmark::State& state) {
  const int grid = static_cast<int>(state.range(0));
  intent::irl::SolverOptions options;
  options.threads = 1;
  intent::bench::IrlPart part(grid, 2 * grid, static_cast<int>(state.range(1)), options);
  for (auto _ : state) part.run();
}

}  // namespace

BENCHMARK(BM_IrlPart)->ArgsProduct({{8, 32}, {1, 8}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Gradient)->ArgsProduct({{16, 32, 64, 128}, {1, 2}})->Args({512, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hvp)->ArgsProduct({{16, 32, 64, 128}, {1, 2}})->Args({512, 1})->Unit(benchmark::kMillisecond);
int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::AddCustomContext("sweeps", intent::irl::sweep_instruction_set());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
