#include "intent/worlds/task_set.hpp"

#include <array>
#include <filesystem>

#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/worlds/world_io.hpp"

namespace intent::worlds {

namespace {

constexpr std::array<EnumName<TaskSetSplit>, 3> kSplitNames{
    {{TaskSetSplit::Train, "train"}, {TaskSetSplit::Validation, "validation"}, {TaskSetSplit::Test, "test"}}};

// `name` as the index writes it: relative to the set's directory, or absolute.
std::string resolve(const std::string& directory, const std::string& name) {
  const std::filesystem::path path(name);
  return path.is_absolute() ? name : (std::filesystem::path(directory) / path).string();
}

// The demonstrations file `entry`.`key` names, checked against `world`; none when the entry has no such key.
std::optional<Demonstrations> recorded_demos(const JsonField& entry, const std::string& key,
                                             const std::string& directory, const GridScene& world) {
  if (!entry.has(key)) return std::nullopt;
  const std::string file = resolve(directory, entry.at(key).string());
  Demonstrations demos = read_demos(file);
  check_demos_fit(demos, grid_mdp(world), file);
  return demos;
}

[[noreturn]] void refuse(const JsonField& field, const std::string& expected, const std::string& found) {
  throw Error(field.file(), field.path(), "expected " + expected + "; got " + found);
}

// Refuses `world` (entry `field`) unless it is of the set's family and size (the first world's).
void check_like_first(const TaskSet& set, const GridScene& world, const JsonField& field) {
  if (world.family != set.family)
    refuse(field, "a world of family " + set.family + " (as the first task's)", "family " + world.family);
  if (world.size != set.size)
    refuse(field, "a " + std::to_string(set.size) + "x" + std::to_string(set.size) + " world (as the first task's)",
           std::to_string(world.size) + "x" + std::to_string(world.size));
}

TaskSetEntry read_entry(const JsonField& entry, std::size_t i, const std::string& directory, TaskSet& set) {
  TaskSetEntry out;
  out.position = i;
  out.name = entry.has("name") ? entry.at("name").string() : "task " + std::to_string(i);
  if (entry.has("split"))
    out.split = parse_task_set_split(entry.at("split").string(), set.index, entry.path() + ".split");
  out.task.support = read_world(resolve(directory, entry.at("support").string()));
  out.task.query = read_world(resolve(directory, entry.at("query").string()));
  if (i == 0) set.family = out.task.support.family, set.size = out.task.support.size;
  check_like_first(set, out.task.support, entry.at("support"));
  check_like_first(set, out.task.query, entry.at("query"));
  out.task.support_demos = recorded_demos(entry, "support_demos", directory, out.task.support);
  out.task.query_demos = recorded_demos(entry, "query_demos", directory, out.task.query);
  if (!out.task.support.task && !out.task.support_demos)
    refuse(entry.at("support"), "a world with a task (a true reward to demonstrate), or support_demos recorded in it",
           "a world without a task");
  if (!out.task.query.task && (out.split != TaskSetSplit::Train || !out.task.query_demos))
    refuse(
        entry.at("query"),
        out.split == TaskSetSplit::Train
            ? "a world with a task (a true reward to demonstrate), or query_demos recorded in it"
            : "a world with a task: a " + to_string(out.split) + " task is scored under the query world's true reward",
        "a world without a task");
  return out;
}

}  // namespace

std::string to_string(TaskSetSplit split) { return name_of(kSplitNames, split); }

TaskSetSplit parse_task_set_split(const std::string& name, const std::string& file, const std::string& field) {
  try {
    return value_of(kSplitNames, name, field);
  } catch (const Error& e) {
    throw Error(file, field, e.message());
  }
}

std::vector<const TaskSetEntry*> TaskSet::of(TaskSetSplit split) const {
  std::vector<const TaskSetEntry*> out;
  for (const TaskSetEntry& entry : tasks)
    if (entry.split == split) out.push_back(&entry);
  return out;
}

std::string task_set_index(const std::string& directory) {
  return (std::filesystem::path(directory) / "tasks.json").string();
}

TaskSet read_task_set(const std::string& directory) {
  TaskSet set;
  set.index = task_set_index(directory);
  const nlohmann::json document = read_json_file(set.index);
  const JsonField root(document, set.index, "");
  root.expect_format("intent.tasks", 1);
  const JsonField tasks = root.at("tasks");
  const std::size_t n = tasks.array_size();
  if (n == 0) refuse(tasks, "at least one task", "none");
  for (std::size_t i = 0; i < n; ++i) set.tasks.push_back(read_entry(tasks.at(i), i, directory, set));
  return set;
}

}  // namespace intent::worlds
