// SpriteWorld rendering: one scene to pixels, and to the float buffer a CNN takes.

#include <benchmark/benchmark.h>

#include "intent/worlds/sprite_tasks.hpp"
#include "intent/worlds/sprites.hpp"

namespace {

void BM_RenderSpriteScene(benchmark::State& state) {
  intent::worlds::SpriteWorldConfig config;
  config.size = static_cast<int>(state.range(0));
  const auto scene = intent::worlds::generate_sprite_world(intent::worlds::TaskSplit::Train, config, 1);
  const intent::worlds::SpriteRenderer renderer(10);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(scene));
}

void BM_RenderToTensorBuffer(benchmark::State& state) {
  const auto scene = intent::worlds::generate_sprite_world(intent::worlds::TaskSplit::Train, {}, 1);
  const intent::worlds::SpriteRenderer renderer(10);
  for (auto _ : state) benchmark::DoNotOptimize(intent::worlds::to_chw_rgb(renderer.render(scene)));
}

void BM_SampleMetaTask(benchmark::State& state) {
  const intent::worlds::SpriteTaskStream stream(1, intent::worlds::TaskSplit::Train);
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(stream.task(0, i++));
}

}  // namespace

BENCHMARK(BM_RenderSpriteScene)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RenderToTensorBuffer)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SampleMetaTask)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
