// The cost field: exact at cell centres, C¹, gradients against central
// differences, lowest where the reward is highest, bad input refused.

#include <cmath>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/planning/cost_field.hpp"

namespace intent::planning {
namespace {

Eigen::VectorXd random_reward(int rows, int cols, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXd r(rows * cols);
  for (Eigen::Index k = 0; k < r.size(); ++k) r[k] = rng.normal();
  return r;
}

TEST(CostField, InterpolatesThroughTheCellCentres) {
  const int rows = 5, cols = 7;
  const Eigen::VectorXd r = random_reward(rows, cols, 1);
  const CostField field(r, rows, cols);
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col) EXPECT_NEAR(field.reward(col + 0.5, row + 0.5), r[row * cols + col], 1e-12);
  // A linear ramp is reproduced exactly between interior centres (cubic convolution is exact on linear data).
  Eigen::VectorXd ramp(rows * cols);
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col) ramp[row * cols + col] = 0.3 * col - 0.2 * row;
  const CostField linear(ramp, rows, cols);
  EXPECT_NEAR(linear.reward(3.3, 2.7), 0.3 * 2.8 - 0.2 * 2.2, 1e-12);
}

TEST(CostField, GradientsMatchCentralDifferences) {
  const int rows = 6, cols = 6;
  const CostField field(random_reward(rows, cols, 2), rows, cols);
  Rng rng(3);
  const double h = 1e-6;
  for (int k = 0; k < 200; ++k) {
    const double x = 0.05 + 5.9 * rng.uniform(), y = 0.05 + 5.9 * rng.uniform();
    Eigen::Vector2d dr, dc;
    field.reward(x, y, &dr);
    field.cost(x, y, &dc);
    const double fx = (field.reward(x + h, y) - field.reward(x - h, y)) / (2 * h);
    const double fy = (field.reward(x, y + h) - field.reward(x, y - h)) / (2 * h);
    const double cx = (field.cost(x + h, y) - field.cost(x - h, y)) / (2 * h);
    const double cy = (field.cost(x, y + h) - field.cost(x, y - h)) / (2 * h);
    EXPECT_NEAR(dr.x(), fx, 1e-6 * std::max(1.0, std::abs(fx))) << x << ", " << y;
    EXPECT_NEAR(dr.y(), fy, 1e-6 * std::max(1.0, std::abs(fy))) << x << ", " << y;
    EXPECT_NEAR(dc.x(), cx, 1e-6 * std::max(1.0, std::abs(cx))) << x << ", " << y;
    EXPECT_NEAR(dc.y(), cy, 1e-6 * std::max(1.0, std::abs(cy))) << x << ", " << y;
  }
}

TEST(CostField, HessiansMatchCentralDifferencesOfTheGradients) {
  const int rows = 6, cols = 6;
  const CostField field(random_reward(rows, cols, 5), rows, cols, 1e-3, NAN, 1.7);
  Rng rng(6);
  const double h = 1e-6;
  for (int k = 0; k < 200; ++k) {
    // Off the cell-centre lines (x − ½ an integer), where the second derivatives jump.
    const double x = std::floor(0.5 + 5.0 * rng.uniform()) + 0.55 + 0.9 * rng.uniform();
    const double y = std::floor(0.5 + 5.0 * rng.uniform()) + 0.55 + 0.9 * rng.uniform();
    Eigen::Matrix2d hr, hc;
    field.reward(x, y, nullptr, &hr);
    field.cost(x, y, nullptr, &hc);
    for (int axis = 0; axis < 2; ++axis) {
      const double dx = axis == 0 ? h : 0.0, dy = axis == 1 ? h : 0.0;
      Eigen::Vector2d rp, rm, cp, cm;
      field.reward(x + dx, y + dy, &rp), field.reward(x - dx, y - dy, &rm);
      field.cost(x + dx, y + dy, &cp), field.cost(x - dx, y - dy, &cm);
      const Eigen::Vector2d fr = (rp - rm) / (2 * h), fc = (cp - cm) / (2 * h);
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(hr(i, axis), fr[i], 1e-6 * std::max(1.0, std::abs(fr[i]))) << x << ", " << y;
        EXPECT_NEAR(hc(i, axis), fc[i], 1e-6 * std::max(1.0, std::abs(fc[i]))) << x << ", " << y;
      }
    }
  }
}

TEST(CostField, IsContinuouslyDifferentiableAcrossCellBoundaries) {
  const CostField field(random_reward(4, 4, 4), 4, 4);
  for (double y : {1.3, 2.0, 2.9}) {
    Eigen::Vector2d left, right;
    // x = 2: a cell boundary, inside one cubic piece; x = 1.5: a cell centre, where two pieces meet.
    const double a = field.reward(2.0 - 1e-9, y, &left), b = field.reward(2.0 + 1e-9, y, &right);
    EXPECT_NEAR(a, b, 1e-7);
    EXPECT_NEAR(left.x(), right.x(), 1e-6);
    const double c = field.reward(1.5 - 1e-9, y, &left), d = field.reward(1.5 + 1e-9, y, &right);
    EXPECT_NEAR(c, d, 1e-7);
    EXPECT_NEAR(left.x(), right.x(), 1e-6);
  }
}

