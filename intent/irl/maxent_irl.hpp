#pragma once
// Tabular and linear MaxEnt IRL: fit a reward to demonstrations in one MDP.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "intent/irl/lbfgs.hpp"
#include "intent/irl/soft_bellman.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::irl {

enum class RewardModelKind {
  Tabular,  // one free value per state
  Linear,   // r = features · θ, with the MDP's per-state features
  Mlp       // r = MLP(features; θ): deep MaxEnt IRL (intent/irl/mlp_reward.hpp)
};

/// "tabular", "linear" or "mlp".
std::string to_string(RewardModelKind kind);
/// The kind to_string names `name`. Throws intent::Error naming `field`, and listing the names, for another name.
RewardModelKind parse_reward_model(const std::string& name, const std::string& field = "model");

/// "state" or "state-action".
std::string to_string(RewardKind kind);
/// The kind to_string names `name`. Throws intent::Error naming `field`, and listing the names, for another name.
RewardKind parse_reward_kind(const std::string& name, const std::string& field = "reward");

struct IrlOptions {
  RewardModelKind model = RewardModelKind::Tabular;
  /// State rewards r(s) [S], or (tabular only) state-action rewards r(s, a)
  /// [A·S], index a·S + s: what a demonstrator's choice of action says
  /// beyond where it went.
  RewardKind reward = RewardKind::State;
  int max_iterations = 200;
  /// λ of the penalty (λ/2)·||θ||². Needed in practice: demonstrations from a
  /// deterministic expert make the unregularised optimum lie at infinity.
  double l2 = 0.01;
  /// A Gaussian prior instead (MAP IRL): the penalty (1/2)·Σ_j λ_j (θ_j − μ_j)²
  /// with μ = prior_mean and λ = prior_precision (each [P], or empty: μ = 0,
  /// λ = l2 for every parameter), and the fit starts from μ (tabular, linear).
  Eigen::VectorXd prior_mean;
  Eigen::VectorXd prior_precision;
  double gradient_tolerance = 1e-6;
  int threads = 1;
  bool show_progress = false;
  /// Mlp: the hidden layers' widths, and the seed of the initial weights.
  std::vector<int> hidden = {64, 64};
  std::uint64_t seed = 0;
  /// With validation demonstrations: stop after this many iterations without
  /// a lower held-out loss, and return the parameters of the lowest.
  int patience = 10;

  /// Throws intent::Error naming the first field out of range: model or reward not one of its enum's
  /// values, state-action rewards with a model other than tabular, max_iterations < 0, l2 or
  /// gradient_tolerance negative or not finite, prior values not finite or precisions < 0, threads
  /// outside [1, kMaxThreads], a hidden width < 1, patience < 1. (Whether the prior's size fits the
  /// model's parameters is maxent_irl's to check: it depends on the MDP.)
  void validate() const;
};

struct IrlResult {
  Eigen::VectorXd reward;          ///< [S], or [A·S] for state-action rewards
  Eigen::VectorXd parameters;      ///< θ: [S] or [A·S] (tabular), [F] (linear) or the mlp's weights
  std::vector<double> loss_curve;  ///< regularised loss at the start and after each iteration
  int iterations = 0;
  LbfgsStop stop = LbfgsStop::NotRun;
  bool converged() const { return stop == LbfgsStop::GradientTolerance || stop == LbfgsStop::LossTolerance; }
  double visitation_gap = 0.0;  ///< ||μ - μ_D||_∞ at the result
  /// With validation demonstrations: the held-out MaxEnt loss (per
  /// trajectory, unregularised) at the start and after each iteration, and
  /// the iteration whose parameters are returned (its minimum).
  std::vector<double> validation_curve;
  int best_iteration = -1;
};

/// Fits the model to `demos` by minimising L(r(θ)) + (λ/2)||θ||² with L-BFGS
/// from θ = 0 (tabular, linear) or from Glorot-initialised weights (mlp,
/// options.seed). With `validation` (held-out demonstrations, may be null),
/// stops early on their MaxEnt loss (options.patience) and returns the best
/// parameters seen. Throws intent::Error if the demonstrations do not fit the
/// MDP, a linear or mlp model is asked for an MDP without features or for
/// state-action rewards, or a hidden width is < 1.
IrlResult maxent_irl(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos, const IrlOptions& options,
                     const std::string& demos_file = "demonstrations",
                     const worlds::Demonstrations* validation = nullptr,
                     const std::string& validation_file = "validation demonstrations");

/// The largest MDP whose tabular reward maxent_reward_sd takes: its posterior
/// costs one Hessian-vector product per state and an S × S inverse.
inline constexpr int kMaxTabularPosteriorStates = 4096;

/// [S]: the Laplace posterior standard deviation of each state's reward
/// (intent/irl/laplace.hpp) for a tabular or linear state reward `reward` [S] that
/// maxent_irl fitted to `demos` with `options`: the block is the values
/// (J = I) or the weights (J = the features), and the prior's precision is
/// `prior_precision` (> 0) plus the fit's own L2 penalty over all K
/// demonstrations, K·l2. Throws intent::Error naming `model` for an mlp,
/// state-action rewards, or a tabular MDP over kMaxTabularPosteriorStates
/// states, and as laplace_covariance and demo_statistics (`demos_file`).
Eigen::VectorXd maxent_reward_sd(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos,
                                 const Eigen::VectorXd& reward, const IrlOptions& options, double prior_precision,
                                 const std::string& demos_file = "demonstrations");

}  // namespace intent::irl
