// OMPL planning over the cost field: every planner finds a collision-free
// path around a block at a cost near the fine-grid optimum, and reports an
// unreachable goal or a start inside an obstacle as a failed result.

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/planning/fine_grid.hpp"
#include "intent/planning/ompl_planner.hpp"
#include "intent/planning/refine.hpp"
#include "tests/support/planner_iterations.hpp"
#include "tests/support/time_scale.hpp"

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
  for (const Planner planner : ompl_planners()) {
    const std::string name = to_string(planner);
    PlanRequest request;
    request.start = start, request.goal = goal, request.planner = planner,
    request.time_s = testing::kPlannerCeilingSeconds, request.iterations = testing::planner_iterations(planner),
    request.goal_tolerance = 0.1;
    const PlanResult r = plan_path(field, world, request);
    EXPECT_TRUE(r.solved()) << name << ": " << r.message();
    if (!r.solved()) continue;
    const std::vector<Eigen::Vector2d> points = positions(r.path);
    EXPECT_NEAR((points.front() - start).norm(), 0.0, 1e-9) << name;
    EXPECT_LE((points.back() - goal).norm(), 0.1 + 1e-9) << name;
    EXPECT_TRUE(path_valid(world, r.path, 0.05)) << name;  // dense FCL check at 1/20 cell
    EXPECT_NEAR(r.cost, path_cost(field, points), 1e-9) << name;
    EXPECT_LT(r.cost, 1.5 * optimum.cost) << name << " cost " << r.cost << " vs optimum " << optimum.cost;
    EXPECT_GE(r.first_solution_s, 0.0) << name;
  }
}

TEST(OmplPlanner, ABoxRobotTurnsToPassAGap) {
  // A wall across the plane with a 0.7-cell gap: a 1.2 × 0.3 box passes it only
  // turned lengthwise, so the path must rotate (SE(2) planning).
  worlds::GridScene scene;
  scene.size = 8;
  for (double y : {1.825, 6.175}) {
    worlds::Solid wall;
    wall.x = 4, wall.y = y, wall.width = 0.4, wall.height = 3.65;
    scene.solids.push_back(wall);
  }
  const CostField field(Eigen::VectorXd::Zero(64), 8, 8);
  const CollisionWorld world(scene, Footprint::parse("box:1.2x0.3"));
  ASSERT_FALSE(world.valid({4, 4, M_PI / 2}));  // the gap is narrower than the box is long...
  ASSERT_TRUE(world.valid({4, 4, 0}));          // ...but wider than it is thick
  PlanRequest request;
  request.start = {1.5, 4}, request.goal = {6.5, 4}, request.time_s = testing::kPlannerCeilingSeconds,
  request.iterations = 20000, request.planner = Planner::BitStar;
  PlanResult r = plan_path(field, world, request);
  ASSERT_TRUE(r.solved()) << r.message();
  EXPECT_TRUE(path_valid(world, r.path, 0.05));
  // Starting across the gap's axis the box has to turn on the way.
  request.start = {1.5, 2.0}, request.goal = {6.5, 6.0};
  r = plan_path(field, world, request);
  ASSERT_TRUE(r.solved()) << r.message();
  EXPECT_TRUE(path_valid(world, r.path, 0.05));
  const CollisionWorld disc_world(scene,
                                  Footprint::parse("disc:0.6"));  // a disc as wide as the box is long cannot pass
  EXPECT_FALSE(plan_path(field, disc_world, request).solved());
}

TEST(OmplPlanner, UnreachableGoalsAndBlockedStartsAreResultsNotErrors) {
  const CostField field(Eigen::VectorXd::Zero(64), 8, 8);
  const CollisionWorld world(blocks(true), Footprint::parse("disc:0.2"));
  PlanRequest request;
  request.start = {1.5, 4}, request.goal = {6.5, 4}, request.time_s = testing::kPlannerCeilingSeconds,
  request.iterations = 500, request.planner = Planner::RrtStar;
  const PlanResult none = plan_path(field, world, request);
  EXPECT_EQ(none.status, PlanStatus::Timeout);
  EXPECT_TRUE(none.path.empty());
  request.start = {4, 4};
  EXPECT_EQ(plan_path(field, world, request).status, PlanStatus::StartBlocked);
  request.start = {1.5, 4}, request.goal = {4, 4};
  EXPECT_EQ(plan_path(field, world, request).status, PlanStatus::GoalBlocked);
  request.goal = {6.5, 4};
  request.planner = Planner::GridSoft;  // not an OMPL planner
  EXPECT_THROW(plan_path(field, world, request), Error);
  EXPECT_THROW(parse_planner("astar"), Error);
  for (Planner p : all_planners()) EXPECT_EQ(parse_planner(to_string(p)), p);
  request.planner = Planner::RrtStar;
  request.start = {-1, 4};
  EXPECT_THROW(plan_path(field, world, request), Error);
}

}  // namespace
}  // namespace intent::planning
