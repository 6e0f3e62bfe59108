// Every options struct of the meta-learners validates itself (validate() names the first bad field), per
// class of field: a range, finiteness, an enum; and the library's entries call it.

#include <limits>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/torch/meta_loop.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/worlds/sprite_tasks.hpp"
#include "tests/support/option_fields.hpp"

namespace intent::irl::mandril {
namespace {

using testing::expect_field_refused;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Adaptation, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      Adaptation{}, [](Adaptation& a) { a.steps = -2; }, "steps");
  expect_field_refused(
      Adaptation{}, [](Adaptation& a) { a.lr = kNan; }, "lr");
  expect_field_refused(
      Adaptation{}, [](Adaptation& a) { a.adam = true; }, "lr");
  expect_field_refused(
      Adaptation{}, [](Adaptation& a) { a.proximal = kInf; }, "proximal");
}

TEST(Adaptation, TheRewardPriorRefusesThemAtItsEntry) {
  const worlds::GridScene scene = worlds::generate_sprite_world(worlds::TaskSplit::Train, {}, 3);
  const RewardPrior prior = RewardPrior::random("linear", scene, 1, 0.1);
  worlds::Demonstrations demos;
  demos.trajectories.push_back({{0, 1}, {0, 0}});
  Adaptation a;
  a.proximal = -1;
  testing::expect_refused_naming([&] { prior.adapted(scene, demos, a); }, "proximal",
                                 "adapted with a negative proximal weight");
}

TEST(MetaTrainConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      MetaTrainConfig{}, [](MetaTrainConfig& c) { c.grid = 65; }, "grid");
  expect_field_refused(
      MetaTrainConfig{}, [](MetaTrainConfig& c) { c.inner_lr = kInf; }, "inner_lr");
  expect_field_refused(
      MetaTrainConfig{}, [](MetaTrainConfig& c) { c.clip = kNan; }, "clip");
  expect_field_refused(
      MetaTrainConfig{}, [](MetaTrainConfig& c) { c.family = static_cast<TaskFamily>(7); }, "family");
  expect_field_refused(  // MDP tasks exist only in task sets
      MetaTrainConfig{}, [](MetaTrainConfig& c) { c.family = TaskFamily::Mdp; }, "family");
  expect_field_refused(
      MetaTrainConfig{},
      // An MDP's features are read by mlp, linear and typed (its object columns); not by a pixel model.
      [](MetaTrainConfig& c) { c.family = TaskFamily::Mdp, c.task_set = "set", c.architecture = "typed-pixels"; },
      "architecture");
  expect_field_refused(
      MetaTrainConfig{},
      [](MetaTrainConfig& c) {
        c.task_set = "set", c.slips = {0.0, 0.1};
      },
      "slips");
  expect_field_refused(
      MetaTrainConfig{}, [](MetaTrainConfig& c) { c.query = static_cast<QueryLoss>(7); }, "query");
  expect_field_refused(
      MetaTrainConfig{}, [](MetaTrainConfig& c) { c.counts = static_cast<worlds::ObjectCounts>(7); }, "counts");
}

TEST(MetaLoopOptions, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      MetaLoopOptions{}, [](MetaLoopOptions& o) { o.meta_batch = 0; }, "meta_batch");
  expect_field_refused(
      MetaLoopOptions{}, [](MetaLoopOptions& o) { o.threads = 0; }, "threads");
  expect_field_refused(
      MetaLoopOptions{}, [](MetaLoopOptions& o) { o.clip = kInf; }, "clip");
  expect_field_refused(
      MetaLoopOptions{}, [](MetaLoopOptions& o) { o.checkpoint_every_s = kNan; }, "checkpoint_every_s");
  expect_field_refused(
      MetaLoopOptions{}, [](MetaLoopOptions& o) { o.validation_every = -1; }, "validation_every");
}

}  // namespace
}  // namespace intent::irl::mandril
