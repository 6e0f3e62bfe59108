#pragma once
// Classifier metrics on a labelled set of scores (higher = more likely a success).

#include <vector>

namespace intent::goals {

/// The probability that a random positive scores above a random negative
/// (ties count 1/2): the area under the ROC curve. `labels` are 0 or 1, same
/// length as `scores`; 0.5 when either class is empty.
double roc_auc(const std::vector<double>& scores, const std::vector<int>& labels);

/// Fraction of items with (score >= threshold) == label.
double accuracy(const std::vector<double>& scores, const std::vector<int>& labels, double threshold);

/// The median of `scores`: the threshold that calls half of a balanced set positive.
double median(std::vector<double> scores);

}  // namespace intent::goals
