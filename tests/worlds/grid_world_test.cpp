// The grid family: valid MDPs, slip, features, true reward, determinism.

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/meta_tasks.hpp"
#include "intent/worlds/reference_grid.hpp"
#include "intent/worlds/tabletop.hpp"
#include "intent/worlds/world_io.hpp"

namespace intent::worlds {
namespace {

// One table per enum: every value's name parses back to it.
TEST(EnumNames, EveryWorldsEnumValueRoundTripsThroughItsName) {
  for (TaskSplit v : {TaskSplit::Train, TaskSplit::TestSeen, TaskSplit::TestUnseen})
    EXPECT_EQ(parse_split(to_string(v)), v);
  for (ObjectCounts v : {ObjectCounts::Fixed, ObjectCounts::Random}) EXPECT_EQ(parse_counts(to_string(v)), v);
  for (ConceptFamily v : kConceptFamilies) EXPECT_EQ(parse_family(to_string(v)), v);
  for (ConceptSplit v : {ConceptSplit::Train, ConceptSplit::Test}) EXPECT_EQ(parse_concept_split(to_string(v)), v);
  EXPECT_EQ(to_string(TaskSplit::TestUnseen), "test-unseen");
}

TEST(GridWorld, MdpIsValidAndSlipsUniformlyToTheOtherMoves) {
  GridWorldConfig config;
  config.size = 6;
  config.slip = 0.16;
  const GridScene scene = generate_grid_world(config);
  const TabularMdp mdp = grid_mdp(scene);
  validate_mdp(mdp, "grid");
  EXPECT_EQ(mdp.n_actions, kGridActions);
  const int s = 2 * 6 + 3;                                 // interior cell (2, 3)
  EXPECT_NEAR(mdp.probability(s, 3, s + 1), 0.84, 1e-15);  // east as intended
  EXPECT_NEAR(mdp.probability(s, 3, s - 6), 0.02, 1e-15);  // slipped north
  EXPECT_NEAR(mdp.probability(s, 3, s), 0.02, 1e-15);      // slipped to stay
  // A corner: moves off the grid stay put, so staying collects their mass.
  EXPECT_NEAR(mdp.probability(0, 1, 0), 0.84 + 0.02 * 5, 1e-15);  // north from (0, 0)
}

TEST(GridWorld, SameSeedSameWorldDifferentSeedDifferentWorld) {
  GridWorldConfig a, b, c;
  a.seed = b.seed = 21;
  c.seed = 22;
  EXPECT_EQ(world_to_json(generate_grid_world(a)).dump(), world_to_json(generate_grid_world(b)).dump());
  EXPECT_NE(world_to_json(generate_grid_world(a)).dump(), world_to_json(generate_grid_world(c)).dump());
}

TEST(GridWorld, TaskRewardAndFeaturesAgreeWithTheScene) {
  GridWorldConfig config;
  config.seed = 5;
  const GridScene scene = generate_grid_world(config);
  ASSERT_TRUE(scene.task);
  const GridTask& task = *scene.task;
  const Eigen::VectorXd r = true_reward(scene);
  ASSERT_EQ(goal_cells(scene).size(), 1u);
  EXPECT_EQ(r[goal_cells(scene)[0]], task.goal_reward);
  EXPECT_EQ(obstacle_cells(scene).size(), 2u * std::max(1, 64 / 20));
  for (int c : obstacle_cells(scene)) EXPECT_EQ(r[c], task.obstacle_reward);
  EXPECT_EQ(task.terrain_reward[task.preferred_terrain], 0.0);
  const Eigen::MatrixXd f = cell_features(scene);
  for (int c = 0; c < scene.cells(); ++c) {
    EXPECT_EQ(f.row(c).head(scene.n_terrain_types()).sum(), 1.0);
    EXPECT_EQ(f(c, scene.terrain[c]), 1.0);
    EXPECT_EQ(f.row(c).tail(scene.n_object_types).sum(), scene.object[c] >= 0 ? 1.0 : 0.0);
    if (scene.object[c] < 0) {
      EXPECT_EQ(r[c], task.terrain_reward[scene.terrain[c]]);
    }
  }
}

TEST(GridWorld, RejectsConfigurationsThatCannotBeBuilt) {
  GridWorldConfig config;
  config.size = 2;
  config.obstacles_per_type = 3;
  EXPECT_THROW(generate_grid_world(config), Error);
  config = {};
  config.slip = 1.0;
  EXPECT_THROW(generate_grid_world(config), Error);
  config = {};
  config.n_object_types = 2;
  EXPECT_THROW(generate_grid_world(config), Error);
}

TEST(ReferenceGridworld, MatchesTheBenchmarkDefinition) {
  const TabularMdp mdp = reference_gridworld(5, 64, 0);
  validate_mdp(mdp, "reference");
  EXPECT_EQ(mdp.n_actions, 5);
  EXPECT_EQ(mdp.horizon, 64);
  EXPECT_DOUBLE_EQ(mdp.start.sum(), 1.0);
  for (int r = 0; r < 5; ++r) EXPECT_DOUBLE_EQ(mdp.start[r * 5], 0.2);
  const int s = 2 * 5 + 2;
  EXPECT_DOUBLE_EQ(mdp.probability(s, 4, s + 1), 0.9);          // right
  EXPECT_DOUBLE_EQ(mdp.probability(s, 4, s - 5), 0.025);        // slipped up
  EXPECT_EQ(reference_gridworld(5, 64, 0).reward, mdp.reward);  // seeded
}

}  // namespace
}  // namespace intent::worlds
