#pragma once
// What both meta-trainers of reward priors share (meta_train.cpp: MAML;
// implicit_train.cpp: iMAML): the tasks of a family's training stream as the
// learner sees them, and the training curves. Internal; includes LibTorch.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "intent/common/rng.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/irl/mandril/reward_model.hpp"
#include "intent/irl/maxent.hpp"

namespace intent::irl::mandril {

/// Task i of batch t of a family's meta-training stream (the training split)
/// in worlds of slip `slip`.
worlds::MetaTask family_task(const MetaTrainConfig& c, std::uint64_t stream_seed, std::uint64_t t, std::uint64_t i,
                             double slip = 0.0);

/// One task as the learner sees it: observations and demonstration statistics
/// in A (support) and B (query), and B's scene for scoring.
struct TaskData {
  Observation support_obs, query_obs;
  DemoStatistics support_demos, query_demos;
  worlds::GridScene support_scene, query_scene;
};

/// The optimal expert's exact expected statistics in `mdp`, from a start drawn
/// uniformly from `starts`: the limit of demo_statistics over many demonstrations.
DemoStatistics expected_statistics(const worlds::TabularMdp& mdp, const std::vector<int>& starts);

/// `support_k` demonstrations of `demonstrator` in A; in B, query_k optimal
/// ones (0: no query set; < 0: expected_statistics instead). Draws from `rng`.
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

/// meta_train's iMAML branch (outer = implicit), for `model` as meta_train
/// built it (initialised, the read-out trained or loaded) with step sizes
/// exp(`log_alphas`) (kept in the file for gradient-step adaptation by name):
/// trains the block's mean (u's fixed at 0) and one log-precision per block
/// tensor (from λ = 1), validates the MAP's median EVD, and writes the prior
/// with its precisions ("prior.precision.j"). Throws as meta_train.
MetaTrainSummary implicit_meta_train(const MetaTrainConfig& config, RewardModel& model,
                                     const std::vector<torch::Tensor>& log_alphas, const std::string& out, bool resume);

}  // namespace intent::irl::mandril
