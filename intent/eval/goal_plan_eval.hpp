#pragma once
// The protocol of `intent eval goal-plan`: for held-out concepts, a goal
// classifier adapted from K positives moves the concept's object in a scene
// where the concept does not hold (CEM over the object's place, then a
// collision-free path there: goal_plan_episode), judged by the
// concept's oracle where the executed path ends; and the same with the
// object the model itself names (a posterior's subject), as `plan --scene`
// moves by default.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "intent/eval/plan_episodes.hpp"
#include "intent/planning/goal_search.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::eval {

struct GoalPlanEvalConfig {
  std::string prior = "data/goals/posterior.pt";  ///< a goal prior (goal meta-train or goal posterior-prior)
  std::vector<worlds::ConceptFamily> families{worlds::ConceptFamily::Zone, worlds::ConceptFamily::Near,
                                              worlds::ConceptFamily::Offset};  ///< concept j is of families[j % n]
  worlds::ConceptSplit split = worlds::ConceptSplit::Test;
  int concepts = 32;
  int shots = 5;   ///< positives K
  int steps = -1;  ///< adaptation steps (-1: the prior's own choice)
  std::uint64_t seed = 1;
  planning::GoalSearchOptions search;

  /// Throws intent::Error naming the first field out of range: families empty or a family not a
  /// ConceptFamily, split not a ConceptSplit, concepts outside [1, 10000], shots outside [1, 100],
  /// steps outside [-1, goals::kMaxAdaptationSteps], a search field
  /// (GoalSearchOptions::validate). Whether `prior` can be read is evaluate_goal_plans' to find out.
  void validate() const;
};

/// Success is judged at these distances (px) of the object's centre from where
/// the concept holds, less the 4-px tolerance of an offset's target: 4, 6, 8.
inline constexpr double kGoalPlanJudgedAtPx[3] = {4, 6, 8};

struct GoalPlanRow {
  int concept = 0;
  std::string spec, family;
  bool started = false;  ///< false: no start scene (no place where the concept fails): skipped, not counted
  double score = 0.0, objective = 0.0;  ///< the search's (planning::GoalSearchResult)
  bool solved = false, collision_free = false;
  double placement_error_px = 0.0;
  bool success[3] = {false, false, false};  ///< at kGoalPlanJudgedAtPx
  double placement_auc = 0.0;               ///< NaN where undefined
  /// The model's own choice of the object to move (GoalClassifier::subject_objects, tried in turn as
  /// planning::search_goal_moving_any does; -1 for a FLO model or when no detection can be one), and the
  /// success with it (the oracle's where they agree).
  int model_movable = -1;
  bool model_chose_oracle = false;
  bool model_success[3] = {false, false, false};
};

/// What the evaluation counts, for one family or all.
struct GoalPlanTally {
  int started = 0, collisions = 0, success[3] = {0, 0, 0};
  int model_chose_oracle = 0, model_success[3] = {0, 0, 0};  ///< with the model's choice of the object
  std::vector<double> errors, placement_aucs;
};

struct GoalPlanReport {
  std::vector<GoalPlanRow> rows;                   ///< concept by concept
  std::map<std::string, GoalPlanTally> by_family;  ///< started concepts only
  GoalPlanTally all;
  int unstarted = 0;
};

/// Called with each started concept's episode as it ends (to draw it).
using GoalPlanSink = std::function<void(int concept, const GoalPlanEpisode& episode)>;

/// Runs the protocol, with progress on stderr. Throws intent::Error for no
/// families, naming the prior when it cannot be loaded, and as
/// goal_plan_episode does.
GoalPlanReport evaluate_goal_plans(const GoalPlanEvalConfig& config, const GoalPlanSink& on_episode = {});

}  // namespace intent::eval
