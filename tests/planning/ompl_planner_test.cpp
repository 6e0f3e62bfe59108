// OMPL planning over the cost field: every planner finds a collision-free
// path around a block at a cost near the fine-grid optimum, and reports an
// unreachable goal or a start inside an obstacle as a failed result.

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "planning/fine_grid.hpp"
#include "planning/ompl_planner.hpp"

namespace intent::planning {
namespace {

worlds::GridScene blocks(bool split) {
  worlds::GridScene scene;
  scene.size = 8;
  worlds::Solid wall;
  wall.shape = worlds::Solid::Shape::Box;
  wall.x = 4, wall.y = split ? 4 : 3.5, wall.width = 0.6, wall.height = split ? 8 : 5;
  scene.solids.push_back(wall);
  return scene;
}

TEST(OmplPlanner, EveryPlannerFindsACollisionFreePathNearTheOptimum) {
  Eigen::VectorXd reward = Eigen::VectorXd::Constant(64, -0.1);
  reward[6 * 8 + 7] = 1.0;  // the goal cell (row 6, col 7)
  const CostField field(reward, 8, 8);
  const CollisionWorld world(blocks(false), Footprint::parse("disc:0.2"));
  const Eigen::Vector2d start(1.5, 1.5), goal(7.5, 6.5);
  const ReferencePath optimum = fine_grid_optimum(field, world, start, goal);
  ASSERT_TRUE(optimum.found);
  for (const std::string& name : planner_names()) {
    PlanRequest request;
    request.start = start, request.goal = goal, request.planner = name, request.time_s = name == "fmt" ? 3.0 : 0.5, request.goal_tolerance = 0.1;
    const PlanResult r = plan_path(field, world, request);
    EXPECT_TRUE(r.solved) << name << ": " << r.message;
    if (!r.solved) continue;
    EXPECT_NEAR((r.path.front() - start).norm(), 0.0, 1e-9) << name;
    EXPECT_LE((r.path.back() - goal).norm(), 0.1 + 1e-9) << name;
    for (std::size_t k = 1; k < r.path.size(); ++k)  // dense FCL check at 1/20 cell
      EXPECT_TRUE(world.motion_valid({r.path[k - 1].x(), r.path[k - 1].y(), 0}, {r.path[k].x(), r.path[k].y(), 0}, 0.05)) << name;
    EXPECT_NEAR(r.cost, path_cost(field, r.path), 1e-9) << name;
    EXPECT_LT(r.cost, 1.5 * optimum.cost) << name << " cost " << r.cost << " vs optimum " << optimum.cost;
    EXPECT_GE(r.first_solution_s, 0.0) << name;
  }
}

TEST(OmplPlanner, UnreachableGoalsAndBlockedStartsAreResultsNotErrors) {
  const CostField field(Eigen::VectorXd::Zero(64), 8, 8);
  const CollisionWorld world(blocks(true), Footprint::parse("disc:0.2"));
  PlanRequest request;
  request.start = {1.5, 4}, request.goal = {6.5, 4}, request.time_s = 0.2, request.planner = "rrtstar";
  const PlanResult none = plan_path(field, world, request);
  EXPECT_FALSE(none.solved);
  EXPECT_TRUE(none.path.empty());
  EXPECT_FALSE(none.message.empty());
  request.start = {4, 4};
  EXPECT_NE(plan_path(field, world, request).message.find("start"), std::string::npos);
  request.planner = "astar";
  EXPECT_THROW(plan_path(field, world, request), Error);
  request.planner = "rrtstar";
  request.start = {-1, 4};
  EXPECT_THROW(plan_path(field, world, request), Error);
}

}  // namespace
}  // namespace intent::planning
