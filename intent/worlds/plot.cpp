#include "intent/worlds/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace intent::worlds {
namespace {

const cv::Scalar kPalette[] = {{180, 119, 31}, {14, 127, 255},  {44, 160, 44},
                               {40, 39, 214},  {189, 103, 148}, {75, 86, 140}};
const cv::Scalar kInk{40, 40, 40};

std::string tick_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

cv::Mat line_chart(const std::vector<Series>& series, const std::string& title, const std::string& x_label,
                   const std::string& y_label, bool log_x, int width, int height) {
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 70, right = 170, top = 40, bottom = 55;
  const cv::Rect plot(left, top, width - left - right, height - top - bottom);
  auto fx = [&](double x) { return log_x ? std::log2(std::max(x, 1e-300)) : x; };
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : series)
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i]) || !std::isfinite(s.x[i])) continue;
      x0 = std::min(x0, fx(s.x[i])), x1 = std::max(x1, fx(s.x[i]));
      const double lo = s.lo.empty() ? s.y[i] : s.lo[i], hi = s.hi.empty() ? s.y[i] : s.hi[i];
      y0 = std::min(y0, std::min(lo, s.y[i])), y1 = std::max(y1, std::max(hi, s.y[i]));
    }
  if (!(x1 >= x0)) x0 = 0, x1 = 1;
  if (!(y1 >= y0)) y0 = 0, y1 = 1;
  if (x1 == x0) x0 -= 0.5, x1 += 0.5;
  if (y1 == y0) y0 -= 0.5, y1 += 0.5;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad, y1 += pad;
  auto px = [&](double x, double y) {
    return cv::Point(plot.x + static_cast<int>((fx(x) - x0) / (x1 - x0) * plot.width),
                     plot.y + plot.height - static_cast<int>((y - y0) / (y1 - y0) * plot.height));
  };
  cv::rectangle(img, plot, cv::Scalar(200, 200, 200), 1);
  for (int k = 0; k <= 5; ++k) {
    const double y = y0 + (y1 - y0) * k / 5;
    const int py = plot.y + plot.height - plot.height * k / 5;
    cv::line(img, {plot.x, py}, {plot.x + plot.width, py}, cv::Scalar(235, 235, 235), 1);
    cv::putText(img, tick_label(y), {4, py + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
    const double xv = x0 + (x1 - x0) * k / 5;
    const int pxv = plot.x + plot.width * k / 5;
    cv::putText(img, tick_label(log_x ? std::exp2(xv) : xv), {pxv - 10, plot.y + plot.height + 18},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  }
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const cv::Scalar colour = kPalette[k % 6];
    if (!s.lo.empty() && s.lo.size() == s.y.size()) {
      std::vector<cv::Point> band;
      for (std::size_t i = 0; i < s.y.size(); ++i)
        if (std::isfinite(s.lo[i])) band.push_back(px(s.x[i], s.lo[i]));
      for (std::size_t i = s.y.size(); i-- > 0;)
        if (std::isfinite(s.hi[i])) band.push_back(px(s.x[i], s.hi[i]));
      if (band.size() >= 3) {
        cv::Mat overlay = img.clone();
        cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{band}, colour, cv::LINE_AA);
        cv::addWeighted(overlay, 0.2, img, 0.8, 0, img);
      }
    }
    std::vector<cv::Point> line;
    for (std::size_t i = 0; i < s.y.size(); ++i)
      if (std::isfinite(s.y[i]) && std::isfinite(s.x[i])) line.push_back(px(s.x[i], s.y[i]));
    cv::polylines(img, line, false, colour, 2, cv::LINE_AA);
    if (line.size() <= 40)
      for (const cv::Point& p : line) cv::circle(img, p, 3, colour, cv::FILLED, cv::LINE_AA);
    cv::line(img, {width - right + 12, top + 12 + 20 * static_cast<int>(k)},
             {width - right + 36, top + 12 + 20 * static_cast<int>(k)}, colour, 3, cv::LINE_AA);
    cv::putText(img, s.name, {width - right + 42, top + 16 + 20 * static_cast<int>(k)}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                kInk, 1, cv::LINE_AA);
  }
  cv::putText(img, title, {left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, kInk, 1, cv::LINE_AA);
  cv::putText(img, x_label, {plot.x + plot.width / 2 - 40, height - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1,
              cv::LINE_AA);
  cv::Mat label(24, plot.height, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(label, y_label, {plot.height / 2 - 40, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1, cv::LINE_AA);
  cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
  label.copyTo(img(cv::Rect(40, plot.y, 24, plot.height)));
  return img;
}

std::vector<double> moving_average(const std::vector<double>& y) {
  const std::size_t w = std::max<std::size_t>(1, y.size() / 100);
  std::vector<double> s(y.size());
  double acc = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    acc += y[i];
    if (i >= w) acc -= y[i - w];
    s[i] = acc / static_cast<double>(std::min(i + 1, w));
  }
  return s;
}

}  // namespace intent::worlds
