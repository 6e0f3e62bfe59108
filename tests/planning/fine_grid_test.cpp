// The fine-grid reference: exact on open ground, around obstacles, never
// through them, and "not found" (no exception) for an enclosed goal.

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/planning/fine_grid.hpp"

namespace intent::planning {
namespace {

worlds::GridScene with_solids(std::vector<worlds::Solid> solids) {
  worlds::GridScene scene;
  scene.size = 8;
  scene.solids = std::move(solids);
  return scene;
}

worlds::Solid box(double x, double y, double w, double h) {
  worlds::Solid s;
  s.shape = worlds::Solid::Shape::Box;
  s.x = x, s.y = y, s.width = w, s.height = h;
  return s;
}

TEST(FineGrid, StraightOnOpenGroundAndAroundABlock) {
  const CostField flat(Eigen::VectorXd::Zero(64), 8, 8);
  const double c0 = flat.cost(1, 1);  // softplus(0) + ε everywhere
  const CollisionWorld open(with_solids({}), Footprint::parse("disc:0.2"));
  const ReferencePath straight = fine_grid_optimum(flat, open, {1.0625, 4.0625}, {6.9375, 4.0625});
  ASSERT_TRUE(straight.found);
  EXPECT_NEAR(straight.cost, c0 * 5.875, 1e-9);  // along a lattice row: exact

  const CollisionWorld blocked(with_solids({box(4, 4, 1, 5)}), Footprint::parse("disc:0.2"));
  const ReferencePath around = fine_grid_optimum(flat, blocked, {1.0625, 4.0625}, {6.9375, 4.0625});
  ASSERT_TRUE(around.found);
  EXPECT_GT(around.cost, straight.cost * 1.2);
  for (std::size_t k = 1; k < around.waypoints.size(); ++k) {
    const Eigen::Vector2d a = around.waypoints[k - 1], b = around.waypoints[k];
    EXPECT_TRUE(blocked.motion_valid({a.x(), a.y(), 0}, {b.x(), b.y(), 0}, 0.01))
        << a.transpose() << " -> " << b.transpose();
  }
  EXPECT_NEAR(around.cost, path_cost(flat, around.waypoints), 1e-12);
}

TEST(FineGrid, ReportsAnEnclosedGoalAsNotFound) {
  const CostField flat(Eigen::VectorXd::Zero(64), 8, 8);
  // A wall from border to border at x = 4.
  const CollisionWorld split(with_solids({box(4, 4, 0.5, 8)}), Footprint::parse("disc:0.2"));
  const ReferencePath none = fine_grid_optimum(flat, split, {1, 4}, {7, 4});
  EXPECT_FALSE(none.found);
  EXPECT_FALSE(fine_grid_optimum(flat, split, {4, 4}, {7, 4}).found);  // start inside the wall
  EXPECT_THROW(fine_grid_optimum(flat, split, {-1, 4}, {7, 4}), Error);
}

}  // namespace
}  // namespace intent::planning
