// nav2d's passage judgement on hand-built walls: a wall across the plane
// separates, a gap wider than the clearance lets through, a narrower one does not.

#include <algorithm>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/worlds/nav2d.hpp"

namespace intent::worlds {
namespace {

// 4 × 4, one terrain, the goal (type 0) in the top-right cell, no obstacle
// objects on the grid: every other cell is a start cell.
GridScene open_square() {
  GridScene s;
  s.size = 4;
  s.terrain_names = {"grass"};
  s.n_object_types = 3;
  s.terrain.assign(16, 0);
  s.object.assign(16, -1);
  s.object[3] = 0;
  GridTask task;
  task.terrain_reward = {0.0};
  s.task = task;
  return s;
}

// A wall along the grid line x = 2 from y = y0 to y = y1.
Solid wall(double y0, double y1) {
  Solid w;
  w.x = 2.0, w.y = 0.5 * (y0 + y1), w.width = 0.2, w.height = y1 - y0;
  return w;
}

TEST(Nav2d, APassageIsOpenExactlyWhenItClearsTheRobot) {
  GridScene s = open_square();
  EXPECT_TRUE(goal_reachable_around_solids(s));
  s.solids = {wall(0, 4)};  // across the whole plane: the left half is cut off
  EXPECT_FALSE(goal_reachable_around_solids(s));
  s.solids = {wall(0, 3)};  // a one-cell gap at the bottom row
  EXPECT_TRUE(goal_reachable_around_solids(s));
  // A gap of 0.5 cells around the bottom row's centre line (y = 3.5): the
  // segment between the centres passes 0.25 from each end, under 0.3.
  s.solids = {wall(0, 3.25), wall(3.75, 4)};
  EXPECT_FALSE(goal_reachable_around_solids(s));
  // 0.7 cells: 0.35 of clearance each side.
  s.solids = {wall(0, 3.15), wall(3.85, 4)};
  EXPECT_TRUE(goal_reachable_around_solids(s));
}

TEST(Nav2d, AddWallsKeepsTheGoalReachableAndRefusesAWorldWhereNothingReachesIt) {
  GridScene s = open_square();
  add_walls(s, 3, 7);
  EXPECT_EQ(s.solids.size(), 3u);
  EXPECT_TRUE(goal_reachable_around_solids(s));
  GridScene cut = open_square();
  cut.solids = {wall(0, 4)};  // the left half cannot reach the goal: it stays cut off
  const std::vector<int> reaching = start_cells_reaching_goal(cut);
  add_walls(cut, 1, 7);
  EXPECT_EQ(start_cells_reaching_goal(cut), reaching);
  GridScene enclosed = open_square();
  enclosed.object[2] = 1, enclosed.object[7] = 2;  // obstacles on both edges of the goal's corner
  ASSERT_TRUE(start_cells_reaching_goal(enclosed).empty());
  EXPECT_THROW(add_walls(enclosed, 1, 7), Error);
}

TEST(Nav2d, ACellLeftOnlyDiagonallyBetweenObstacleCornersIsNoPlanningStart) {
  // The goal at (3, 3); obstacles at (0, 1) and (1, 0) leave (0, 0) a pocket
  // that the 8-connected grid MDP leaves through the diagonal, which no disc
  // passes: the one start cell that does not reach the goal around the solids.
  GridScene s = open_square();
  s.object[3] = -1, s.object[15] = 0;
  s.object[1] = 1, s.object[4] = 2;
  EXPECT_FALSE(goal_reachable_around_solids(s));
  const std::vector<int> reaching = start_cells_reaching_goal(s);
  EXPECT_EQ(reaching.size(), start_cells(s).size() - 1);
  EXPECT_EQ(std::count(reaching.begin(), reaching.end(), 0), 0);
  // Walls can still be added, and they keep every other start cell reaching the goal.
  add_walls(s, 3, 11);
  EXPECT_EQ(s.solids.size(), 3u);
  EXPECT_EQ(start_cells_reaching_goal(s), reaching);
}

}  // namespace
}  // namespace intent::worlds
