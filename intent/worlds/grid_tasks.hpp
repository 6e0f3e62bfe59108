#pragma once
// The grid family's task distribution (`grid`): scenes like those of
// generate_grid_world (one-hot terrain and object-type features), split for
// meta-learning. Of the T object types, the last max(2, T/4) are held out
// (with the default 8: types 6 and 7); the rest are the training types.
//   train        goal and obstacles of training types, in a combination not
//                reserved for test-seen (is_test_seen_combination); distractors
//                of the other training types. No held-out type ever appears.
//   test-seen    training types in a reserved combination.
//   test-unseen  the goal is a held-out type; obstacles and distractors of any
//                other type. With one-hot features a held-out type is an
//                input the prior never saw active: its role can only come from
//                the demonstrations.
// Every environment is laid out so that the goal is reachable from every
// non-obstacle cell within the horizon.

#include <cstdint>

#include "intent/common/rng.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/meta_tasks.hpp"

namespace intent::worlds {

/// Whether object type `type` (in [0, n_object_types)) is held out of the training split.
bool is_held_out_grid_type(int type, int n_object_types);

/// A random task of `split` for scenes of `config` (its object and terrain
/// type counts): types as above, a random preferred terrain, rewards +1 goal,
/// -5 obstacles, -0.1 per terrain rank. Throws intent::Error when `config`
/// has too few object types for the split (at least 5).
GridTask sample_grid_task(TaskSplit split, const GridWorldConfig& config, Rng& rng);

/// An environment of `task` (config's size, dynamics and counts; config.seed
/// unused): the goal once, each obstacle type obstacle_cells_per_type times,
/// distractor_count distractors of the split's other types (or, with
/// config.counts Random, the counts role_objects draws), on random terrain,
/// laid out reachable (lay_out_reachable). Determined by `seed`. Throws
/// intent::Error for a configuration that cannot be built.
GridScene sample_grid_environment(const GridTask& task, TaskSplit split, const GridWorldConfig& config,
                                  std::uint64_t seed);

/// A task of `split` and an environment of it from config.seed: what `intent
/// world --family grid --split` makes.
GridScene generate_grid_split_world(TaskSplit split, const GridWorldConfig& config);

/// The grid family's task stream: a task of `split`, its environment A and
/// the rearranged B, from (seed, split, config, batch, index).
class GridTaskStream : public MetaTaskStream {
 public:
  GridTaskStream(std::uint64_t seed, TaskSplit split, GridWorldConfig config = {});

 protected:
  GridTask sample_task(Rng& rng) const override;
  GridScene sample_environment(const GridTask& task, std::uint64_t seed) const override;

 private:
  GridWorldConfig config_;
};

}  // namespace intent::worlds
