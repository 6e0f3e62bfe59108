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

#include "intent/common/meta_learning.hpp"
#include "intent/irl/experts.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/meta_tasks.hpp"

namespace intent::irl::mandril {

struct Observation;  // reward_model.hpp: what a model sees of an environment
struct ModelSpec;    // model_spec.hpp

/// The task families of meta-training and evaluation.
enum class TaskFamily {
  Sprite,  ///< SpriteWorld: rewards read from the rendered pixels
  Grid,    ///< gridworlds: rewards read from per-cell features
  Mdp,     ///< a task set's MDPs (MetaTrainConfig::task_set): rewards read from per-state features
};
/// "sprite" | "grid" | "mdp".
std::string to_string(TaskFamily family);
/// Throws intent::Error naming `field` for another name.
TaskFamily parse_task_family(const std::string& name, const std::string& field = "family");

/// The task stream of `family` and `split`: SpriteTaskStream or
/// GridTaskStream over the family's default scenes with N = `size`, object
/// counts `counts` and `slip` (the probability that a move goes to a random
/// neighbour instead, in [0, 1)). Throws intent::Error for the mdp family,
/// which only task sets hold.
std::unique_ptr<worlds::MetaTaskStream> task_stream(TaskFamily family, std::uint64_t seed, worlds::TaskSplit split,
                                                    int size, worlds::ObjectCounts counts = worlds::ObjectCounts::Fixed,
                                                    double slip = 0.0);

/// What the query loss of a meta-iteration scores the adapted reward on.
enum class QueryLoss {
  Demos,     ///< query_demos demonstrations sampled in B
  Expected,  ///< the optimal expert's exact expected visitation in B (no sampling noise)
  /// outer implicit only: the negated true return in B of the adapted reward's soft-optimal policy
  /// (irl::soft_return_query_loss), what EVD measures; the MaxEnt loss of the expert in B says nothing of
  /// how bad the cells it avoids are, so it can prefer a prior that makes every object attractive
  Return,
};
/// "demos" | "expected" | "return".
std::string to_string(QueryLoss query);
/// Throws intent::Error naming `field` for another name.
QueryLoss parse_query_loss(const std::string& name, const std::string& field = "query");

/// Which parameter tensors the inner loop adapts.
enum class AdaptedTensors {
  All,   ///< every tensor
  Head,  ///< the last layer only (its weight and bias): the features below are meta-learned, not adapted
};
/// "all" | "head".
std::string to_string(AdaptedTensors adapted);
/// Throws intent::Error naming `field` for another name.
AdaptedTensors parse_adapted_tensors(const std::string& name, const std::string& field = "adapt");

/// The inner loss of K support demonstrations.
enum class InnerLoss {
  Mean,  ///< the MaxEnt loss per demonstration: a step's size does not grow with K
  Sum,   ///< K times it (the negative log-likelihood of all K): more evidence, larger steps
};
/// "mean" | "sum".
std::string to_string(InnerLoss loss);
/// Throws intent::Error naming `field` for another name.
InnerLoss parse_inner_loss(const std::string& name, const std::string& field = "inner_loss");

/// How meta-training differentiates the query loss w.r.t. the prior.
enum class OuterGradient {
  Maml,      ///< through inner_steps gradient steps (second- or first-order: `order`)
  Implicit,  ///< iMAML: through the MAP's optimum (implicit function theorem), for typed priors:
             ///< the prior is the block's mean and one learned precision per tensor (w, b, u)
};
/// "maml" | "implicit".
std::string to_string(OuterGradient outer);
/// Throws intent::Error naming `field` for another name.
OuterGradient parse_outer_gradient(const std::string& name, const std::string& field = "outer");

/// The seed of the stream meta-training's validation tasks come from, for a run of seed `seed`.
std::uint64_t validation_stream_seed(std::uint64_t seed);

/// The shared fields (intent/common/meta_learning.hpp) keep their defaults there:
/// 2000 iterations, α = 0.1 fixed, width 32, validation every 100.
struct MetaTrainConfig : MetaLearningConfig {
  TaskFamily family = TaskFamily::Sprite;
  std::string architecture;        ///< cnn | cell | mlp | linear; empty: cnn for sprite, mlp for grid
  bool alpha_per_element = false;  ///< with learn_alpha: one α per parameter (Meta-SGD) instead of one per tensor
  AdaptedTensors adapt = AdaptedTensors::All;
  InnerLoss inner_loss = InnerLoss::Mean;
  bool cosine_decay = false;          ///< decay the Adam step size to 10% along a cosine over the run
  std::vector<int> support_demos{4};  ///< K in A: each task draws one of these uniformly
  /// Who demonstrates in A: each task draws one of these uniformly (the query in B stays optimal).
  std::vector<Demonstrator> demonstrators{Demonstrator{}};
  /// The worlds' slip: each task draws one of these uniformly, each in [0, 1); other than {0}: implicit only.
  std::vector<double> slips{0.0};
  OuterGradient outer = OuterGradient::Maml;
  int query_demos = 16;  ///< in the rearranged environment B
  QueryLoss query = QueryLoss::Demos;
  int grid = 8;
  worlds::ObjectCounts counts = worlds::ObjectCounts::Fixed;  ///< of the training (and validation) tasks
  int validation_tasks = 64;
  int validation_shots = 4;  ///< K of the validation tasks
  /// The pretrain-all baseline instead of MAML: one model fit to every task's
  /// demonstrations (support in A and query in B) jointly, with no inner loop.
  bool pretrain_all = false;
  /// A prior (meta-train's output) to start from instead of a random
  /// initialisation: its parameters, and its step sizes for the tensors both
  /// adapt. A curriculum, e.g. a prior of 8×8 grids continued on 32×32 ones.
  /// Empty: none. Its tensors must have the shapes of this configuration's.
  std::string init;
  /// A task set's directory (worlds/task_set.hpp) to draw the tasks from
  /// instead of the family's streams: training task (t · meta_batch + i) mod
  /// its count at task i of iteration t, validation on (at most
  /// validation_tasks of) its validation tasks, none when it has none. The
  /// set decides the family (sprite for sprite worlds, mdp for MDPs, else
  /// grid) and the grid size (0 for MDPs); its worlds their slip (`slips`
  /// must stay {0}). Empty: none.
  std::string task_set;

