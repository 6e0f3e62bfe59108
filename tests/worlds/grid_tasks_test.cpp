// The grid family's meta-learning splits: what each split may and may not
// contain, that every environment is solvable, and that the stream is a pure
// function of its settings.

#include <set>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "worlds/grid_tasks.hpp"
#include "worlds/world_io.hpp"

namespace intent::worlds {
namespace {

TEST(GridTasks, TheDefaultEightTypesHoldOutTwoAndReserveSomeCombinationsOfTheRest) {
  const GridWorldConfig config;
  std::set<int> held_out;
  for (int t = 0; t < config.n_object_types; ++t)
    if (is_held_out_grid_type(t, config.n_object_types)) held_out.insert(t);
  EXPECT_EQ(held_out, (std::set<int>{6, 7}));
  // Among the training types, some (goal, {obstacles}) combinations are reserved and most are not.
  int reserved = 0, combinations = 0;
  for (int g = 0; g < 6; ++g)
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b)
        if (g != a && g != b) reserved += is_test_seen_combination(g, a, b), ++combinations;
  EXPECT_EQ(combinations, 60);
  // "One in eight" by a hash: the count must lie where Binomial(60, 1/8) puts 99.9% of its mass, 1..17
  // (P(X = 0) = 3.3e-4, P(X >= 18) = 2.7e-4); a hash that reserved none or a third would fail.
  EXPECT_GE(reserved, 1);
  EXPECT_LE(reserved, 17);
}

TEST(GridTasks, EachSplitDrawsWhatItPromises) {
  const GridWorldConfig config;
  const int types = config.n_object_types;
  std::set<int> train_goals, seen_combinations, unseen_goals;
  for (std::uint64_t i = 0; i < 400; ++i) {
    const MetaTask train = GridTaskStream(3, TaskSplit::Train, config).task(i / 8, i % 8);
    const GridTask& t = *train.support.task;
    ASSERT_FALSE(is_test_seen_combination(t.goal_type, t.obstacle_types[0], t.obstacle_types[1])) << i;
    for (const GridScene* scene : {&train.support, &train.query})
      for (int o : scene->object) ASSERT_FALSE(o >= 0 && is_held_out_grid_type(o, types)) << i;  // distractors too
    train_goals.insert(t.goal_type);

    const GridTask seen = *GridTaskStream(3, TaskSplit::TestSeen, config).task(0, i).support.task;
    ASSERT_TRUE(is_test_seen_combination(seen.goal_type, seen.obstacle_types[0], seen.obstacle_types[1])) << i;
    for (int type : {seen.goal_type, seen.obstacle_types[0], seen.obstacle_types[1]})
      ASSERT_FALSE(is_held_out_grid_type(type, types));
    seen_combinations.insert(seen.goal_type * 100 + std::min(seen.obstacle_types[0], seen.obstacle_types[1]) * 10 +
                             std::max(seen.obstacle_types[0], seen.obstacle_types[1]));

    const MetaTask unseen = GridTaskStream(3, TaskSplit::TestUnseen, config).task(0, i);
    const GridTask& u = *unseen.support.task;
    ASSERT_TRUE(is_held_out_grid_type(u.goal_type, types)) << i;
    EXPECT_NE(u.obstacle_types[0], u.obstacle_types[1]);
    EXPECT_EQ(unseen.support.split, "test-unseen");
  }
  EXPECT_EQ(train_goals.size(), 6u);  // every training type is a goal somewhere
  // One world of a split, as `intent world --family grid --split` makes it: named by its seed.
  GridWorldConfig one = config;
  one.seed = 21;
  const GridScene world = generate_grid_split_world(TaskSplit::TestUnseen, one);
  EXPECT_TRUE(is_held_out_grid_type(world.task->goal_type, types));
  EXPECT_EQ(world.seed, 21u);
  EXPECT_TRUE(goal_reachable_everywhere(world));
  EXPECT_EQ(world_to_json(world).dump(), world_to_json(generate_grid_split_world(TaskSplit::TestUnseen, one)).dump());
  EXPECT_GE(seen_combinations.size(), 3u);
}

TEST(GridTasks, EveryEnvironmentIsReachableAtEightAndThirtyTwoAndTheStreamIsAFunctionOfItsSettings) {
  for (int size : {8, 32}) {
    GridWorldConfig config;
    config.size = size;
    const GridTaskStream stream(11, TaskSplit::Train, config);
    for (std::uint64_t i = 0; i < (size == 8 ? 100u : 12u); ++i) {
      const MetaTask m = stream.task(0, i);
      ASSERT_TRUE(goal_reachable_everywhere(m.support)) << size << " " << i;
      ASSERT_TRUE(goal_reachable_everywhere(m.query)) << size << " " << i;
      EXPECT_EQ(m.support.horizon, 2 * size);
      EXPECT_EQ(goal_cells(m.support).size(), 1u);
      EXPECT_EQ(obstacle_cells(m.support).size(), static_cast<std::size_t>(2 * obstacle_cells_per_type(config)));
      EXPECT_EQ(world_to_json(m.support)["task"], world_to_json(m.query)["task"]);
      EXPECT_NE(m.support.object, m.query.object);
      validate_scene(m.support, "support");
      validate_scene(m.query, "query");
    }
    EXPECT_EQ(world_to_json(stream.task(2, 5).support).dump(), world_to_json(stream.task(2, 5).support).dump());
    EXPECT_NE(world_to_json(stream.task(2, 5).support).dump(), world_to_json(stream.task(2, 6).support).dump());
  }
}

TEST(GridTasks, TooFewObjectTypesAreRefusedAndFiveAreEnoughForEverySplit) {
  GridWorldConfig config;
  config.n_object_types = 4;  // 2 held out leaves 2 training types: no task of three
  Rng rng(1);
  EXPECT_THROW(sample_grid_task(TaskSplit::Train, config, rng), Error);
  // The fewest types the splits take: training types 0, 1 and 2, whose three
  // combinations hold both kinds, so that every larger count can draw both.
  int reserved = 0;
  for (int goal : {0, 1, 2}) reserved += is_test_seen_combination(goal, (goal + 1) % 3, (goal + 2) % 3);
  EXPECT_GT(reserved, 0);
  EXPECT_LT(reserved, 3);
  config.n_object_types = 5;
  for (TaskSplit split : {TaskSplit::Train, TaskSplit::TestSeen, TaskSplit::TestUnseen})
    EXPECT_NO_THROW(sample_grid_task(split, config, rng));
}

}  // namespace
}  // namespace intent::worlds
