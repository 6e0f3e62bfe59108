#include "intent/planning/cost_field.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "intent/common/error.hpp"
#include "intent/common/statistics.hpp"

namespace intent::planning {
namespace {

// Keys' cubic convolution kernel (a = −½) and its first and second
// derivatives, for the four samples at offsets −1, 0, 1, 2 from the cell left
// of the point, t in [0, 1).
void keys_weights(double t, double w[4], double dw[4], double ddw[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = -0.5 * t3 + t2 - 0.5 * t;
  w[1] = 1.5 * t3 - 2.5 * t2 + 1.0;
  w[2] = -1.5 * t3 + 2.0 * t2 + 0.5 * t;
  w[3] = 0.5 * t3 - 0.5 * t2;
  dw[0] = -1.5 * t2 + 2.0 * t - 0.5;
  dw[1] = 4.5 * t2 - 5.0 * t;
  dw[2] = -4.5 * t2 + 4.0 * t + 0.5;
  dw[3] = 1.5 * t2 - t;
  ddw[0] = -3.0 * t + 2.0;
  ddw[1] = 9.0 * t - 5.0;
  ddw[2] = -9.0 * t + 4.0;
  ddw[3] = 3.0 * t - 1.0;
}

}  // namespace

CostField::CostField(const Eigen::VectorXd& reward, int rows, int cols, double epsilon, double reference, double scale)
    : values_(reward), rows_(rows), cols_(cols), epsilon_(epsilon), scale_(scale) {
  if (!(scale > 0 && std::isfinite(scale))) throw Error("", "scale", "expected a positive finite scale");
  if (rows < 1 || cols < 1) throw Error("", "grid", "expected at least one row and one column");
  if (reward.size() != static_cast<Eigen::Index>(rows) * cols)
    throw Error("", "reward",
                "expected " + std::to_string(rows * cols) + " cell values, got " + std::to_string(reward.size()));
  if (!reward.allFinite()) throw Error("", "reward", "expected finite values");
  if (!(epsilon > 0)) throw Error("", "epsilon", "expected a positive number");
  if (!std::isnan(reference) && !std::isfinite(reference))
    throw Error("", "reference", "expected a finite reference reward");
  r_max_ = std::isnan(reference) ? reward.maxCoeff() : reference;
}

double CostField::reward(double x, double y, Eigen::Vector2d* gradient, Eigen::Matrix2d* hessian) const {
  // Sample coordinates: centres at integers. Outside the plane, clamp (and the
  // derivative across the border is zero).
  const double u_raw = x - 0.5, v_raw = y - 0.5;
  const double u = std::clamp(u_raw, -0.5, cols_ - 0.5), v = std::clamp(v_raw, -0.5, rows_ - 0.5);
  const double fu = std::floor(u), fv = std::floor(v);
  const int i = static_cast<int>(fu), j = static_cast<int>(fv);
  double wx[4], dwx[4], ddwx[4], wy[4], dwy[4], ddwy[4];
  keys_weights(u - fu, wx, dwx, ddwx);
  keys_weights(v - fv, wy, dwy, ddwy);
  double value = 0.0, dx = 0.0, dy = 0.0, dxx = 0.0, dxy = 0.0, dyy = 0.0;
  for (int b = 0; b < 4; ++b) {
    const int row = std::clamp(j - 1 + b, 0, rows_ - 1);
    double along = 0.0, along_dx = 0.0, along_dxx = 0.0;
    for (int a = 0; a < 4; ++a) {
      const double r = values_[static_cast<Eigen::Index>(row) * cols_ + std::clamp(i - 1 + a, 0, cols_ - 1)];
      along += wx[a] * r;
      along_dx += dwx[a] * r;
      along_dxx += ddwx[a] * r;
    }
    value += wy[b] * along;
    dx += wy[b] * along_dx;
    dy += dwy[b] * along;
    dxx += wy[b] * along_dxx;
    dxy += dwy[b] * along_dx;
    dyy += ddwy[b] * along;
  }
  const double in_x = u == u_raw ? 1.0 : 0.0, in_y = v == v_raw ? 1.0 : 0.0;
  if (gradient) *gradient = Eigen::Vector2d(in_x * dx, in_y * dy);
  if (hessian) *hessian << in_x * dxx, in_x * in_y * dxy, in_x * in_y * dxy, in_y * dyy;
  return value;
}

double CostField::cost(double x, double y, Eigen::Vector2d* gradient, Eigen::Matrix2d* hessian) const {
  Eigen::Vector2d dr;
  Eigen::Matrix2d ddr;
  const double z = scale_ * (r_max_ - reward(x, y, gradient || hessian ? &dr : nullptr, hessian ? &ddr : nullptr));
  if (gradient) *gradient = -scale_ * dr / (1.0 + std::exp(-z));  // softplus' = σ
  if (hessian) {                                                  // softplus'' = σ(1 − σ)
    const double sigma = 1.0 / (1.0 + std::exp(-z));
    *hessian = scale_ * scale_ * sigma * (1.0 - sigma) * dr * dr.transpose() - scale_ * sigma * ddr;
  }
  return softplus(z) + epsilon_;
}

CostField ranked_cost_field(const Eigen::VectorXd& reward, int rows, int cols, double epsilon) {
  if (rows < 1 || cols < 1 || reward.size() != static_cast<Eigen::Index>(rows) * cols || !reward.allFinite())
    return CostField(reward, rows, cols, epsilon);  // throws the constructor's error
  Eigen::Index goal = 0;
  reward.maxCoeff(&goal);
  const int goal_row = static_cast<int>(goal) / cols, goal_col = static_cast<int>(goal) % cols;
  std::vector<double> away, others;
  for (Eigen::Index c = 0; c < reward.size(); ++c) {
    if (c == goal) continue;
    others.push_back(reward[c]);
    const int row = static_cast<int>(c) / cols, col = static_cast<int>(c) % cols;
    if (std::max(std::abs(row - goal_row), std::abs(col - goal_col)) > 1) away.push_back(reward[c]);
  }
  if (away.empty()) away = others;
  if (away.empty()) return CostField(reward, rows, cols, epsilon);  // one cell: nothing to rank
  double spread = quantile(away, 0.75) - quantile(away, 0.25);
  if (!(spread > 0)) {
    const double mean = std::accumulate(away.begin(), away.end(), 0.0) / static_cast<double>(away.size());
    double squares = 0.0;
    for (double r : away) squares += (r - mean) * (r - mean);
    spread = std::sqrt(squares / static_cast<double>(away.size()));
  }
  if (!(spread > 0)) spread = 1.0;
  // The other cells of a goal that covers several stand far above the rest
  // (Tukey's far-out fence): they must not set the reference, or every free
  // cell would look far below it and an obstacle little worse.
  const double fence = quantile(away, 0.75) + 3.0 * spread;
  double reference = -INFINITY;
  for (double r : away)
    if (r <= fence) reference = std::max(reference, r);
  return CostField(reward.cwiseMin(reference), rows, cols, epsilon, reference, 1.0 / spread);
}

}  // namespace intent::planning
