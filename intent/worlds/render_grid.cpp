#include "intent/worlds/render_grid.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "intent/common/error.hpp"
#include "intent/worlds/sprites.hpp"

namespace intent::worlds {
namespace {

const cv::Scalar kTerrainColours[] = {{80, 160, 95}, {70, 110, 150}, {140, 200, 220}, {150, 150, 150}};
const cv::Scalar kObjectColours[] = {{200, 60, 40},  {40, 40, 200},   {200, 200, 40}, {160, 40, 160},
                                     {40, 160, 220}, {240, 240, 240}, {30, 30, 30},   {100, 200, 60}};
const cv::Scalar kGold{0, 200, 255};
const cv::Scalar kRed{30, 30, 230};
const cv::Scalar kWhite{255, 255, 255};
const cv::Scalar kInk{40, 40, 40};

cv::Point centre(int cell, int cols, int px) { return {(cell % cols) * px + px / 2, (cell / cols) * px + px / 2}; }

void draw_object(cv::Mat& img, cv::Point c, int type, int px) {
  const cv::Scalar colour = kObjectColours[type % 8];
  const int r = px * 3 / 10;
  switch ((type / 8) % 4) {  // shape varies once the colours run out
    case 0:
      cv::circle(img, c, r, colour, cv::FILLED, cv::LINE_AA);
      break;
    case 1:
      cv::rectangle(img, c - cv::Point(r, r), c + cv::Point(r, r), colour, cv::FILLED, cv::LINE_AA);
      break;
    case 2: {
      const std::vector<cv::Point> tri{{c.x, c.y - r}, {c.x + r, c.y + r}, {c.x - r, c.y + r}};
      cv::fillConvexPoly(img, tri, colour, cv::LINE_AA);
      break;
    }
    default: {
      const std::vector<cv::Point> dia{{c.x, c.y - r}, {c.x + r, c.y}, {c.x, c.y + r}, {c.x - r, c.y}};
      cv::fillConvexPoly(img, dia, colour, cv::LINE_AA);
    }
  }
  const std::string label = std::to_string(type);
  const double scale = px / 80.0;
  int base = 0;
  const cv::Size size = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
  const double luminance = 0.114 * colour[0] + 0.587 * colour[1] + 0.299 * colour[2];
  cv::putText(img, label, c + cv::Point(-size.width / 2, size.height / 2), cv::FONT_HERSHEY_SIMPLEX, scale,
              luminance > 140 ? kInk : kWhite, 1, cv::LINE_AA);
}

std::string task_caption(const GridScene& scene) {
  std::string caption = scene.family + (scene.split.empty() ? "" : " (" + scene.split + ")") + " " +
                        std::to_string(scene.size) + "x" + std::to_string(scene.size) + " seed " +
                        std::to_string(scene.seed);
  if (!scene.task) return caption;
  const GridTask& t = *scene.task;
  auto name = [&](int type) {
    return scene.family == "sprite" ? describe_sprite(type) + " (" + std::to_string(type) + ")" : std::to_string(type);
  };
  return caption + "  goal " + name(t.goal_type) + "  obstacles " + name(t.obstacle_types[0]) + ", " +
         name(t.obstacle_types[1]) + "  prefers " + scene.terrain_names[t.preferred_terrain];
}

cv::Mat render_sprite_scene(const GridScene& scene, int px) {
  static const SpriteRenderer renderer(10);
  const int zoom = std::max(1, px / renderer.cell_px());
  cv::Mat big;
  cv::resize(renderer.render(scene), big, cv::Size(), zoom, zoom, cv::INTER_NEAREST);
  draw_solids(big, scene, renderer.cell_px() * zoom);  // for people only: the model's view has no solids
  return with_caption(big, task_caption(scene));
}

}  // namespace

void outline_task_cells(cv::Mat& img, const GridScene& scene, int px) {
  for (int c : goal_cells(scene))
    cv::circle(img, centre(c, scene.size, px), px * 9 / 20, kGold, std::max(2, px / 16), cv::LINE_AA);
  for (int c : obstacle_cells(scene)) {
    const cv::Point o((c % scene.size) * px + 2, (c / scene.size) * px + 2);
    cv::rectangle(img, o, o + cv::Point(px - 5, px - 5), kRed, std::max(2, px / 20), cv::LINE_AA);
  }
}

cv::Mat with_caption(const cv::Mat& body, const std::string& text) {
  constexpr double kScale = 0.45;
  constexpr int kLine = 18;
  std::vector<std::string> lines{""};
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    const std::string joined = lines.back().empty() ? word : lines.back() + " " + word;
    int base = 0;
    if (!lines.back().empty() &&
        cv::getTextSize(joined, cv::FONT_HERSHEY_SIMPLEX, kScale, 1, &base).width > body.cols - 12)
      lines.push_back(word);
    else
      lines.back() = joined;
  }
  cv::Mat out(body.rows + 10 + kLine * static_cast<int>(lines.size()), body.cols, CV_8UC3, kWhite);
  body.copyTo(out(cv::Rect(0, 0, body.cols, body.rows)));
  for (std::size_t i = 0; i < lines.size(); ++i)
    cv::putText(out, lines[i], {6, body.rows + 18 + kLine * static_cast<int>(i)}, cv::FONT_HERSHEY_SIMPLEX, kScale,
                kInk, 1, cv::LINE_AA);
  return out;
}

