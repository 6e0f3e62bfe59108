#include "intent/planning/world_plan.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/rng.hpp"
#include "intent/irl/experts.hpp"
#include "intent/planning/fine_grid.hpp"
#include "intent/worlds/nav2d.hpp"

namespace intent::planning {
namespace {

// A rollout of the grid policy from the start's cell, as a path through cell
// centres (from the start itself), stopping once it reaches the goal's cell.
PlanResult grid_rollout(const worlds::GridScene& scene, const Eigen::VectorXd& reward, const CollisionWorld& world,
                        const CostField& field, const WorldPlan& plan, const WorldPlanOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  result.planner = options.planner;
  const worlds::TabularMdp mdp = worlds::grid_mdp(scene);
  Rng rng(options.seed);
  const irl::ExpertKind kind =
      options.planner == Planner::GridOptimal ? irl::ExpertKind::Optimal : irl::ExpertKind::Soft;
  const worlds::Demonstrations rollout =
      irl::sample_demonstrations(mdp, reward, kind, 1, {cell_at(plan.start, scene.size)}, rng);
  const int goal_cell = cell_at(plan.goal, scene.size);
  result.path.push_back({plan.start.x(), plan.start.y(), 0.0});
  for (int s : rollout.trajectories.front().states) {
    const Eigen::Vector2d p = s == goal_cell ? plan.goal : cell_centre(s, scene.size);
    if (std::hypot(p.x() - result.path.back().x, p.y() - result.path.back().y) > 1e-12)
      result.path.push_back({p.x(), p.y(), 0.0});
    if (s == goal_cell) break;
  }
  result.seconds = result.first_solution_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.cost = path_cost(field, positions(result.path));
  const Pose& end = result.path.back();
  if (std::hypot(end.x - plan.goal.x(), end.y - plan.goal.y()) > options.goal_tolerance)
    result.status = PlanStatus::HorizonTooShort;
  else if (!path_valid(world, result.path))
    result.status = PlanStatus::CrossesSolid;
  else
    result.status = PlanStatus::Solved;
  if (!result.solved()) result.path.clear();
  return result;
}

}  // namespace

int cell_at(const Eigen::Vector2d& p, int size) {
  const int col = std::clamp(static_cast<int>(std::floor(p.x())), 0, size - 1);
  const int row = std::clamp(static_cast<int>(std::floor(p.y())), 0, size - 1);
  return row * size + col;
}

Eigen::Vector2d cell_centre(int cell, int size) { return {cell % size + 0.5, cell / size + 0.5}; }

CostField world_cost_field(const Eigen::VectorXd& reward, int size) { return ranked_cost_field(reward, size, size); }

Eigen::Vector2d reward_goal(const Eigen::VectorXd& reward, int size) {
  Eigen::Index best = 0;
  reward.maxCoeff(&best);
  return cell_centre(static_cast<int>(best), size);
}

Eigen::Vector2d default_start(const worlds::GridScene& scene, const CollisionWorld& world,
                              const Eigen::Vector2d& goal) {
  double farthest = -1;
  Eigen::Vector2d start;
  // With a task, only the cells from which the goal can be reached at all
  // (all of them when none can: the planner then says so).
  std::vector<int> candidates = scene.task ? worlds::start_cells_reaching_goal(scene) : std::vector<int>{};
  if (candidates.empty()) candidates = worlds::start_cells(scene);
  for (int c : candidates) {
    const Eigen::Vector2d p = cell_centre(c, scene.size);
    const double d = (p - goal).norm();
    if (d > farthest && world.valid({p.x(), p.y(), 0.0})) farthest = d, start = p;
  }
  if (farthest < 0) throw Error("", "start", "the robot fits at no start cell of the world; give a start");
  return start;
}

void WorldPlanOptions::validate() const {
  PlanRequest request;  // the planner's share of the options, checked as plan_path checks them
  request.planner = planner, request.time_s = time_s, request.iterations = planner_iterations;
  request.goal_tolerance = goal_tolerance;
  if (start) request.start = *start;
  if (goal) request.goal = *goal;
  request.validate();
  refine_options.validate();
  robot.validate();
}

WorldPlan plan_in_world(const worlds::GridScene& scene, const Eigen::VectorXd& reward,
                        const WorldPlanOptions& options) {
  options.validate();
  if (reward.size() != scene.cells())
    throw Error("", "reward",
                "expected " + std::to_string(scene.cells()) + " cell values for the " + std::to_string(scene.size) +
                    "x" + std::to_string(scene.size) + " world, got " + std::to_string(reward.size()));
  const CostField field = world_cost_field(reward, scene.size);
  const CollisionWorld world(scene, options.robot);
  WorldPlan plan;
  plan.goal = options.goal ? *options.goal : reward_goal(reward, scene.size);
  plan.start = options.start ? *options.start : default_start(scene, world, plan.goal);
  for (const Eigen::Vector2d* p : {&plan.start, &plan.goal})
    if (!(p->x() >= 0 && p->x() <= scene.size && p->y() >= 0 && p->y() <= scene.size))
      throw Error("", p == &plan.start ? "start" : "goal",
                  "outside the " + std::to_string(scene.size) + "x" + std::to_string(scene.size) + " plane");
  if (!is_ompl(options.planner)) {
    plan.plan = grid_rollout(scene, reward, world, field, plan, options);
    return plan;
  }
  PlanRequest request;
  request.start = plan.start, request.goal = plan.goal, request.goal_tolerance = options.goal_tolerance;
  request.planner = options.planner, request.time_s = options.time_s, request.seed = options.seed;
  request.iterations = options.planner_iterations;
  plan.plan = plan_path(field, world, request);
  if (plan.plan.solved() && options.refine)
    plan.refined = refine_path(field, world, plan.plan.path, options.refine_options);
  return plan;
}

std::vector<int> cells_visited(const std::vector<Pose>& path, int size) {
  std::vector<int> cells;
  auto visit = [&](double x, double y) {
    const int c = cell_at({x, y}, size);
    if (cells.empty() || cells.back() != c) cells.push_back(c);
  };
  if (!path.empty()) visit(path.front().x, path.front().y);
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Pose& a = path[k - 1];
    const Pose& b = path[k];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / 0.05)));
    for (int j = 1; j <= n; ++j) visit(a.x + (b.x - a.x) * j / n, a.y + (b.y - a.y) * j / n);
  }
  std::vector<int> unique;
  for (int c : cells)
    if (std::find(unique.begin(), unique.end(), c) == unique.end()) unique.push_back(c);
  return unique;
}

}  // namespace intent::planning
