#pragma once
// Classifier metrics on a labelled set of scores (higher = more likely a success).

#include <vector>

#include "intent/common/statistics.hpp"  // roc_auc

namespace intent::goals {

/// Fraction of items with (score >= threshold) == label.
double accuracy(const std::vector<double>& scores, const std::vector<int>& labels, double threshold);

/// The median of `scores`: the threshold that calls half of a balanced set positive.
double median(std::vector<double> scores);

/// Predicted probabilities of success against what happened, in kCalibrationBins equal-width bins of
/// [0, 1] (the last closed): per bin the count, the sum of the probabilities and the number of
/// successes. Bins of several sets add.
struct CalibrationBins {
  static constexpr int kCalibrationBins = 10;
  int count[kCalibrationBins] = {};
  double probability[kCalibrationBins] = {};
  double successes[kCalibrationBins] = {};

  /// Adds items (probabilities in [0, 1], labels 0 or 1, of one length). Throws intent::Error
  /// naming `probabilities` for a value outside [0, 1] or NaN, or for lengths that differ.
  void add(const std::vector<double>& probabilities, const std::vector<int>& labels);
  CalibrationBins& operator+=(const CalibrationBins& other);
  int total() const;
  /// Σ_bins (n_b / n) · |mean probability_b − success rate_b|: 0 for a calibrated classifier, up to 1;
  /// NaN for no items.
  double expected_calibration_error() const;
};

/// A monotone map of log-odds z to calibrated log-odds: scale · z + offset (scale > 0).
struct LogisticCalibration {
  double scale = 1.0, offset = 0.0;
  double operator()(double z) const { return scale * z + offset; }
};

/// Platt scaling: the scale and offset that maximise the likelihood of `labels` (0 or 1) under
/// σ(scale · z + offset), against Platt's smoothed targets ((n₊ + 1)/(n₊ + 2) for a positive,
/// 1/(n₋ + 2) for a negative), which keep the fit finite where the scores separate the labels. Newton's
/// method with a backtracking line search, from (1, 0). Throws intent::Error naming `log_odds` for no
/// items, lengths that differ, a non-finite score, or a fit whose scale is not positive (scores that
/// rank the labels backwards: no monotone calibration of them exists).
LogisticCalibration fit_logistic_calibration(const std::vector<double>& log_odds, const std::vector<int>& labels);

}  // namespace intent::goals
