// intent.path files: a plan round-trips through write and read, and damaged
// files are rejected naming the field.

#include <fstream>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/planning/path_io.hpp"
#include "tests/support/temp_dir.hpp"

namespace intent::planning {
namespace {

TEST(PathFile, RoundTripsAPlanAndRejectsDamagedFiles) {
  testing::TempDir dir;
  WorldPlan plan;
  plan.start = {1.5, 2.5}, plan.goal = {6.5, 6.5};
  plan.plan.status = PlanStatus::Solved, plan.plan.planner = Planner::BitStar;
  plan.plan.path = {{1.5, 2.5, 0.0}, {4.0, 4.0, 0.3}, {6.5, 6.5, 0.5}};
  plan.plan.cost = 7.25;
  plan.refined = RefineResult{};
  plan.refined->status = RefineStatus::Converged, plan.refined->cost = 7.0;
  plan.refined->path = {{1.5, 2.5, 0.0}, {4.2, 3.9, 0.3}, {6.5, 6.5, 0.5}};
  write_path(dir.file("p.json"), path_to_json(plan, "box:0.5x0.3", 0.25));
  const PathFile read = read_path(dir.file("p.json"));
  EXPECT_TRUE(read.solved);
  EXPECT_EQ(read.planner, "bitstar");
  EXPECT_EQ(read.robot, "box:0.5x0.3");
  ASSERT_EQ(read.waypoints.size(), 3u);
  EXPECT_DOUBLE_EQ(read.waypoints[1].x, 4.2);  // the refined path is the one to follow
  EXPECT_DOUBLE_EQ(read.waypoints[1].theta, 0.3);
  EXPECT_DOUBLE_EQ(read.cost, 7.0);
  EXPECT_DOUBLE_EQ(read.goal.y(), 6.5);

  nlohmann::json damaged = path_to_json(plan, "disc:0.25", 0.25);
  damaged["waypoints"][1] = {1.0, 2.0};  // not [x, y, θ]
  std::ofstream(dir.file("bad.json")) << damaged.dump();
  try {
    read_path(dir.file("bad.json"));
    FAIL() << "accepted a waypoint without a heading";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("waypoints"), std::string::npos) << e.what();
  }
  damaged = path_to_json(plan, "disc:0.25", 0.25);
  damaged["format"] = "intent.world";
  std::ofstream(dir.file("bad.json")) << damaged.dump();
  EXPECT_THROW(read_path(dir.file("bad.json")), Error);
  EXPECT_THROW(read_path(dir.file("missing.json")), Error);
}

}  // namespace
}  // namespace intent::planning
