#include "intent/eval/plan_eval.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/progress.hpp"
#include "intent/common/statistics.hpp"
#include "intent/irl/laplace.hpp"
#include "intent/planning/fine_grid.hpp"
#include "intent/planning/refine.hpp"
#include "intent/worlds/nav2d.hpp"

namespace intent::eval {

using irl::risk_averse_reward;

namespace {

// The walls of task j's world B (the tuning tasks' apart, so that no test world is a tuning one).
constexpr std::uint64_t kWallSeedStride = 7919, kTuningWallSeedOffset = 1'000'003;

// The reward a setting plans with: the true one, or the inferred one at risk κ.
Eigen::VectorXd planning_reward(const AdaptedTask& task, const worlds::GridScene& scene, double risk, bool truth) {
  if (truth) return worlds::true_reward(scene);
  return risk > 0 ? risk_averse_reward(task.reward, task.sd, risk) : task.reward;
}

std::string risk_label(double risk) {
  char text[48];
  std::snprintf(text, sizeof text, "inferred, risk %g", risk);
  return risk > 0 ? text : "inferred";
}

// The κ with the most successes on the training-split tuning tasks (ties: the smaller κ), and each κ's count.
double choose_risk(const PlanEvalConfig& config, std::vector<std::pair<double, int>>* tuning) {
  if (config.risks.size() == 1) return config.risks.front();
  AdaptedRewardsOptions options;
  options.tuning = options.uncertainty = true;
  options.prior_precision = config.prior_precision;
  std::fprintf(stderr, "choosing the risk on %d training-split tuning tasks...\n", config.tasks.tuning_tasks);
  const std::vector<AdaptedTask> tasks = adapted_rewards(config.tasks, config.shots, options);
  double best = config.risks.front();
  int best_successes = -1;
  for (double risk : config.risks) {
    int successes = 0;
    for (std::size_t j = 0; j < tasks.size(); ++j) {
      worlds::GridScene scene = tasks[j].query;
      worlds::add_walls(scene, config.walls, config.tasks.seed * kWallSeedStride + kTuningWallSeedOffset + j);
      successes += plan_episode(scene, planning_reward(tasks[j], scene, risk, false), config.plan).success();
    }
    std::fprintf(stderr, "  risk %g: %d/%zu\n", risk, successes, tasks.size());
    tuning->emplace_back(risk, successes);
    if (successes > best_successes) best_successes = successes, best = risk;
  }
  return best;
}

}  // namespace

void PlanEvalConfig::validate() const {
  IrlEvalConfig mandril = tasks;
  mandril.methods = {"mandril"}, mandril.shots = {shots};
  mandril.validate();
  require_in_range(walls, 0, 64, "walls");
  if (risks.empty()) throw Error("", "risks", "expected at least one risk level");
  for (double k : risks) require_finite_at_least(k, 0.0, "risks");
  require_finite_at_least(prior_precision, 0.0, "prior_precision");
  plan.validate();
}

PlanEvalReport evaluate_plans(PlanEvalConfig config, const PlanEvalSink& on_episode) {
  config.validate();
  std::vector<double>& risks = config.risks;
  std::sort(risks.begin(), risks.end());
  risks.erase(std::unique(risks.begin(), risks.end()), risks.end());
  PlanEvalReport report;
  report.chosen_risk = choose_risk(config, &report.tuning);
  std::fprintf(stderr, "adapting the prior to %d tasks from %d demonstrations each...\n", config.tasks.tasks,
               config.shots);
  AdaptedRewardsOptions options;
  options.uncertainty = risks.back() > 0;
  options.prior_precision = config.prior_precision;
  const std::vector<AdaptedTask> tasks = adapted_rewards(config.tasks, config.shots, options);
  report.tasks = static_cast<int>(tasks.size());
  report.settings.push_back({"true", true, 0.0, false, {}, 1.0});
  for (double risk : risks)
    report.settings.push_back({risk_label(risk), false, risk, risk == report.chosen_risk, {}, 1.0});
  std::vector<std::vector<double>> cost_ratios(report.settings.size());  // per setting, over tasks both solved
  Progress progress("eval plan", static_cast<std::int64_t>(tasks.size()), "task");
  for (std::size_t j = 0; j < tasks.size(); ++j) {
    worlds::GridScene scene = tasks[j].query;
    worlds::add_walls(scene, config.walls, config.tasks.seed * kWallSeedStride + j);
    const bool feasible = route_exists(scene, episode_start(scene, config.plan));
    report.feasible_tasks += feasible;
    const planning::CostField true_field = planning::world_cost_field(worlds::true_reward(scene), scene.size);
    double true_cost = -1.0;  // of the true reward's plan, when it succeeded
    for (std::size_t s = 0; s < report.settings.size(); ++s) {
      PlanEvalSetting& setting = report.settings[s];
      const Eigen::VectorXd reward = planning_reward(tasks[j], scene, setting.risk, setting.truth);
      const PlanEpisode episode = plan_episode(scene, reward, config.plan);
      const planning::WorldPlan& plan = episode.plan;
      ++setting.outcomes[episode.failure];
      setting.feasible_successes += feasible && episode.success();
      if (setting.truth && episode.success()) true_cost = plan.cost();
      if (!setting.truth && episode.success() && true_cost > 0)
        cost_ratios[s].push_back(planning::path_cost(true_field, planning::positions(plan.path())) / true_cost);
      PlanEvalRow row{static_cast<int>(j), setting.truth, setting.risk, plan.plan.solved(), episode.failure,
                      episode.success(),   feasible,      plan.cost(),  plan.plan.message()};
      row.unrefined_cost = plan.plan.cost;
      if (plan.refined) {
        row.refine_iterations = plan.refined->iterations;
        row.refine_converged = plan.refined->status == planning::RefineStatus::Converged ||
                               plan.refined->status == planning::RefineStatus::AcceptableLevel;
      }
      report.rows.push_back(row);
      if (on_episode) on_episode(static_cast<int>(j), setting, scene, reward, episode);
    }
    int chosen_successes = 0;
    for (PlanEvalSetting& setting : report.settings)
      if (setting.chosen) chosen_successes = setting.outcomes[PlanFailure::None];
    progress.update(static_cast<std::int64_t>(j + 1), "success " + std::to_string(chosen_successes));
  }
  progress.finish();
  for (std::size_t s = 1; s < report.settings.size(); ++s)
    report.settings[s].median_cost_ratio = quantile(cost_ratios[s], 0.5);
  return report;
}

}  // namespace intent::eval
