#pragma once
// A small deterministic L-BFGS minimiser for the smooth convex IRL objectives.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace intent::irl {

struct LbfgsOptions {
  int max_iterations = 200;
  int memory = 10;                   ///< correction pairs kept
  double gradient_tolerance = 1e-6;  ///< stop when ||∇f||_∞ <= this
  double loss_tolerance = 1e-12;     ///< stop when |Δf| <= this · max(1, |f|)
  int max_line_search_steps = 40;

  /// Throws intent::Error naming the first field out of range: max_iterations < 0, memory < 1, a
  /// tolerance negative or not finite, max_line_search_steps < 1.
  void validate() const;
};

/// Why minimize_lbfgs stopped.
enum class LbfgsStop {
  GradientTolerance,  ///< ||∇f||_∞ <= gradient_tolerance
  LossTolerance,      ///< |Δf| <= loss_tolerance · max(1, |f|)
  IterationLimit,     ///< max_iterations done, no tolerance met
  LineSearchFailed,   ///< no step along the direction decreased f (Armijo) in max_line_search_steps halvings
  Stopped,            ///< the caller's on_iteration returned false (e.g. validation early stopping)
  NotRun,             ///< no minimisation has filled this result
};

/// "gradient norm below tolerance", "iteration limit", ...: for logs and files.
std::string describe(LbfgsStop stop);

struct LbfgsResult {
  Eigen::VectorXd x;
  double loss = 0.0;
  Eigen::VectorXd gradient;
  int iterations = 0;
  int evaluations = 0;
  LbfgsStop stop = LbfgsStop::NotRun;
  /// A tolerance was met (not the iteration limit or a failed line search).
  bool converged() const { return stop == LbfgsStop::GradientTolerance || stop == LbfgsStop::LossTolerance; }
  std::vector<double> loss_curve;  ///< f at the start and after each iteration
};

/// f(x, gradient) returns f(x) and writes ∇f(x) into *gradient.
using SmoothObjective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* gradient)>;

/// Called after each iteration with (iteration, loss, x); returning false stops
/// the run there (LbfgsStop::Stopped), with x as the result.
using LbfgsCallback = std::function<bool(int iteration, double loss, const Eigen::VectorXd& x)>;

/// Minimises `f` from `x0` with L-BFGS and a backtracking (Armijo) line search.
/// `on_iteration` is called after each iteration when given. Stopping on the
/// iteration limit is an outcome reported in the result, not an error. Throws
/// intent::Error naming the field for options out of range (max_iterations <
/// 0, memory < 1, a tolerance negative or NaN, max_line_search_steps < 1).
LbfgsResult minimize_lbfgs(const SmoothObjective& f, Eigen::VectorXd x0, const LbfgsOptions& options,
                           const LbfgsCallback& on_iteration = {});

}  // namespace intent::irl
