#pragma once
// Classifier metrics on a labelled set of scores (higher = more likely a success).

#include <vector>

#include "intent/common/statistics.hpp"  // roc_auc

namespace intent::goals {

/// Fraction of items with (score >= threshold) == label.
double accuracy(const std::vector<double>& scores, const std::vector<int>& labels, double threshold);

/// The median of `scores`: the threshold that calls half of a balanced set positive.
double median(std::vector<double> scores);

}  // namespace intent::goals
