// Ipopt refinement: the program's objective gradient and constraint Jacobian
// against central differences, and refinement of a detour around a block that
// lowers the cost, stays collision-free, and falls back to the input path when
// it cannot do better.

#include <cmath>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/planning/fine_grid.hpp"
#include "intent/planning/refine.hpp"

namespace intent::planning {
namespace {

worlds::GridScene block_scene() {
  worlds::GridScene scene;
  scene.size = 8;
  worlds::Solid block;
  block.shape = worlds::Solid::Shape::Box;
  block.x = 4, block.y = 4, block.width = 1.5, block.height = 3, block.angle = 0.3;
  scene.solids.push_back(block);
  return scene;
}

Eigen::VectorXd varied_reward() {
  Eigen::VectorXd r(64);
  for (int k = 0; k < 64; ++k) r[k] = std::sin(0.7 * k) - 0.02 * k;
  return r;
}

// A detour around the block's left side with waypoints off any symmetry.
std::vector<Pose> detour() {
  return {{1.2, 1.1, 0}, {1.7, 2.3, 0.2}, {2.1, 4.6, 0.4}, {2.6, 6.4, 0.1}, {4.3, 7.1, 0}, {6.8, 6.9, 0}};
}

TEST(Refine, ObjectiveGradientMatchesCentralDifferences) {
  const CostField field(varied_reward(), 8, 8);
  const CollisionWorld world(block_scene(), Footprint::parse("disc:0.2"));
  const RefinementProblem problem(field, world, detour(), 0.1, 0.03, 1.0, 3.0);
  const Eigen::VectorXd z = problem.initial();
  Eigen::VectorXd g;
  problem.objective(z, &g);
  ASSERT_EQ(g.size(), problem.variables());
  const double h = 1e-6;
  for (int k = 0; k < z.size(); ++k) {
    Eigen::VectorXd p = z, m = z;
    p[k] += h, m[k] -= h;
    const double fd = (problem.objective(p) - problem.objective(m)) / (2 * h);
    EXPECT_NEAR(g[k], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "variable " << k;
  }
}

TEST(Refine, ConstraintJacobianMatchesCentralDifferences) {
  const CostField field(varied_reward(), 8, 8);
  for (const char* robot : {"disc:0.2", "box:0.5x0.3"}) {
    const CollisionWorld world(block_scene(), Footprint::parse(robot));
    const RefinementProblem problem(field, world, detour(), 0.1, 0.03, 1.0, 3.0);
    const Eigen::VectorXd z = problem.initial();
    std::vector<int> rows, cols;
    problem.jacobian_structure(rows, cols);
    std::vector<double> values;
    problem.constraints(z, &values);
    ASSERT_EQ(values.size(), rows.size());
    Eigen::MatrixXd analytic = Eigen::MatrixXd::Zero(problem.constraint_rows(), problem.variables());
    for (std::size_t e = 0; e < values.size(); ++e) analytic(rows[e], cols[e]) += values[e];
    const double h = 1e-5;  // FCL's GJK distances are accurate to ~1e-9; a smaller step amplifies that
    for (int k = 0; k < z.size(); ++k) {
      Eigen::VectorXd p = z, m = z;
      p[k] += h, m[k] -= h;
      const Eigen::VectorXd fd = (problem.constraints(p) - problem.constraints(m)) / (2 * h);
      for (int i = 0; i < problem.constraint_rows(); ++i)
        EXPECT_NEAR(analytic(i, k), fd[i], 1e-5) << robot << " row " << i << " variable " << k;
    }
  }
}

TEST(Refine, LagrangianHessianMatchesCentralDifferencesOfTheGradients) {
  // σ∇²f + Σ λ_r ∇²g_r against differences of σ∇f + Σ λ_r ∇g_r, the segment rows with multipliers of both
  // signs; the clearance rows' curvature is left out by contract, so their multipliers are 0 here.
  const CostField field(varied_reward(), 8, 8, 1e-3, NAN, 1.3);
  const CollisionWorld world(block_scene(), Footprint::parse("disc:0.2"));
  const RefinementProblem problem(field, world, detour(), 0.1, 0.03, 1.0, 3.0);
  const Eigen::VectorXd z = problem.initial();
  const double sigma = 0.7;
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(problem.constraint_rows());
  for (int i = 0; i < problem.segments(); ++i) lambda[problem.clearance_rows() + i] = 0.3 * std::sin(1.0 + i);
  std::vector<int> rows, cols;
  problem.hessian_structure(rows, cols);
  std::vector<double> values;
  problem.lagrangian_hessian(z, sigma, lambda.data(), values);
  ASSERT_EQ(values.size(), rows.size());
  Eigen::MatrixXd analytic = Eigen::MatrixXd::Zero(problem.variables(), problem.variables());
  for (std::size_t e = 0; e < values.size(); ++e) {
    ASSERT_GE(rows[e], cols[e]) << "the lower triangle";
    analytic(rows[e], cols[e]) += values[e];
    if (rows[e] != cols[e]) analytic(cols[e], rows[e]) += values[e];
  }
  // ∇ of the Lagrangian: the objective's gradient and the Jacobian's transpose times λ.
  auto lagrangian_gradient = [&](const Eigen::VectorXd& at) {
    Eigen::VectorXd g;
    problem.objective(at, &g);
    std::vector<double> jacobian;
    problem.constraints(at, &jacobian);
    std::vector<int> jr, jc;
    problem.jacobian_structure(jr, jc);
    Eigen::VectorXd out = sigma * g;
    for (std::size_t e = 0; e < jacobian.size(); ++e) out[jc[e]] += lambda[jr[e]] * jacobian[e];
    return out;
  };
  const double h = 1e-6;
  for (int k = 0; k < z.size(); ++k) {
    Eigen::VectorXd p = z, m = z;
    p[k] += h, m[k] -= h;
    const Eigen::VectorXd fd = (lagrangian_gradient(p) - lagrangian_gradient(m)) / (2 * h);
    for (int i = 0; i < z.size(); ++i)
      EXPECT_NEAR(analytic(i, k), fd[i], 1e-5 * std::max(1.0, std::abs(fd[i]))) << "entry " << i << ", " << k;
  }
}

TEST(Refine, LowersTheCostAndStaysCollisionFree) {
  const CostField field(varied_reward(), 8, 8);
  for (const char* robot : {"disc:0.2", "box:0.5x0.3"}) {
    const CollisionWorld world(block_scene(), Footprint::parse(robot));
    const std::vector<Pose> input = detour();
    ASSERT_TRUE(path_valid(world, input));
    const RefineResult r = refine_path(field, world, input);
    EXPECT_TRUE(r.refined()) << robot << ": " << r.message();
    // Five times finer than refine_path's own re-verification (0.05).
    EXPECT_TRUE(path_valid(world, r.path, 0.01)) << robot;
    const double before = path_cost(field, positions(input));
    EXPECT_LT(r.cost, 0.98 * before) << robot << ": a hand-drawn detour leaves room to improve";
    EXPECT_NEAR(r.path.front().x, input.front().x, 1e-12);
    EXPECT_NEAR(r.path.back().y, input.back().y, 1e-12);
    EXPECT_NEAR(r.cost, path_cost(field, positions(r.path)), 1e-9);
  }
}

bool same_poses(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].x != b[k].x || a[k].y != b[k].y || a[k].theta != b[k].theta) return false;
  return true;
}

TEST(Refine, KeepsTheInputWhenThereIsNothingToGain) {
  const CostField field(varied_reward(), 8, 8);
  const CollisionWorld world(block_scene(), Footprint::parse("disc:0.2"));
  // Shorter than the resampling spacing: no interior waypoint to move.
  const std::vector<Pose> short_hop{{0.5, 0.5, 0}, {0.5, 0.6, 0}};
  const RefineResult none = refine_path(field, world, short_hop);
  EXPECT_EQ(none.status, RefineStatus::NothingToRefine);
  EXPECT_FALSE(none.refined());
  EXPECT_TRUE(same_poses(none.path, short_hop));
  EXPECT_EQ(none.cost, path_cost(field, positions(short_hop)));
  // A straight line over a uniform cost is optimal: whatever Ipopt does, the
  // result costs what the input does, and an unrefined result is the input itself.
  const CostField flat(Eigen::VectorXd::Constant(64, -0.1), 8, 8);
  const std::vector<Pose> straight{{0.5, 0.5, 0}, {0.5, 2.5, 0}};
  const RefineResult r = refine_path(flat, world, straight);
  EXPECT_NEAR(r.cost, path_cost(flat, positions(straight)), 1e-6);
  if (!r.refined()) {
    EXPECT_TRUE(same_poses(r.path, straight)) << r.message();
  }
  EXPECT_THROW(refine_path(field, world, {{1, 1, 0}}), Error);
  RefineOptions bad;
  bad.spacing = 0;
  EXPECT_THROW(refine_path(field, world, straight, bad), Error);
}

TEST(Refine, ResampleKeepsCornersAndSpacing) {
  const std::vector<Pose> path{{0, 0, 0}, {1, 0, 0}, {1, 2, M_PI}};
  const std::vector<Pose> dense = resample(path, 0.25, 100);
  ASSERT_EQ(dense.size(), 1u + 4u + 8u);  // segments of 1 and 2 cells in pieces of 0.25
  EXPECT_DOUBLE_EQ(dense[4].x, 1.0);
  EXPECT_DOUBLE_EQ(dense[4].y, 0.0);
  for (std::size_t k = 1; k < dense.size(); ++k)
    EXPECT_LE(std::hypot(dense[k].x - dense[k - 1].x, dense[k].y - dense[k - 1].y), 0.25 + 1e-12);
  EXPECT_LE(resample(path, 0.01, 20).size(), 20u);
}

}  // namespace
}  // namespace intent::planning
