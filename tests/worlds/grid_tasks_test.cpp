// The grid family's meta-learning splits: what each split may and may not
// contain, that every environment is solvable, and that the stream is a pure
// function of its settings.

#include <array>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/worlds/grid_tasks.hpp"
#include "intent/worlds/sprite_tasks.hpp"
#include "intent/worlds/world_io.hpp"
#include "tests/support/temp_dir.hpp"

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

// How many cells each role covers in one scene: the goal's, then each obstacle type's and each
// distractor type's (types neither goal nor obstacle).
struct RoleCounts {
  int goal = 0;
  std::vector<int> obstacle, distractor;
};
RoleCounts role_counts(const GridScene& scene) {
  std::map<int, int> per_type;
  for (int o : scene.object)
    if (o >= 0) ++per_type[o];
  RoleCounts c;
  for (const auto& [type, n] : per_type)
    if (type == scene.task->goal_type)
      c.goal = n;
    else if (type == scene.task->obstacle_types[0] || type == scene.task->obstacle_types[1])
      c.obstacle.push_back(n);
    else
      c.distractor.push_back(n);
  return c;
}

TEST(GridTasks, RandomCountsSayNothingOfRolesWhereFixedCountsNameThem) {
  // Over 600 scenes of each family's training stream, the distribution of a type's cell count is the
  // same whatever its role: each of 1, 2, 3 cells in about a third of the goals, obstacle types and
  // distractor types. With n ≥ 600 draws per role a frequency has sd ≤ 0.019; the band 1/3 ± 0.09 is
  // ±4.7 sd (a role that never took a count, or whose counts were fixed, lies far outside it).
  GridWorldConfig grid;
  grid.counts = ObjectCounts::Random;
  SpriteWorldConfig sprite;
  sprite.counts = ObjectCounts::Random;
  const GridTaskStream grids(5, TaskSplit::Train, grid);
  const SpriteTaskStream sprites(5, TaskSplit::Train, sprite);
  for (const MetaTaskStream* stream : std::vector<const MetaTaskStream*>{&grids, &sprites}) {
    std::array<std::array<double, 4>, 3> frequency{};  // [role][count]
    std::array<double, 3> draws{};
    for (std::uint64_t i = 0; i < 600; ++i) {
      const RoleCounts c = role_counts(stream->task(i / 8, i % 8).support);
      ASSERT_GE(c.goal, 1);
      ASSERT_LE(c.goal, 3);
      ++frequency[0][c.goal], ++draws[0];
      for (int role = 1; role < 3; ++role)
        for (int n : role == 1 ? c.obstacle : c.distractor) {
          ASSERT_GE(n, 1);
          ASSERT_LE(n, 3);
          ++frequency[role][n], ++draws[role];
        }
    }
    for (int role = 0; role < 3; ++role) {
      ASSERT_GE(draws[role], 600);
      for (int n = 1; n <= 3; ++n) EXPECT_NEAR(frequency[role][n] / draws[role], 1.0 / 3.0, 0.09) << role << " " << n;
    }
  }
  // The fixed setting: every obstacle type on 3 cells, the goal on 1.
  const RoleCounts fixed = role_counts(GridTaskStream(5, TaskSplit::Train, {}).task(0, 0).support);
  EXPECT_EQ(fixed.goal, 1);
  EXPECT_EQ(fixed.obstacle, (std::vector<int>{3, 3}));
}

TEST(GridTasks, ARearrangedSceneKeepsEveryGoalCell) {
  GridWorldConfig config;
  config.counts = ObjectCounts::Random;
  for (std::uint64_t i = 0; i < 40; ++i) {
    const MetaTask t = GridTaskStream(9, TaskSplit::TestUnseen, config).task(0, i);
    EXPECT_EQ(goal_cells(t.query).size(), goal_cells(t.support).size()) << i;
    EXPECT_EQ(obstacle_cells(t.query).size(), obstacle_cells(t.support).size()) << i;
  }
}

TEST(GridTasks, TheFixedSettingStillMakesTheShippedExampleWorlds) {
  // data/examples/sprite-unseen-{a,b}.json were made before random counts existed
  // (intent world --family sprite --split test-unseen --seed 7; --rearrange it --seed 8).
  const std::string examples = std::string(INTENT_SOURCE_DIR) + "/data/examples/";
  const GridScene a = generate_sprite_world(TaskSplit::TestUnseen, {}, 7);
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const testing::TempDir dir;
  write_world(dir.file("a.json"), a);
  write_world(dir.file("b.json"), rearrange(a, 8));
  EXPECT_EQ(bytes(dir.file("a.json")), bytes(examples + "sprite-unseen-a.json"));
  EXPECT_EQ(bytes(dir.file("b.json")), bytes(examples + "sprite-unseen-b.json"));
}

}  // namespace
}  // namespace intent::worlds
