#include "worlds/sprite_tasks.hpp"

#include <algorithm>
#include <deque>

#include "common/error.hpp"
#include "worlds/sprites.hpp"

namespace intent::worlds {
namespace {

constexpr int kLayoutAttempts = 200;

// The sprite pool a split draws task and distractor sprites from.
std::vector<int> pool(SpriteSplit split) {
  std::vector<int> sprites;
  for (int i = 0; i < kSprites; ++i)
    if (is_held_out_sprite(i) == (split == SpriteSplit::TestUnseen)) sprites.push_back(i);
  return sprites;
}

SpriteSplit split_of(const GridScene& scene) {
  return scene.split.empty() ? SpriteSplit::Train : parse_split(scene.split, "split");
}

// Lays out `objects` on fresh terrain until the goal is reachable everywhere.
void lay_out(GridScene& scene, const std::vector<int>& objects, Rng& rng) {
  for (int attempt = 0; attempt < kLayoutAttempts; ++attempt) {
    scene.terrain = random_terrain(scene.size, scene.n_terrain_types(), rng);
    place_objects(scene, objects, rng);
    if (goal_reachable_everywhere(scene)) return;
  }
  throw Error("", "--size",
              "no layout in " + std::to_string(kLayoutAttempts) +
                  " attempts lets every cell reach the goal; use a larger grid or fewer obstacles");
}

}  // namespace

std::string split_name(SpriteSplit split) {
  switch (split) {
    case SpriteSplit::Train:
      return "train";
    case SpriteSplit::TestSeen:
      return "test-seen";
    default:
      return "test-unseen";
  }
}

SpriteSplit parse_split(const std::string& name, const std::string& option) {
  if (name == "train") return SpriteSplit::Train;
  if (name == "test-seen") return SpriteSplit::TestSeen;
  if (name == "test-unseen") return SpriteSplit::TestUnseen;
  throw Error("", option, "expected train, test-seen or test-unseen, got \"" + name + "\"");
}

bool is_test_seen_combination(int goal, int obstacle_a, int obstacle_b) {
  const std::uint64_t key = (static_cast<std::uint64_t>(goal) << 16) |
                            (static_cast<std::uint64_t>(std::min(obstacle_a, obstacle_b)) << 8) |
                            static_cast<std::uint64_t>(std::max(obstacle_a, obstacle_b));
  return Rng(key ^ 0x7e57'5eedULL).next_u64() % 8 == 0;
}

GridTask sample_sprite_task(SpriteSplit split, Rng& rng) {
  std::vector<int> sprites = pool(split);
  GridTask task;
  for (;;) {
    // Three distinct sprites: a partial Fisher–Yates shuffle.
    for (int k = 0; k < 3; ++k) std::swap(sprites[k], sprites[k + rng.below(sprites.size() - k)]);
    task.goal_type = sprites[0];
    task.obstacle_types = {sprites[1], sprites[2]};
    if (split == SpriteSplit::TestUnseen) break;
    if (is_test_seen_combination(sprites[0], sprites[1], sprites[2]) == (split == SpriteSplit::TestSeen)) break;
  }
  task.preferred_terrain = static_cast<int>(rng.below(sprite_terrain_names().size()));
  task.terrain_reward = terrain_rewards(static_cast<int>(sprite_terrain_names().size()), task.preferred_terrain);
  return task;
}

GridScene sample_sprite_environment(const GridTask& task, SpriteSplit split, const SpriteWorldConfig& config,
                                    std::uint64_t seed) {
  const int n = config.size;
  if (n < 3 || n > 1024) throw Error("", "--size", "expected an integer in [3, 1024], got " + std::to_string(n));
  if (!(config.slip >= 0.0 && config.slip < 1.0)) throw Error("", "--slip", "expected a number in [0, 1)");
  if (!(config.discount > 0.0 && config.discount <= 1.0)) throw Error("", "--discount", "expected a number in (0, 1]");
  if (config.horizon < 0) throw Error("", "--horizon", "expected an integer >= 1 (0 for 2N)");
  GridScene scene;
  scene.family = "sprite";
  scene.split = split_name(split);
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
  std::vector<int> distractors(config.distractors >= 0 ? config.distractors : std::max(1, n * n / 32));
  for (int& d : distractors) d = others[rng.below(others.size())];
  lay_out(scene, task_objects(task, per_type, distractors), rng);
  return scene;
}

GridScene generate_sprite_world(SpriteSplit split, const SpriteWorldConfig& config, std::uint64_t seed) {
  Rng rng(seed);
  const GridTask task = sample_sprite_task(split, rng);
  GridScene scene = sample_sprite_environment(task, split, config, rng.next_u64());
  scene.seed = seed;  // the world is named by the seed it was asked for
  return scene;
}

GridScene rearrange(const GridScene& scene, std::uint64_t seed) {
  if (!scene.task) throw Error("", "task", "only a scene with a task can be rearranged");
  split_of(scene);  // validates the split name
  GridScene out = scene;
  out.seed = seed;
  // The goal first, then the rest in a canonical order: the result depends on
  // the scene's objects, not on where they were.
  std::vector<int> objects;
  for (int o : scene.object)
    if (o >= 0 && o != scene.task->goal_type) objects.push_back(o);
  std::sort(objects.begin(), objects.end());
  objects.insert(objects.begin(), scene.task->goal_type);
  Rng rng(seed);
  lay_out(out, objects, rng);
  return out;
}

bool goal_reachable_everywhere(const GridScene& scene) {
  const int n = scene.size;
  std::vector<char> blocked(scene.cells(), 0);
  for (int c : obstacle_cells(scene)) blocked[c] = 1;
  std::vector<int> distance(scene.cells(), -1);
  std::deque<int> frontier;
  for (int c : goal_cells(scene)) distance[c] = 0, frontier.push_back(c);
  if (frontier.empty()) return false;
  while (!frontier.empty()) {
    const int c = frontier.front();
    frontier.pop_front();
    for (const auto& move : grid_moves()) {
      const int r = c / n + move[0], col = c % n + move[1];
      if (r < 0 || r >= n || col < 0 || col >= n) continue;
      const int next = r * n + col;
      if (blocked[next] || distance[next] >= 0) continue;
      distance[next] = distance[c] + 1;
      frontier.push_back(next);
    }
  }
  for (int c = 0; c < scene.cells(); ++c)
    if (!blocked[c] && (distance[c] < 0 || distance[c] > scene.horizon - 1)) return false;
  return true;
}

SpriteTaskStream::SpriteTaskStream(std::uint64_t seed, SpriteSplit split, SpriteWorldConfig config)
    : root_(seed), split_(split), config_(config) {}

MetaTask SpriteTaskStream::task(std::uint64_t batch, std::uint64_t index) const {
  Rng rng = root_.split(batch).split(index);
  const GridTask task = sample_sprite_task(split_, rng);
  MetaTask meta;
  meta.support = sample_sprite_environment(task, split_, config_, rng.next_u64());
  meta.query = rearrange(meta.support, rng.next_u64());
  return meta;
}

std::vector<MetaTask> SpriteTaskStream::batch(std::uint64_t batch, int size) const {
  std::vector<MetaTask> tasks;
  tasks.reserve(size);
  for (int i = 0; i < size; ++i) tasks.push_back(task(batch, static_cast<std::uint64_t>(i)));
  return tasks;
}

}  // namespace intent::worlds
