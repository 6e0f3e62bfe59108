#include "intent/worlds/task_set.hpp"

#include <array>
#include <filesystem>

#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/worlds/mdp_io.hpp"
#include "intent/worlds/world_io.hpp"

namespace intent::worlds {

namespace {

constexpr std::array<EnumName<TaskSetSplit>, 3> kSplitNames{
    {{TaskSetSplit::Train, "train"}, {TaskSetSplit::Validation, "validation"}, {TaskSetSplit::Test, "test"}}};

// One environment of an entry, a world or an MDP by its file's "format".
struct Environment {
  GridScene world;
  std::optional<TabularMdp> mdp;
  bool scored() const { return mdp ? mdp->reward.size() > 0 : world.task.has_value(); }
  TabularMdp tabular() const { return mdp ? *mdp : grid_mdp(world); }
};

Environment read_environment(const std::string& file) {
  const nlohmann::json document = read_json_file(file);
  const JsonField root(document, file, "");
  const std::string format = root.at("format").string();
  if (format == "intent.mdp") return {GridScene{}, mdp_from_json(document, file)};
  if (format != "intent.world") root.at("format").fail("\"intent.world\" or \"intent.mdp\"");
  return {world_from_json(document, file), std::nullopt};
}

// The demonstrations file `entry`.`key` names, checked against `environment`; none when the entry has no such key.
std::optional<Demonstrations> recorded_demos(const JsonField& entry, const std::string& key,
                                             const std::string& directory, const Environment& environment) {
  if (!entry.has(key)) return std::nullopt;
  const std::string file = path_in_set(directory, entry.at(key).string());
  Demonstrations demos = read_demos(file);
  check_demos_fit(demos, environment.tabular(), file);
  return demos;
}

[[noreturn]] void refuse(const JsonField& field, const std::string& expected, const std::string& found) {
  throw Error(field.file(), field.path(), "expected " + expected + "; got " + found);
}

std::string names_of(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "\"" : ", \"") + n + "\"";
  return "[" + out + "]";
}

// Refuses `environment` (entry `field`) unless it is of the set's kind: a world of its family and size, or an
// MDP with its feature names.
void check_like_first(const TaskSet& set, const Environment& environment, const JsonField& field) {
  if (set.family == "mdp") {
    if (!environment.mdp) refuse(field, "an intent.mdp file (as the first task's)", "an intent.world file");
    if (environment.mdp->feature_names != set.feature_names ||
        environment.mdp->features.cols() != static_cast<Eigen::Index>(set.feature_names.size()))
      refuse(
          field, "an MDP with the features " + names_of(set.feature_names),
          std::to_string(environment.mdp->features.cols()) + " features " + names_of(environment.mdp->feature_names));
    return;
  }
  const GridScene& world = environment.world;
  if (environment.mdp) refuse(field, "an intent.world file (as the first task's)", "an intent.mdp file");
  if (world.family != set.family)
    refuse(field, "a world of family " + set.family + " (as the first task's)", "family " + world.family);
  if (world.size != set.size)
    refuse(field, "a " + std::to_string(set.size) + "x" + std::to_string(set.size) + " world (as the first task's)",
           std::to_string(world.size) + "x" + std::to_string(world.size));
}

// The kind of set the first environment makes: its family and size, or "mdp" with its feature names (those
// the index names, when it does, which it must then have; and some: reward models read them).
void adopt_kind(TaskSet& set, const Environment& first, const JsonField& root, const JsonField& field) {
  if (!first.mdp) {
    set.family = first.world.family, set.size = first.world.size;
    return;
  }
  set.family = "mdp";
  set.feature_names = first.mdp->feature_names;
  if (root.has("feature_names")) {
    const JsonField names = root.at("feature_names");
    set.feature_names.clear();
    for (std::size_t i = 0; i < names.array_size(); ++i) set.feature_names.push_back(names.at(i).string());
  }
  if (set.feature_names.empty()) refuse(field, "an MDP with named per-state features", "none");
}

TaskSetEntry read_entry(const JsonField& root, const JsonField& entry, std::size_t i, const std::string& directory,
                        TaskSet& set) {
  TaskSetEntry out;
  out.position = i;
  out.name = entry.has("name") ? entry.at("name").string() : "task " + std::to_string(i);
  if (entry.has("split"))
    out.split = parse_task_set_split(entry.at("split").string(), set.index, entry.path() + ".split");
  const Environment a = read_environment(path_in_set(directory, entry.at("support").string()));
  const Environment b = read_environment(path_in_set(directory, entry.at("query").string()));
  if (i == 0) adopt_kind(set, a, root, entry.at("support"));
  check_like_first(set, a, entry.at("support"));
  check_like_first(set, b, entry.at("query"));
  out.task.support = a.world, out.task.query = b.world;
  out.task.support_mdp = a.mdp, out.task.query_mdp = b.mdp;
  out.task.support_demos = recorded_demos(entry, "support_demos", directory, a);
  out.task.query_demos = recorded_demos(entry, "query_demos", directory, b);
  const std::string rewarded = set.family == "mdp" ? "an MDP with a true reward" : "a world with a task";
  if (!a.scored() && !out.task.support_demos)
    refuse(entry.at("support"), rewarded + " (a true reward to demonstrate), or support_demos recorded in it", "none");
  if (!b.scored() && (out.split != TaskSetSplit::Train || !out.task.query_demos))
    refuse(entry.at("query"),
           out.split == TaskSetSplit::Train
               ? rewarded + " (a true reward to demonstrate), or query_demos recorded in it"
               : rewarded + ": a " + to_string(out.split) + " task is scored under the query's true reward",
           "none");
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

std::string path_in_set(const std::string& directory, const std::string& name) {
  const std::filesystem::path path(name);
  return path.is_absolute() ? name : (std::filesystem::path(directory) / path).string();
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
  for (std::size_t i = 0; i < n; ++i) set.tasks.push_back(read_entry(root, tasks.at(i), i, directory, set));
  return set;
}

}  // namespace intent::worlds
