#include "intent/planning/render_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "intent/worlds/render_grid.hpp"

namespace intent::planning {
namespace {

cv::Point to_pixel(double x, double y, int px) {
  return {static_cast<int>(std::lround(x * px)), static_cast<int>(std::lround(y * px))};
}

void draw_path(cv::Mat& image, const std::vector<Pose>& path, const cv::Scalar& colour, int thickness, int px) {
  std::vector<cv::Point> points;
  for (const Pose& p : path) points.push_back(to_pixel(p.x, p.y, px));
  if (points.size() >= 2) cv::polylines(image, points, false, colour, thickness, cv::LINE_AA);
}

void draw_footprint(cv::Mat& image, const Pose& q, const Footprint& robot, const cv::Scalar& colour, int px) {
  if (robot.shape == Footprint::Shape::Disc) {
    cv::circle(image, to_pixel(q.x, q.y, px), static_cast<int>(std::lround(robot.radius * px)), colour, 1, cv::LINE_AA);
    return;
  }
  const cv::RotatedRect box(cv::Point2f(static_cast<float>(q.x * px), static_cast<float>(q.y * px)),
                            cv::Size2f(static_cast<float>(robot.width * px), static_cast<float>(robot.height * px)),
                            static_cast<float>(q.theta * 180.0 / M_PI));
  cv::Point2f corners[4];
  box.points(corners);
  for (int k = 0; k < 4; ++k) cv::line(image, corners[k], corners[(k + 1) % 4], colour, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat render_plan(const CostField& field, const worlds::GridScene& scene, const WorldPlan& plan,
                    const Footprint& robot, const std::string& title, int px) {
  const int side = scene.size * px;
  cv::Mat level(side, side, CV_64FC1);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) level.at<double>(y, x) = std::log(field.cost((x + 0.5) / px, (y + 0.5) / px));
  double lo = 0, hi = 0;
  cv::minMaxLoc(level, &lo, &hi);
  cv::Mat bytes, image;
  level.convertTo(bytes, CV_8UC1, hi > lo ? -255.0 / (hi - lo) : 0.0,
                  hi > lo ? 255.0 * hi / (hi - lo) : 128.0);  // cheap = 255
  cv::applyColorMap(bytes, image, cv::COLORMAP_VIRIDIS);
  worlds::outline_task_cells(image, scene, px);
  worlds::draw_solids(image, scene, px);
  const cv::Scalar white(255, 255, 255), orange(0, 140, 255), green(60, 200, 60), gold(0, 200, 255);
  draw_path(image, plan.plan.path, white, 2, px);
  if (plan.refined && plan.refined->refined()) {
    draw_path(image, plan.refined->path, orange, 3, px);
    if (robot.shape == Footprint::Shape::Box)
      for (std::size_t k = 0; k < plan.refined->path.size(); k += 4)
        draw_footprint(image, plan.refined->path[k], robot, orange, px);
  } else if (robot.shape == Footprint::Shape::Box) {
    for (const Pose& q : plan.plan.path) draw_footprint(image, q, robot, white, px);
  }
  draw_footprint(image, {plan.start.x(), plan.start.y(), plan.path().empty() ? 0.0 : plan.path().front().theta}, robot,
                 green, px);
  cv::circle(image, to_pixel(plan.start.x(), plan.start.y(), px), std::max(4, px / 8), green, cv::FILLED, cv::LINE_AA);
  cv::circle(image, to_pixel(plan.goal.x(), plan.goal.y(), px), std::max(5, px / 4), gold, 2, cv::LINE_AA);
  return worlds::with_caption(image, title);
}

cv::Mat render_goal_search(const worlds::TabletopScene& before, const GoalSearchResult& found) {
  constexpr int kCellPx = 40;  // 8 units: 320 px, a 5× magnified table
  const CostField flat(Eigen::VectorXd::Zero(found.plane.cells()), found.plane.size, found.plane.size);
  Footprint object;
  object.radius = worlds::kObjectRadius / kTablePxPerUnit;
  const int side = found.plane.size * kCellPx;
  auto magnified = [side](const worlds::TabletopScene& scene, const std::string& caption) {
    cv::Mat big;
    cv::resize(worlds::render_tabletop(scene), big, cv::Size(side, side), 0, 0, cv::INTER_NEAREST);
    return worlds::with_caption(big, caption);
  };
  char score[64];
  std::snprintf(score, sizeof score, "after: p(success) %.3f", found.score);
  std::vector<cv::Mat> panels{
      magnified(before, "before"), magnified(found.goal_scene, score),
      render_plan(flat, found.plane, found.plan, object,
                  found.solved() ? "the moved object's path" : "NO PATH: " + found.plan.plan.message(), kCellPx)};
  int rows = 0;
  for (const cv::Mat& p : panels) rows = std::max(rows, p.rows);
  for (cv::Mat& p : panels)
    if (p.rows < rows) cv::copyMakeBorder(p, p, 0, rows - p.rows, 0, 0, cv::BORDER_CONSTANT, cv::Scalar(255, 255, 255));
  cv::Mat out;
  cv::hconcat(panels, out);
  return out;
}

}  // namespace intent::planning
