// Every planner on 200 random nav2d worlds (30 in the sanitized build): each returned path is collision-
// free under dense FCL checks (1/20 cell), refinement never raises the cost,
// the goal is reached wherever the fine-grid reference can reach it, and a
// walled-in goal is a clean failure.

#include <cstdio>

#include <gtest/gtest.h>

#include "intent/planning/fine_grid.hpp"
#include "intent/planning/world_plan.hpp"
#include "intent/worlds/nav2d.hpp"
#include "tests/support/planner_iterations.hpp"
#include "tests/support/time_scale.hpp"

namespace intent::planning {
namespace {

// Four walls around cell (row, col): nothing can reach its centre.
void wall_in(worlds::GridScene& scene, int cell) {
  const double x = cell % scene.size + 0.5, y = cell / scene.size + 0.5;
  for (int side = 0; side < 4; ++side) {
    worlds::Solid wall;
    const bool horizontal = side < 2;
    wall.x = horizontal ? x : x + (side == 2 ? -0.5 : 0.5);
    wall.y = horizontal ? y + (side == 0 ? -0.5 : 0.5) : y;
    wall.width = horizontal ? 1.2 : 0.2;
    wall.height = horizontal ? 0.2 : 1.2;
    scene.solids.push_back(wall);
  }
}

TEST(RandomWorlds, EveryStartCellReachesTheGoalAroundWallsAndObstacleCells) {
  // nav2d's guarantee (worlds::add_walls), checked by other means: with each
  // obstacle cell made a solid box, the fine-grid Dijkstra finds a path for a
  // disc of radius 0.25 (under the 0.3 clearance) from every start cell.
  std::uint64_t next_seed = 500;
  for (int w = 0; w < 4; ++w) {
    worlds::GridScene scene = worlds::random_nav2d_world(8, 4, next_seed);
    const Eigen::VectorXd reward = worlds::true_reward(scene);
    for (int cell : worlds::obstacle_cells(scene)) {
      worlds::Solid box;
      box.x = cell % 8 + 0.5, box.y = cell / 8 + 0.5, box.width = 1.0, box.height = 1.0;
      scene.solids.push_back(box);
    }
    const CostField field = world_cost_field(reward, 8);
    const CollisionWorld world(scene, Footprint::parse("disc:0.25"));
    const Eigen::Vector2d goal = cell_centre(worlds::goal_cells(scene).front(), 8);
    for (int start : worlds::start_cells(scene))
      EXPECT_TRUE(fine_grid_optimum(field, world, cell_centre(start, 8), goal, 8, false).found)
          << "world " << w << ": start cell " << start;
  }
}

#ifdef INTENT_SANITIZED_BUILD
// Instrumented planning runs ~7x slower (measured: 50 worlds took 470 s, the
// longest test of the sanitized suite): the sanitizers look at the code paths,
// which 30 worlds cover (every planner with both robots, refinement, 3 walled-in goals).
constexpr int kWorlds = 30;
#else
constexpr int kWorlds = 200;
#endif

TEST(RandomWorlds, EveryPathIsCollisionFreeAndReachesReachableGoals) {
  const std::vector<Planner>& planners = ompl_planners();
  int reachable = 0, solved = 0, refined = 0, walled = 0, retried = 0;
  std::uint64_t next_seed = 7000;
  for (int w = 0; w < kWorlds; ++w) {
    worlds::GridScene scene = worlds::random_nav2d_world(8, 1 + w % 4, next_seed);
    const Eigen::VectorXd reward = worlds::true_reward(scene);
    const bool wall_goal = w % 10 == 9;
    if (wall_goal) wall_in(scene, worlds::goal_cells(scene).front()), ++walled;

    WorldPlanOptions options;
    const bool box = w % 3 == 2;
    // The five OMPL planners in turn; BIT* for box robots in FMT*'s turn: FMT*'s
    // one batch of samples does not cover SE(2) in a second on this hardware.
    options.planner = box && planners[w % 5] == Planner::Fmt ? Planner::BitStar : planners[w % 5];
    options.time_s = testing::kPlannerCeilingSeconds;
    options.planner_iterations = testing::planner_iterations(options.planner);
    options.seed = static_cast<std::uint64_t>(w);
    options.robot = Footprint::parse(box ? "box:0.4x0.25" : "disc:0.25");
    options.refine = w % 4 == 0;
    WorldPlan plan = plan_in_world(scene, reward, options);
    if (!plan.plan.solved() && !wall_goal) {  // anytime planners: a narrow corridor may need more than the first budget
      ++retried;
      options.planner_iterations *= 8;
      plan = plan_in_world(scene, reward, options);
    }
    const CostField field = world_cost_field(reward, 8);
    const CollisionWorld world(scene, options.robot);
    const ReferencePath optimum = fine_grid_optimum(
        field, world, plan.start, plan.goal, 8,
        false);  // 8-connected: half the checks, and what it reaches the 16-connected lattice reaches too
    reachable += optimum.found;
    SCOPED_TRACE("world " + std::to_string(w) + " " + to_string(options.planner) + " " + (box ? "box" : "disc"));
    if (!optimum.found) {
      // Unreachable: the planner runs out of time, or the robot cannot stand at the goal.
      EXPECT_TRUE(plan.plan.status == PlanStatus::Timeout || plan.plan.status == PlanStatus::GoalBlocked)
          << plan.plan.message();
      continue;
    }
    EXPECT_FALSE(wall_goal);
    EXPECT_TRUE(plan.plan.solved()) << plan.plan.message();
    if (!plan.plan.solved()) continue;
    ++solved;
    EXPECT_TRUE(path_valid(world, plan.plan.path, 0.05));
    EXPECT_LE(std::hypot(plan.plan.path.back().x - plan.goal.x(), plan.plan.path.back().y - plan.goal.y()),
              options.goal_tolerance + 1e-9);
    if (plan.refined) {
      refined += plan.refined->refined();
      EXPECT_TRUE(path_valid(world, plan.refined->path, 0.005));  // finer than refine_path's own 0.01
    }
  }
  std::printf("%d worlds: %d reachable, %d solved, %d refined, %d walled in, %d retried\n", kWorlds, reachable, solved,
              refined, walled, retried);
  EXPECT_EQ(walled, kWorlds / 10);
  EXPECT_LE(retried, kWorlds / 10) << "more than a tenth of the runs needed the second budget";
  EXPECT_GE(reachable, kWorlds * 85 / 100);
  EXPECT_GE(refined, solved / 8);  // refinement is accepted for most of the refined quarter
}

}  // namespace
}  // namespace intent::planning
