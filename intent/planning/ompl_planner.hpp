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

#include "intent/planning/collision.hpp"
#include "intent/planning/cost_field.hpp"

namespace intent::planning {

/// The planners: OMPL's asymptotically optimal ones, and two rollouts of the
/// reward's grid policy (planning::plan_in_world only; see WorldPlanOptions).
enum class Planner { RrtStar, InformedRrtStar, BitStar, PrmStar, Fmt, GridOptimal, GridSoft };

/// "rrtstar", "informedrrtstar", "bitstar", "prmstar", "fmt", "grid-optimal", "grid-soft".
std::string to_string(Planner planner);
/// Throws intent::Error naming `field` and listing the names for another name.
Planner parse_planner(const std::string& name, const std::string& field = "planner");
/// OMPL's planners (those plan_path accepts), in the order above.
const std::vector<Planner>& ompl_planners();
/// Every planner, in the order above.
const std::vector<Planner>& all_planners();
inline bool is_ompl(Planner p) { return p != Planner::GridOptimal && p != Planner::GridSoft; }

/// The longest planning time a request may ask for (an hour): OMPL's optimising
/// planners spend all of it, so a larger or infinite budget is a mistake.
inline constexpr double kMaxPlanSeconds = 3600.0;

struct PlanRequest {
  Eigen::Vector2d start{0.5, 0.5};
  Eigen::Vector2d goal{0.5, 0.5};
  double goal_tolerance = 0.25;        ///< cells
  Planner planner = Planner::BitStar;  ///< one of ompl_planners()
  double time_s = 1.0;                 ///< (0, kMaxPlanSeconds]
  /// > 0: also stop after this many iterations of the planner (for FMT*, its
  /// batch of samples), time_s remaining a ceiling: a budget that does not
  /// depend on the machine's speed or load. 0: time_s alone.
  int iterations = 0;
  /// OMPL's random seed. OMPL seeds its generator once per process: only the
  /// first request of a process can set it; later ones report it unchanged.
  std::uint64_t seed = 0;

  /// Throws intent::Error naming the first field out of range: start or goal not finite,
  /// goal_tolerance not positive and finite, planner not a Planner, time_s outside
  /// (0, kMaxPlanSeconds], iterations < 0. (Whether start and goal lie in the plane is plan_path's to
  /// check: it depends on the world.)
  void validate() const;
};

/// How a planning request ended. Only Solved comes with a path.
enum class PlanStatus {
  Solved,           ///< an exact solution: the path reaches the goal region
  StartBlocked,     ///< the robot fits at the start in no heading tried
  GoalBlocked,      ///< the robot fits at the goal in no heading tried
  Timeout,          ///< no path to the goal region within the time budget
  HorizonTooShort,  ///< grid policy: the rollout ends before the goal (the MDP's horizon)
  CrossesSolid,     ///< grid policy: the rollout passes through a solid obstacle
  NotRun,           ///< no planner has filled this result
};

/// One line for the user, e.g. "the start is inside an obstacle".
std::string describe(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::NotRun;
  std::vector<Pose> path;          ///< start ... goal, cells and radians (θ = 0 for a disc); empty unless solved
  double cost = 0.0;               ///< path_cost of the path's positions
  double first_solution_s = -1.0;  ///< when the first solution was reported (-1: none)
  double seconds = 0.0;
  double time_budget_s = 0.0;  ///< what the planner was given
  int iteration_budget = 0;    ///< PlanRequest::iterations
  Planner planner = Planner::BitStar;
  bool solved() const { return status == PlanStatus::Solved; }
  /// Why not solved (or "solved"), with the budget where it ran out.
  std::string message() const;
};

/// A box robot starts at the first heading in {0, π/8, ..., 7π/8} that fits.
/// Throws intent::Error for a grid planner, a time outside (0, kMaxPlanSeconds], or a
/// start/goal outside the plane. A start or goal where the robot cannot fit,
/// or no solution in the time, is a result with that status and no path.
PlanResult plan_path(const CostField& field, const CollisionWorld& world, const PlanRequest& request);

}  // namespace intent::planning