TEST(CostField, IsPositiveAndLowestAtTheBestCell) {
  Eigen::VectorXd r = Eigen::VectorXd::Constant(16, -0.1);
  r[2 * 4 + 3] = 1.0;  // row 2, col 3
  const CostField field(r, 4, 4, 1e-3);
  double lowest = INFINITY, at_x = 0, at_y = 0;
  for (double x = 0.05; x < 4; x += 0.1)
    for (double y = 0.05; y < 4; y += 0.1) {
      const double c = field.cost(x, y);
      EXPECT_GT(c, 0.0);
      if (c < lowest) lowest = c, at_x = x, at_y = y;
    }
  // Inside the best cell (not exactly at its centre: cubic interpolation
  // overshoots a little next to a peak at the border).
  EXPECT_TRUE(at_x >= 3.0 && at_x < 4.0) << at_x;
  EXPECT_TRUE(at_y >= 2.0 && at_y < 3.0) << at_y;
  EXPECT_NEAR(field.cost(3.5, 2.5), std::log(2.0) + 1e-3, 1e-12);  // softplus(0) + ε
  EXPECT_NEAR(softplus(800.0), 800.0, 1e-12);
  EXPECT_NEAR(softplus(-800.0), 0.0, 1e-12);
}

TEST(CostField, RefusesBadInput) {
  EXPECT_THROW(CostField(Eigen::VectorXd::Zero(5), 2, 3), Error);
  EXPECT_THROW(CostField(Eigen::VectorXd::Zero(0), 0, 0), Error);
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(4);
  nan[1] = NAN;
  EXPECT_THROW(CostField(nan, 2, 2), Error);
  EXPECT_THROW(CostField(Eigen::VectorXd::Zero(4), 2, 2, 0.0), Error);
}

// A 9×9 plain of free cells (0 and -0.1 in a checkerboard), one obstacle
// cell (-5) at (1, 1) and the goal spike at the centre (4, 4).
Eigen::VectorXd plain_with_goal(double goal) {
  Eigen::VectorXd r(81);
  for (int c = 0; c < 81; ++c) r[c] = ((c / 9 + c % 9) % 2) ? -0.1 : 0.0;
  r[1 * 9 + 1] = -5.0;
  r[4 * 9 + 4] = goal;
  return r;
}

TEST(RankedCost, IsUnchangedByTheRewardsScaleOffsetAndGoalHeight) {
  const CostField base = ranked_cost_field(plain_with_goal(10.0), 9, 9);
  const CostField scaled = ranked_cost_field(3.0 * plain_with_goal(10.0).array() + 7.0, 9, 9);
  const CostField taller = ranked_cost_field(plain_with_goal(1000.0), 9, 9);
  Rng rng(5);
  for (int k = 0; k < 100; ++k) {
    const double x = 9 * rng.uniform(), y = 9 * rng.uniform();
    EXPECT_NEAR(scaled.cost(x, y), base.cost(x, y), 1e-9) << x << ", " << y;
    EXPECT_NEAR(taller.cost(x, y), base.cost(x, y), 1e-9) << x << ", " << y;
  }
}

TEST(RankedCost, TheGoalsSpikeDoesNotRingAndObstaclesCostFarMoreThanFreeGround) {
  const Eigen::VectorXd r = plain_with_goal(10.0);
  const CostField ranked = ranked_cost_field(r, 9, 9), raw(r, 9, 9, 1e-3, 0.0);
  // Around the goal, the clamped interpolation never rises above the costliest
  // free cell; the unclamped one rings: Keys' negative lobes dip the reward
  // next to the spike, which a planner pays to cross.
  const double free_max = std::max(ranked.cost(6.5, 6.5), ranked.cost(6.5, 7.5));
  double ranked_ring = 0.0, raw_ring = 0.0;
  for (double t = 0.0; t <= 1.0; t += 0.01) {
    ranked_ring = std::max(ranked_ring, ranked.cost(3.0 + 3.0 * t, 4.5));
    raw_ring = std::max(raw_ring, raw.cost(3.0 + 3.0 * t, 4.5));
  }
  EXPECT_LE(ranked_ring, free_max + 1e-9);
  EXPECT_GT(raw_ring, raw.cost(6.5, 6.5) + 0.2);
  // The obstacle, five times the free cells' spread below them, costs tens of
  // times a free cell; with r_max = 0 and no scale it costs ~7 times.
  EXPECT_GT(ranked.cost(1.5, 1.5), 20 * free_max);
  EXPECT_LT(raw.cost(1.5, 1.5), 10 * raw.cost(6.5, 6.5));
}

TEST(RankedCost, AGoalOfSeveralCellsCostsTheRestAsAGoalOfOne) {
  // Tasks with random counts have up to three goal cells. The others must not become the reference that
  // every free cell is measured from: with the plain maximum of the cells away from the argmax, free ground
  // cost (10 − 0)/0.1 and the obstacle (10 + 5)/0.1, 1.5 times as much, and plans cut through obstacles.
  const Eigen::VectorXd one = plain_with_goal(10.0);
  Eigen::VectorXd three = one;
  three[0 * 9 + 8] = 9.0, three[8 * 9 + 0] = 9.5;
  const CostField a = ranked_cost_field(one, 9, 9), b = ranked_cost_field(three, 9, 9);
  for (const auto& [x, y] : {std::pair{1.5, 1.5}, {6.5, 6.5}, {2.5, 7.5}, {7.5, 2.5}})
    EXPECT_NEAR(b.cost(x, y), a.cost(x, y), 1e-9) << x << ", " << y;
  EXPECT_GT(b.cost(1.5, 1.5), 20 * b.cost(6.5, 6.5));
}

}  // namespace
}  // namespace intent::planning
