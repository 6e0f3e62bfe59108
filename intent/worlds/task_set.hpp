#pragma once
// Task sets (docs/formats.md, intent.tasks): meta-learning tasks that a user
// brings or that `intent tasks` exports. A directory holds the index
// tasks.json and the files it names: per task its support environment A and
// query environment B (intent.world files, or intent.mdp files with
// per-state features: one kind throughout), optionally the demonstrations
// recorded in each (intent.demos), and the split the task belongs to.

#include <string>
#include <vector>

#include "intent/worlds/meta_tasks.hpp"

namespace intent::worlds {

/// What a task of a set is for.
enum class TaskSetSplit {
  Train,       ///< meta-training draws it
  Validation,  ///< meta-training keeps the prior that scores best on these; evaluation tunes each method on them
  Test,        ///< evaluation scores on them
};
/// "train" | "validation" | "test".
std::string to_string(TaskSetSplit split);
/// Throws intent::Error naming `file` and `field` for another name.
TaskSetSplit parse_task_set_split(const std::string& name, const std::string& file, const std::string& field);

struct TaskSetEntry {
  std::size_t position = 0;  ///< its place in the index's "tasks", from 0
  std::string name;          ///< the entry's "name", else "task <position>"
  TaskSetSplit split = TaskSetSplit::Train;
  MetaTask task;  ///< the worlds, and the demonstrations recorded in them
};

struct TaskSet {
  std::string index;                       ///< the index file read, for messages
  std::string family;                      ///< of every world: grid, sprite or nav2d; "mdp" for a set of MDPs
  int size = 0;                            ///< N of every world; 0 for MDPs
  std::vector<std::string> feature_names;  ///< of every MDP (the index's "feature_names" when given); worlds: none
  std::vector<TaskSetEntry> tasks;         ///< in the index's order

  /// The tasks of `split`, in the index's order (empty when none).
  std::vector<const TaskSetEntry*> of(TaskSetSplit split) const;
};

/// A file or folder as a set's index names it (a task set's, an image set's):
/// `name` itself when absolute, else relative to the set's `directory`.
std::string path_in_set(const std::string& directory, const std::string& name);

/// The index of the task set in `directory`: directory/tasks.json.
std::string task_set_index(const std::string& directory);

/// Reads the task set in `directory` and every file its index names (paths
/// relative to the directory, or absolute). Throws intent::Error naming the
/// index and the entry's field (e.g. "tasks[3].query_demos"), or the file
/// named, when: the index is not an intent.tasks document of version 1, it
/// lists no task, a world, MDP or demonstrations file is missing or invalid,
/// worlds and MDPs are mixed, worlds differ in family or size, MDPs in their
/// feature names (or from the index's "feature_names") or have none,
/// demonstrations do not fit their environment, one without a true reward
/// (a world without a task, an MDP without "reward") has no demonstrations
/// recorded, or a validation or test task's query has none (those are
/// scored under B's true reward).
TaskSet read_task_set(const std::string& directory);

}  // namespace intent::worlds
