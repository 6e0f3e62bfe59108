#include "intent/eval/goal_plan_eval.hpp"

#include <cmath>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/progress.hpp"
#include "intent/common/rng.hpp"
#include "intent/goals/flo.hpp"

namespace intent::eval {

using goals::GoalClassifier;

void GoalPlanEvalConfig::validate() const {
  if (families.empty()) throw Error("", "families", "expected at least one concept family");
  for (worlds::ConceptFamily f : families) require_known(worlds::to_string(f), "families");
  require_known(worlds::to_string(split), "split");
  require_in_range(concepts, 1, 10000, "concepts");
  require_in_range(shots, 1, 100, "shots");
  require_in_range(steps, -1, goals::kMaxAdaptationSteps, "steps");
  search.validate();
}

namespace {

constexpr double kTolerancePx = 4;  // an offset's own tolerance: success at 4 px is the oracle

// The row's model_* fields: the object the model moves in the start scene, and the success moving it (a
// search of its own only where it is not the concept's object).
void judge_model_choice(const worlds::Concept& concept, const GoalClassifier& classifier,
                        const GoalPlanEpisode& episode, const planning::SceneScorer& score,
                        const planning::GoalSearchOptions& search, GoalPlanRow& row) {
  const std::vector<int> candidates = classifier.subject_objects(*episode.start);
  if (candidates.empty()) return;
  // As plan --scene chooses (the oracle's episode reused where the model tries the concept's object).
  const GoalPlanEpisode own = planning::first_reaching_goal(candidates, [&](int candidate) {
    return candidate == episode.movable ? episode : goal_plan_from(concept, *episode.start, candidate, score, search);
  });
  row.model_movable = own.movable;
  row.model_chose_oracle = row.model_movable == episode.movable;
  for (int k = 0; k < 3; ++k) row.model_success[k] = own.success(kGoalPlanJudgedAtPx[k] - kTolerancePx);
}

}  // namespace

GoalPlanReport evaluate_goal_plans(const GoalPlanEvalConfig& config, const GoalPlanSink& on_episode) {
  config.validate();
  const GoalClassifier prior = GoalClassifier::load(config.prior);
  GoalPlanReport report;
  Progress progress("eval goal-plan", config.concepts, "concept");
  for (int j = 0; j < config.concepts; ++j) {
    Rng rng = Rng(config.seed).split(0x90a1).split(static_cast<std::uint64_t>(j));
    const worlds::Concept concept =
        worlds::sample_concept(config.families[j % config.families.size()], config.split, rng);
    std::vector<cv::Mat> positives;
    for (int k = 0; k < config.shots; ++k)
      positives.push_back(worlds::render_tabletop(worlds::sample_positive(concept, config.split, rng)));
    const GoalClassifier classifier = prior.adapted(positives, config.steps);
    planning::GoalSearchOptions search = config.search;
    search.seed = config.seed * 7919 + static_cast<std::uint64_t>(j);
    const planning::SceneScorer score = [&](const std::vector<cv::Mat>& images) { return classifier.log_odds(images); };
    const GoalPlanEpisode episode = goal_plan_episode(concept, config.split, score, search, rng, true);
    GoalPlanRow row;
    row.concept = j, row.spec = concept.spec(), row.family = worlds::to_string(concept.family);
    row.started = bool(episode.start);
    if (!row.started) {
      ++report.unstarted;
      report.rows.push_back(row);
      progress.update(j + 1, "skipped");
      continue;
    }
    row.score = episode.found.score, row.objective = episode.found.objective, row.solved = episode.found.solved();
    row.collision_free = episode.collision_free, row.placement_error_px = episode.placement_error;
    row.placement_auc = episode.placement_auc;
    for (int k = 0; k < 3; ++k) row.success[k] = episode.success(kGoalPlanJudgedAtPx[k] - kTolerancePx);
    judge_model_choice(concept, classifier, episode, score, search, row);
    for (GoalPlanTally* t : {&report.by_family[row.family], &report.all}) {
      ++t->started;
      t->collisions += row.solved && !row.collision_free;
      t->model_chose_oracle += row.model_chose_oracle;
      for (int k = 0; k < 3; ++k) t->success[k] += row.success[k], t->model_success[k] += row.model_success[k];
      t->errors.push_back(row.placement_error_px);
      if (!std::isnan(row.placement_auc)) t->placement_aucs.push_back(row.placement_auc);
    }
    report.rows.push_back(row);
    if (on_episode) on_episode(j, episode);
    progress.update(j + 1, "success " + std::to_string(report.all.success[0]));
  }
  progress.finish();
  return report;
}

}  // namespace intent::eval
