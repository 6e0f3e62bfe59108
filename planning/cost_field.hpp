#pragma once
// The continuous cost a planner minimises over a grid scene's plane (DESIGN
// §7): a per-cell reward (learned or true), interpolated bicubically, turned
// into a positive cost c(x) = softplus(r_max − r(x)) + ε, with its gradient.
//
// Units: world units are cells; cell (row, col) covers [col, col+1) ×
// [row, row+1) in (x, y), and its value sits at its centre (col + ½, row + ½).

#include <cmath>

#include <Eigen/Core>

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
  /// `gradient`, when not null, receives (∂r/∂x, ∂r/∂y).
  double reward(double x, double y, Eigen::Vector2d* gradient = nullptr) const;
  /// c(x, y) = softplus(r_max − r(x, y)) + ε, and its gradient.
  double cost(double x, double y, Eigen::Vector2d* gradient = nullptr) const;

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double epsilon() const { return epsilon_; }
  double max_reward() const { return r_max_; }

 private:
  Eigen::VectorXd values_;
  int rows_, cols_;
  double epsilon_, r_max_, scale_;
};

/// The r_max planning uses for a reward whose goal is its highest cell: the
/// largest value outside that cell. DESIGN §7's max over all cells lets a
/// learned reward's goal spike (often several times the spread elsewhere) set
/// the cost everywhere, so that c is nearly uniform off the goal and crossing
/// an obstacle cell costs little more than a detour; measured against the
/// true reward's planning, this reference keeps obstacle cells several times
/// costlier than free ones for both. Equals the max when several cells tie.
double reward_reference(const Eigen::VectorXd& reward);

/// softplus(z) = log(1 + e^z), without overflow for large |z|.
double softplus(double z);

}  // namespace intent::planning
