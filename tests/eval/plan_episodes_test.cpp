// The planning evaluations' episodes: a plan is judged against the scene's true
// task (goal reached, obstacle cells avoided), and a goal-plan episode starts
// only from a scene where its concept does not hold.

#include <cmath>

#include <opencv2/core.hpp>

#include <gtest/gtest.h>

#include "intent/eval/plan_episodes.hpp"
#include "intent/planning/collision.hpp"
#include "intent/planning/refine.hpp"
#include "tests/support/planner_iterations.hpp"
#include "tests/support/time_scale.hpp"

namespace intent::eval {

using planning::cell_at;
using planning::CollisionWorld;
using planning::default_start;
using planning::Footprint;
using planning::GoalSearchOptions;
using planning::GoalSearchResult;
using planning::kTablePxPerUnit;
using planning::path_valid;
using planning::Planner;
using planning::PlanStatus;
using planning::Pose;
using planning::SceneScorer;
using planning::WorldPlanOptions;

namespace {

// A 5 × 5 grid, one terrain: the goal (type 0) at row 2, column 4; obstacles
// (types 1 and 2) down column 2, on rows 1–3 or, with `wall`, on every row.
worlds::GridScene corridor(bool wall) {
  worlds::GridScene s;
  s.size = 5;
  s.terrain_names = {"grass"};
  s.n_object_types = 3;
  s.terrain.assign(25, 0);
  s.object.assign(25, -1);
  s.object[2 * 5 + 4] = 0;
  for (int row = wall ? 0 : 1; row <= (wall ? 4 : 3); ++row) s.object[row * 5 + 2] = 1 + row % 2;
  worlds::GridTask task;
  task.terrain_reward = {0.0};
  s.task = task;
  worlds::validate_scene(s, "corridor");
  return s;
}

WorldPlanOptions from_the_left() {
  WorldPlanOptions o;
  o.planner = Planner::GridOptimal;  // deterministic: no time budget
  o.start = Eigen::Vector2d(0.5, 2.5);
  return o;
}

TEST(DefaultStart, SkipsACellThatReachesTheGoalOnlyDiagonallyBetweenObstacleCorners) {
  // (0, 0) is the open cell farthest from the goal at (2, 4); obstacles at
  // (0, 1) and (1, 0) leave it only through the diagonal, which a disc cannot pass.
  worlds::GridScene s = corridor(false);
  s.object[1] = 1, s.object[5] = 2;
  const CollisionWorld world(s, Footprint{});
  const Eigen::Vector2d start = default_start(s, world, Eigen::Vector2d(4.5, 2.5));
  EXPECT_EQ(cell_at(start, 5), 4 * 5 + 0);  // (4, 0): as far, and open
  const PlanEpisode episode = plan_episode(s, worlds::true_reward(s), [] {
    WorldPlanOptions o;
    o.planner = Planner::GridOptimal;
    return o;
  }());
  EXPECT_TRUE(episode.success()) << describe(episode.failure);
}

TEST(PlanEpisode, JudgesThePathAgainstTheTrueTask) {
  // The true reward: around the obstacles, to the goal.
  const worlds::GridScene open = corridor(false);
  const PlanEpisode good = plan_episode(open, worlds::true_reward(open), from_the_left());
  EXPECT_TRUE(good.success()) << describe(good.failure);
  // A reward whose best cell is not the goal: the path ends elsewhere.
  Eigen::VectorXd elsewhere = worlds::true_reward(open);
  elsewhere[0] = 10.0;
  EXPECT_EQ(plan_episode(open, elsewhere, from_the_left()).failure, PlanFailure::WrongGoal);
  // A wall of obstacle objects: every path to the goal crosses an obstacle cell.
  const worlds::GridScene closed = corridor(true);
  const PlanEpisode crossed = plan_episode(closed, worlds::true_reward(closed), from_the_left());
  EXPECT_TRUE(crossed.plan.plan.solved());
  EXPECT_EQ(crossed.failure, PlanFailure::ObstacleCell);
  // A solid across the grid policy's way: no path (the rollout would cross it).
  worlds::GridScene blocked = open;
  worlds::Solid box;
  box.x = 3.5, box.y = 2.5, box.width = 1.0, box.height = 5.0;
  blocked.solids.push_back(box);
  const PlanEpisode none = plan_episode(blocked, worlds::true_reward(blocked), from_the_left());
  EXPECT_EQ(none.failure, PlanFailure::NoPath);
  EXPECT_EQ(none.plan.plan.status, PlanStatus::CrossesSolid);
}

TEST(RouteExists, ATaskWalledOffOrReachableOnlyThroughObstaclesIsInfeasibleNotAPlannerFailure) {
  const Eigen::Vector2d left(0.5, 2.5);
  // Open: the true reward succeeds, and the task is feasible.
  const worlds::GridScene open = corridor(false);
  EXPECT_TRUE(route_exists(open, left));
  // Obstacle objects down the whole column: the true reward's plan crosses one, and no route avoids them.
  const worlds::GridScene closed = corridor(true);
  EXPECT_FALSE(route_exists(closed, left));
  EXPECT_FALSE(plan_episode(closed, worlds::true_reward(closed), from_the_left()).success());
  // A wall across the grid: walled off.
  worlds::GridScene walled = open;
  worlds::Solid box;
  box.x = 3.5, box.y = 2.5, box.width = 0.2, box.height = 5.0;
  walled.solids.push_back(box);
  EXPECT_FALSE(route_exists(walled, left));
  EXPECT_FALSE(plan_episode(walled, worlds::true_reward(walled), from_the_left()).success());
  // From the goal's side of that wall the task is feasible again, and that is where the default start
  // goes: it starts only where the goal can be reached at all.
  EXPECT_TRUE(route_exists(walled, Eigen::Vector2d(4.5, 0.5)));
  WorldPlanOptions defaults;
  defaults.planner = Planner::GridOptimal;
  const Eigen::Vector2d start = episode_start(walled, defaults);
  EXPECT_GT(start.x(), 3.5);
  EXPECT_TRUE(route_exists(walled, start));
  EXPECT_TRUE(plan_episode(walled, worlds::true_reward(walled), defaults).success());
}

TEST(GoalPlanStart, IsAScenewhereTheConceptDoesNotHoldWithObjectsApartAndOnTheTable) {
  for (worlds::ConceptFamily family :
       {worlds::ConceptFamily::Zone, worlds::ConceptFamily::Near, worlds::ConceptFamily::Offset})
    for (int k = 0; k < 10; ++k) {
      Rng rng = Rng(3).split(static_cast<int>(family)).split(k);
      const worlds::Concept concept = worlds::sample_concept(family, worlds::ConceptSplit::Test, rng);
      const std::optional<worlds::TabletopScene> start = goal_plan_start(concept, worlds::ConceptSplit::Test, rng);
      ASSERT_TRUE(start) << concept.spec();
      EXPECT_FALSE(worlds::concept_holds(concept, *start)) << concept.spec();
      for (std::size_t i = 0; i < start->objects.size(); ++i) {
        const worlds::TableObject& o = start->objects[i];
        EXPECT_GE(std::min({o.x, o.y, worlds::kTabletopPx - o.x, worlds::kTabletopPx - o.y}),
                  worlds::kPlacementMargin - 1e-9);
        for (std::size_t j = i + 1; j < start->objects.size(); ++j)
        EXPECT_GE(std::hypot(o.x - start->objects[j].x, o.y - start->objects[j].y), worlds::kObjectSeparation - 1e-9)
            << concept.spec();
      }
    }
}

// The centroid of the pixels of one pure colour (red: channel 2 of BGR, green: 1).
Eigen::Vector2d centroid(const cv::Mat& m, int channel) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double n = 0;
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) {
      const cv::Vec3b& bgr = m.at<cv::Vec3b>(y, x);
      bool pure = bgr[channel] > 150;
      for (int c = 0; c < 3; ++c) pure = pure && (c == channel || bgr[c] < 90);
      if (pure) sum += Eigen::Vector2d(x + 0.5, y + 0.5), n += 1;
    }
  return n > 0 ? Eigen::Vector2d(sum / n) : Eigen::Vector2d(-100, -100);
}

