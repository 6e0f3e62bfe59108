// The summaries every report prints: checked against hand-computed values and
// published t quantiles.

#include <cmath>

#include <gtest/gtest.h>

#include "intent/common/rng.hpp"
#include "intent/common/statistics.hpp"

namespace intent {
namespace {

TEST(StudentT, MatchesPublishedQuantiles) {
  // Two-sided 95% critical values, t_{0.975, df}, from standard tables.
  const std::pair<double, double> table[] = {{1, 12.7062047362}, {2, 4.3026527297},   {3, 3.1824463053},
                                             {4, 2.7764451052},  {9, 2.2621571628},   {15, 2.1314495456},
                                             {31, 2.0395134464}, {1000, 1.9623390808}};
  for (const auto& [df, t] : table) EXPECT_NEAR(student_t_quantile(0.975, df), t, 1e-8) << "df " << df;
  EXPECT_NEAR(student_t_quantile(0.995, 5), 4.0321429836, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.025, 4), -2.7764451052, 1e-8);  // symmetric
  EXPECT_NEAR(student_t_quantile(0.5, 7), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(student_t_quantile(1.0, 3)));
  EXPECT_TRUE(std::isnan(student_t_quantile(0.9, 0)));
}

TEST(MeanCi, UsesTheSampleSdAndTheTQuantile) {
  // {1, 2, 3, 4}: mean 2.5, sample sd sqrt(5/3), n = 4: half-width t_{0.975,3} · sd / 2.
  const auto [mean, half] = mean_ci({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(mean, 2.5);
  EXPECT_NEAR(half, 3.1824463053 * std::sqrt(5.0 / 3.0) / 2.0, 1e-9);
  // For small n the normal 1.96 would be far too narrow; for large n they agree.
  std::vector<double> many;
  for (int i = 0; i < 2000; ++i) many.push_back(i % 2);
  EXPECT_NEAR(mean_ci(many).second, 1.96 * std::sqrt(0.25 * 2000 / 1999.0) / std::sqrt(2000.0), 1e-4);
  EXPECT_EQ(mean_ci({7.0}), (std::pair<double, double>{7.0, 0.0}));
  EXPECT_TRUE(std::isnan(mean_ci({}).first));
}

TEST(Quantile, InterpolatesBetweenOrderStatistics) {
  const std::vector<double> v{4, 1, 3, 2};  // sorted: 1 2 3 4, positions 0..3
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile(v, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 2.0), 4.0);  // clamped
  EXPECT_DOUBLE_EQ(quantile({5.0}, 0.3), 5.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

TEST(RocAuc, CountsOrderedPairsAndHalvesTies) {
  EXPECT_DOUBLE_EQ(roc_auc({0.9, 0.8, 0.2, 0.1}, {1, 1, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(roc_auc({0.1, 0.2, 0.8, 0.9}, {1, 1, 0, 0}), 0.0);
  // Pairs (pos, neg): (0.8, 0.5) win, (0.8, 0.9) loss, (0.3, 0.5) loss, (0.3, 0.9) loss -> 1/4.
  EXPECT_DOUBLE_EQ(roc_auc({0.8, 0.3, 0.5, 0.9}, {1, 1, 0, 0}), 0.25);
  EXPECT_DOUBLE_EQ(roc_auc({0.5, 0.5, 0.5, 0.5}, {1, 0, 1, 0}), 0.5);  // all tied
  EXPECT_DOUBLE_EQ(roc_auc({0.7, 0.5, 0.5}, {1, 1, 0}), 0.75);         // one win, one tie
  EXPECT_DOUBLE_EQ(roc_auc({0.7, 0.5}, {1, 1}), 0.5);                  // no negatives
}

TEST(ProportionCi, IsTheWilsonIntervalAndStaysInsideZeroOne) {
  // 8 of 10: Wilson's interval is [0.490, 0.943] (published tables).
  const auto [lo, hi] = proportion_ci(8, 10);
  EXPECT_NEAR(lo, 0.4902, 1e-4);
  EXPECT_NEAR(hi, 0.9433, 1e-4);
  // All successes: not the degenerate [1, 1] of the normal approximation.
  const auto [all_lo, all_hi] = proportion_ci(32, 32);
  EXPECT_NEAR(all_lo, 0.8928, 1e-4);
  EXPECT_NEAR(all_hi, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(proportion_ci(0, 5).first, 0.0);
  EXPECT_TRUE(std::isnan(proportion_ci(0, 0).first));
}

TEST(BootstrapMeanCi, CoversTheMeanWithTheNormalWidthAndIsDeterministic) {
  std::vector<double> v;
  Rng rng(3);
  for (int i = 0; i < 400; ++i) v.push_back(rng.uniform());
  const auto [lo, hi] = bootstrap_mean_ci(v, 4000, 11);
  const auto [mean, half] = mean_ci(v);
  EXPECT_LT(lo, mean);
  EXPECT_GT(hi, mean);
  // For a mean of 400 uniforms the bootstrap and the t interval agree closely.
  EXPECT_NEAR(hi - lo, 2 * half, 0.15 * 2 * half);
  EXPECT_EQ(bootstrap_mean_ci(v, 4000, 11), (std::pair<double, double>{lo, hi}));
  // Paired differences that are all negative give an interval below zero.
  EXPECT_LT(bootstrap_mean_ci({-1.0, -0.5, -2.0, -0.1}).second, 0.0);
  EXPECT_TRUE(std::isnan(bootstrap_mean_ci({}).first));
}

}  // namespace
}  // namespace intent
