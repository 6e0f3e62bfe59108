// Rendering tabletop scenes: wood, zones, anti-aliased objects, lighting.

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "intent/worlds/tabletop.hpp"

namespace intent::worlds {
namespace {

const cv::Vec3f kColours[kTabletopColours] = {{40, 40, 220},  {60, 190, 60},  {220, 90, 40},  {40, 220, 235},
                                              {200, 60, 200}, {220, 210, 60}, {30, 140, 255}, {245, 245, 245}};
const cv::Vec3f kZoneBgr[kZoneColours] = {{150, 150, 235}, {150, 225, 150}, {235, 185, 150}, {150, 230, 235}};

constexpr int kSuper = 4;  // supersampling factor of object drawing

std::vector<cv::Point> polygon(int sides, double radius, double phase, double cx, double cy, double inner = 0.0) {
  std::vector<cv::Point> p;
  const int n = inner > 0 ? 2 * sides : sides;
  for (int k = 0; k < n; ++k) {
    const double r = (inner > 0 && k % 2 == 1) ? inner : radius;
    const double a = phase + 2.0 * M_PI * k / n;
    p.emplace_back(static_cast<int>(std::lround(cx + r * std::cos(a))),
                   static_cast<int>(std::lround(cy + r * std::sin(a))));
  }
  return p;
}

// Draws `shape` filled with `value` into `img` (at kSuper×) centred at (cx, cy).
void draw_shape(cv::Mat& img, TableShape shape, double cx, double cy, const cv::Scalar& value) {
  const double R = kObjectRadius * kSuper;
  const cv::Point c(static_cast<int>(std::lround(cx)), static_cast<int>(std::lround(cy)));
  auto fill = [&](const std::vector<cv::Point>& pts) {
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, value, cv::LINE_8);
  };
  switch (shape) {
    case TableShape::Circle:
      cv::circle(img, c, static_cast<int>(R), value, cv::FILLED);
      break;
    case TableShape::Ring:
      cv::circle(img, c, static_cast<int>(0.78 * R), value, static_cast<int>(0.45 * R));
      break;
    case TableShape::Square:
      fill(polygon(4, 1.2 * R, M_PI / 4, cx, cy));
      break;
    case TableShape::Triangle:
      fill(polygon(3, 1.15 * R, -M_PI / 2, cx, cy + 0.15 * R));
      break;
    case TableShape::Diamond:
      fill(polygon(4, 1.15 * R, 0.0, cx, cy));
      break;
    case TableShape::Cross:
      cv::rectangle(img, cv::Point(c.x - static_cast<int>(R), c.y - static_cast<int>(0.35 * R)),
                    cv::Point(c.x + static_cast<int>(R), c.y + static_cast<int>(0.35 * R)), value, cv::FILLED);
      cv::rectangle(img, cv::Point(c.x - static_cast<int>(0.35 * R), c.y - static_cast<int>(R)),
                    cv::Point(c.x + static_cast<int>(0.35 * R), c.y + static_cast<int>(R)), value, cv::FILLED);
      break;
    case TableShape::Hexagon:
      fill(polygon(6, 1.05 * R, 0.0, cx, cy));
      break;
    case TableShape::Star:
      fill(polygon(5, 1.25 * R, -M_PI / 2, cx, cy, 0.5 * R));
      break;
  }
}

// Blends one object into `image` (CV_32FC3, 64×64): drawn at 4× in a small
// patch with its coverage mask, area-resampled, composited.
void blend_object(cv::Mat& image, const TableObject& o) {
  check_object_type(o.type);
  constexpr int half = 7, size = 2 * half;  // 14 px patch around the centre
  const int ox = static_cast<int>(std::floor(o.x)) - half, oy = static_cast<int>(std::floor(o.y)) - half;
  const double cx = (o.x - ox) * kSuper, cy = (o.y - oy) * kSuper;
  cv::Mat colour(size * kSuper, size * kSuper, CV_32FC3, cv::Scalar::all(0));
  cv::Mat mask(size * kSuper, size * kSuper, CV_32F, cv::Scalar(0));
  const cv::Vec3f bgr = kColours[colour_of(o.type)];
  const TableShape shape = shape_of(o.type);
  draw_shape(colour, shape, cx, cy, cv::Scalar(bgr[0] * 0.55, bgr[1] * 0.55, bgr[2] * 0.55));  // a darker rim
  draw_shape(mask, shape, cx, cy, cv::Scalar(1.0));
  // The fill, shrunk by a rim: the same shape drawn about 1 px smaller.
  cv::Mat inner(size * kSuper, size * kSuper, CV_32F, cv::Scalar(0));
  cv::erode(mask, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
  colour.setTo(cv::Scalar(bgr[0], bgr[1], bgr[2]), inner > 0.5f);
  cv::Mat small_colour, small_mask;
  cv::resize(colour, small_colour, cv::Size(size, size), 0, 0, cv::INTER_AREA);  // premultiplied by coverage
  cv::resize(mask, small_mask, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  for (int y = 0; y < size; ++y) {
    const int iy = oy + y;
    if (iy < 0 || iy >= image.rows) continue;
    for (int x = 0; x < size; ++x) {
      const int ix = ox + x;
      if (ix < 0 || ix >= image.cols) continue;
      const float m = small_mask.at<float>(y, x);
      cv::Vec3f& px = image.at<cv::Vec3f>(iy, ix);
      px = px * (1.0f - m) + small_colour.at<cv::Vec3f>(y, x);
    }
  }
}

// Fraction of pixel [p, p+1) covered by the interval [a, b].
double coverage(int p, double a, double b) {
  return std::clamp(std::min(b, p + 1.0) - std::max(a, double(p)), 0.0, 1.0);
}

}  // namespace

cv::Mat render_tabletop(const TabletopScene& scene) {
  constexpr int N = kTabletopPx;
  cv::Mat image(N, N, CV_32FC3);
  // Wood: grain stripes bent by a slow wave, with a little per-pixel noise.
  Rng rng = Rng(scene.seed).split(0x7ab1e);
  const double phase = 2 * M_PI * rng.uniform(), bend = 2 * M_PI * rng.uniform();
  const double period = 5.0 + 4.0 * rng.uniform(), tone = 0.9 + 0.2 * rng.uniform();
  for (int y = 0; y < N; ++y)
    for (int x = 0; x < N; ++x) {
      const double grain = std::sin(2 * M_PI * (y + 2.5 * std::sin(2 * M_PI * x / 48.0 + bend)) / period + phase);
      const double g = tone * (1.0 + 0.07 * grain + 0.05 * (rng.uniform() - 0.5));
      image.at<cv::Vec3f>(y, x) = cv::Vec3f(62, 105, 148) * static_cast<float>(g);
    }
  for (const TableZone& z : scene.zones) {
    check_zone_colour(z.colour);
    const cv::Vec3f c = kZoneBgr[z.colour];
    for (int y = std::max(0, int(z.y0)); y < std::min(N, int(z.y1) + 1); ++y)
      for (int x = std::max(0, int(z.x0)); x < std::min(N, int(z.x1) + 1); ++x) {
        const float m = static_cast<float>(0.9 * coverage(x, z.x0, z.x1) * coverage(y, z.y0, z.y1));
        cv::Vec3f& px = image.at<cv::Vec3f>(y, x);
        px = px * (1.0f - m) + c * m;
      }
  }
  for (const TableObject& o : scene.objects) blend_object(image, o);
  cv::Mat out(N, N, CV_8UC3);
  for (int y = 0; y < N; ++y)
    for (int x = 0; x < N; ++x) {
      const double gain =
          scene.brightness * (1.0 + scene.light_x * (x - N / 2.0) / N + scene.light_y * (y - N / 2.0) / N);
      const cv::Vec3f v = image.at<cv::Vec3f>(y, x) * static_cast<float>(gain);
      out.at<cv::Vec3b>(y, x) =
          cv::Vec3b(cv::saturate_cast<uchar>(v[0]), cv::saturate_cast<uchar>(v[1]), cv::saturate_cast<uchar>(v[2]));
    }
  return out;
}

}  // namespace intent::worlds
