// FCL collision checking against hand-computed geometry: a disc and a box
// robot near a box obstacle, the plane's borders, signed distances and their
// gradients, and swept motions.

#include <cmath>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/planning/collision.hpp"

namespace intent::planning {
namespace {

// An 8×8 plane with one 2×2 box centred at (4, 4).
worlds::GridScene one_block() {
  worlds::GridScene scene;
  scene.size = 8;
  worlds::Solid block;
  block.shape = worlds::Solid::Shape::Box;
  block.x = 4, block.y = 4, block.width = 2, block.height = 2;
  scene.solids.push_back(block);
  return scene;
}

TEST(Collision, DiscAgainstABoxAndTheBorders) {
  const CollisionWorld world(one_block(), Footprint::parse("disc:0.5"));
  EXPECT_TRUE(world.valid({1.5, 1.5, 0}));
  EXPECT_FALSE(world.valid({4, 4, 0}));      // inside the block
  EXPECT_FALSE(world.valid({2.6, 4, 0}));    // 0.4 from its left face
  EXPECT_TRUE(world.valid({2.4, 4, 0}));     // 0.6 from it
  EXPECT_FALSE(world.valid({0.3, 1.5, 0}));  // through the left border
  Eigen::Vector2d g;
  EXPECT_NEAR(world.distance({1.5, 4, 0}, &g), 1.5 - 0.5,
              1e-6);  // to the block's left face (x = 3), also the border (x = 0)
  EXPECT_NEAR(world.distance({2.0, 4, 0}, &g), 0.5, 1e-6);
  EXPECT_NEAR(g.x(), -1.0, 1e-6);  // moving left increases the distance
  EXPECT_NEAR(g.y(), 0.0, 1e-6);
  EXPECT_LT(world.distance({2.7, 4, 0}), 0.0);  // penetrating by 0.2: signed distance is negative
  // The distance gradient matches central differences where one obstacle is nearest.
  const double h = 1e-5;
  const double fd = (world.distance({2.0 + h, 3.7, 0}) - world.distance({2.0 - h, 3.7, 0})) / (2 * h);
  world.distance({2.0, 3.7, 0}, &g);
  EXPECT_NEAR(g.x(), fd, 1e-4);
}

TEST(Collision, BoxFootprintTurnsWithItsPose) {
  const CollisionWorld world(one_block(), Footprint::parse("box:1.6x0.4"));
  // Long axis along x, 1.9 left of the block's centre line: its tip reaches x = 2.1 + 0.8 = 2.9 < 3.
  EXPECT_TRUE(world.valid({2.1, 4, 0}));
  EXPECT_FALSE(world.valid({2.3, 4, 0}));                         // tip at 3.1
  EXPECT_TRUE(world.valid({2.3, 4, M_PI / 2}));                   // turned: half-width 0.2 only
  EXPECT_TRUE(world.motion_valid({1.5, 1.5, 0}, {6.5, 1.5, 0}));  // below the block
  EXPECT_FALSE(world.motion_valid({1.5, 4, 0}, {6.5, 4, 0}));     // through it
}

TEST(Collision, FootprintSpecsAreCheckedAndNamed) {
  EXPECT_EQ(Footprint::parse("box:0.6x0.4").shape, Footprint::Shape::Box);
  EXPECT_DOUBLE_EQ(Footprint::parse("disc:0.3").radius, 0.3);
  for (const char* bad : {"disc", "disc:-1", "disc:0.3x", "box:1", "box:1x", "box:0x1", "ball:1"}) {
    try {
      Footprint::parse(bad);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "robot") << e.what();
    }
  }
}

}  // namespace
}  // namespace intent::planning
