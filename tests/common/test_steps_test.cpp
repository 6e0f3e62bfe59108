// The one test-time step rule of both learners: more steps only where the
// validation score says they help by more than its resolution.

#include <map>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/test_steps.hpp"

namespace intent {
namespace {

TEST(TestSteps, CandidatesStartAtTheTrainingCountAndStopAtTheCap) {
  EXPECT_EQ(test_step_candidates(1, 10), (std::vector<int>{1, 2, 3, 5, 10}));    // FLO's
  EXPECT_EQ(test_step_candidates(3, 50), (std::vector<int>{3, 5, 10, 20, 50}));  // MandRIL's
  EXPECT_EQ(test_step_candidates(7, 10), (std::vector<int>{7, 10}));
  EXPECT_THROW(test_step_candidates(0, 10), Error);
}

TEST(TestSteps, MoreStepsMustEarnMoreThanTheScoresResolution) {
  const auto choose = [](std::map<int, double> scores) {
    std::vector<int> candidates;
    for (const auto& [k, s] : scores) candidates.push_back(k);
    return choose_test_steps(candidates, [&](int k) { return std::pair{scores.at(k), nlohmann::json::object()}; });
  };
  EXPECT_EQ(choose({{1, 0.80}, {2, 0.85}, {3, 0.84}}).steps, 2);
  EXPECT_EQ(choose({{1, 0.80}, {2, 0.8005}, {3, 0.8009}}).steps, 1);  // gains within 0.001: the fewer steps
  EXPECT_EQ(choose({{1, 0.80}, {2, 0.8005}, {3, 0.8011}}).steps, 3);  // measured from the count kept
  EXPECT_EQ(choose({{3, -0.05}, {5, -0.04}, {10, -0.06}}).steps, 5);  // −median EVD: lower EVD wins
  const TestStepChoice c = choose({{1, 0.7}, {2, 0.9}});
  ASSERT_EQ(c.scores.size(), 2u);
  EXPECT_EQ(c.scores[1].at("steps"), 2);
  EXPECT_DOUBLE_EQ(c.scores[1].at("score").get<double>(), 0.9);
  EXPECT_THROW(choose_test_steps({}, [](int) { return std::pair{0.0, nlohmann::json::object()}; }), Error);
}

}  // namespace
}  // namespace intent
