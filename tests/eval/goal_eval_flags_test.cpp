// What `goal eval` counts as flagged is what `goal learn` warns about: the
// posterior's explanation check and, for pictures, the prior's familiarity
// record, so that pictures from another camera are flagged and in-grammar
// goals are not.

#include <gtest/gtest.h>

#include "intent/eval/goal_eval.hpp"

namespace intent::eval {
namespace {

// The share of `method`'s rows of `family` that are flagged.
double flagged_share(const std::vector<GoalEvalRow>& rows, const std::string& method, const std::string& family) {
  double flagged = 0, n = 0;
  for (const GoalEvalRow& r : rows)
    if (r.method == method && r.family == family) flagged += r.flagged, n += 1;
  EXPECT_GT(n, 0) << method << " " << family;
  return flagged / n;
}

TEST(GoalEvalFlags, ForeignPicturesAreFlaggedByTheShippedPriorsAndHeldOutZoneGoalsAreNot) {
  GoalEvalConfig config;
  config.posterior = std::string(INTENT_SOURCE_DIR) + "/data/goals/posterior.pt";
  config.prior = std::string(INTENT_SOURCE_DIR) + "/data/goals/flo.pt";
  config.methods = {"posterior", "posterior-exact", "flo"};
  config.families = {"blurred", "recoloured", "zone"};
  config.concepts = 6;
  config.shots = {5};
  config.query = 4;
  const std::vector<GoalEvalRow> rows = evaluate_goals(config);
  // Before the familiarity record counted, the posterior flagged blurred positives half the time and
  // recoloured ones a quarter (data/goals/README.md); the record warns about both (data/goals/familiarity.md).
  for (const std::string family : {"blurred", "recoloured"}) {
    EXPECT_GE(flagged_share(rows, "posterior", family), 5.0 / 6) << family;
    EXPECT_GE(flagged_share(rows, "flo", family), 5.0 / 6) << family;
  }
  EXPECT_LE(flagged_share(rows, "posterior", "zone"), 1.0 / 6);
  EXPECT_LE(flagged_share(rows, "flo", "zone"), 1.0 / 6);
  // The generator's own objects bypass the pictures: what is flagged there is the grammar's doing alone.
  EXPECT_LE(flagged_share(rows, "posterior-exact", "recoloured"), 1.0 / 6);
}

}  // namespace
}  // namespace intent::eval
