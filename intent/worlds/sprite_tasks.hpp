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

#include "intent/common/rng.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/meta_tasks.hpp"

namespace intent::worlds {

/// A random task of `split`: sprites and terrain preference (grass or dirt, the
/// other at -0.1), rewards +1 goal / -5 obstacles.
GridTask sample_sprite_task(TaskSplit split, Rng& rng);

struct SpriteWorldConfig {
  int size = 8;                ///< N
  int obstacles_per_type = 0;  ///< 0: max(1, N²/20)
  int distractors = -1;        ///< -1: max(1, N²/32)
  double slip = 0.0;
  int horizon = 0;  ///< 0: 2N
  double discount = 0.99;
  ObjectCounts counts = ObjectCounts::Fixed;  ///< how many cells each role covers

  /// Throws intent::Error naming the first field out of range: size outside [3, 1024],
  /// obstacles_per_type < 0, distractors < -1, slip outside [0, 1), horizon < 0, discount outside
  /// [0, 1], counts not an ObjectCounts.
  void validate() const;
};

/// An environment of `task`: the goal sprite once, each obstacle sprite
/// `obstacles_per_type` times, distractor sprites of the split's pool (or,
/// with counts Random, the counts role_objects draws), and a
/// random terrain tiling, laid out so that from every non-obstacle cell the goal
/// can be reached without touching an obstacle within the horizon. Determined
/// by `seed`. Throws intent::Error for a configuration that cannot be built.
GridScene sample_sprite_environment(const GridTask& task, TaskSplit split, const SpriteWorldConfig& config,
                                    std::uint64_t seed);

/// A task and an environment from one seed: what `intent world --family sprite` makes.
GridScene generate_sprite_world(TaskSplit split, const SpriteWorldConfig& config, std::uint64_t seed);

/// The sprite family's task stream: a task of `split`, its environment A and
/// the rearranged B, from (seed, split, config, batch, index).
class SpriteTaskStream : public MetaTaskStream {
 public:
  SpriteTaskStream(std::uint64_t seed, TaskSplit split, SpriteWorldConfig config = {});

 protected:
  GridTask sample_task(Rng& rng) const override;
  GridScene sample_environment(const GridTask& task, std::uint64_t seed) const override;

 private:
  SpriteWorldConfig config_;
};

}  // namespace intent::worlds
