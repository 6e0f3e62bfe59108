// Classifier metrics against hand-computed values.

#include <gtest/gtest.h>

#include "goals/metrics.hpp"

namespace intent::goals {
namespace {

TEST(Metrics, RocAucCountsOrderedPairsAndHalvesTies) {
  EXPECT_DOUBLE_EQ(roc_auc({0.9, 0.8, 0.2, 0.1}, {1, 1, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(roc_auc({0.1, 0.2, 0.8, 0.9}, {1, 1, 0, 0}), 0.0);
  // Pairs (pos, neg): (0.8, 0.5) win, (0.8, 0.9) loss, (0.3, 0.5) loss, (0.3, 0.9) loss -> 1/4.
  EXPECT_DOUBLE_EQ(roc_auc({0.8, 0.3, 0.5, 0.9}, {1, 1, 0, 0}), 0.25);
  EXPECT_DOUBLE_EQ(roc_auc({0.5, 0.5, 0.5, 0.5}, {1, 0, 1, 0}), 0.5);  // all tied
  EXPECT_DOUBLE_EQ(roc_auc({0.7, 0.5, 0.5}, {1, 1, 0}), 0.75);         // one win, one tie
  EXPECT_DOUBLE_EQ(roc_auc({0.7, 0.5}, {1, 1}), 0.5);                  // no negatives
}

TEST(Metrics, AccuracyAndMedian) {
  EXPECT_DOUBLE_EQ(accuracy({0.9, 0.4, 0.6, 0.1}, {1, 1, 0, 0}, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  const std::vector<double> s{-3, -1, -2, -4};
  EXPECT_DOUBLE_EQ(accuracy(s, {1, 1, 0, 0}, median(s)), 0.5);  // exactly half are called positive
}

}  // namespace
}  // namespace intent::goals
