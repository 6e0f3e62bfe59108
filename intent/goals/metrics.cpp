#include "intent/goals/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "intent/common/error.hpp"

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

void CalibrationBins::add(const std::vector<double>& probabilities, const std::vector<int>& labels) {
  if (probabilities.size() != labels.size())
    throw Error("", "probabilities",
                "expected one per label: " + std::to_string(probabilities.size()) + " for " +
                    std::to_string(labels.size()) + " labels");
  for (std::size_t i = 0; i < probabilities.size(); ++i) {
    const double p = probabilities[i];
    if (!(p >= 0.0 && p <= 1.0))
      throw Error("", "probabilities", "expected values in [0, 1], got " + std::to_string(p) + " at " + std::to_string(i));
    const int bin = std::min(kCalibrationBins - 1, static_cast<int>(p * kCalibrationBins));
    count[bin] += 1, probability[bin] += p, successes[bin] += labels[i] == 1;
  }
}

CalibrationBins& CalibrationBins::operator+=(const CalibrationBins& other) {
  for (int b = 0; b < kCalibrationBins; ++b)
    count[b] += other.count[b], probability[b] += other.probability[b], successes[b] += other.successes[b];
  return *this;
}

int CalibrationBins::total() const { return std::accumulate(count, count + kCalibrationBins, 0); }

double CalibrationBins::expected_calibration_error() const {
  const int n = total();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  double error = 0.0;
  for (int b = 0; b < kCalibrationBins; ++b)
    error += std::abs(probability[b] - successes[b]) / n;  // n_b/n · |mean p_b − rate_b|
  return error;
}

}  // namespace intent::goals