  /// Throws intent::Error naming the field for values out of range.
  void validate() const;
  nlohmann::json to_json() const;
};

struct MetaTrainSummary {
  int iterations = 0;
  double seconds = 0.0;
  double irl_seconds = 0.0;          ///< of this process's training: solver and bridge (solves, HVPs)
  double validation_seconds = 0.0;   ///< of this process's training
  double validation_evd = -1.0;      ///< median over the validation tasks, of the prior written (the best), -1 if none
  double validation_success = -1.0;  ///< mean, of the same
  int resumed_from = 0;              ///< the checkpoint's iteration count a resumed run began at (0: from scratch)
};

/// Meta-trains and writes `out` (the prior: the parameters with the lowest
/// median validation EVD of the run, or the last ones without validation;
/// the metadata records which iteration, and as "test_steps" the test-time
/// step count chosen by the one rule of intent/common/test_steps.hpp, from the
/// training count to 50, on −median validation EVD at those parameters),
/// `out`.ckpt (checkpoints, atomic,
/// every checkpoint_every_s and at the end), `out`.curves.csv and
/// `out`.curves.png. With `resume`, continues from `out`.ckpt when it exists
/// and matches the configuration (the iteration count may be larger); the
/// parameters are bit-identical to an uninterrupted run's. Shows progress on
/// stderr. Throws intent::Error for a bad configuration, an unreadable or
/// mismatched checkpoint, or I/O failure.
MetaTrainSummary meta_train(const MetaTrainConfig& config, const std::string& out, bool resume);

/// How a model adapts to demonstrations at test time.
struct Adaptation {
  int steps = -1;         ///< -1: the steps the prior was meta-trained with
  double lr = 0.0;        ///< > 0: this step size for every tensor instead of the prior's own
  bool adam = false;      ///< Adam with step size `lr` on every tensor instead of gradient steps
  double proximal = 0.0;  ///< λ of (λ/2)|φ − θ|² added to the loss: keeps φ near the model it started from

  /// Throws intent::Error naming the first field out of range: steps < -1, lr negative or not finite
  /// (with adam: not positive), proximal negative or not finite.
  void validate() const;
};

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
  /// A randomly initialised mlp or linear model of `mdp`'s features. Throws
  /// intent::Error naming "architecture" for another.
  static RewardPrior random(const std::string& architecture, const worlds::TabularMdp& mdp, std::uint64_t seed,
                            double inner_lr, int hidden = 32);

