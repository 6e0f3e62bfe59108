#pragma once
// The continuous cost a planner minimises over a grid scene's plane (DESIGN
// §7): a per-cell reward (learned or true), interpolated bicubically, turned
// into a positive cost c(x) = softplus(scale · (r_max − r(x))) + ε, with its
// gradient; ranked_cost_field chooses r_max and the scale from the reward.
//
// Units: world units are cells; cell (row, col) covers [col, col+1) ×
// [row, row+1) in (x, y), and its value sits at its centre (col + ½, row + ½).

#include <cmath>

#include <Eigen/Core>

#include "intent/common/logistic.hpp"  // softplus, for the callers of this header

namespace intent::planning {

class CostField {
 public:
  /// `reward` holds rows × cols cell values, row-major. ε > 0 keeps every
  /// cost strictly positive, so that path length always costs something.
  /// `reference` is the r_max of the cost (NaN: the largest cell value);
  /// `scale` > 0 multiplies the softplus argument: c = softplus(scale · (r_max − r)) + ε.
  /// Throws intent::Error for a size mismatch, an empty grid, NaN or inf
  /// values, or ε <= 0.
  CostField(const Eigen::VectorXd& reward, int rows, int cols, double epsilon = 1e-3, double reference = NAN,
            double scale = 1.0);

  /// r(x, y): Keys' cubic convolution (a = −½) through the cell centres, the
  /// border cells extended outwards; C¹, and exact at the centres. Points
  /// outside the plane are clamped onto it (zero gradient across the border).
  /// `gradient`, when not null, receives (∂r/∂x, ∂r/∂y); `hessian` the second
  /// derivatives (piecewise linear: they jump across cell-centre lines, where
  /// either one-sided value is returned; zero across the border).
  double reward(double x, double y, Eigen::Vector2d* gradient = nullptr, Eigen::Matrix2d* hessian = nullptr) const;
  /// c(x, y) = softplus(scale · (r_max − r(x, y))) + ε, its gradient and its
  /// Hessian (each when not null; as reward's).
  double cost(double x, double y, Eigen::Vector2d* gradient = nullptr, Eigen::Matrix2d* hessian = nullptr) const;

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double epsilon() const { return epsilon_; }
  double max_reward() const { return r_max_; }

 private:
  Eigen::VectorXd values_;
  int rows_, cols_;
  double epsilon_, r_max_, scale_;
};

/// The cost field planning uses: c = softplus((r_ref − r̃(x)) / σ) + ε, with
/// r̃ the interpolation of the cell values clamped to at most r_ref. The
/// goal is the highest cell; σ is the interquartile range of the cells
/// outside its 3×3 neighbourhood (all cells but the goal on grids too small
/// to have any; their standard deviation when that is 0, and 1 when both
/// are) and r_ref the largest of those cells below q75 + 3σ (above it: the
/// other cells of a goal that covers several). So the cost depends only
/// on how the reward ranks and spreads the cells away from the goal: it is
/// unchanged by r -> a·r + b (a > 0) and by the height of the goal's spike,
/// which neither sets the cost everywhere nor rings (Keys' overshoot) into
/// dips around the goal. Same contract and errors as the constructor.
CostField ranked_cost_field(const Eigen::VectorXd& reward, int rows, int cols, double epsilon = 1e-3);

}  // namespace intent::planning
