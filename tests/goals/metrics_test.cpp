// Classifier metrics against hand-computed values.

#include <cmath>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/logistic.hpp"
#include "intent/common/rng.hpp"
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

TEST(Metrics, ExpectedCalibrationErrorAgainstHandComputedBins) {
  CalibrationBins bins;
  // Bin 0.9–1: p 0.95 twice, one success (|0.95 − 0.5| · 2/4); bin 0.1–0.2: p 0.15 twice, none (0.15 · 2/4).
  bins.add({0.95, 0.95, 0.15, 0.15}, {1, 0, 0, 0});
  EXPECT_NEAR(bins.expected_calibration_error(), 0.5 * 0.45 + 0.5 * 0.15, 1e-12);
  CalibrationBins more;
  more.add({1.0, 0.0}, {1, 0});  // p = 1 lands in the last bin; both exact
  bins += more;
  EXPECT_EQ(bins.total(), 6);
  EXPECT_NEAR(bins.expected_calibration_error(), (2 * 0.45 + 2 * 0.15) / 6, 1e-12);  // the exact ones add 0
  EXPECT_TRUE(std::isnan(CalibrationBins{}.expected_calibration_error()));
  EXPECT_THROW(bins.add({1.5}, {1}), Error);
  EXPECT_THROW(bins.add({0.5, 0.5}, {1}), Error);
}

TEST(Metrics, ACalibratedClassifierScoresNearZeroAndAnOverconfidentOneItsExcess) {
  Rng rng(4);
  std::vector<double> p, overconfident;
  std::vector<int> y;
  for (int i = 0; i < 20000; ++i) {
    p.push_back(rng.uniform());
    y.push_back(rng.uniform() < p.back());
    overconfident.push_back(p.back() < 0.5 ? 0.0 : 1.0);
  }
  CalibrationBins calibrated, sure;
  calibrated.add(p, y);
  sure.add(overconfident, y);
  EXPECT_LT(calibrated.expected_calibration_error(), 0.02);
  // Saying 0 or 1 where the truth is p: the mean of min(p, 1 − p) over uniform p, 1/4.
  EXPECT_NEAR(sure.expected_calibration_error(), 0.25, 0.02);
}

TEST(Metrics, PlattScalingRecoversAKnownMiscalibrationAndRemovesItsError) {
  // Scores whose truth is σ(0.5 z + 1): too confident and too low a threshold.
  Rng rng(8);
  std::vector<double> z, calibrated, raw;
  std::vector<int> y;
  for (int i = 0; i < 20000; ++i) {
    z.push_back(4 * rng.normal());
    y.push_back(rng.uniform() < logistic(0.5 * z.back() + 1.0));
  }
  const LogisticCalibration fit = fit_logistic_calibration(z, y);
  EXPECT_NEAR(fit.scale, 0.5, 0.03);
  EXPECT_NEAR(fit.offset, 1.0, 0.06);
  for (double v : z) raw.push_back(logistic(v)), calibrated.push_back(logistic(fit(v)));
  CalibrationBins before, after;
  before.add(raw, y);
  after.add(calibrated, y);
  EXPECT_GT(before.expected_calibration_error(), 0.1);
  EXPECT_LT(after.expected_calibration_error(), 0.02);
}

TEST(Metrics, PlattScalingStaysFiniteOnSeparatedScoresAndRefusesBackwardOnes) {
  const LogisticCalibration separated = fit_logistic_calibration({-3, -2, 2, 3}, {0, 0, 1, 1});
  EXPECT_TRUE(std::isfinite(separated.scale) && separated.scale > 0) << separated.scale;
  EXPECT_THROW(fit_logistic_calibration({3, 2, -2, -3}, {0, 0, 1, 1}), Error);
  EXPECT_THROW(fit_logistic_calibration({}, {}), Error);
  EXPECT_THROW(fit_logistic_calibration({0.0, std::nan("")}, {0, 1}), Error);
}

}  // namespace
}  // namespace intent::goals
