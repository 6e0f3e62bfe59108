#include "goals/metrics.hpp"

#include <algorithm>
#include <numeric>

namespace intent::goals {

double roc_auc(const std::vector<double>& scores, const std::vector<int>& labels) {
  // Mann–Whitney U over ranks, with tied scores sharing their mean rank.
  const std::size_t n = scores.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  double positive_rank_sum = 0.0;
  std::size_t positives = 0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && scores[order[j]] == scores[order[i]]) ++j;
    const double rank = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k)
      if (labels[order[k]] == 1) positive_rank_sum += rank, ++positives;
    i = j;
  }
  const std::size_t negatives = n - positives;
  if (positives == 0 || negatives == 0) return 0.5;
  const double p = static_cast<double>(positives);
  return (positive_rank_sum - p * (p + 1) / 2) / (p * static_cast<double>(negatives));
}

double accuracy(const std::vector<double>& scores, const std::vector<int>& labels, double threshold) {
  if (scores.empty()) return 0.0;
  std::size_t right = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) right += (scores[i] >= threshold) == (labels[i] == 1);
  return static_cast<double>(right) / static_cast<double>(scores.size());
}

double median(std::vector<double> scores) {
  if (scores.empty()) return 0.0;
  const std::size_t mid = scores.size() / 2;
  std::nth_element(scores.begin(), scores.begin() + mid, scores.end());
  const double hi = scores[mid];
  if (scores.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(scores.begin(), scores.begin() + mid));
}

}  // namespace intent::goals
