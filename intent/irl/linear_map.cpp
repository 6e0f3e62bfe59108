#include "intent/irl/linear_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"

namespace intent::irl {

void LinearMapOptions::validate() const {
  require_at_least(max_iterations, 1, "max_iterations");
  require_finite(gradient_tolerance, "gradient_tolerance");
  require_positive(gradient_tolerance, "gradient_tolerance");
}

namespace {

void check_block(const MaxEntObjective& objective, const Eigen::MatrixXd& features, const std::string& field) {
  const Eigen::Index S = objective.solver().mdp().n_states;
  if (features.rows() != S || features.cols() == 0)
    throw Error("", field,
                "expected " + std::to_string(S) + " rows (the MDP's states) and at least one column, got " +
                    std::to_string(features.rows()) + " x " + std::to_string(features.cols()));
  if (!features.allFinite()) throw Error("", field, "expected finite values");
}

void check_prior(const Eigen::MatrixXd& features, const Eigen::VectorXd& mean, const Eigen::VectorXd& precision) {
  const Eigen::Index P = features.cols();
  if (mean.size() != P || !mean.allFinite())
    throw Error("", "prior_mean", "expected " + std::to_string(P) + " finite values (one per feature)");
  if (precision.size() != P || !precision.allFinite() || !(precision.array() > 0).all())
    throw Error("", "prior_precision", "expected " + std::to_string(P) + " finite values > 0 (one per feature)");
}

double demonstrations(const MaxEntObjective& objective) {
  return static_cast<double>(std::max(1, objective.demos().front().count));
}

// F(θ) and ∇F(θ); leaves the objective's solve at J·θ (for the Hessian).
double map_objective(MaxEntObjective& objective, const Eigen::MatrixXd& features, const Eigen::VectorXd& mean,
                     const Eigen::VectorXd& precision, const Eigen::VectorXd& theta, Eigen::VectorXd* gradient) {
  const double k = demonstrations(objective);
  Eigen::VectorXd reward_gradient;
  const double loss = objective.evaluate(Eigen::VectorXd(features * theta), &reward_gradient);
  const Eigen::ArrayXd offset = (theta - mean).array();
  *gradient = k * features.transpose() * reward_gradient + (precision.array() * offset).matrix();
  return k * loss + 0.5 * (precision.array() * offset.square()).sum();
}

// K·Jᵀ∇²ℓ J + diag(λ) at the objective's last evaluate().
Eigen::MatrixXd hessian_at_last(MaxEntObjective& objective, const Eigen::MatrixXd& features,
                                const Eigen::VectorXd& precision) {
  const Eigen::Index P = features.cols();
  Eigen::MatrixXd hj(features.rows(), P);
  for (Eigen::Index j = 0; j < P; ++j) hj.col(j) = objective.hvp(features.col(j));
  Eigen::MatrixXd h = demonstrations(objective) * (features.transpose() * hj);
  h = 0.5 * (h + h.transpose());  // symmetric up to rounding
  h.diagonal() += precision;
  return h;
}

}  // namespace

LinearMapResult linear_map(MaxEntObjective& objective, const Eigen::MatrixXd& features,
                           const Eigen::VectorXd& prior_mean, const Eigen::VectorXd& prior_precision,
                           const Eigen::VectorXd& start, const LinearMapOptions& options) {
  options.validate();
  check_block(objective, features, "features");
  check_prior(features, prior_mean, prior_precision);
  if (start.size() != 0 && (start.size() != features.cols() || !start.allFinite()))
    throw Error("", "start", "expected " + std::to_string(features.cols()) + " finite values, or none");
  LinearMapResult result;
  result.weights = start.size() ? start : prior_mean;
  Eigen::VectorXd gradient;
  result.objective = map_objective(objective, features, prior_mean, prior_precision, result.weights, &gradient);
  for (;;) {
    result.gradient_norm = gradient.lpNorm<Eigen::Infinity>();
    result.converged = result.gradient_norm <= options.gradient_tolerance;
    if (result.converged || result.iterations == options.max_iterations) break;
    const Eigen::VectorXd step = -hessian_at_last(objective, features, prior_precision).ldlt().solve(gradient);
    // The Newton decrement δ² = −∇F·step bounds what any step can still gain
    // (F − F* ≈ δ²/2): at rounding level the optimum is reached, whatever the
    // gradient's scale (a precision of 1e12 pins a parameter, and rounding
    // there leaves a gradient of ~1e12 ulp).
    const double slope = gradient.dot(step);
    if (-slope <= 1e-15 * std::max(1.0, std::abs(result.objective))) {
      result.converged = true;
      break;
    }
    // Backtracking (Armijo): a full Newton step near the optimum, shorter
    // ones far from it, where the MaxEnt loss is far from quadratic.
    bool accepted = false;
    Eigen::VectorXd trial_gradient;
    for (double t = 1.0; t > 1e-10 && !accepted; t *= 0.5) {
      const Eigen::VectorXd trial = result.weights + t * step;
      const double f = map_objective(objective, features, prior_mean, prior_precision, trial, &trial_gradient);
      if (f <= result.objective + 1e-4 * t * slope) {
        result.weights = trial, result.objective = f, gradient = trial_gradient;
        accepted = true;
      }
    }
    if (!accepted) {  // restore the solve at the weights kept
      map_objective(objective, features, prior_mean, prior_precision, result.weights, &gradient);
      result.gradient_norm = gradient.lpNorm<Eigen::Infinity>();
      break;
    }
    ++result.iterations;
  }
  if (!result.converged) {
    // Stopped by the iteration cap or a failed line search. F as evaluated carries the solver's rounding
    // (~1e-12 of F), which can hide the last of the descent: the optimum all the same when Newton's
    // decrement at the weights kept is at that level.
    const Eigen::VectorXd step = -hessian_at_last(objective, features, prior_precision).ldlt().solve(gradient);
    result.converged = -gradient.dot(step) <= 1e-10 * std::max(1.0, std::abs(result.objective));
  }
  return result;
}

Eigen::MatrixXd linear_map_hessian(MaxEntObjective& objective, const Eigen::MatrixXd& features,
                                   const Eigen::VectorXd& prior_precision, const Eigen::VectorXd& weights) {
  check_block(objective, features, "features");
  check_prior(features, Eigen::VectorXd::Zero(features.cols()), prior_precision);
  if (weights.size() != features.cols() || !weights.allFinite())
    throw Error("", "weights", "expected " + std::to_string(features.cols()) + " finite values");
  objective.evaluate(Eigen::VectorXd(features * weights), nullptr);
  return hessian_at_last(objective, features, prior_precision);
}

QueryObjective maxent_query_loss(MaxEntObjective& query) {
  return
      [&query](const Eigen::VectorXd& reward, Eigen::VectorXd* gradient) { return query.evaluate(reward, gradient); };
}

QueryObjective soft_return_query_loss(MaxEntObjective& policy, const Eigen::VectorXd& true_reward) {
  if (!policy.demos().front().visitation.isZero())
    throw Error("", "policy", "expected demonstrations of visitation 0 (a start distribution alone)");
  if (true_reward.size() != policy.solver().mdp().n_states || !true_reward.allFinite())
    throw Error("", "true_reward",
                "expected " + std::to_string(policy.solver().mdp().n_states) + " finite rewards (one per state)");
  return [&policy, true_reward](const Eigen::VectorXd& reward, Eigen::VectorXd* gradient) {
    Eigen::VectorXd visitation;
    policy.evaluate(reward, &visitation);  // μ − 0
    *gradient = -policy.hvp(true_reward);
    return -visitation.dot(true_reward);
  };
}

PriorMetaGradient prior_meta_gradient(MaxEntObjective& support, const Eigen::MatrixXd& support_features,
                                      const QueryObjective& query, const Eigen::MatrixXd& query_features,
                                      const Eigen::VectorXd& prior_mean, const Eigen::VectorXd& prior_precision,
                                      const LinearMapOptions& options) {
  PriorMetaGradient out;
  out.map = linear_map(support, support_features, prior_mean, prior_precision, {}, options);
  if (query_features.cols() != support_features.cols() || !query_features.allFinite())
    throw Error(
        "", "query_features",
        "expected finite values in " + std::to_string(support_features.cols()) + " columns (the support's block)");
  const Eigen::VectorXd& theta = out.map.weights;
  Eigen::VectorXd query_reward_gradient;
  out.query_loss = query(Eigen::VectorXd(query_features * theta), &query_reward_gradient);
  // linear_map leaves the support's solve at θ*.
  const Eigen::VectorXd v = hessian_at_last(support, support_features, prior_precision)
                                .ldlt()
                                .solve(Eigen::VectorXd(query_features.transpose() * query_reward_gradient));
  out.d_mean = prior_precision.cwiseProduct(v);
  out.d_log_precision = -(prior_precision.array() * (theta - prior_mean).array() * v.array()).matrix();
  return out;
}

}  // namespace intent::irl
