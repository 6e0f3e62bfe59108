#pragma once
// The tasks of the MandRIL meta-test protocol (irl_eval.hpp): which are
// evaluated and which tune each method, from a family's streams or a task set,
// with the demonstrations in A whose first K each method reads. Internal to
// intent_eval. This header does not include LibTorch.

#include <vector>

#include "intent/eval/irl_eval.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/meta_tasks.hpp"

namespace intent::eval {

/// The largest K the protocol takes.
inline constexpr int kMaxShots = 64;

/// A test task: environments A and B, and the demonstrations in A of which
/// the first K are used: those the task recorded, else max(16, the largest K)
/// sampled (the first 16 the same for every K).
struct TestTask {
  worlds::MetaTask envs;
  worlds::Demonstrations demos;
};

/// The first `k` of `demos` (k at most their count).
worlds::Demonstrations first(const worlds::Demonstrations& demos, int k);

struct ProtocolTasks {
  std::vector<TestTask> tuning;     ///< config.tuning_tasks, when asked for
  std::vector<TestTask> evaluated;  ///< config.tasks, when asked for
};
/// The tuning tasks (training-split tasks of a stream of their own, or the
/// first validation tasks of config.task_set) and the evaluated ones (of
/// config.setting, or the set's first test tasks), each only when asked for;
/// a task set is read once. Throws intent::Error naming the set's index when
/// it holds fewer tasks than asked, or a task whose recorded demonstrations
/// are fewer than the largest K, and as worlds::read_task_set does.
ProtocolTasks protocol_tasks(const IrlEvalConfig& config, bool with_tuning, bool with_evaluated);

}  // namespace intent::eval
