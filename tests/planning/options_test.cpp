// Every options struct of planning/ validates itself (validate() names the first bad field), per class
// of field: a range, finiteness, an enum; and the library's entries call it.

#include <limits>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/planning/goal_search.hpp"
#include "intent/planning/ompl_planner.hpp"
#include "intent/planning/refine.hpp"
#include "intent/planning/world_plan.hpp"
#include "intent/worlds/grid_world.hpp"
#include "tests/support/option_fields.hpp"

namespace intent::planning {
namespace {

using testing::expect_field_refused;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(RefineOptions, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      RefineOptions{}, [](RefineOptions& o) { o.spacing = 0; }, "spacing");
  expect_field_refused(
      RefineOptions{}, [](RefineOptions& o) { o.trust_radius = kInf; }, "trust_radius");
  expect_field_refused(
      RefineOptions{}, [](RefineOptions& o) { o.margin = kNan; }, "margin");
  expect_field_refused(
      RefineOptions{}, [](RefineOptions& o) { o.max_waypoints = 2; }, "max_waypoints");
  expect_field_refused(
      RefineOptions{}, [](RefineOptions& o) { o.max_segment = 0.5; }, "max_segment");
  expect_field_refused(
      RefineOptions{}, [](RefineOptions& o) { o.max_iterations = 0; }, "max_iterations");
  expect_field_refused(
      RefineOptions{}, [](RefineOptions& o) { o.smoothness = -1; }, "smoothness");
  expect_field_refused(
      RefineOptions{}, [](RefineOptions& o) { o.check_step = kNan; }, "check_step");
}

TEST(PlanRequest, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      PlanRequest{}, [](PlanRequest& o) { o.time_s = kMaxPlanSeconds * 2; }, "time_s");
  expect_field_refused(
      PlanRequest{}, [](PlanRequest& o) { o.time_s = kNan; }, "time_s");
  expect_field_refused(
      PlanRequest{}, [](PlanRequest& o) { o.iterations = -1; }, "iterations");
  expect_field_refused(
      PlanRequest{}, [](PlanRequest& o) { o.goal_tolerance = 0; }, "goal_tolerance");
  expect_field_refused(
      PlanRequest{}, [](PlanRequest& o) { o.start.x() = kNan; }, "start");
  expect_field_refused(
      PlanRequest{}, [](PlanRequest& o) { o.planner = static_cast<Planner>(99); }, "planner");
}

TEST(WorldPlanOptions, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      WorldPlanOptions{}, [](WorldPlanOptions& o) { o.time_s = 0; }, "time_s");
  expect_field_refused(
      WorldPlanOptions{}, [](WorldPlanOptions& o) { o.planner_iterations = -1; }, "iterations");
  expect_field_refused(
      WorldPlanOptions{}, [](WorldPlanOptions& o) { o.goal_tolerance = kInf; }, "goal_tolerance");
  expect_field_refused(
      WorldPlanOptions{}, [](WorldPlanOptions& o) { o.goal = Eigen::Vector2d(kNan, 1); }, "goal");
  expect_field_refused(
      WorldPlanOptions{}, [](WorldPlanOptions& o) { o.refine_options.spacing = -1; }, "spacing");
  expect_field_refused(
      WorldPlanOptions{}, [](WorldPlanOptions& o) { o.robot.radius = 0; }, "robot");
  expect_field_refused(
      WorldPlanOptions{}, [](WorldPlanOptions& o) { o.robot.shape = static_cast<Footprint::Shape>(5); }, "robot");
  expect_field_refused(
      WorldPlanOptions{}, [](WorldPlanOptions& o) { o.planner = static_cast<Planner>(99); }, "planner");
}

TEST(WorldPlanOptions, PlanInWorldRefusesThemAtItsEntry) {
  worlds::GridWorldConfig config;
  config.size = 6;
  const worlds::GridScene world = worlds::generate_grid_world(config);
  WorldPlanOptions o;
  o.refine_options.max_iterations = 0;
  testing::expect_refused_naming([&] { plan_in_world(world, worlds::true_reward(world), o); }, "max_iterations",
                                 "planned with refinement of 0 iterations");
}

TEST(GoalSearchOptions, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      GoalSearchOptions{}, [](GoalSearchOptions& o) { o.population = 1; }, "population");
  expect_field_refused(
      GoalSearchOptions{}, [](GoalSearchOptions& o) { o.elites = o.population + 1; }, "elites");
  expect_field_refused(
      GoalSearchOptions{}, [](GoalSearchOptions& o) { o.iterations = 0; }, "iterations");
  expect_field_refused(
      GoalSearchOptions{}, [](GoalSearchOptions& o) { o.perturbations = 0; }, "perturbations");
  expect_field_refused(
      GoalSearchOptions{}, [](GoalSearchOptions& o) { o.refine_side = 0; }, "refine_side");
  expect_field_refused(
      GoalSearchOptions{}, [](GoalSearchOptions& o) { o.jitter_px = kNan; }, "jitter_px");
  expect_field_refused(
      GoalSearchOptions{}, [](GoalSearchOptions& o) { o.refine_step_px = kInf; }, "refine_step_px");
  expect_field_refused(
      GoalSearchOptions{}, [](GoalSearchOptions& o) { o.time_s = -1; }, "time_s");
  expect_field_refused(
      GoalSearchOptions{}, [](GoalSearchOptions& o) { o.planner = static_cast<Planner>(99); }, "planner");
}

}  // namespace
}  // namespace intent::planning
