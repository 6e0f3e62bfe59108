#pragma once
// MandRIL (DESIGN §4): a reward prior meta-learned with MAML over many
// navigation tasks, so that a few demonstrations of a new task suffice.
// This header does not include LibTorch.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "worlds/demonstrations.hpp"
#include "worlds/grid_world.hpp"

namespace intent::irl::mandril {

/// The task families of meta-training and evaluation.
enum class TaskFamily {
  Sprite,  ///< SpriteWorld: rewards read from the rendered pixels
  Grid,    ///< gridworlds: rewards read from per-cell features
};
/// "sprite" | "grid".
std::string to_string(TaskFamily family);
/// Throws intent::Error naming `option` for another name.
TaskFamily parse_task_family(const std::string& name, const std::string& option = "--family");

/// What the query loss of a meta-iteration scores the adapted reward on.
enum class QueryLoss {
  Demos,     ///< query_demos demonstrations sampled in B
  Expected,  ///< the optimal expert's exact expected visitation in B (no sampling noise)
};
/// "demos" | "expected".
std::string to_string(QueryLoss query);
/// Throws intent::Error naming `option` for another name.
QueryLoss parse_query_loss(const std::string& name, const std::string& option = "--query");

struct MetaTrainConfig {
  TaskFamily family = TaskFamily::Sprite;
  std::string architecture;  ///< cnn | mlp | linear; empty: cnn for sprite, mlp for grid
  int iterations = 2000;
  int meta_batch = 8;         ///< tasks per meta-iteration
  int inner_steps = 1;        ///< gradient steps on the support demonstrations
  double inner_lr = 0.1;      ///< α (initial value when learned)
  bool learn_alpha = false;   ///< one learned α per parameter tensor
  int order = 2;              ///< 2: exact second-order MAML; 1: first-order
  double outer_lr = 1e-3;     ///< Adam step size
  bool cosine_decay = false;  ///< decay the Adam step size to 10% along a cosine over the run
  double clip = 10.0;         ///< meta-gradient norm clip (0: none)
  int support_demos = 4;      ///< K during meta-training, in environment A
  int query_demos = 16;       ///< in the rearranged environment B
  QueryLoss query = QueryLoss::Demos;
  int grid = 8;
  int hidden = 32;
  std::uint64_t seed = 0;
  int validation_every = 100;  ///< iterations between validation EVDs (0: never)
  int validation_tasks = 16;
  double checkpoint_every_s = 120;
  /// Worker threads computing the meta-batch's tasks in parallel (0: this
  /// rank's cores). Results are bit-identical for any count, so it is not
  /// part of the configuration a resume must match.
  int threads = 0;
  /// The pretrain-all baseline instead of MAML: one model fit to every task's
  /// demonstrations (support in A and query in B) jointly, with no inner loop.
  bool pretrain_all = false;
  nlohmann::json provenance = nlohmann::json::object();  ///< recorded in the prior (e.g. the command line)

  /// Throws intent::Error naming the option for values out of range.
  void validate() const;
  nlohmann::json to_json() const;
};

struct MetaTrainSummary {
  int iterations = 0;
  double seconds = 0.0;
  double irl_seconds = 0.0;         ///< of this process's training: solver and bridge (solves, HVPs)
  double validation_seconds = 0.0;  ///< of this process's training
  double validation_evd = -1.0;     ///< of the prior written (the best validation), -1 if none
  double validation_success = -1.0;
};

/// Meta-trains and writes `out` (the prior: the parameters with the lowest
/// validation EVD seen by this process, or the last ones without validation;
/// the metadata records which iteration), `out`.ckpt (checkpoints, atomic,
/// every checkpoint_every_s and at the end), `out`.curves.csv and
/// `out`.curves.png. With `resume`, continues from `out`.ckpt when it exists
/// and matches the configuration (the iteration count may be larger); the
/// parameters are bit-identical to an uninterrupted run's. Shows progress on
/// stderr. Throws intent::Error for a bad configuration, an unreadable or
/// mismatched checkpoint, or I/O failure.
MetaTrainSummary meta_train(const MetaTrainConfig& config, const std::string& out, bool resume);

/// A reward model as a user holds it: a meta-learned prior, a model adapted
/// to a task, or a fresh random one. Immutable; copies share the parameters.
class RewardPrior {
 public:
  /// Throws intent::Error naming the file for missing, truncated, corrupted
  /// or foreign archives.
  static RewardPrior load(const std::string& path);
  /// A randomly initialised model for scenes like `scene`, adapting with step `inner_lr`.
  static RewardPrior random(const std::string& architecture, const worlds::GridScene& scene, std::uint64_t seed,
                            double inner_lr, int hidden = 32);

  /// [N²] reward of `scene`. Throws intent::Error if the scene does not fit the model.
  Eigen::VectorXd reward(const worlds::GridScene& scene) const;
  /// This model after `steps` gradient steps on the MaxEnt loss of `demos` in
  /// `scene`, with its own inner step sizes, or with `lr` when lr > 0.
  RewardPrior adapted(const worlds::GridScene& scene, const worlds::Demonstrations& demos, int steps,
                      double lr = 0.0) const;
  /// Writes a LibTorch archive (atomic); `info` is added to the metadata.
  void save(const std::string& path, const nlohmann::json& info) const;
  const nlohmann::json& metadata() const;
  /// The adaptation steps the prior was meta-trained with (metadata
  /// "training.inner_steps"; 1 when not recorded): the default at test time.
  int inner_steps() const;

  struct Impl;

 private:
  explicit RewardPrior(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

}  // namespace intent::irl::mandril
