#include "intent/planning/collision.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"

namespace intent::planning {
namespace {

// Planar shapes as prisms of this height around z = 0: every query is in z = 0.
constexpr double kThickness = 1.0;

// Motions are checked with the footprint grown by this much at poses close
// enough that the grown footprints cover everything the robot sweeps between
// them: a certificate for the continuous motion, not just for its samples.
constexpr double kSweepMargin = 0.01;

std::shared_ptr<fcl::CollisionGeometryd> prism(const Footprint& f, double grow = 0.0) {
  if (f.shape == Footprint::Shape::Disc) return std::make_shared<fcl::Cylinderd>(f.radius + grow, kThickness);
  return std::make_shared<fcl::Boxd>(f.width + 2 * grow, f.height + 2 * grow, kThickness);
}

fcl::Transform3d planar(double x, double y, double theta) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.translation() = fcl::Vector3d(x, y, 0.0);
  t.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

}  // namespace

Footprint Footprint::parse(const std::string& text, const std::string& field) {
  Footprint f;
  try {
    std::size_t used = 0;
    if (text.rfind("disc:", 0) == 0) {
      f.shape = Shape::Disc;
      f.radius = std::stod(text.substr(5), &used);
      if (5 + used == text.size() && f.radius > 0 && f.radius < 10) return f;
    } else if (text.rfind("box:", 0) == 0) {
      const std::string dims = text.substr(4);
      const auto cross = dims.find('x');
      if (cross != std::string::npos) {
        f.shape = Shape::Box;
        f.width = std::stod(dims.substr(0, cross), &used);
        std::size_t used_h = 0;
        f.height = std::stod(dims.substr(cross + 1), &used_h);
        if (used == cross && cross + 1 + used_h == dims.size() && f.width > 0 && f.height > 0 && f.width < 10 &&
            f.height < 10)
          return f;
      }
    }
  } catch (const std::exception&) {
  }
  throw Error("", field, "expected disc:R or box:WxH with sizes in (0, 10) cells, got '" + text + "'");
}

void Footprint::validate() const {
  const auto size_ok = [](double v) { return v > 0 && v < 10; };
  if (shape == Shape::Disc ? !size_ok(radius) : shape == Shape::Box ? !(size_ok(width) && size_ok(height)) : true)
    throw Error("", "robot", "expected a disc or a box with sizes in (0, 10) cells");
}

struct CollisionWorld::Impl {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacles;
  std::shared_ptr<fcl::CollisionGeometryd> robot, swept;  // the footprint, and grown by kSweepMargin
  double circumradius = 0.0;                              // how far a footprint point is from the centre, at most
  bool collides(const std::shared_ptr<fcl::CollisionGeometryd>& shape, const Pose& q) const;
};

bool CollisionWorld::Impl::collides(const std::shared_ptr<fcl::CollisionGeometryd>& shape, const Pose& q) const {
  const fcl::CollisionObjectd robot_object(shape, planar(q.x, q.y, q.theta));
  fcl::CollisionRequestd request;
  // Only obstacles whose bounding box meets the robot's bounding square need
  // FCL's narrow phase: a wall across the plane is far from most poses.
  const double reach = circumradius + 0.05;
  for (const auto& o : obstacles) {
    const fcl::AABBd& box = o->getAABB();
    if (q.x + reach < box.min_.x() || q.x - reach > box.max_.x() || q.y + reach < box.min_.y() ||
        q.y - reach > box.max_.y())
      continue;
    fcl::CollisionResultd result;
    if (fcl::collide(&robot_object, o.get(), request, result) > 0) return true;
  }
  return false;
}

CollisionWorld::CollisionWorld(const worlds::GridScene& scene, const Footprint& robot)
    : impl_(std::make_unique<Impl>()), robot_(robot), size_(scene.size) {
  robot.validate();
  impl_->robot = prism(robot);
  impl_->swept = prism(robot, kSweepMargin);
  impl_->circumradius =
      robot.shape == Footprint::Shape::Disc ? robot.radius : 0.5 * std::hypot(robot.width, robot.height);
  auto add = [&](std::shared_ptr<fcl::CollisionGeometryd> shape, double x, double y, double theta) {
    impl_->obstacles.push_back(std::make_unique<fcl::CollisionObjectd>(shape, planar(x, y, theta)));
    impl_->obstacles.back()->computeAABB();
  };
  for (const worlds::Solid& s : scene.solids) {
    if (s.shape == worlds::Solid::Shape::Box)
      add(std::make_shared<fcl::Boxd>(s.width, s.height, kThickness), s.x, s.y, s.angle);
    else
      add(std::make_shared<fcl::Cylinderd>(s.radius, kThickness), s.x, s.y, 0.0);
  }
  // The borders: walls 1 cell thick just outside [0, N] × [0, N].
  const double n = scene.size;
  add(std::make_shared<fcl::Boxd>(n + 2, 1.0, kThickness), n / 2, -0.5, 0.0);
  add(std::make_shared<fcl::Boxd>(n + 2, 1.0, kThickness), n / 2, n + 0.5, 0.0);
  add(std::make_shared<fcl::Boxd>(1.0, n + 2, kThickness), -0.5, n / 2, 0.0);
  add(std::make_shared<fcl::Boxd>(1.0, n + 2, kThickness), n + 0.5, n / 2, 0.0);
}

CollisionWorld::~CollisionWorld() = default;

bool CollisionWorld::valid(const Pose& q) const { return !impl_->collides(impl_->robot, q); }

int CollisionWorld::obstacle_count() const { return static_cast<int>(impl_->obstacles.size()); }

double CollisionWorld::distance_to(int k, const Pose& q, Eigen::Vector2d* gradient) const {
  const fcl::CollisionObjectd robot(impl_->robot, planar(q.x, q.y, q.theta));
  // Nearest points and signed distance; a GJK tolerance far below FCL's 1e-6
  // default so that the normal taken from the nearest points is a gradient
  // accurate enough for Ipopt and for finite-difference checks.
  fcl::DistanceRequestd request(true, true, 0.0, 0.0, 1e-10, fcl::GST_LIBCCD);
  fcl::DistanceResultd result;
  fcl::distance(&robot, impl_->obstacles.at(k).get(), request, result);
  if (gradient) {
    // From the obstacle's nearest point to the robot's; reversed when penetrating.
    const Eigen::Vector3d d = result.nearest_points[0] - result.nearest_points[1];
    const Eigen::Vector2d planar_d(d.x(), d.y());
    *gradient = planar_d.norm() > 1e-12
                    ? Eigen::Vector2d(planar_d.normalized() * (result.min_distance < 0 ? -1.0 : 1.0))
                    : Eigen::Vector2d::Zero();
  }
  return result.min_distance;
}

double CollisionWorld::distance(const Pose& q, Eigen::Vector2d* gradient) const {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < obstacle_count(); ++k) {
    Eigen::Vector2d g;
    const double d = distance_to(k, q, gradient ? &g : nullptr);
    if (d < best) {
      best = d;
      if (gradient) *gradient = g;
    }
  }
  return best;
}

bool CollisionWorld::motion_valid(const Pose& a, const Pose& b, double step) const {
  if (!valid(a) || !valid(b)) return false;
  // Between consecutive poses no footprint point moves more than 2 · kSweepMargin
  // (translation plus rotation about the centre, for a box), so the grown
  // footprints at the poses cover the swept area. `step` can only make it finer.
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const double turn = robot_.shape == Footprint::Shape::Disc ? 0.0 : std::remainder(b.theta - a.theta, 2 * M_PI);
  const double travel = length + std::abs(turn) * impl_->circumradius;
  const double spacing = std::min(std::max(step, 1e-6), 2 * kSweepMargin);
  const int n = std::max(1, static_cast<int>(std::ceil(travel / spacing)));
  for (int k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    if (impl_->collides(impl_->swept, {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.theta + s * turn})) return false;
  }
  return true;
}

}  // namespace intent::planning
