// Which tasks the MandRIL meta-test protocol evaluates and tunes on (irl_eval_tasks.hpp), the tasks a model
// file was made for, and a task set adopted as the evaluated tasks (irl_eval.hpp).
#include "intent/eval/irl_eval_tasks.hpp"

#include <algorithm>
#include <memory>
#include <string>

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/worlds/task_set.hpp"

namespace intent::eval {

using irl::sample_demonstrations;
using irl::mandril::parse_task_family;
using irl::mandril::RewardPrior;
using irl::mandril::task_stream;
using irl::mandril::TaskFamily;

namespace {

// Every task samples this many demonstrations in A, or the largest K when more: its first K are the same for
// every K (and for runs before K could pass 16).
constexpr int kSampledShots = 16;

// `envs` with its demonstrations in A: those it recorded, else max(kSampledShots, the largest K) sampled from the
// stream `seed`'s task j's rng.
TestTask test_task(const IrlEvalConfig& config, worlds::MetaTask envs, std::uint64_t seed, int j) {
  TestTask t{std::move(envs), {}};
  if (t.envs.support_demos) {
    t.demos = *t.envs.support_demos;
    return t;
  }
  const worlds::TabularMdp a = worlds::support_mdp(t.envs);
  Rng rng = Rng(seed).split(0xde305).split(j);
  const int count = std::max(kSampledShots, *std::max_element(config.shots.begin(), config.shots.end()));
  t.demos = sample_demonstrations(a, a.reward, config.demonstrator, count, worlds::support_starts(t.envs), rng,
                                  config.rationality);
  return t;
}

// The first `count` tasks of `split` in `set` (`option` the count's name, for messages), their demos sampled
// (where none are recorded) with seed `seed`. Throws intent::Error naming the set's index when it holds fewer,
// or a task whose recorded demonstrations are fewer than the largest K.
std::vector<TestTask> set_tasks(const IrlEvalConfig& config, const worlds::TaskSet& set, worlds::TaskSetSplit split,
                                int count, std::uint64_t seed, const std::string& option) {
  const std::vector<const worlds::TaskSetEntry*> entries = set.of(split);
  if (static_cast<int>(entries.size()) < count)
    throw Error(set.index, "tasks",
                "holds " + std::to_string(entries.size()) + " " + worlds::to_string(split) + " tasks; " + option +
                    " asks for " + std::to_string(count));
  const int most = *std::max_element(config.shots.begin(), config.shots.end());
  std::vector<TestTask> out;
  for (int j = 0; j < count; ++j) {
    const worlds::TaskSetEntry& entry = *entries[static_cast<std::size_t>(j)];
    const auto& recorded = entry.task.support_demos;
    if (recorded && static_cast<int>(recorded->trajectories.size()) < most)
      throw Error(set.index, "tasks[" + std::to_string(entry.position) + "].support_demos",
                  "holds " + std::to_string(recorded->trajectories.size()) +
                      " demonstrations; K = " + std::to_string(most) + " needs as many");
    out.push_back(test_task(config, entry.task, seed, j));
  }
  return out;
}

// "validation": training-split tasks of a stream of their own, apart from the tuning tasks' and from
// meta-training's (whose streams are keyed by the training seed alone).
constexpr std::uint64_t kValidationStream = 0x7a1d0e7a1ULL;

std::unique_ptr<worlds::MetaTaskStream> evaluated_stream(const IrlEvalConfig& config) {
  if (config.setting == "validation")
    return task_stream(config.family, config.seed ^ kValidationStream, worlds::TaskSplit::Train, config.grid,
                       config.counts, config.slip);
  return task_stream(config.family, config.seed, worlds::parse_split(config.setting), config.grid, config.counts,
                     config.slip);
}

// The tuning tasks' stream: training-split tasks apart from every evaluated stream.
constexpr std::uint64_t kTuningStream = 0x70e1ULL;

std::unique_ptr<worlds::MetaTaskStream> tuning_stream(const IrlEvalConfig& config) {
  return task_stream(config.family, config.seed ^ kTuningStream, worlds::TaskSplit::Train, config.grid, config.counts,
                     config.slip);
}

// Tasks 0..count-1 of batch 0 of `stream`, their demos sampled with seed `seed`.
std::vector<TestTask> stream_tasks(const IrlEvalConfig& config, const worlds::MetaTaskStream& stream, int count,
                                   std::uint64_t seed) {
  std::vector<TestTask> out;
  for (int j = 0; j < count; ++j)
    out.push_back(test_task(config, stream.task(0, static_cast<std::uint64_t>(j)), seed, j));
  return out;
}

}  // namespace

worlds::Demonstrations first(const worlds::Demonstrations& demos, int k) {
  worlds::Demonstrations out = demos;
  out.trajectories.resize(k);
  return out;
}

ProtocolTasks protocol_tasks(const IrlEvalConfig& config, bool with_tuning, bool with_evaluated) {
  const std::uint64_t tuning_seed = config.seed ^ kTuningStream;
  ProtocolTasks out;
  if (!config.task_set.empty()) {
    const worlds::TaskSet set = worlds::read_task_set(config.task_set);
    if (with_tuning)
      out.tuning =
          set_tasks(config, set, worlds::TaskSetSplit::Validation, config.tuning_tasks, tuning_seed, "tuning_tasks");
    if (with_evaluated)
      out.evaluated = set_tasks(config, set, worlds::TaskSetSplit::Test, config.tasks, config.seed, "tasks");
    return out;
  }
  if (with_tuning) out.tuning = stream_tasks(config, *tuning_stream(config), config.tuning_tasks, tuning_seed);
  if (with_evaluated) out.evaluated = stream_tasks(config, *evaluated_stream(config), config.tasks, config.seed);
  return out;
}

ModelTasks model_tasks(const std::string& path) {
  const nlohmann::json metadata = RewardPrior::load(path).metadata();  // a copy: the prior is a temporary
  const JsonField root(metadata, path, "metadata");
  ModelTasks tasks;
  if (root.has("family")) {
    try {
      tasks.family = parse_task_family(root.at("family").string(), "metadata.family");
    } catch (const Error& e) {
      throw Error(path, "metadata.family", e.message());
    }
  }
  // MDP priors read features only: no grid (0).
  tasks.grid = static_cast<int>(root.at("model").at("grid").integer(tasks.family == TaskFamily::Mdp ? 0 : 3, 64));
  return tasks;
}

void adopt_task_set(IrlEvalConfig& config, const std::string& directory, bool all_test_tasks, bool all_tuning_tasks) {
  const worlds::TaskSet set = worlds::read_task_set(directory);
  config.task_set = directory;
  config.family = set.family == "sprite" ? TaskFamily::Sprite
                  : set.family == "mdp"  ? TaskFamily::Mdp
                                         : TaskFamily::Grid;
  config.grid = set.size;
  const std::string& model = !config.prior.empty() ? config.prior : config.pretrained;
  const auto tasks_of = [](TaskFamily family, int grid) {
    return family == TaskFamily::Mdp
               ? std::string("MDPs")
               : std::to_string(grid) + "x" + std::to_string(grid) + " " + to_string(family) + " worlds";
  };
  if (!model.empty()) {
    const ModelTasks of = model_tasks(model);
    if (of.family != config.family || of.grid != set.size)
      throw Error(model, "task_set",
                  "was meta-trained on " + tasks_of(of.family, of.grid) + "; the set holds " +
                      tasks_of(config.family, set.size));
  }
  if (all_test_tasks) config.tasks = static_cast<int>(set.of(worlds::TaskSetSplit::Test).size());
  // A set without validation tasks keeps the count: the methods that tune then say the set has none.
  const std::size_t validation = set.of(worlds::TaskSetSplit::Validation).size();
  if (all_tuning_tasks && validation > 0) config.tuning_tasks = static_cast<int>(validation);
}

std::vector<worlds::MetaTask> evaluated_environments(const IrlEvalConfig& config) {
  std::vector<worlds::MetaTask> out;
  for (const TestTask& t : protocol_tasks(config, false, true).evaluated) out.push_back(t.envs);
  return out;
}

std::vector<worlds::MetaTask> tuning_environments(const IrlEvalConfig& config) {
  std::vector<worlds::MetaTask> out;
  for (const TestTask& t : protocol_tasks(config, true, false).tuning) out.push_back(t.envs);
  return out;
}

}  // namespace intent::eval
