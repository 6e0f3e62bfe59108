#pragma once
// MAP MaxEnt IRL of a reward linear in a small block of parameters, and the
// implicit gradient of a held-out loss through that MAP (iMAML).
//
// For a reward r = J·θ (J [S × P] the block's features, P small: a typed
// prior's terrain weights, object offset and type weights) and K
// demonstrations, the MAP minimises the negative log-likelihood of all K
// under a diagonal Gaussian prior N(μ, diag(λ)⁻¹):
//
//   F(θ) = K · ℓ(J θ) + ½ Σ_i λ_i (θ_i − μ_i)²,
//
// with ℓ the per-demonstration MaxEnt loss (intent/irl/maxent.hpp). F is
// strictly convex (ℓ is convex in r, λ > 0), so the MAP is unique; Newton's
// method with the exact Hessian K·Jᵀ∇²ℓ J + diag(λ) (P Hessian-vector
// products) and a backtracking line search reaches it from any start, and
// more demonstrations only sharpen it: no step size can make it diverge.
//
// The meta-gradient of a query loss L_q(θ*) (of the reward J_q θ* in another
// environment: the MaxEnt loss of demonstrations there, or the negated true
// return of its soft-optimal policy) w.r.t. the prior follows from ∇F(θ*) = 0 (the implicit function theorem): with
// H v = ∇L_q(θ*),
//
//   dL_q/dμ = λ ⊙ v,   dL_q/d(log λ_i) = −λ_i (θ*_i − μ_i) v_i.

#include <functional>

#include <Eigen/Core>

#include "intent/irl/maxent.hpp"

namespace intent::irl {

struct LinearMapOptions {
  int max_iterations = 100;          ///< Newton iterations
  double gradient_tolerance = 1e-9;  ///< stop when ||∇F||∞ is at most this

  /// Throws intent::Error naming the field: max_iterations < 1, gradient_tolerance not finite or not > 0.
  void validate() const;
};

struct LinearMapResult {
  Eigen::VectorXd weights;     ///< θ [P]
  double objective = 0.0;      ///< F(θ)
  double gradient_norm = 0.0;  ///< ||∇F(θ)||∞
  int iterations = 0;          ///< Newton steps taken
  /// gradient_norm <= the tolerance, or the Newton decrement δ² at rounding
  /// level: below 1e-15·max(1, |F|) during the iterations, or, when they end
  /// otherwise (the cap, or no step lowering F as evaluated), below
  /// 1e-10·max(1, |F|): the solver's rounding of F hides what is left
  bool converged = false;
};

/// The MAP θ* of F above, Newton from `start` [P] (empty: from the prior mean).
/// `objective` holds the K demonstrations (one batch item; K =
/// objective.demos()[0].count, at least 1) in its MDP; `features` [S × P].
/// `prior_mean` [P] finite, `prior_precision` [P] finite and > 0. Ends
/// unconverged after max_iterations, or when no step along Newton's
/// direction decreases F. Throws intent::Error naming the argument for sizes that do
/// not match, non-finite values or precisions <= 0, and as options.validate().
LinearMapResult linear_map(MaxEntObjective& objective, const Eigen::MatrixXd& features,
                           const Eigen::VectorXd& prior_mean, const Eigen::VectorXd& prior_precision,
                           const Eigen::VectorXd& start = {}, const LinearMapOptions& options = {});

/// [P × P] K·Jᵀ ∇²ℓ(J θ) J + diag(prior_precision), the Hessian of F at
/// `weights`: P Hessian-vector products. Throws intent::Error as linear_map.
Eigen::MatrixXd linear_map_hessian(MaxEntObjective& objective, const Eigen::MatrixXd& features,
                                   const Eigen::VectorXd& prior_precision, const Eigen::VectorXd& weights);

/// A query objective: its value at a reward [S_q] of the query's MDP, and its
/// gradient w.r.t. that reward into `gradient` (never null).
using QueryObjective = std::function<double(const Eigen::VectorXd& reward, Eigen::VectorXd* gradient)>;

/// The MaxEnt loss of `query`'s demonstrations (per demonstration; one batch
/// item). Keeps a reference to `query`.
QueryObjective maxent_query_loss(MaxEntObjective& query);

/// The negated expected discounted return, under `true_reward` [S], of the
/// soft-optimal policy of the reward, from the start distribution of
/// `policy`'s demonstrations: −μ(r)·r_true, with gradient −∇²L(r)·r_true (μ
/// is the MaxEnt loss's gradient when the demonstrations' visitation is 0, so
/// its derivative is the loss's Hessian: one Hessian-vector product). What
/// EVD measures, made differentiable: the greedy policy's return is the limit
/// of large reward scales. Keeps a reference to `policy`. Throws
/// intent::Error naming `policy` when its demonstrations' visitation is not
/// 0, and `true_reward` for a size mismatch or non-finite values.
QueryObjective soft_return_query_loss(MaxEntObjective& policy, const Eigen::VectorXd& true_reward);

/// The query loss at the MAP and its gradient w.r.t. the prior.
struct PriorMetaGradient {
  double query_loss = 0.0;          ///< the query loss at J_q θ*
  Eigen::VectorXd d_mean;           ///< [P] dℓ_q/dμ
  Eigen::VectorXd d_log_precision;  ///< [P] dℓ_q/d(log λ)
  LinearMapResult map;              ///< θ* on the support
};

/// The MAP on the support (`support`, `support_features`, as linear_map with
/// `options`) and the implicit gradient through it of `query` (a loss of the
/// reward query_features·θ, query_features [S_q × P], S_q the query MDP's
/// states). Exact up to the MAP's convergence (the implicit function theorem
/// holds at ∇F = 0). Throws intent::Error as linear_map, naming
/// `query_features` for a column count other than the support's, and as
/// `query` does.
PriorMetaGradient prior_meta_gradient(MaxEntObjective& support, const Eigen::MatrixXd& support_features,
                                      const QueryObjective& query, const Eigen::MatrixXd& query_features,
                                      const Eigen::VectorXd& prior_mean, const Eigen::VectorXd& prior_precision,
                                      const LinearMapOptions& options = {});

}  // namespace intent::irl