  /// [N²] reward of `scene`. Throws intent::Error if the scene does not fit the model.
  Eigen::VectorXd reward(const worlds::GridScene& scene) const;
  /// [S] reward of an MDP's states, read from its per-state features (mlp and
  /// linear priors). Throws intent::Error naming the model's file for a
  /// prior that reads pictures or object types, or another feature count.
  Eigen::VectorXd reward(const worlds::TabularMdp& mdp) const;
  /// This model after `adaptation` on the MaxEnt loss of `demos` in `scene`
  /// (see Adaptation). A step that makes the rewards non-finite ends the
  /// adaptation: the diverged model is returned, its rewards non-finite.
  /// Throws intent::Error when the scene does not fit the model or the demos
  /// do not fit the scene, and for negative steps or Adam without a step size.
  RewardPrior adapted(const worlds::GridScene& scene, const worlds::Demonstrations& demos,
                      const Adaptation& adaptation = {}) const;
  /// The same in an MDP (its per-state features; mlp and linear priors).
  /// Throws as reward(mdp) and adapted(scene) do.
  RewardPrior adapted(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos,
                      const Adaptation& adaptation = {}) const;
  /// typed and typed-pixels priors: this model adapted by MAP instead of
  /// gradient steps: Newton to convergence (irl::linear_map: ||∇||∞ ≤ 1e-9,
  /// from any start the same optimum) on the negative log-likelihood of the K
  /// `demos` in `scene` (K times the per-demonstration MaxEnt loss) plus a
  /// Gaussian prior over the tensors the prior adapts (w, b, u), centred at
  /// this model's values. Its precision: with implicit_steps = 0, the prior's
  /// learned one (has_learned_precision(); meta-trained by implicit
  /// gradients), else the implicit prior of inner_steps() gradient steps;
  /// with implicit_steps > 0, the implicit prior of that many steps,
  /// Σ_j K·(φ_j − θ_j)² / (2·implicit_steps·α_j·scale) (α the step sizes,
  /// scale as with_posterior's). The reward is linear in the block, so the
  /// problem is strictly convex: more demonstrations only sharpen it, and no
  /// step size can make it diverge. The metadata records the Newton
  /// iterations and the final gradient norm. Throws intent::Error for other
  /// architectures, implicit_steps < 0, and as adapted() does.
  RewardPrior map_adapted(const worlds::GridScene& scene, const worlds::Demonstrations& demos,
                          int implicit_steps = 0) const;
  /// Whether the prior holds a learned Gaussian prior over its block (a
  /// precision per parameter, meta-trained by implicit gradients): then MAP
  /// is its test-time rule.
  bool has_learned_precision() const;
  /// The models after each of `at_steps` steps (ascending, each ≤ adaptation.steps
  /// when that is given) of one adaptation run: what a sweep over step counts needs.
  std::vector<RewardPrior> adaptation_path(const worlds::GridScene& scene, const worlds::Demonstrations& demos,
                                           const Adaptation& adaptation, const std::vector<int>& at_steps) const;
  /// The same in an MDP (as adapted(mdp)).
  std::vector<RewardPrior> adaptation_path(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos,
                                           const Adaptation& adaptation, const std::vector<int>& at_steps) const;
  /// This model with the Laplace posterior over its head (the last weight
  /// and bias, in which every architecture's reward is linear; typed: w, b
  /// and u) given `demos` in `scene`, at this model's parameters (adapt
  /// first), over the directions orthogonal to the constant shift:
  /// precision = K times the exact Hessian of the per-demonstration MaxEnt
  /// loss through the head's Jacobian, plus `prior_precision` × I
  /// (irl::laplace_covariance); 0: the prior's learned precision when it
  /// holds one (has_learned_precision(): the posterior of map_adapted's
  /// problem), else the implicit prior of the model's own
  /// gradient steps, precision K / (scale · n · α_j) for parameter j
  /// (n = inner_steps(), α its step size, scale K for a `sum` inner loss and 1
  /// for `mean`; a parameter never adapted is held fixed). Saved with the
  /// model. Throws intent::Error as adapted() does, and for a negative
  /// prior_precision.
  RewardPrior with_posterior(const worlds::GridScene& scene, const worlds::Demonstrations& demos,
                             double prior_precision = 1.0) const;
  bool has_posterior() const;
  /// [N²] the reward's posterior standard deviation in `scene` (any scene the
  /// model reads). Throws intent::Error when the model has no posterior.
  Eigen::VectorXd reward_sd(const worlds::GridScene& scene) const;
  /// Writes a LibTorch archive (atomic); `info` (an object, or null for nothing) is added to the metadata.
  void save(const std::string& path, const nlohmann::json& info) const;
  const nlohmann::json& metadata() const;
  /// The default adaptation steps at test time: metadata "test_steps"
  /// ("adaptation_steps" in priors written before it; meta-train's choice on
  /// its validation tasks), else the steps it was
  /// meta-trained with ("training.inner_steps"), else 1.
  int inner_steps() const;

  struct Impl;

 private:
  explicit RewardPrior(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  // A fresh model of `spec` for tasks of `family`, adapting with step `inner_lr`.
  static RewardPrior random_of(const ModelSpec& spec, const std::string& family, std::uint64_t seed, double inner_lr);
  // adaptation_path in an environment already checked to fit: its MDP and what the model sees of it.
  std::vector<RewardPrior> path_in(const worlds::TabularMdp& mdp, const Observation& obs,
                                   const worlds::Demonstrations& demos, const Adaptation& adaptation,
                                   const std::vector<int>& at_steps) const;
  // [P] per parameter of the posterior's block, the precision of the
  // implicit prior of `steps` gradient steps on the inner loss of K
  // demonstrations, per demonstration (the loss MaxEnt IRL minimises; K times
  // it for K·L): 1 / (steps · α_j · scale), 1e12 (fixed) where α_j = 0.
  Eigen::VectorXd implicit_precision(int demonstrations, int steps) const;
  // [P] the precision of the K-demonstration MAP's Gaussian prior: the
  // learned one when implicit_steps = 0 and the prior holds one, else K times
  // implicit_precision of implicit_steps (0: inner_steps()) steps.
  Eigen::VectorXd block_precision(int demonstrations, int implicit_steps) const;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace intent::irl::mandril
