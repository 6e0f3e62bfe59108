#include "intent/worlds/grid_tasks.hpp"

#include <algorithm>

#include "intent/common/error.hpp"

namespace intent::worlds {
namespace {

int held_out_types(int n_object_types) { return std::max(2, n_object_types / 4); }

}  // namespace

bool is_held_out_grid_type(int type, int n_object_types) {
  return type >= n_object_types - held_out_types(n_object_types);
}

GridTask sample_grid_task(TaskSplit split, const GridWorldConfig& config, Rng& rng) {
  const int types = config.n_object_types;
  if (types - held_out_types(types) < 3)
    throw Error("", "object types",
                "the grid family's splits need at least 5 object types, got " + std::to_string(types));
  std::vector<int> training, held_out;
  for (int t = 0; t < types; ++t) (is_held_out_grid_type(t, types) ? held_out : training).push_back(t);
  GridTask task;
  if (split == TaskSplit::TestUnseen) {
    rng.draw_front(held_out, 1);
    task.goal_type = held_out[0];
    std::vector<int> others;
    for (int t = 0; t < types; ++t)
      if (t != task.goal_type) others.push_back(t);
    rng.draw_front(others, 2);
    task.obstacle_types = {others[0], others[1]};
  } else {
    const bool seen = split == TaskSplit::TestSeen;
    // A reserved combination is about one in eight: a few draws. The loop
    // ends for every type count: the training types always include 0, 1 and
    // 2, whose three combinations are of both kinds (tested).
    for (;;) {
      rng.draw_front(training, 3);
      if (is_test_seen_combination(training[0], training[1], training[2]) == seen) break;
    }
    task.goal_type = training[0];
    task.obstacle_types = {training[1], training[2]};
  }
  task.preferred_terrain = static_cast<int>(rng.below(config.n_terrain_types));
  task.terrain_reward = terrain_rewards(config.n_terrain_types, task.preferred_terrain);
  return task;
}

GridScene sample_grid_environment(const GridTask& task, TaskSplit split, const GridWorldConfig& config,
                                  std::uint64_t seed) {
  GridScene scene = blank_grid_scene(config);
  scene.split = to_string(split);
  scene.seed = seed;
  scene.task = task;
  std::vector<int> others;
  for (int t = 0; t < config.n_object_types; ++t) {
    const bool in_task = t == task.goal_type || t == task.obstacle_types[0] || t == task.obstacle_types[1];
    if (!in_task && (split == TaskSplit::TestUnseen || !is_held_out_grid_type(t, config.n_object_types)))
      others.push_back(t);
  }
  Rng rng(seed);
  const std::vector<int> objects =
      role_objects(task, config.counts, obstacle_cells_per_type(config), distractor_count(config), others, rng);
  lay_out_reachable(scene, objects, rng);
  return scene;
}

GridScene generate_grid_split_world(TaskSplit split, const GridWorldConfig& config) {
  Rng rng(config.seed);
  const GridTask task = sample_grid_task(split, config, rng);
  GridScene scene = sample_grid_environment(task, split, config, rng.next_u64());
  scene.seed = config.seed;  // the world is named by the seed it was asked for
  return scene;
}

GridTaskStream::GridTaskStream(std::uint64_t seed, TaskSplit split, GridWorldConfig config)
    : MetaTaskStream(seed, split), config_(config) {}

GridTask GridTaskStream::sample_task(Rng& rng) const { return sample_grid_task(split(), config_, rng); }

GridScene GridTaskStream::sample_environment(const GridTask& task, std::uint64_t seed) const {
  return sample_grid_environment(task, split(), config_, seed);
}

}  // namespace intent::worlds
