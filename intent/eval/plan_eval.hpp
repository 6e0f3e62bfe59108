#pragma once
// The end-to-end protocol of `intent eval plan`: rewards adapted by a MandRIL
// prior from K demonstrations of held-out tasks, applied to the rearranged
// worlds B with walls added, planned with OMPL (+ Ipopt); each plan judged
// against the true task (plan_episode). The true reward's plan comes
// first in every task: the others' paths are costed against it. With several
// risk levels κ (plans on r − κσ), the one with the most successes on
// training-split tuning tasks is chosen before any test task is planned.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "intent/eval/irl_eval.hpp"
#include "intent/eval/plan_episodes.hpp"
#include "intent/planning/world_plan.hpp"

namespace intent::eval {

struct PlanEvalConfig {
  /// The tasks, as evaluate_irl draws them: prior, setting, counts, tasks,
  /// tuning_tasks, seed, family and grid.
  IrlEvalConfig tasks;
  int shots = 4;  ///< demonstrations K in A
  int walls = 4;  ///< added to each rearranged world B
  /// κ of the lower bound r − κσ, each >= 0 (0: the point estimate); several:
  /// the one chosen on the tuning tasks marks the summary.
  std::vector<double> risks{0.0};
  double prior_precision = 1.0;     ///< of the Laplace posterior, when a κ > 0 needs σ
  planning::WorldPlanOptions plan;  ///< planner, budget, refinement, robot

  /// Throws intent::Error naming the first field out of range: a tasks field (IrlEvalConfig::validate,
  /// for the mandril method), shots outside 1..16, walls outside [0, 64], risks empty or a risk negative or not
  /// finite, prior_precision negative or not finite, a plan field (WorldPlanOptions::validate).
  void validate() const;
};

/// One plan: task j's true reward (truth) or its inferred reward at risk κ.
struct PlanEvalRow {
  int task = 0;
  bool truth = false;
  double risk = 0.0;
  bool solved = false;
  PlanFailure failure = PlanFailure::NoPath;
  bool success = false;
  bool feasible = true;           ///< route_exists in the task's world (with its walls): else no reward can succeed
  double cost = 0.0;              ///< under the planned reward's own cost field
  std::string message;            ///< the planner's
  double unrefined_cost = 0.0;    ///< the planner's path before refinement, same field
  int refine_iterations = -1;     ///< Ipopt's; -1 when refinement did not run
  bool refine_converged = false;  ///< Ipopt met its tolerance or its acceptable level
};

/// A setting of the summary: "true", "inferred" (κ = 0) or "inferred, risk κ".
struct PlanEvalSetting {
  std::string label;
  bool truth = false;
  double risk = 0.0;
  bool chosen = false;                  ///< the κ chosen on the tuning tasks (or the only one); never "true"
  std::map<PlanFailure, int> outcomes;  ///< tasks per outcome (None: success)
  /// The path's cost under the true reward's cost field over the true
  /// reward's own plan, median over the tasks both solved (1 for "true").
  double median_cost_ratio = 1.0;
  int feasible_successes = 0;  ///< successes on the feasible tasks
};

struct PlanEvalReport {
  std::vector<PlanEvalRow> rows;          ///< task by task, the true reward first, then each κ
  std::vector<PlanEvalSetting> settings;  ///< "true", then each κ ascending
  double chosen_risk = 0.0;
  std::vector<std::pair<double, int>> tuning;  ///< successes per κ on the tuning tasks (with several risks)
  int tasks = 0;
  int feasible_tasks = 0;  ///< of them, those where route_exists: success is also reported over these
};

/// What a caller sees of each plan as it is made (to draw it): the task, its
/// setting, the world B with walls, the reward planned with and the episode.
using PlanEvalSink = std::function<void(int task, const PlanEvalSetting& setting, const worlds::GridScene& scene,
                                        const Eigen::VectorXd& reward, const PlanEpisode& episode)>;

/// Runs the protocol, with progress on stderr. Throws intent::Error as
/// adapted_rewards and plan_episode do, and naming `risks` for none or one < 0.
/// OMPL draws from one process-wide stream seeded by the process's first
/// plan (planning::PlanRequest::seed): a run reproduces another's rows when
/// it is the process's first planning too.
PlanEvalReport evaluate_plans(PlanEvalConfig config, const PlanEvalSink& on_episode = {});

}  // namespace intent::eval
