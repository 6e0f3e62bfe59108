#include "irl/lbfgs.hpp"

#include <cmath>
#include <deque>

#include "common/error.hpp"

namespace intent::irl {

LbfgsResult minimize_lbfgs(const SmoothObjective& f, Eigen::VectorXd x0, const LbfgsOptions& options,
                           const LbfgsCallback& on_iteration) {
  if (options.max_iterations < 0) throw Error("", "max_iterations", "expected an integer >= 0");
  if (options.memory < 1) throw Error("", "memory", "expected at least 1 correction pair");
  if (!(options.gradient_tolerance >= 0)) throw Error("", "gradient_tolerance", "expected a number >= 0");
  if (!(options.loss_tolerance >= 0)) throw Error("", "loss_tolerance", "expected a number >= 0");
  if (options.max_line_search_steps < 1) throw Error("", "max_line_search_steps", "expected an integer >= 1");
  LbfgsResult result;
  result.x = std::move(x0);
  result.loss = f(result.x, &result.gradient);
  result.evaluations = 1;
  result.loss_curve.push_back(result.loss);

  std::deque<Eigen::VectorXd> s_hist, y_hist;
  std::deque<double> rho_hist;
  Eigen::VectorXd direction, x_new, g_new;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (result.gradient.lpNorm<Eigen::Infinity>() <= options.gradient_tolerance) {
      result.stop = LbfgsStop::GradientTolerance;
      return result;
    }
    // Two-loop recursion: direction = -H_k ∇f.
    direction = -result.gradient;
    std::vector<double> alpha(s_hist.size());
    for (int i = static_cast<int>(s_hist.size()) - 1; i >= 0; --i) {
      alpha[i] = rho_hist[i] * s_hist[i].dot(direction);
      direction -= alpha[i] * y_hist[i];
    }
    if (!s_hist.empty())
      direction *= s_hist.back().dot(y_hist.back()) / y_hist.back().squaredNorm();
    else
      direction /= std::max(1.0, result.gradient.norm());  // first step: unit length at most
    for (std::size_t i = 0; i < s_hist.size(); ++i) {
      const double beta = rho_hist[i] * y_hist[i].dot(direction);
      direction += (alpha[i] - beta) * s_hist[i];
    }
    double slope = result.gradient.dot(direction);
    if (!(slope < 0.0)) {  // not a descent direction: restart from steepest descent
      s_hist.clear(), y_hist.clear(), rho_hist.clear();
      direction = -result.gradient / std::max(1.0, result.gradient.norm());
      slope = result.gradient.dot(direction);
    }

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
    Eigen::VectorXd s = x_new - result.x;
    Eigen::VectorXd y = g_new - result.gradient;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.norm() * y.norm()) {  // keep the update positive definite
      s_hist.push_back(std::move(s));
      y_hist.push_back(std::move(y));
      rho_hist.push_back(1.0 / sy);
      if (static_cast<int>(s_hist.size()) > options.memory)
        s_hist.pop_front(), y_hist.pop_front(), rho_hist.pop_front();
    }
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
  }
  return "unknown stop";
}

}  // namespace intent::irl
