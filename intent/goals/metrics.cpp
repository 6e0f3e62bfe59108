#include "intent/goals/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "intent/common/error.hpp"
#include "intent/common/logistic.hpp"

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
      throw Error("", "probabilities",
                  "expected values in [0, 1], got " + std::to_string(p) + " at " + std::to_string(i));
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

namespace {

// The negative log-likelihood of the smoothed targets under σ(a z + b).
double calibration_loss(const std::vector<double>& z, const std::vector<double>& target, double a, double b) {
  double loss = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double u = a * z[i] + b;
    loss += target[i] * softplus(-u) + (1.0 - target[i]) * softplus(u);
  }
  return loss;
}

}  // namespace

LogisticCalibration fit_logistic_calibration(const std::vector<double>& log_odds, const std::vector<int>& labels) {
  if (log_odds.empty() || log_odds.size() != labels.size())
    throw Error("", "log_odds",
                "expected one score per label and at least one, got " + std::to_string(log_odds.size()) + " for " +
                    std::to_string(labels.size()) + " labels");
  double positives = 0;
  for (std::size_t i = 0; i < log_odds.size(); ++i) {
    if (!std::isfinite(log_odds[i]))
      throw Error("", "log_odds", "expected finite scores, got one at " + std::to_string(i));
    positives += labels[i] == 1;
  }
  const double negatives = static_cast<double>(labels.size()) - positives;
  const double hi = (positives + 1) / (positives + 2), lo = 1 / (negatives + 2);
  std::vector<double> target;
  for (int y : labels) target.push_back(y == 1 ? hi : lo);
  double a = 1.0, b = 0.0, loss = calibration_loss(log_odds, target, a, b);
  for (int iteration = 0; iteration < 100; ++iteration) {
    double ga = 0, gb = 0, haa = 0, hab = 0, hbb = 0;
    for (std::size_t i = 0; i < log_odds.size(); ++i) {
      const double p = logistic(a * log_odds[i] + b), r = p - target[i], w = p * (1 - p), z = log_odds[i];
      ga += r * z, gb += r, haa += w * z * z, hab += w * z, hbb += w;
    }
    // Newton's step on the 2 × 2 system, a tiny ridge keeping it invertible where every p saturates.
    haa += 1e-12, hbb += 1e-12;
    const double det = haa * hbb - hab * hab;
    const double da = (hbb * ga - hab * gb) / det, db = (haa * gb - hab * ga) / det;
    double step = 1.0, next = calibration_loss(log_odds, target, a - da, b - db);
    while (!(next <= loss) && step > 1e-10)
      step *= 0.5, next = calibration_loss(log_odds, target, a - step * da, b - step * db);
    if (!(next <= loss)) break;
    a -= step * da, b -= step * db;
    const bool converged = loss - next <= 1e-12 * std::max(1.0, loss);
    loss = next;
    if (converged) break;
  }
  if (!(a > 0) || !std::isfinite(b))
    throw Error(
        "", "log_odds",
        "expected scores that rank positives above negatives: the calibration's scale came out " + std::to_string(a));
  return {a, b};
}

}  // namespace intent::goals
