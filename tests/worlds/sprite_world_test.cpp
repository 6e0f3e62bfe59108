// SpriteWorld: the sprite library, the renderer, the task splits, environments
// and their rearrangements, and the meta-training task stream.

#include <map>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "intent/common/error.hpp"
#include "intent/worlds/sprite_tasks.hpp"
#include "intent/worlds/sprites.hpp"
#include "intent/worlds/world_io.hpp"

namespace intent::worlds {
namespace {

std::multiset<int> objects_of(const GridScene& scene) {
  std::multiset<int> out;
  for (int o : scene.object)
    if (o >= 0) out.insert(o);
  return out;
}

TEST(Sprites, HundredDistinctLooksWithHeldOutOnesMixingEveryAttribute) {
  std::set<std::tuple<int, int, int>> looks;
  std::set<int> held_out_shapes, held_out_colours, held_out_patterns;
  for (int i = 0; i < kSprites; ++i) {
    const SpriteLook l = sprite_look(i);
    looks.insert({l.shape, l.colour, l.pattern});
    if (is_held_out_sprite(i))
      held_out_shapes.insert(l.shape), held_out_colours.insert(l.colour), held_out_patterns.insert(l.pattern);
  }
  EXPECT_EQ(looks.size(), 100u);
  EXPECT_GE(held_out_shapes.size(), 4u);
  EXPECT_GE(held_out_colours.size(), 4u);
  EXPECT_GE(held_out_patterns.size(), 3u);
  EXPECT_THROW(sprite_look(100), Error);
  EXPECT_THROW(sprite_look(-1), Error);
}

TEST(Sprites, EverySpriteLooksDifferentAtTenPixels) {
  const SpriteRenderer renderer(10);
  std::vector<cv::Mat> tiles;
  for (int i = 0; i < kSprites; ++i) tiles.push_back(renderer.sprite_on(i, 0));
  // Terrain texture varies per cell, so compare against a fixed variant: the
  // same scene seed draws the same variant for a one-cell scene.
  for (int i = 0; i < kSprites; ++i)
    for (int j = i + 1; j < kSprites; ++j) {
      cv::Mat diff;
      cv::absdiff(tiles[i], tiles[j], diff);
      EXPECT_GT(cv::sum(diff)[0] + cv::sum(diff)[1] + cv::sum(diff)[2], 1500.0) << "sprites " << i << " and " << j;
    }
}

TEST(Sprites, TerrainIsTexturedAndTheTwoTypesDiffer) {
  const SpriteRenderer renderer(10);
  GridScene scene;
  scene.size = 4;
  scene.terrain.assign(16, 0);
  scene.object.assign(16, -1);
  for (int c = 8; c < 16; ++c) scene.terrain[c] = 1;
  const cv::Mat img = renderer.render(scene);
  cv::Scalar grass_mean, grass_std, dirt_mean, dirt_std;
  cv::meanStdDev(img(cv::Rect(0, 0, 40, 20)), grass_mean, grass_std);
  cv::meanStdDev(img(cv::Rect(0, 20, 40, 20)), dirt_mean, dirt_std);
  EXPECT_GT(grass_std[1], 2.0);  // not one colour value
  EXPECT_GT(dirt_std[2], 2.0);
  EXPECT_GT(grass_mean[1] - dirt_mean[1], 20.0);  // grass is greener
}

TEST(SpriteRenderer, RendersEightyByEightyAndATensorReadyBuffer) {
  const GridScene scene = generate_sprite_world(TaskSplit::Train, {}, 3);
  const SpriteRenderer renderer(10);
  const cv::Mat img = renderer.render(scene);
  EXPECT_EQ(img.rows, 80);
  EXPECT_EQ(img.cols, 80);
  EXPECT_EQ(img.type(), CV_8UC3);
  const std::vector<float> chw = to_chw_rgb(img);
  ASSERT_EQ(chw.size(), 3u * 80 * 80);
  const cv::Vec3b p = img.at<cv::Vec3b>(17, 42);
  EXPECT_FLOAT_EQ(chw[0 * 6400 + 17 * 80 + 42], p[2] / 255.0f);  // R first
  EXPECT_FLOAT_EQ(chw[2 * 6400 + 17 * 80 + 42], p[0] / 255.0f);
  EXPECT_THROW(SpriteRenderer(2), Error);
}

TEST(SpriteWorld, SameSeedGivesByteIdenticalWorldAndPicture) {
  for (TaskSplit split : {TaskSplit::Train, TaskSplit::TestSeen, TaskSplit::TestUnseen}) {
    const GridScene a = generate_sprite_world(split, {}, 11), b = generate_sprite_world(split, {}, 11);
    EXPECT_EQ(world_to_json(a).dump(), world_to_json(b).dump());
    std::vector<unsigned char> pa, pb;
    const SpriteRenderer renderer(10);
    cv::imencode(".png", renderer.render(a), pa);
    cv::imencode(".png", renderer.render(b), pb);
    EXPECT_EQ(pa, pb);
    EXPECT_NE(world_to_json(generate_sprite_world(split, {}, 12)).dump(), world_to_json(a).dump());
  }
}

TEST(SpriteTasks, TrainStreamNeverHoldsATestSeenCombinationOrAHeldOutSprite) {
  const SpriteTaskStream stream(2024, TaskSplit::Train);
  std::set<int> goals;
  for (std::uint64_t t = 0; t < 100000; ++t) {
    Rng rng = Rng(2024).split(t / 8).split(t % 8);  // the stream's own keying
    const GridTask task = sample_sprite_task(TaskSplit::Train, rng);
    ASSERT_FALSE(is_test_seen_combination(task.goal_type, task.obstacle_types[0], task.obstacle_types[1])) << t;
    ASSERT_FALSE(is_held_out_sprite(task.goal_type) || is_held_out_sprite(task.obstacle_types[0]) ||
                 is_held_out_sprite(task.obstacle_types[1]))
        << t;
    goals.insert(task.goal_type);
  }
  EXPECT_EQ(goals.size(), 80u);
  // Whole environments, distractors included, from the stream itself.
  for (std::uint64_t t = 0; t < 300; ++t) {
    const MetaTask m = stream.task(t / 8, t % 8);
    for (int o : m.support.object) EXPECT_FALSE(o >= 0 && is_held_out_sprite(o));
    for (int o : m.query.object) EXPECT_FALSE(o >= 0 && is_held_out_sprite(o));
  }
}

TEST(SpriteTasks, TestSplitsDrawWhatTheyPromise) {
  Rng rng(5);
  int reserved = 0, combinations = 0;
  for (int g = 0; g < kTrainSprites; ++g)
    for (int a = 0; a < kTrainSprites; ++a)
      for (int b = a + 1; b < kTrainSprites; ++b)
        if (g != a && g != b) reserved += is_test_seen_combination(g, a, b), ++combinations;
  EXPECT_NEAR(static_cast<double>(reserved) / combinations, 1.0 / 8, 0.01);
  EXPECT_EQ(is_test_seen_combination(3, 10, 20), is_test_seen_combination(3, 20, 10));  // obstacles unordered
  for (int i = 0; i < 2000; ++i) {
    const GridTask seen = sample_sprite_task(TaskSplit::TestSeen, rng);
    EXPECT_TRUE(is_test_seen_combination(seen.goal_type, seen.obstacle_types[0], seen.obstacle_types[1]));
    EXPECT_FALSE(is_held_out_sprite(seen.goal_type));
    const GridTask unseen = sample_sprite_task(TaskSplit::TestUnseen, rng);
    EXPECT_TRUE(is_held_out_sprite(unseen.goal_type) && is_held_out_sprite(unseen.obstacle_types[0]) &&
                is_held_out_sprite(unseen.obstacle_types[1]));
  }
  const GridScene unseen = generate_sprite_world(TaskSplit::TestUnseen, {}, 9);
  for (int o : unseen.object) EXPECT_TRUE(o < 0 || is_held_out_sprite(o));
}

TEST(SpriteTasks, EveryEnvironmentIsSolvableAndRearrangingKeepsTheTask) {
  const SpriteTaskStream stream(7, TaskSplit::Train);
  for (std::uint64_t i = 0; i < 200; ++i) {
    const MetaTask m = stream.task(0, i);
    ASSERT_TRUE(goal_reachable_everywhere(m.support)) << i;
    ASSERT_TRUE(goal_reachable_everywhere(m.query)) << i;
    EXPECT_EQ(goal_cells(m.support).size(), 1u);
    EXPECT_EQ(world_to_json(m.support)["task"], world_to_json(m.query)["task"]);
    EXPECT_EQ(objects_of(m.support), objects_of(m.query));
    EXPECT_NE(m.support.object, m.query.object);
    EXPECT_NE(m.support.terrain, m.query.terrain);
  }
  // The same task and index always give the same pair.
  EXPECT_EQ(world_to_json(stream.task(3, 4).query).dump(), world_to_json(stream.task(3, 4).query).dump());
  EXPECT_NE(world_to_json(stream.task(3, 4).query).dump(), world_to_json(stream.task(3, 5).query).dump());
}

TEST(SpriteTasks, UnreachableGoalsAreDetected) {
  GridScene scene = generate_sprite_world(TaskSplit::Train, {}, 1);
  // Wall the goal in with obstacles.
  const int g = goal_cells(scene)[0], n = scene.size;
  for (const auto& m : grid_moves()) {
    const int r = g / n + m[0], c = g % n + m[1];
    if ((m[0] || m[1]) && r >= 0 && r < n && c >= 0 && c < n) scene.object[r * n + c] = scene.task->obstacle_types[0];
  }
  EXPECT_FALSE(goal_reachable_everywhere(scene));
}

}  // namespace
}  // namespace intent::worlds