// Log-odds of success from the pixels alone, a smooth bump as a classifier's
// would be: p = σ(3 − distance) is high where the red object's centroid is
// within ~3 px of the green object's centroid + `offset` (or of `offset`
// itself, with `absolute`).
SceneScorer red_at(Eigen::Vector2d offset, bool absolute = false) {
  return [offset, absolute](const std::vector<cv::Mat>& images) {
    std::vector<double> p;
    for (const cv::Mat& m : images) {
      const Eigen::Vector2d target = absolute ? offset : Eigen::Vector2d(centroid(m, 1) + offset);
      p.push_back(3.0 - (centroid(m, 2) - target).norm());
    }
    return p;
  };
}

TEST(SearchGoal, PutsTheObjectWhereThePixelScorerSaysSuccessAndCarriesItThereWithoutCollision) {
  worlds::TabletopScene scene;
  scene.objects = {{0, 14, 50}, {9, 34, 30}, {18, 46, 46}};  // red circle (movable), green ring, blue square
  const Eigen::Vector2d target(44, 18);
  GoalSearchOptions options;
  options.seed = 3;
  options.time_s = testing::kPlannerCeilingSeconds;
  options.planner_iterations = testing::planner_iterations(options.planner);
  const GoalSearchResult found = search_goal(scene, 0, red_at(target, true), options);
  const Eigen::Vector2d goal(found.goal_scene.objects[0].x, found.goal_scene.objects[0].y);
  EXPECT_LT((goal - target).norm(), 1.5) << goal.transpose();
  EXPECT_GT(found.score, 0.85);     // the scorer's best is 0.95, at the target itself
  EXPECT_GT(found.objective, 0.5);  // the perturbed renderings agree
  EXPECT_GT(found.candidates_scored, options.population * options.iterations);  // perturbations were scored too
  ASSERT_TRUE(found.solved()) << found.plan.plan.message();
  Footprint object;
  object.shape = Footprint::Shape::Disc;
  object.radius = worlds::kObjectRadius / kTablePxPerUnit;
  EXPECT_TRUE(path_valid(CollisionWorld(found.plane, object), found.plan.path()));
}