cv::Mat render_scene(const GridScene& scene, int px) {
  if (scene.family == "sprite") return render_sprite_scene(scene, px);
  const int n = scene.size;
  cv::Mat img(n * px, n * px, CV_8UC3);
  for (int c = 0; c < scene.cells(); ++c) {
    const cv::Rect cell((c % n) * px, (c / n) * px, px, px);
    img(cell).setTo(kTerrainColours[scene.terrain[c] % 4]);
  }
  for (int i = 0; i <= n; ++i) {
    cv::line(img, {i * px, 0}, {i * px, n * px}, cv::Scalar(60, 60, 60), 1);
    cv::line(img, {0, i * px}, {n * px, i * px}, cv::Scalar(60, 60, 60), 1);
  }
  for (int c = 0; c < scene.cells(); ++c)
    if (scene.object[c] >= 0) draw_object(img, centre(c, n, px), scene.object[c], px);
  if (scene.task) outline_task_cells(img, scene, px);
  draw_solids(img, scene, px);
  return with_caption(img, task_caption(scene));
}

void draw_solids(cv::Mat& image, const GridScene& scene, int px) {
  const cv::Scalar charcoal(45, 45, 50);
  for (const Solid& s : scene.solids) {
    const cv::Point2f centre(static_cast<float>(s.x * px), static_cast<float>(s.y * px));
    if (s.shape == Solid::Shape::Disc) {
      cv::circle(image, centre, static_cast<int>(std::lround(s.radius * px)), charcoal, cv::FILLED, cv::LINE_AA);
      continue;
    }
    const cv::RotatedRect box(centre, cv::Size2f(static_cast<float>(s.width * px), static_cast<float>(s.height * px)),
                              static_cast<float>(s.angle * 180.0 / M_PI));
    cv::Point2f corners[4];
    box.points(corners);
    std::vector<cv::Point> polygon(corners, corners + 4);
    cv::fillConvexPoly(image, polygon, charcoal, cv::LINE_AA);
  }
}

void draw_trajectories(cv::Mat& image, const Demonstrations& demos, int cols) {
  const int px = image.cols / cols;
  const int K = static_cast<int>(demos.trajectories.size());
  for (int k = 0; k < K; ++k) {
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(static_cast<double>((k * 47) % 180), 230, 255)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b v = bgr.at<cv::Vec3b>(0, 0);
    const cv::Scalar colour(v[0], v[1], v[2]);
    // Offset each trajectory a little so that shared cells show every line.
    const cv::Point offset((k % 5 - 2) * px / 14, (k / 5 % 5 - 2) * px / 14);
    std::vector<cv::Point> points;
    for (int s : demos.trajectories[k].states) points.push_back(centre(s, cols, px) + offset);
    cv::polylines(image, points, false, colour, std::max(2, px / 16), cv::LINE_AA);
    cv::circle(image, points.front(), px / 8, colour, cv::FILLED, cv::LINE_AA);
    cv::circle(image, points.back(), px / 6, colour, 2, cv::LINE_AA);
  }
}

cv::Mat render_reward(const Eigen::VectorXd& values, int rows, int cols, const GridScene* scene,
                      const std::string& title, const Demonstrations* demos, int px) {
  if (rows < 1 || cols < 1 || static_cast<Eigen::Index>(rows) * cols != values.size())
    throw Error("", "reward",
                "cannot lay " + std::to_string(values.size()) + " values out as " + std::to_string(rows) + "x" +
                    std::to_string(cols) + " cells");
  px = std::max(px, 160 / rows);  // thin layouts (a corridor) still get a readable colour bar
  const double lo = values.minCoeff(), hi = values.maxCoeff();
  const double span = hi > lo ? hi - lo : 1.0;
  cv::Mat level(rows, cols, CV_8UC1);
  for (int i = 0; i < rows * cols; ++i)
    level.at<unsigned char>(i / cols, i % cols) = static_cast<unsigned char>(255.0 * (values[i] - lo) / span);
  cv::Mat small, heat;
  cv::applyColorMap(level, small, cv::COLORMAP_VIRIDIS);
  cv::resize(small, heat, cv::Size(cols * px, rows * px), 0, 0, cv::INTER_NEAREST);
  if (scene && scene->size == cols && scene->size == rows) {
    if (scene->task) outline_task_cells(heat, *scene, px);
    draw_solids(heat, *scene, px);
  }
  if (demos) draw_trajectories(heat, *demos, cols);

  constexpr int kBar = 70;
  cv::Mat out(heat.rows, heat.cols + kBar, CV_8UC3, kWhite);
  heat.copyTo(out(cv::Rect(0, 0, heat.cols, heat.rows)));
  cv::Mat ramp(256, 1, CV_8UC1), bar;
  for (int i = 0; i < 256; ++i) ramp.at<unsigned char>(i, 0) = static_cast<unsigned char>(255 - i);
  cv::applyColorMap(ramp, bar, cv::COLORMAP_VIRIDIS);
  cv::resize(bar, bar, cv::Size(16, heat.rows - 20), 0, 0, cv::INTER_LINEAR);
  bar.copyTo(out(cv::Rect(heat.cols + 8, 10, 16, heat.rows - 20)));
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", hi);
  cv::putText(out, text, {heat.cols + 27, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  std::snprintf(text, sizeof text, "%.3g", lo);
  cv::putText(out, text, {heat.cols + 27, heat.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  return with_caption(out, title);
}

}  // namespace intent::worlds
