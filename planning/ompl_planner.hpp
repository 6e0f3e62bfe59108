#pragma once
// Asymptotically optimal sampling-based planning (DESIGN §7) with OMPL over
// the cost field: the objective integrates c(x) along the path, FCL decides
// state and motion validity, the goal is a disc around the goal position (any
// heading). A disc robot plans over R² (its heading changes nothing), a box
// robot over SE(2).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "planning/collision.hpp"
#include "planning/cost_field.hpp"

namespace intent::planning {

struct PlanRequest {
  Eigen::Vector2d start{0.5, 0.5};
  Eigen::Vector2d goal{0.5, 0.5};
  double goal_tolerance = 0.25;  // cells
  std::string planner = "bitstar";  // rrtstar | informedrrtstar | bitstar | prmstar | fmt
  double time_s = 1.0;
  /// OMPL's random seed. OMPL seeds its generator once per process: only the
  /// first request of a process can set it; later ones report it unchanged.
  std::uint64_t seed = 0;
};

/// How a planning request ended. Only Solved comes with a path.
enum class PlanStatus {
  Solved,             ///< an exact solution: the path reaches the goal region
  StartBlocked,       ///< the robot fits at the start in no heading tried
  GoalBlocked,        ///< the robot fits at the goal in no heading tried
  Timeout,            ///< no path to the goal region within the time budget
  HorizonTooShort,    ///< grid policy: the rollout ends before the goal (the MDP's horizon)
  CrossesSolid,       ///< grid policy: the rollout passes through a solid obstacle
};

/// One line for the user, e.g. "the start is inside an obstacle".
std::string describe(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::Timeout;
  std::vector<Pose> path;                  ///< start ... goal, cells and radians (θ = 0 for a disc); empty unless solved
  double cost = 0.0;                       ///< path_cost of the path's positions
  double first_solution_s = -1.0;          ///< when the first solution was reported (-1: none)
  double seconds = 0.0;
  double time_budget_s = 0.0;              ///< what the planner was given
  std::string planner;
  bool solved() const { return status == PlanStatus::Solved; }
  /// Why not solved (or "solved"), with the budget where it ran out.
  std::string message() const;
};

/// A box robot starts at the first heading in {0, π/8, ..., 7π/8} that fits.
/// Throws intent::Error for an unknown planner, a non-positive time, or a
/// start/goal outside the plane. A start or goal where the robot cannot fit,
/// or no solution in the time, is a result with that status and no path.
PlanResult plan_path(const CostField& field, const CollisionWorld& world, const PlanRequest& request);

/// The planner names plan_path accepts.
const std::vector<std::string>& planner_names();

}  // namespace intent::planning
