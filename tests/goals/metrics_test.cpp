// Classifier metrics against hand-computed values.

#include <gtest/gtest.h>

#include "intent/goals/metrics.hpp"

namespace intent::goals {
namespace {

TEST(Metrics, AccuracyAndMedian) {
  EXPECT_DOUBLE_EQ(accuracy({0.9, 0.4, 0.6, 0.1}, {1, 1, 0, 0}, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  const std::vector<double> s{-3, -1, -2, -4};
  EXPECT_DOUBLE_EQ(accuracy(s, {1, 1, 0, 0}, median(s)), 0.5);  // exactly half are called positive
}

}  // namespace
}  // namespace intent::goals
