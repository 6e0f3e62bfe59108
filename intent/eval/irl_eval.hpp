#pragma once
// The MandRIL meta-test protocol (DESIGN §4): for each held-out task, K
// demonstrations in environment A; adapt; apply the adapted reward to the
// rearranged environment B; score EVD and success there under B's true reward.
// This header does not include LibTorch.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "intent/irl/experts.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/sprite_tasks.hpp"

namespace intent::eval {

struct IrlEvalConfig {
  irl::mandril::TaskFamily family = irl::mandril::TaskFamily::Sprite;
  /// test-seen | test-unseen | validation (training-split tasks of a stream of their own, apart from the
  /// tuning tasks and from meta-training's: where design choices are made, before any test run)
  std::string setting = "test-seen";
  std::vector<int> shots{1, 2, 4, 8, 16};
  int tasks = 32;
  /// mandril, mandril-risk (the same adaptation, scored on its lower
  /// confidence bound; for a prior with a learned precision, MAP and the
  /// posterior at the MAP), mandril-map (typed priors: RewardPrior::map_adapted,
  /// under the prior's learned precision when it holds one, else with the
  /// implicit step count chosen per K on the tuning tasks), scratch,
  /// pretrain-all, linear, tied-linear (a rival tuned per K) and oracle-roles
  /// (a ceiling; see irl_eval.cpp).
  std::vector<std::string> methods{"mandril", "scratch", "pretrain-all", "linear"};
  std::string prior;       ///< for mandril
  std::string pretrained;  ///< for pretrain-all
  int prior_steps = -1;    ///< mandril adaptation steps; -1: chosen per K on the tuning tasks
  /// Validation tasks (training split) that choose, per K, the baselines' Adam
  /// step size, proximal weight and step count, and MandRIL's step count.
  int tuning_tasks = 8;
  double risk = 10.0;            ///< κ of mandril-risk: it is scored on r − κσ (irl::risk_averse_reward)
  double prior_precision = 1.0;  ///< of mandril-risk's posterior (0: the implicit prior, RewardPrior::with_posterior)
  int grid = 8;                  ///< N of the N×N tasks, in [3, 64]
  /// Object counts of the evaluated and the tuning tasks (Random: counts say nothing of roles).
  worlds::ObjectCounts counts = worlds::ObjectCounts::Fixed;
  /// Who demonstrates, in the evaluated and the tuning tasks: the optimal expert, or the soft expert of
  /// `rationality` β (π ∝ exp(β Q), irl::sample_demonstrations), the demonstrator MaxEnt assumes at β = 1.
  irl::ExpertKind demonstrator = irl::ExpertKind::Optimal;
  double rationality = 1.0;
  double slip = 0.0;  ///< of the evaluated and tuning tasks' worlds, in [0, 1)
  std::uint64_t seed = 1;
  /// A task set's directory (worlds/task_set.hpp): its first `tasks` test
  /// tasks are evaluated and its first `tuning_tasks` validation tasks tune,
  /// instead of the family's streams (`setting`, `counts` and `slip` then
  /// say nothing); demonstrations recorded in A are used, the first K of
  /// them, else sampled as for a stream's task. Empty: none.
  std::string task_set;
  /// Where the rows done so far are kept (JSON, written atomically about once
  /// a second), so that a killed run can continue; empty: nowhere.
  std::string checkpoint;
  /// Continue from `checkpoint` when it exists (it must have been written
  /// with the same settings).
  bool resume = false;

