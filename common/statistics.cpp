#include "common/statistics.hpp"

#include <cmath>

namespace intent {

std::pair<double, double> mean_ci(const std::vector<double>& v) {
  if (v.empty()) return {NAN, NAN};
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double var = 0.0;
  for (double x : v) var += (x - mean) * (x - mean);
  const double sd = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0;
  return {mean, 1.96 * sd / std::sqrt(static_cast<double>(v.size()))};
}

}  // namespace intent
