#pragma once
// What the meta-learning task families (`sprite`, `grid`) share: the splits,
// the pair of environments a task is learned and scored in, the rearrangement
// that makes the second from the first, and the on-the-fly stream that
// meta-training and evaluation draw tasks from.

#include <cstdint>
#include <string>
#include <vector>

#include <optional>

#include "intent/common/rng.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/grid_world.hpp"

namespace intent::worlds {

/// Which tasks of a family: what meta-training sees, and the two held-out kinds.
enum class TaskSplit {
  Train,       ///< training object types in a combination not reserved for test-seen
  TestSeen,    ///< training object types in a reserved combination: seen parts, never seen together
  TestUnseen,  ///< held-out object types: never in a training scene
};

/// "train", "test-seen", "test-unseen"; parse throws intent::Error naming `field` otherwise.
std::string to_string(TaskSplit split);
TaskSplit parse_split(const std::string& name, const std::string& field = "split");

/// The objects (types) of a scene of `task`, the goal's first, as `counts`
/// says; `others` the pool of distractor types (not the task's), `per_obstacle`
/// and `distractors` the fixed setting's counts. Draws from `rng`; with
/// Fixed exactly the draws the generators have always made.
std::vector<int> role_objects(const GridTask& task, ObjectCounts counts, int per_obstacle, int distractors,
                              const std::vector<int>& others, Rng& rng);

/// Whether the combination of goal and (unordered) obstacles is reserved for
/// test-seen: a fixed hash of (goal, {obstacles}), so no training stream can
/// ever produce one. About one combination in eight is reserved.
bool is_test_seen_combination(int goal, int obstacle_a, int obstacle_b);

/// Puts `objects` (types) on fresh terrain (random_terrain) and random
/// distinct cells until goal_reachable_everywhere holds. Throws intent::Error
/// when 200 layouts all fail (too many obstacles for the grid).
void lay_out_reachable(GridScene& scene, const std::vector<int>& objects, Rng& rng);

/// The same task with the same objects moved to new cells and the terrain
/// re-tiled (still reachable everywhere), determined by `seed`. Throws
/// intent::Error for a scene without a task or with an unknown split name.
GridScene rearrange(const GridScene& scene, std::uint64_t seed);

/// True when every cell that holds no obstacle reaches a goal cell through
/// non-obstacle cells (8-connected moves) in at most horizon - 1 steps.
bool goal_reachable_everywhere(const GridScene& scene);

/// One meta-learning task: the support environment A and the rearranged query environment B.
struct MetaTask {
  GridScene support;
  GridScene query;
  /// Demonstrations recorded in A and in B (a task set's files, worlds/task_set.hpp); where absent,
  /// learners sample them from the world's true reward. The streams never record any.
  std::optional<Demonstrations> support_demos, query_demos;
  /// A task set's intent.mdp files in place of the worlds (`support` and `query` then default scenes):
  /// tabular MDPs with per-state features, and a true reward where one is demonstrated or scored.
  std::optional<TabularMdp> support_mdp, query_mdp;
};

/// A's tabular MDP: the task's own MDP, else grid_mdp of its support world.
TabularMdp support_mdp(const MetaTask& task);
/// B's tabular MDP: the task's own MDP, else grid_mdp of its query world.
TabularMdp query_mdp(const MetaTask& task);
/// Where demonstrations in A start: the support world's start_cells; empty
/// (drawn from the MDP's start distribution) for an MDP.
std::vector<int> support_starts(const MetaTask& task);

/// A family's on-the-fly task stream: task i of batch t depends only on the
/// stream's settings and (t, i), so a batch is the same however it is split
/// across workers, and nothing is stored. A family supplies its task sampler
/// and its environment sampler.
class MetaTaskStream {
 public:
  virtual ~MetaTaskStream() = default;
  /// A task of the split, its environment A and the rearranged B.
  MetaTask task(std::uint64_t batch, std::uint64_t index) const;
  /// Tasks 0..size-1 of `batch`.
  std::vector<MetaTask> batch(std::uint64_t batch, int size) const;
  TaskSplit split() const { return split_; }

 protected:
  MetaTaskStream(std::uint64_t seed, TaskSplit split) : root_(seed), split_(split) {}
  virtual GridTask sample_task(Rng& rng) const = 0;
  virtual GridScene sample_environment(const GridTask& task, std::uint64_t seed) const = 0;

 private:
  Rng root_;
  TaskSplit split_;
};

}  // namespace intent::worlds
