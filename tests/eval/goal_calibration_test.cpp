// goal calibrate's fit: on training concepts, it makes the shipped FLO prior's
// p(success) at K = 1 mean what it says on other concepts (held-out types),
// without changing how any concept's queries rank.

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/eval/goal_calibration.hpp"
#include "intent/eval/goal_eval.hpp"
#include "intent/goals/flo.hpp"
#include "tests/support/temp_dir.hpp"

namespace intent::eval {
namespace {

// The rows of `prior`'s flo method at K = 1 on held-out-type concepts of seed 2 (not the test protocol's 1).
std::vector<GoalEvalRow> held_out_rows(const std::string& prior) {
  GoalEvalConfig config;
  config.prior = prior;
  config.methods = {"flo"};
  config.concepts = 6;
  config.shots = {1};
  config.query = 10;
  config.seed = 2;
  return evaluate_goals(config);
}

TEST(GoalCalibration, FittedOnTrainingConceptsItCalibratesOneShotModelsOfHeldOutTypesAndKeepsTheirRanking) {
  testing::TempDir dir;
  const std::string shipped = std::string(INTENT_SOURCE_DIR) + "/data/goals/flo.pt";
  // The shipped prior without its table: what the fit starts from.
  goals::GoalClassifier::load(shipped).with_calibration({{1}, {{1.0, 0.0}}}, nullptr).save(dir.file("raw.pt"), nullptr);
  GoalCalibrationConfig config;
  config.prior = dir.file("raw.pt");
  config.concepts = 6;
  config.shots = {1, 5};
  config.query = 10;
  const std::vector<ShotCalibration> fits = fit_goal_calibration(config);
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_EQ(fits[0].shots, 1);
  EXPECT_LT(fits[0].calibration_error_after, fits[0].calibration_error_before);
  goals::GoalClassifier::load(config.prior)
      .with_calibration(calibration_table(fits), nullptr)
      .save(dir.file("calibrated.pt"), nullptr);
  const std::vector<GoalEvalRow> before = held_out_rows(dir.file("raw.pt"));
  const std::vector<GoalEvalRow> after = held_out_rows(dir.file("calibrated.pt"));
  goals::CalibrationBins pooled_before, pooled_after;
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_DOUBLE_EQ(after[i].auc, before[i].auc) << "a monotone map keeps each concept's ranking";
    pooled_before += before[i].calibration, pooled_after += after[i].calibration;
  }
  // Measured: 0.23 before, 0.09 after on 32 concepts per family (data/goals/README.md).
  EXPECT_LT(pooled_after.expected_calibration_error(), 0.6 * pooled_before.expected_calibration_error());
  config.split = "elsewhere";
  EXPECT_THROW(fit_goal_calibration(config), Error);
  config.split = "train";
  config.prior = std::string(INTENT_SOURCE_DIR) + "/data/goals/posterior.pt";
  EXPECT_THROW(fit_goal_calibration(config), Error);
}

}  // namespace
}  // namespace intent::eval
