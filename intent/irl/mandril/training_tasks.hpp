#pragma once
// What both meta-trainers of reward priors share (meta_train.cpp: MAML;
// implicit_train.cpp: iMAML): the tasks of a family's training stream as the
// learner sees them, and the training curves. Internal; includes LibTorch.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "intent/common/rng.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/irl/mandril/reward_model.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/worlds/task_set.hpp"

namespace intent::irl::mandril {

/// Where meta-training draws its tasks: the family's streams (the training
/// split), or the task set config.task_set names.
class TrainingTasks {
 public:
  /// `set`: the task set config.task_set names, read (null: the family's streams).
  TrainingTasks(const MetaTrainConfig& config, std::shared_ptr<const worlds::TaskSet> set);
  /// Task i of batch t in worlds of slip `slip`: the stream's; a set's
  /// training task (t · meta_batch + i) mod their count, in its own worlds.
  worlds::MetaTask train(std::uint64_t t, std::uint64_t i, double slip = 0.0) const;
  /// Validation task i < validation_count() in worlds of slip `slip`: of a
  /// stream of its own (seed validation_stream_seed), or the set's i-th
  /// validation task, in its own worlds.
  worlds::MetaTask validation(int i, double slip = 0.0) const;
  /// config.validation_tasks; with a set, at most its validation tasks.
  int validation_count() const;
  /// Scene i < per_iteration of read-out pretraining iteration `it`
  /// (typed-pixels): a support world of a stream of its own, or of the set's
  /// training task (it · per_iteration + i) mod their count.
  worlds::GridScene readout_scene(int it, int i, int per_iteration) const;

 private:
  const MetaTrainConfig& config_;
  std::shared_ptr<const worlds::TaskSet> set_;
  std::vector<const worlds::TaskSetEntry*> train_, validation_;
};

/// meta_train's configuration with a task set's family (sprite for sprite
/// worlds, mdp for MDPs, else grid) and grid size (0 for MDPs), when
/// config.task_set names one; the set read, or null. Throws intent::Error as
/// worlds::read_task_set does, and naming the entry when MAML (outer maml)
/// meets an environment whose dynamics (states, actions, transitions,
/// horizon, discount) differ from the first's: its solver slots share one.
std::shared_ptr<const worlds::TaskSet> adopt_task_set(MetaTrainConfig& config);

/// One task as the learner sees it: observations, MDPs and demonstration
/// statistics in A (support) and B (query), and the worlds for scoring.
struct TaskData {
  Observation support_obs, query_obs;
  DemoStatistics support_demos, query_demos;
  worlds::TabularMdp support_mdp, query_mdp;
  worlds::GridScene support_scene, query_scene;  ///< default scenes for an MDP task (has_worlds false)
  bool has_worlds = true;
};

/// The optimal expert's exact expected statistics in `mdp`, from a start drawn
/// uniformly from `starts` (empty: from the MDP's start distribution): the
/// limit of demo_statistics over many demonstrations.
DemoStatistics expected_statistics(const worlds::TabularMdp& mdp, const std::vector<int>& starts);

/// `support_k` demonstrations of `demonstrator` in A; in B, query_k optimal
/// ones (0: no query set; < 0: expected_statistics instead). Draws from `rng`.
/// Demonstrations the task recorded take the place of sampled ones: in A
/// min(support_k, recorded) of them, a subset drawn from `rng`; in B all
/// (when query_k != 0).
TaskData task_data(const worlds::MetaTask& task, int support_k, int query_k, Rng& rng,
                   const Demonstrator& demonstrator = {});

/// A meta-training run's curves, checkpointed by name.
struct Curves {
  std::vector<double> iteration, meta_loss, support_loss, val_iteration, val_evd, val_success;
  std::vector<std::pair<std::string, std::vector<double>*>> all();
  /// Iteration `done`'s sums over its tasks: {meta loss, support loss before adaptation}.
  void record(int done, const std::vector<double>& sums);
};

/// `out`.curves.csv and `out`.curves.png (atomic). Throws intent::Error on I/O failure.
void write_curves(const std::string& out, const Curves& c);

/// The prior file's step sizes: "alpha.j" = exp(ρ_j), 0 for a tensor not adapted (ρ_j undefined).
NamedTensors step_size_extras(const std::vector<torch::Tensor>& log_alphas);

/// meta_train's iMAML branch (outer = implicit) on `tasks`, for `model` as meta_train
/// built it (initialised, the read-out trained or loaded) with step sizes
/// exp(`log_alphas`) (kept in the file for gradient-step adaptation by name):
/// trains the block's mean (u's fixed at 0) and one log-precision per block
/// tensor (from λ = 1), validates the MAP's median EVD, and writes the prior
/// with its precisions ("prior.precision.j"). Throws as meta_train.
MetaTrainSummary implicit_meta_train(const MetaTrainConfig& config, const TrainingTasks& tasks, RewardModel& model,
                                     const std::vector<torch::Tensor>& log_alphas, const std::string& out, bool resume);

}  // namespace intent::irl::mandril
