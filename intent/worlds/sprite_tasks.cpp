#include "intent/worlds/sprite_tasks.hpp"

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/worlds/sprites.hpp"

namespace intent::worlds {
namespace {

// The sprite pool a split draws task and distractor sprites from.
std::vector<int> pool(TaskSplit split) {
  std::vector<int> sprites;
  for (int i = 0; i < kSprites; ++i)
    if (is_held_out_sprite(i) == (split == TaskSplit::TestUnseen)) sprites.push_back(i);
  return sprites;
}

}  // namespace

GridTask sample_sprite_task(TaskSplit split, Rng& rng) {
  std::vector<int> sprites = pool(split);
  GridTask task;
  for (;;) {
    rng.draw_front(sprites, 3);  // three distinct sprites
    task.goal_type = sprites[0];
    task.obstacle_types = {sprites[1], sprites[2]};
    if (split == TaskSplit::TestUnseen) break;
    if (is_test_seen_combination(sprites[0], sprites[1], sprites[2]) == (split == TaskSplit::TestSeen)) break;
  }
  task.preferred_terrain = static_cast<int>(rng.below(sprite_terrain_names().size()));
  task.terrain_reward = terrain_rewards(static_cast<int>(sprite_terrain_names().size()), task.preferred_terrain);
  return task;
}

void SpriteWorldConfig::validate() const {
  require_in_range(size, 3, 1024, "size");
  require_at_least(obstacles_per_type, 0, "obstacles_per_type");
  require_at_least(distractors, -1, "distractors");
  if (!(slip >= 0.0 && slip < 1.0)) throw Error("", "slip", "expected a number in [0, 1)");
  require_at_least(horizon, 0, "horizon");
  require_number_in_range(discount, 0.0, 1.0, "discount");
  require_known(to_string(counts), "counts");
}

GridScene sample_sprite_environment(const GridTask& task, TaskSplit split, const SpriteWorldConfig& config,
                                    std::uint64_t seed) {
  config.validate();
  const int n = config.size;
  GridScene scene;
  scene.family = "sprite";
  scene.split = to_string(split);
  scene.seed = seed;
  scene.size = n;
  scene.terrain_names = sprite_terrain_names();
  scene.n_object_types = kSprites;
  scene.slip = config.slip;
  scene.horizon = config.horizon > 0 ? config.horizon : 2 * n;
  scene.discount = config.discount;
  scene.task = task;

  Rng rng(seed);
  const int per_type = config.obstacles_per_type > 0 ? config.obstacles_per_type : std::max(1, n * n / 20);
  std::vector<int> others;
  for (int s : pool(split))
    if (s != task.goal_type && s != task.obstacle_types[0] && s != task.obstacle_types[1]) others.push_back(s);
  const int distractors = config.distractors >= 0 ? config.distractors : std::max(1, n * n / 32);
  lay_out_reachable(scene, role_objects(task, config.counts, per_type, distractors, others, rng), rng);
  return scene;
}

GridScene generate_sprite_world(TaskSplit split, const SpriteWorldConfig& config, std::uint64_t seed) {
  Rng rng(seed);
  const GridTask task = sample_sprite_task(split, rng);
  GridScene scene = sample_sprite_environment(task, split, config, rng.next_u64());
  scene.seed = seed;  // the world is named by the seed it was asked for
  return scene;
}

SpriteTaskStream::SpriteTaskStream(std::uint64_t seed, TaskSplit split, SpriteWorldConfig config)
    : MetaTaskStream(seed, split), config_(config) {}

GridTask SpriteTaskStream::sample_task(Rng& rng) const { return sample_sprite_task(split(), rng); }

GridScene SpriteTaskStream::sample_environment(const GridTask& task, std::uint64_t seed) const {
  return sample_sprite_environment(task, split(), config_, seed);
}

}  // namespace intent::worlds
