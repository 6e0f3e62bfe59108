// Every configuration of the evaluation protocols validates itself (validate() names the first bad
// field), per class of field: a range, finiteness, an enum; and the protocols call it before they load
// or draw anything.

#include <limits>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/eval/deep_irl_eval.hpp"
#include "intent/eval/goal_calibration.hpp"
#include "intent/eval/goal_eval.hpp"
#include "intent/eval/goal_plan_eval.hpp"
#include "intent/eval/irl_eval.hpp"
#include "intent/eval/plan_eval.hpp"
#include "tests/support/option_fields.hpp"

namespace intent::eval {
namespace {

using testing::expect_field_refused;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

IrlEvalConfig linear_only() {
  IrlEvalConfig c;
  c.methods = {"linear"};  // no model file needed
  return c;
}

TEST(IrlEvalConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.grid = 2; }, "grid");
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.shots = {65}; }, "shots");
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.shots = {}; }, "shots");
  expect_field_refused(  // MDP tasks exist only in task sets
      linear_only(), [](IrlEvalConfig& c) { c.family = irl::mandril::TaskFamily::Mdp; }, "family");
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.tuning_tasks = 0; }, "tuning_tasks");
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.risk = kInf; }, "risk");
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.prior_precision = kNan; }, "prior_precision");
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.family = static_cast<irl::mandril::TaskFamily>(5); }, "family");
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.counts = static_cast<worlds::ObjectCounts>(5); }, "counts");
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.methods = {"mandril"}; }, "prior");
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.rationality = kNan; }, "rationality");
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.slip = 1.0; }, "slip");
  expect_field_refused(
      linear_only(), [](IrlEvalConfig& c) { c.demonstrator = static_cast<irl::ExpertKind>(5); }, "demonstrator");
}

TEST(AdaptedRewardsOptions, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      AdaptedRewardsOptions{}, [](AdaptedRewardsOptions& o) { o.prior_precision = -1; }, "prior_precision");
  expect_field_refused(
      AdaptedRewardsOptions{}, [](AdaptedRewardsOptions& o) { o.prior_precision = kInf; }, "prior_precision");
}

TEST(DeepIrlEvalConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      DeepIrlEvalConfig{}, [](DeepIrlEvalConfig& c) { c.size = 3; }, "size");
  expect_field_refused(
      DeepIrlEvalConfig{}, [](DeepIrlEvalConfig& c) { c.demos = {0}; }, "demos");
  expect_field_refused(
      DeepIrlEvalConfig{}, [](DeepIrlEvalConfig& c) { c.l2_grid = {kNan}; }, "l2_grid");
  expect_field_refused(
      DeepIrlEvalConfig{}, [](DeepIrlEvalConfig& c) { c.hidden = {0}; }, "hidden");
  expect_field_refused(
      DeepIrlEvalConfig{}, [](DeepIrlEvalConfig& c) { c.test_worlds = 0; }, "test_worlds");
  DeepIrlEvalConfig bad;
  bad.max_iterations = -1;
  EXPECT_THROW(evaluate_deep_irl(bad, {}), Error);
}

PlanEvalConfig plan_config() {
  PlanEvalConfig c;
  c.tasks.prior = "a-prior.pt";  // never read: validate() checks settings, not files
  return c;
}

TEST(PlanEvalConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      plan_config(), [](PlanEvalConfig& c) { c.shots = 0; }, "shots");
  expect_field_refused(
      plan_config(), [](PlanEvalConfig& c) { c.walls = -1; }, "walls");
  expect_field_refused(
      plan_config(), [](PlanEvalConfig& c) { c.risks = {}; }, "risks");
  expect_field_refused(
      plan_config(),
      [](PlanEvalConfig& c) {
        c.risks = {0, kNan};
      },
      "risks");
  expect_field_refused(
      plan_config(), [](PlanEvalConfig& c) { c.prior_precision = -1; }, "prior_precision");
  expect_field_refused(
      plan_config(), [](PlanEvalConfig& c) { c.plan.time_s = 0; }, "time_s");
  expect_field_refused(
      plan_config(), [](PlanEvalConfig& c) { c.plan.planner = static_cast<planning::Planner>(99); }, "planner");
  expect_field_refused(
      plan_config(), [](PlanEvalConfig& c) { c.tasks.prior.clear(); }, "prior");
  PlanEvalConfig bad = plan_config();
  bad.walls = -3;
  // Refused before the prior file (which does not exist) is read.
  testing::expect_refused_naming([&] { evaluate_plans(bad); }, "walls", "evaluated with -3 walls");
}

TEST(GoalPlanEvalConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      GoalPlanEvalConfig{}, [](GoalPlanEvalConfig& c) { c.families = {}; }, "families");
  expect_field_refused(
      GoalPlanEvalConfig{}, [](GoalPlanEvalConfig& c) { c.families = {static_cast<worlds::ConceptFamily>(9)}; },
      "families");
  expect_field_refused(
      GoalPlanEvalConfig{}, [](GoalPlanEvalConfig& c) { c.split = static_cast<worlds::ConceptSplit>(9); }, "split");
  expect_field_refused(
      GoalPlanEvalConfig{}, [](GoalPlanEvalConfig& c) { c.shots = 0; }, "shots");
  expect_field_refused(
      GoalPlanEvalConfig{}, [](GoalPlanEvalConfig& c) { c.search.jitter_px = kNan; }, "jitter_px");
}

GoalEvalConfig pixel_only() {
  GoalEvalConfig c;
  c.methods = {"pixel"};
  return c;
}

TEST(GoalEvalConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      pixel_only(), [](GoalEvalConfig& c) { c.shots = {51}; }, "shots");
  expect_field_refused(
      pixel_only(), [](GoalEvalConfig& c) { c.head_lr = kNan; }, "head_lr");
  expect_field_refused(
      pixel_only(), [](GoalEvalConfig& c) { c.families = {"beside"}; }, "families");
  expect_field_refused(
      pixel_only(), [](GoalEvalConfig& c) { c.families = {"zone-size"}; }, "families");
  expect_field_refused(
      pixel_only(), [](GoalEvalConfig& c) { c.conjunction_log_prior = 0.5; }, "conjunction_log_prior");
  expect_field_refused(
      pixel_only(), [](GoalEvalConfig& c) { c.methods = {"flo"}; }, "prior");
}

TEST(GoalCalibrationConfig, ValidateNamesTheFieldOfEachClassOfBadValue) {
  GoalCalibrationConfig ok;
  ok.prior = "flo.pt";
  expect_field_refused(
      ok, [](GoalCalibrationConfig& c) { c.prior.clear(); }, "prior");
  expect_field_refused(
      ok, [](GoalCalibrationConfig& c) { c.split = "validation"; }, "split");
  expect_field_refused(
      ok,
      [](GoalCalibrationConfig& c) {
        c.shots = {5, 5};
      },
      "shots");
  expect_field_refused(
      ok, [](GoalCalibrationConfig& c) { c.shots = {0}; }, "shots");
  expect_field_refused(
      ok, [](GoalCalibrationConfig& c) { c.concepts = 0; }, "concepts");
  expect_field_refused(
      ok, [](GoalCalibrationConfig& c) { c.query = 0; }, "query");
}

}  // namespace
}  // namespace intent::eval
