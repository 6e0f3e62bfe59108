#pragma once
// Planning in a world with a per-cell reward, end to end: where to start and
// where the goal is, which planner (OMPL's, or a rollout of the grid policy),
// optional Ipopt refinement, and the checks every returned path passes. What
// `intent plan`, `intent bench plan` and the end-to-end evaluations share.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "intent/planning/collision.hpp"
#include "intent/planning/cost_field.hpp"
#include "intent/planning/ompl_planner.hpp"
#include "intent/planning/refine.hpp"
#include "intent/worlds/grid_world.hpp"

namespace intent::planning {

struct WorldPlanOptions {
  /// OMPL planners, or GridOptimal / GridSoft: a rollout of the optimal /
  /// soft-optimal policy of the reward on the scene's tabular MDP, through
  /// cell centres (it knows nothing of solids: a rollout that crosses one is
  /// reported as CrossesSolid).
  Planner planner = Planner::BitStar;
  double time_s = 1.0;
  int planner_iterations = 0;  ///< PlanRequest::iterations (0: time_s alone)
  std::uint64_t seed = 0;
  double goal_tolerance = 0.25;
  bool refine = true;  ///< Ipopt, OMPL planners only
  RefineOptions refine_options;
  Footprint robot;
  std::optional<Eigen::Vector2d> start, goal;  ///< cells; defaults below

  /// Throws intent::Error naming the first field out of range: planner not a Planner, time_s outside
  /// (0, kMaxPlanSeconds], planner_iterations < 0, goal_tolerance not positive and finite, a
  /// refine_options field (RefineOptions::validate), the robot (Footprint::validate), a start or goal
  /// that is not finite.
  void validate() const;
};

struct WorldPlan {
  Eigen::Vector2d start, goal;
  PlanResult plan;                      ///< the planner's path (before refinement)
  std::optional<RefineResult> refined;  ///< when refinement ran
  /// The path to follow: the refined one when refinement was accepted.
  const std::vector<Pose>& path() const { return refined && refined->refined() ? refined->path : plan.path; }
  double cost() const { return refined && refined->refined() ? refined->cost : plan.cost; }
};

/// The cost field plan_in_world plans over: ranked_cost_field of `reward`
/// ([size²], per cell).
CostField world_cost_field(const Eigen::VectorXd& reward, int size);

/// The cell (row · size + col) holding point p (cells), clamped onto the grid,
/// and the centre of a cell.
int cell_at(const Eigen::Vector2d& p, int size);
Eigen::Vector2d cell_centre(int cell, int size);

/// The centre of the highest-reward cell (the inferred goal); ties to the lowest index.
Eigen::Vector2d reward_goal(const Eigen::VectorXd& reward, int size);

/// The default start: the centre of the start cell farthest from `goal` where
/// the robot fits, among the cells that reach the task's goal around the
/// solids (worlds::start_cells_reaching_goal; all worlds::start_cells when
/// the scene has no task or none reaches its goal); ties to the lowest cell. Throws
/// intent::Error when the robot fits at no start cell.
Eigen::Vector2d default_start(const worlds::GridScene& scene, const CollisionWorld& world, const Eigen::Vector2d& goal);

/// Plans in `scene` over the cost field of `reward` ([N²], per cell). Throws
/// intent::Error for a reward of the wrong size, an unknown planner, or a
/// start/goal outside the plane; an unreachable goal or a blocked start is a
/// plan whose status says so.
WorldPlan plan_in_world(const worlds::GridScene& scene, const Eigen::VectorXd& reward, const WorldPlanOptions& options);

/// The cells whose square [col, col+1) × [row, row+1) the robot's centre
/// passes through along `path` (sampled every 0.05 cells), in path order, no repeats.
std::vector<int> cells_visited(const std::vector<Pose>& path, int size);

}  // namespace intent::planning
