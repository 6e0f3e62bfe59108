#pragma once
// Line charts for people: training curves, metric-vs-shots comparisons.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace intent::worlds {

struct Series {
  std::string name;
  std::vector<double> x, y;
  std::vector<double> lo, hi;  ///< optional band (e.g. a 95% CI), same length as y
};

/// A chart of `series` (each a coloured line with markers, its band shaded),
/// labelled axes with ticks, a title and a legend. Non-finite points are
/// skipped. Returns an 8-bit BGR image of width × height.
cv::Mat line_chart(const std::vector<Series>& series, const std::string& title, const std::string& x_label,
                   const std::string& y_label, bool log_x = false, int width = 720, int height = 440);

/// A trailing moving average over 1% of the points (at least 1): keeps the
/// trend of a noisy training curve readable.
std::vector<double> moving_average(const std::vector<double>& y);

}  // namespace intent::worlds
