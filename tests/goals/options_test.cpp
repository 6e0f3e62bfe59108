// Every options struct of goals/ validates itself (validate() names the first bad field), per class of
// field: a range, finiteness, an enum.

#include <limits>

#include <gtest/gtest.h>

#include "intent/goals/baselines.hpp"
#include "intent/goals/concept_posterior.hpp"
#include "intent/goals/concept_posterior_fit.hpp"
#include "intent/goals/flo.hpp"
#include "intent/goals/posterior_prior.hpp"
#include "tests/support/option_fields.hpp"

namespace intent::goals {
namespace {

using testing::expect_field_refused;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ScratchConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      ScratchConfig{}, [](ScratchConfig& c) { c.steps = -1; }, "steps");
  expect_field_refused(
      ScratchConfig{}, [](ScratchConfig& c) { c.lr = kInf; }, "lr");
  expect_field_refused(
      ScratchConfig{}, [](ScratchConfig& c) { c.lr = 0; }, "lr");
}

TEST(AutoencoderConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      AutoencoderConfig{}, [](AutoencoderConfig& c) { c.latent = 5000; }, "latent");
  expect_field_refused(
      AutoencoderConfig{}, [](AutoencoderConfig& c) { c.lr = kNan; }, "lr");
}

TEST(PosteriorFitOptions, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      PosteriorFitOptions{}, [](PosteriorFitOptions& o) { o.rounds = -1; }, "rounds");
  expect_field_refused(
      PosteriorFitOptions{}, [](PosteriorFitOptions& o) { o.threads = -1; }, "threads");
}

TEST(PosteriorScalars, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      PosteriorScalars{}, [](PosteriorScalars& s) { s.noise = 0.6; }, "noise");
  expect_field_refused(
      PosteriorScalars{}, [](PosteriorScalars& s) { s.bias = kNan; }, "bias");
  expect_field_refused(
      PosteriorPriorConfig{}, [](PosteriorPriorConfig& c) { c.fit.rounds = -2; }, "rounds");
}

TEST(FloConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      FloConfig{},
      [](FloConfig& c) {
        c.shots = {5, 0};
      },
      "shots");
  expect_field_refused(
      FloConfig{}, [](FloConfig& c) { c.outer_lr = kInf; }, "outer_lr");
  expect_field_refused(
      FloConfig{}, [](FloConfig& c) { c.dense_weight = kNan; }, "dense_weight");
  expect_field_refused(
      FloConfig{}, [](FloConfig& c) { c.curriculum = static_cast<Curriculum>(9); }, "curriculum");
  expect_field_refused(
      FloConfig{}, [](FloConfig& c) { c.architecture = static_cast<GoalArchitecture>(9); }, "architecture");
  expect_field_refused(
      FloConfig{}, [](FloConfig& c) { c.families = {static_cast<worlds::ConceptFamily>(9)}; }, "families");
  expect_field_refused(
      FloConfig{}, [](FloConfig& c) { c.recolour_weight = -1; }, "recolour_weight");
  expect_field_refused(
      FloConfig{}, [](FloConfig& c) { c.object_zone_weight = kNan; }, "object_zone_weight");
  expect_field_refused(
      FloConfig{}, [](FloConfig& c) { c.recoloured_shapes_only = true; }, "recoloured_shapes_only");
  expect_field_refused(
      FloConfig{},
      [](FloConfig& c) {
        c.architecture = GoalArchitecture::Convnet;
        c.recolour_weight = 1;
      },
      "recolour_weight");
  expect_field_refused(
      FloConfig{}, [](FloConfig& c) { c.head = CellHead::Anchored; }, "head");  // no trunk to keep
  expect_field_refused(
      FloConfig{},
      [](FloConfig& c) {
        c.trunk = "trunk.pt";
        c.pretrain_trunk = 10;
      },
      "pretrain_trunk");
  expect_field_refused(
      FloConfig{},
      [](FloConfig& c) {
        c.architecture = GoalArchitecture::Convnet;
        c.trunk = "trunk.pt";
      },
      "trunk");
}

}  // namespace
}  // namespace intent::goals
