#include "intent/goals/metrics.hpp"

#include <algorithm>
#include <numeric>

namespace intent::goals {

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
