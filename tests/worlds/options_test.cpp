// Every world generator's configuration validates itself (validate() names the first bad field), per
// class of field: a range, finiteness, an enum; and the generators call it.

#include <limits>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/objectworld.hpp"
#include "intent/worlds/sprite_tasks.hpp"
#include "tests/support/option_fields.hpp"

namespace intent::worlds {
namespace {

using testing::expect_field_refused;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(GridWorldConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      GridWorldConfig{}, [](GridWorldConfig& c) { c.size = 1; }, "size");
  expect_field_refused(
      GridWorldConfig{}, [](GridWorldConfig& c) { c.slip = 1.0; }, "slip");
  expect_field_refused(
      GridWorldConfig{}, [](GridWorldConfig& c) { c.slip = kNan; }, "slip");
  expect_field_refused(
      GridWorldConfig{}, [](GridWorldConfig& c) { c.discount = kNan; }, "discount");
  expect_field_refused(
      GridWorldConfig{}, [](GridWorldConfig& c) { c.horizon = -1; }, "horizon");
  expect_field_refused(
      GridWorldConfig{}, [](GridWorldConfig& c) { c.n_terrain_types = 5; }, "terrain types");
  expect_field_refused(
      GridWorldConfig{}, [](GridWorldConfig& c) { c.n_object_types = 2; }, "object types");
  expect_field_refused(
      GridWorldConfig{}, [](GridWorldConfig& c) { c.distractors = -1; }, "distractors");
  expect_field_refused(
      GridWorldConfig{}, [](GridWorldConfig& c) { c.counts = static_cast<ObjectCounts>(4); }, "counts");
  GridWorldConfig bad;
  bad.discount = 2;
  EXPECT_THROW(generate_grid_world(bad), Error);
}

TEST(SpriteWorldConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      SpriteWorldConfig{}, [](SpriteWorldConfig& c) { c.size = 2; }, "size");
  expect_field_refused(
      SpriteWorldConfig{}, [](SpriteWorldConfig& c) { c.slip = -0.1; }, "slip");
  expect_field_refused(
      SpriteWorldConfig{}, [](SpriteWorldConfig& c) { c.discount = kNan; }, "discount");
  expect_field_refused(
      SpriteWorldConfig{}, [](SpriteWorldConfig& c) { c.distractors = -2; }, "distractors");
  expect_field_refused(
      SpriteWorldConfig{}, [](SpriteWorldConfig& c) { c.counts = static_cast<ObjectCounts>(4); }, "counts");
  SpriteWorldConfig bad;
  bad.horizon = -3;
  EXPECT_THROW(generate_sprite_world(TaskSplit::Train, bad, 1), Error);
}

TEST(ObjectWorldConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      ObjectWorldConfig{}, [](ObjectWorldConfig& c) { c.size = 300; }, "size");
  expect_field_refused(
      ObjectWorldConfig{}, [](ObjectWorldConfig& c) { c.objects = 1; }, "objects");
  expect_field_refused(
      ObjectWorldConfig{}, [](ObjectWorldConfig& c) { c.intended = kNan; }, "intended");
  expect_field_refused(
      ObjectWorldConfig{}, [](ObjectWorldConfig& c) { c.discount = 1.5; }, "discount");
  expect_field_refused(
      ObjectWorldConfig{}, [](ObjectWorldConfig& c) { c.horizon = -1; }, "horizon");
  ObjectWorldConfig bad;
  bad.objects = 10'000;
  EXPECT_THROW(objectworld(bad), Error);
}

}  // namespace
}  // namespace intent::worlds