TEST(GoalPlanEpisode, IsJudgedWhereThePathEndsWithSlackForNearMisses) {
  const worlds::Concept concept = worlds::parse_concept("offset(0,9,17,0,4)");  // red circle right of green ring
  // A seed whose start scene holds no other object of pure red or green, so that the scorer sees A and B alone,
  // and leaves room on the table 24 px right of B.
  std::uint64_t seed = 0;
  bool alone = false;
  for (; seed < 200 && !alone; ++seed) {
    Rng rng(seed);
    const auto start = goal_plan_start(concept, worlds::ConceptSplit::Test, rng);
    ASSERT_TRUE(start);
    alone = start->find(9)->x <= 30;
    for (const worlds::TableObject& o : start->objects)
      alone =
          alone && (o.type == 0 || o.type == 9 || (worlds::colour_of(o.type) != 0 && worlds::colour_of(o.type) != 1));
  }
  ASSERT_TRUE(alone) << "no seed below 200 gives a start scene the pixel scorer can read";
  --seed;
  // An iteration budget, not a time budget: the outcome must not depend on the machine's load.
  GoalSearchOptions options;
  options.time_s = testing::kPlannerCeilingSeconds;
  options.planner_iterations = testing::planner_iterations(options.planner);
  Rng exact_rng(seed);
  const GoalPlanEpisode exact =
      goal_plan_episode(concept, worlds::ConceptSplit::Test, red_at({17, 0}), options, exact_rng);
  ASSERT_TRUE(exact.start && exact.found.solved());
  EXPECT_TRUE(exact.collision_free);
  EXPECT_EQ(exact.placement_error, 0.0);
  EXPECT_TRUE(exact.success());
  // The end scene is where the path ends, within the planner's goal tolerance of the search's goal.
  const Pose& end = exact.found.plan.path().back();
  EXPECT_DOUBLE_EQ(exact.end_scene.objects[exact.movable].x, end.x * kTablePxPerUnit);
  // A scorer that wants A 7 px beyond the target: 3 px outside the tolerance, a success only with slack.
  Rng beyond_rng(seed);
  const GoalPlanEpisode beyond =
      goal_plan_episode(concept, worlds::ConceptSplit::Test, red_at({24, 0}), options, beyond_rng);
  ASSERT_TRUE(beyond.start && beyond.found.solved());
  EXPECT_GT(beyond.placement_error, 1.5);
  EXPECT_LT(beyond.placement_error, 4.0);
  EXPECT_FALSE(beyond.success());
  EXPECT_FALSE(beyond.success(1.0));
  EXPECT_TRUE(beyond.success(4.0));
}

TEST(GoalPlanEpisode, AConceptThatMovingCannotBreakIsNeverASuccess) {
  // present(A) holds wherever A stands: there is no start scene, and an
  // episode without one fails, however much the classifier likes the scene.
  Rng rng(5);
  const worlds::Concept present = worlds::parse_concept("present(3)");
  EXPECT_FALSE(goal_plan_start(present, worlds::ConceptSplit::Train, rng, 2, 20));
  const SceneScorer always = [](const std::vector<cv::Mat>& images) {
    return std::vector<double>(images.size(), 20.0);
  };
  const GoalPlanEpisode episode = goal_plan_episode(present, worlds::ConceptSplit::Train, always, {}, rng);
  EXPECT_FALSE(episode.start);
  EXPECT_FALSE(episode.success());
}

}  // namespace
}  // namespace intent::eval
