#pragma once
// SpriteWorld's task distribution (DESIGN §6, `sprite`): tasks, their splits,
// random environments, rearranged environments, and the task stream that
// meta-training draws from.
//
// A task is (goal sprite, two obstacle sprites, terrain preference). Splits:
//   train        three training sprites (0..79) in a combination not reserved for test-seen;
//   test-seen    three training sprites in a reserved combination: each reserved
//                combination is decided by a fixed hash of (goal, {obstacles}),
//                so no train stream can ever produce one;
//   test-unseen  three held-out sprites (80..99).
// Distractor sprites come from the same pool as the task's sprites.

#include <cstdint>
#include <string>
#include <vector>

#include "common/rng.hpp"
#include "worlds/grid_world.hpp"

namespace intent::worlds {

enum class SpriteSplit { Train, TestSeen, TestUnseen };

/// "train", "test-seen", "test-unseen"; parse throws intent::Error naming `option` otherwise.
std::string split_name(SpriteSplit split);
SpriteSplit parse_split(const std::string& name, const std::string& option = "--split");

/// Whether the combination of goal and (unordered) obstacles is reserved for
/// test-seen. Defined for training sprites; about one combination in eight is reserved.
bool is_test_seen_combination(int goal, int obstacle_a, int obstacle_b);

/// A random task of `split`: sprites and terrain preference (grass or dirt, the
/// other at -0.1), rewards +1 goal / -5 obstacles.
GridTask sample_sprite_task(SpriteSplit split, Rng& rng);

struct SpriteWorldConfig {
  int size = 8;                ///< N
  int obstacles_per_type = 0;  ///< 0: max(1, N²/20)
  int distractors = -1;        ///< -1: max(1, N²/32)
  double slip = 0.0;
  int horizon = 0;  ///< 0: 2N
  double discount = 0.99;
};

/// An environment of `task`: the goal sprite once, each obstacle sprite
/// `obstacles_per_type` times, distractor sprites of the split's pool, and a
/// random terrain tiling, laid out so that from every non-obstacle cell the goal
/// can be reached without touching an obstacle within the horizon. Determined
/// by `seed`. Throws intent::Error for a configuration that cannot be built.
GridScene sample_sprite_environment(const GridTask& task, SpriteSplit split, const SpriteWorldConfig& config,
                                    std::uint64_t seed);

/// A task and an environment from one seed: what `intent world --family sprite` makes.
GridScene generate_sprite_world(SpriteSplit split, const SpriteWorldConfig& config, std::uint64_t seed);

/// The same task with the same objects moved to new cells and the terrain
/// re-tiled (still solvable in the sense above), determined by `seed`.
GridScene rearrange(const GridScene& scene, std::uint64_t seed);

/// True when every cell that holds no obstacle reaches a goal cell through
/// non-obstacle cells (8-connected moves) in at most horizon - 1 steps.
bool goal_reachable_everywhere(const GridScene& scene);

/// One meta-learning task: the support environment A and the rearranged query environment B.
struct MetaTask {
  GridScene support;
  GridScene query;
};

/// The on-the-fly task stream for meta-training: task i of batch t depends
/// only on (seed, split, config, t, i), so a batch is the same however it is
/// split across workers, and nothing is stored.
class SpriteTaskStream {
 public:
  SpriteTaskStream(std::uint64_t seed, SpriteSplit split, SpriteWorldConfig config = {});
  MetaTask task(std::uint64_t batch, std::uint64_t index) const;
  std::vector<MetaTask> batch(std::uint64_t batch, int size) const;

 private:
  Rng root_;
  SpriteSplit split_;
  SpriteWorldConfig config_;
};

}  // namespace intent::worlds
