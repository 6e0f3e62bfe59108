#pragma once
// Collision checking for the continuous (nav2d) view of a scene, by FCL: the
// scene's solid obstacles and the four borders of its plane against the
// robot's footprint. World units are cells (DESIGN §6); poses are (x, y, θ).

#include <memory>
#include <string>

#include <Eigen/Core>

#include "intent/worlds/grid_world.hpp"

namespace intent::planning {

struct Footprint {
  enum class Shape { Disc, Box } shape = Shape::Disc;
  double radius = 0.25;              ///< Disc
  double width = 0.5, height = 0.5;  ///< Box: along the robot's x and y axes
  /// "disc:R" or "box:WxH" (cells). Throws intent::Error naming `field` otherwise.
  static Footprint parse(const std::string& text, const std::string& field = "robot");
  /// Throws intent::Error naming "robot" unless the shape is a Shape and its sizes (radius, or width and
  /// height) lie in (0, 10) cells.
  void validate() const;
};

struct Pose {
  double x = 0, y = 0, theta = 0;
};

class CollisionWorld {
 public:
  /// The solids of `scene` plus walls just outside its size × size plane.
  /// Throws intent::Error as robot.validate() does.
  CollisionWorld(const worlds::GridScene& scene, const Footprint& robot);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// True when the robot at `q` touches nothing.
  bool valid(const Pose& q) const;
  /// Signed distance from the robot at `q` to the nearest obstacle (negative:
  /// penetration depth), and when not null its gradient in (x, y): the unit
  /// normal from the obstacle's nearest point to the robot's.
  double distance(const Pose& q, Eigen::Vector2d* gradient = nullptr) const;
  /// The obstacles (the scene's solids, then the 4 borders) and the signed
  /// distance from the robot at `q` to obstacle `k` in [0, obstacle_count()),
  /// with its (x, y) gradient as above: C¹ in the translation away from
  /// contact, unlike the minimum over all obstacles.
  int obstacle_count() const;
  double distance_to(int k, const Pose& q, Eigen::Vector2d* gradient = nullptr) const;
  /// True when the robot touches nothing anywhere along the straight motion
  /// a → b (θ interpolated the short way): a and b are valid, and the footprint
  /// grown by 0.01 cells touches nothing at poses close enough (at most `step`,
  /// and at most 0.02 cells of travel of any footprint point, apart) that the
  /// grown footprints cover the whole swept area. Conservative by 0.01 cells.
  bool motion_valid(const Pose& a, const Pose& b, double step = 0.05) const;

  const Footprint& robot() const { return robot_; }
  int size() const { return size_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Footprint robot_;
  int size_;
};

}  // namespace intent::planning
