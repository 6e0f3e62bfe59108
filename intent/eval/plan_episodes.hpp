#pragma once
// The episodes of the end-to-end planning evaluations (`intent eval plan`,
// `intent eval goal-plan`): how one task is set up, planned and judged. The
// CLI verbs loop over tasks and write the tables; the judging lives here so
// that it is tested like the IRL and goal evaluations.

#include <limits>
#include <optional>

#include <Eigen/Core>

#include "intent/common/rng.hpp"
#include "intent/planning/goal_search.hpp"
#include "intent/planning/world_plan.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::eval {

/// Why a world-planning episode failed; None for a success.
enum class PlanFailure {
  None,
  NoPath,        ///< the planner found no path (PlanResult::status says why)
  WrongGoal,     ///< the path ends outside the true goal cells
  ObstacleCell,  ///< the path passes through a cell of an obstacle object
  Collision,     ///< the path touches a solid (dense FCL check at 0.05 cells)
};
/// "success", "no path", "wrong goal", "obstacle cell", "collision".
std::string describe(PlanFailure failure);

struct PlanEpisode {
  planning::WorldPlan plan;
  PlanFailure failure = PlanFailure::NoPath;
  bool success() const { return failure == PlanFailure::None; }
};

/// Plans in `scene` (a grid scene with a task: goal and obstacle objects, and
/// solids) with `reward` ([N²]) from the start cell farthest from the true
/// goal (options.start, when set, instead), to the reward's argmax cell, and
/// judges the path against the scene's true task. Failures are checked in the
/// order of PlanFailure. Throws intent::Error as plan_in_world does, or when
/// the scene has no goal cell.
PlanEpisode plan_episode(const worlds::GridScene& scene, const Eigen::VectorXd& reward,
                         planning::WorldPlanOptions options);

/// Where plan_episode starts: options.start, else the default start (the
/// start cell farthest from the first goal cell among those that reach it,
/// planning::default_start). Throws intent::Error as default_start does, or
/// when the scene has no goal cell.
Eigen::Vector2d episode_start(const worlds::GridScene& scene, const planning::WorldPlanOptions& options);

/// Whether the task of `scene` can be solved at all from `start` (cells):
/// its cell reaches a goal cell through edge-adjacent moves that enter no
/// obstacle cell and stay clear of every solid
/// (worlds::start_cells_reaching_goal, the rule walls are added by). A task
/// that cannot (walled off, or reachable only through obstacles) is
/// infeasible: no reward, the true one included, can succeed there.
bool route_exists(const worlds::GridScene& scene, const Eigen::Vector2d& start);

struct GoalPlanEpisode {
  /// A positive scene of the concept with its object moved to where the
  /// concept does not hold; none when no such scene was found (the episode
  /// is then not run, and evaluations skip it and count it).
  std::optional<worlds::TabletopScene> start;
  int movable = -1;                  ///< the index of the concept's object in *start
  planning::GoalSearchResult found;  ///< when started
  /// The start scene with the object where the executed path ends (the
  /// search's goal when no path was found).
  worlds::TabletopScene end_scene;
  /// worlds::placement_error of end_scene, px (infinity when not started).
  double placement_error = std::numeric_limits<double>::infinity();
  /// placement_auc of the scorer in the start scene (NaN when not started or not measured).
  double placement_auc = std::numeric_limits<double>::quiet_NaN();
  bool collision_free = false;  ///< the path touches no other object (dense FCL check at 0.05 units)
  /// Started, a path found, collision-free, and the object within `slack_px`
  /// of where the concept holds (0: the oracle itself; an offset at
  /// tolerance 4 px judged "at 6 px" is slack 2).
  bool success(double slack_px = 0.0) const {
    return start && found.solved() && collision_free && placement_error <= slack_px;
  }
};

/// The start scene of a goal-plan episode: a positive of `concept` drawn from
/// `rng`, with the concept's object moved to a uniformly random place on the
/// table (kPlacementMargin from the border, kObjectSeparation from the other
/// objects) where the concept does not hold. Tries `positives` positives of
/// `attempts` moves each; none when every try failed.
std::optional<worlds::TabletopScene> goal_plan_start(const worlds::Concept& concept, worlds::ConceptSplit split,
                                                     Rng& rng, int positives = 20, int attempts = 200);

/// The within-scene placement AUC: over every place on a `step_px` grid
/// where the object `movable` of `scene` fits (worlds::placeable), the
/// ROC-AUC of `score` at the places where `concept` holds against the places
/// where it does not — the ranking a goal search needs, in the scene it
/// searches. NaN when either set is empty. Throws intent::Error for
/// `movable` out of range, step_px <= 0, or a scorer that returns the wrong
/// number of scores.
double placement_auc(const worlds::Concept& concept, const worlds::TabletopScene& scene, int movable,
                     const planning::SceneScorer& score, double step_px = 1.0);

/// search_goal from `start` moving object `movable` with `score` (options.seed
/// as given), judged by `concept` at the end of the executed path. With
/// `measure_placement_auc`, also the start scene's placement_auc at 1 px.
/// Throws intent::Error for `movable` out of range.
GoalPlanEpisode goal_plan_from(const worlds::Concept& concept, const worlds::TabletopScene& start, int movable,
                               const planning::SceneScorer& score, const planning::GoalSearchOptions& options,
                               bool measure_placement_auc = false);

/// One goal-plan episode: goal_plan_start, then goal_plan_from with the concept's own object.
GoalPlanEpisode goal_plan_episode(const worlds::Concept& concept, worlds::ConceptSplit split,
                                  const planning::SceneScorer& score, const planning::GoalSearchOptions& options,
                                  Rng& rng, bool measure_placement_auc = false);

}  // namespace intent::eval