  /// The settings that determine the results (all but checkpoint and resume).
  nlohmann::json settings() const;
  /// Throws intent::Error naming the first option out of range or inconsistent: family or counts not
  /// one of its enum's values, grid outside [3, 64], a setting other than test-seen or test-unseen,
  /// tuning_tasks outside [1, 10000], prior_steps < -1, demonstrator not an ExpertKind, rationality
  /// not positive and finite, slip outside [0, 1), an unknown method or one without its model
  /// file, shots outside 1..64, tasks outside [2, 10000], risk or prior_precision negative or not finite.
  void validate() const;
};

struct IrlEvalRow {
  std::string method;
  int shots = 0;
  int task = 0;
  double evd = 0.0;
  double success = 0.0;
  double obstacle_auc = 0.5;  ///< how the reward in B ranks obstacles below free cells (irl::obstacle_ranking_auc)
  int argmax = -1;            ///< the cell of B where the reward is highest
  /// mandril-risk only (else -1): the fraction of B's cells whose true reward
  /// lies within ±2σ of the estimate after an affine alignment, and the AUC
  /// with which σ flags the cells of above-median aligned error.
  double sd_coverage = -1.0, sd_error_auc = -1.0;
};

struct IrlEvalReport {
  std::vector<IrlEvalRow> rows;
  /// Per method and K ("mandril": {"4": {...}}): the adaptation chosen on the
  /// tuning tasks and its mean tuning EVD; "diverged": runs per method whose
  /// rewards were non-finite (scored as the zero reward).
  nlohmann::json tuning = nlohmann::json::object();
};

/// The tasks a model file was made for: its metadata's "family" (sprite when
/// absent) and "model.grid" (the grid it was meta-trained or initialised on).
struct ModelTasks {
  irl::mandril::TaskFamily family = irl::mandril::TaskFamily::Sprite;
  int grid = 8;
};
/// Throws intent::Error naming the file as RewardPrior::load does.
ModelTasks model_tasks(const std::string& path);

/// `config` set to evaluate on the task set in `directory`: its family
/// (sprite for sprite worlds, else grid) and grid size, which must be those of
/// the prior or pretrained model named (when one is); with `all_test_tasks`
/// every test task of the set, with `all_tuning_tasks` every validation task
/// (when it has any: the methods that tune then refuse a set without).
/// Throws intent::Error as worlds::read_task_set does, and naming the model
/// file when it was meta-trained on another family or grid size.
void adopt_task_set(IrlEvalConfig& config, const std::string& directory, bool all_test_tasks, bool all_tuning_tasks);

/// Runs the protocol; shows progress on stderr. With config.resume, the rows
/// of config.checkpoint are kept and the run goes on after them, so the report
/// equals that of an uninterrupted run. Throws intent::Error naming the
/// checkpoint when it is unreadable or was written with other settings.
IrlEvalReport evaluate_irl(const IrlEvalConfig& config);

/// A held-out task after adaptation: the rearranged environment B and the
/// reward the adapted model assigns to B's cells.
struct AdaptedTask {
  worlds::GridScene query;
  Eigen::VectorXd reward;  ///< [N²]
  Eigen::VectorXd sd;      ///< [N²] the reward's posterior sd (RewardPrior::with_posterior), or empty
};

struct AdaptedRewardsOptions {
  bool tuning = false;           ///< the config.tuning_tasks training-split tasks instead of the evaluated ones
  bool uncertainty = false;      ///< also the posterior sd of each reward
  double prior_precision = 1.0;  ///< of the posterior
  /// Throws intent::Error naming "prior_precision" unless it is finite and >= 0.
  void validate() const;
};

/// The same held-out tasks evaluate_irl uses (config.setting, config.seed,
/// config.tasks; or its tuning tasks), adapted by the prior (config.prior)
/// from the first `shots` demonstrations in A with config.prior_steps steps
/// (-1: the count evaluate_irl chooses on the tuning tasks), or by MAP for a
/// prior with a learned precision (its rule), and the adapted rewards of B.
/// Throws intent::Error as IrlEvalConfig::validate and options.validate() do.
std::vector<AdaptedTask> adapted_rewards(const IrlEvalConfig& config, int shots,
                                         const AdaptedRewardsOptions& options = {});

/// The environments (A, B) of the tasks evaluate_irl evaluates, and of the
/// config.tuning_tasks validation tasks that choose the baselines' step size
/// and count: those come from the training split's stream, seeded apart from
/// the test tasks, whatever config.setting is (no test task tunes anything).
std::vector<worlds::MetaTask> evaluated_environments(const IrlEvalConfig& config);
std::vector<worlds::MetaTask> tuning_environments(const IrlEvalConfig& config);

}  // namespace intent::eval
