#include "intent/irl/lbfgs.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"

namespace intent::irl {

void LbfgsOptions::validate() const {
  require_at_least(max_iterations, 0, "max_iterations");
  require_at_least(memory, 1, "memory");
  require_finite_at_least(gradient_tolerance, 0.0, "gradient_tolerance");
  require_finite_at_least(loss_tolerance, 0.0, "loss_tolerance");
  require_at_least(max_line_search_steps, 1, "max_line_search_steps");
}

namespace {

// The last `memory` correction pairs (s, y) = (Δx, Δ∇f) and the two-loop
// recursion over them (Nocedal & Wright, Algorithm 7.4).
class CorrectionPairs {
 public:
  explicit CorrectionPairs(int memory) : memory_(memory) {}

  // -H_k g; with no pairs yet, -g scaled to unit length at most.
  Eigen::VectorXd direction(const Eigen::VectorXd& g) const {
    Eigen::VectorXd d = -g;
    std::vector<double> alpha(s_.size());
    for (int i = static_cast<int>(s_.size()) - 1; i >= 0; --i) {
      alpha[i] = rho_[i] * s_[i].dot(d);
      d -= alpha[i] * y_[i];
    }
    if (!s_.empty())
      d *= s_.back().dot(y_.back()) / y_.back().squaredNorm();
    else
      d /= std::max(1.0, g.norm());
    for (std::size_t i = 0; i < s_.size(); ++i) {
      const double beta = rho_[i] * y_[i].dot(d);
      d += (alpha[i] - beta) * s_[i];
    }
    return d;
  }

  // Keeps the pair when s·y > 0 (so that H_k stays positive definite), dropping the oldest beyond `memory`.
  void add(Eigen::VectorXd s, Eigen::VectorXd y) {
    const double sy = s.dot(y);
    if (!(sy > 1e-12 * s.norm() * y.norm())) return;
    s_.push_back(std::move(s));
    y_.push_back(std::move(y));
    rho_.push_back(1.0 / sy);
    if (static_cast<int>(s_.size()) > memory_) s_.pop_front(), y_.pop_front(), rho_.pop_front();
  }

  void clear() { s_.clear(), y_.clear(), rho_.clear(); }

 private:
  int memory_;
  std::deque<Eigen::VectorXd> s_, y_;
  std::deque<double> rho_;
};

void validate(const LbfgsOptions& options) { options.validate(); }

}  // namespace

LbfgsResult minimize_lbfgs(const SmoothObjective& f, Eigen::VectorXd x0, const LbfgsOptions& options,
                           const LbfgsCallback& on_iteration) {
  validate(options);
  LbfgsResult result;
  result.x = std::move(x0);
  result.loss = f(result.x, &result.gradient);
  result.evaluations = 1;
  result.loss_curve.push_back(result.loss);

  CorrectionPairs pairs(options.memory);
  Eigen::VectorXd direction, x_new, g_new;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (result.gradient.lpNorm<Eigen::Infinity>() <= options.gradient_tolerance) {
      result.stop = LbfgsStop::GradientTolerance;
      return result;
    }
    direction = pairs.direction(result.gradient);
    double slope = result.gradient.dot(direction);
    if (!(slope < 0.0)) {  // not a descent direction: restart from steepest descent
      pairs.clear();
      direction = -result.gradient / std::max(1.0, result.gradient.norm());
      slope = result.gradient.dot(direction);
    }

    // Backtracking to the Armijo condition.
    double step = 1.0;
    double loss_new = 0.0;
    bool accepted = false;
    for (int ls = 0; ls < options.max_line_search_steps; ++ls, step *= 0.5) {
      x_new = result.x + step * direction;
      loss_new = f(x_new, &g_new);
      ++result.evaluations;
      if (std::isfinite(loss_new) && loss_new <= result.loss + 1e-4 * step * slope) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      result.stop = LbfgsStop::LineSearchFailed;
      return result;
    }
    pairs.add(x_new - result.x, g_new - result.gradient);
    const double change = std::abs(result.loss - loss_new);
    result.x.swap(x_new);
    result.gradient.swap(g_new);
    result.loss = loss_new;
    result.iterations = it + 1;
    result.loss_curve.push_back(result.loss);
    if (on_iteration && !on_iteration(result.iterations, result.loss, result.x)) {
      result.stop = LbfgsStop::Stopped;
      return result;
    }
    if (change <= options.loss_tolerance * std::max(1.0, std::abs(result.loss))) {
      result.stop = LbfgsStop::LossTolerance;
      return result;
    }
  }
  result.stop = result.gradient.lpNorm<Eigen::Infinity>() <= options.gradient_tolerance ? LbfgsStop::GradientTolerance
                                                                                        : LbfgsStop::IterationLimit;
  return result;
}

std::string describe(LbfgsStop stop) {
  switch (stop) {
    case LbfgsStop::GradientTolerance:
      return "gradient norm below tolerance";
    case LbfgsStop::LossTolerance:
      return "loss change below tolerance";
    case LbfgsStop::IterationLimit:
      return "iteration limit";
    case LbfgsStop::LineSearchFailed:
      return "line search found no decrease";
    case LbfgsStop::Stopped:
      return "stopped early by its caller";
    case LbfgsStop::NotRun:
      return "not run";
  }
  return "unknown stop";
}

}  // namespace intent::irl
