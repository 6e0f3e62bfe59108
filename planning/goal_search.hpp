#pragma once
// Classifier-driven goals (DESIGN §7): in a tabletop scene where one object is
// movable, the cross-entropy method searches the object's final position for
// the scene a goal classifier likes best (render each candidate, score the
// batch, refit to the elites), then a collision-free path carries the object
// there among the other objects.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "planning/world_plan.hpp"
#include "worlds/tabletop.hpp"

namespace intent::planning {

/// p(success) for each image (8-bit BGR, 64 × 64), in order: e.g. an adapted
/// goals::GoalClassifier's probabilities.
using SceneScorer = std::function<std::vector<double>(const std::vector<cv::Mat>&)>;

/// Tabletop pixels per planning unit: the 64-px table is an 8 × 8 plane.
inline constexpr double kTablePxPerUnit = 8.0;

struct GoalSearchOptions {
  int population = 64;  ///< candidates per CEM iteration
  int elites = 8;
  int iterations = 6;
  std::uint64_t seed = 0;
  Planner planner = Planner::BitStar;
  double time_s = 0.5;         ///< planning budget for the carrying path
  int planner_iterations = 0;  ///< PlanRequest::iterations of the carrying path (0: time_s alone)
  bool refine = true;
};

struct GoalSearchResult {
  worlds::TabletopScene goal_scene;        ///< the scene with the object at its chosen position
  double score = 0.0;                      ///< the classifier's p(success) there
  std::vector<double> best_per_iteration;  ///< best score so far after each CEM iteration
  int candidates_scored = 0;
  worlds::GridScene plane;  ///< the 8 × 8 plane: the other objects as disc solids
  WorldPlan plan;           ///< units of the plane (px / kTablePxPerUnit)
  bool solved() const { return plan.plan.solved(); }
};

/// The 8 × 8 planning plane of `scene` for moving object `movable`: every other
/// object is a disc solid of radius kObjectRadius; no task, no terrain cost.
worlds::GridScene tabletop_plane(const worlds::TabletopScene& scene, int movable);

/// The search. Candidates where the object would leave the table or touch
/// another object score 0 without being rendered. Deterministic in `seed`
/// (and in the OMPL seed of the process, see PlanRequest::seed). Throws
/// intent::Error for `movable` out of range or out-of-range options; a path
/// that cannot be found is a result with solved() false and the plan's message.
GoalSearchResult search_goal(const worlds::TabletopScene& scene, int movable, const SceneScorer& score,
                             const GoalSearchOptions& options = {});

}  // namespace intent::planning
