#pragma once
// Tabular and linear MaxEnt IRL: fit a reward to demonstrations in one MDP.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "irl/lbfgs.hpp"
#include "irl/soft_bellman.hpp"
#include "worlds/demonstrations.hpp"
#include "worlds/mdp.hpp"

namespace intent::irl {

enum class RewardModelKind {
  Tabular,  // one free value per state
  Linear,   // r = features · θ, with the MDP's per-state features
  Mlp       // r = MLP(features; θ): deep MaxEnt IRL (irl/mlp_reward.hpp)
};

/// "tabular", "linear" or "mlp". Throws intent::Error naming `field` for another name.
RewardModelKind parse_reward_model(const std::string& name, const std::string& field = "--model");

struct IrlOptions {
  RewardModelKind model = RewardModelKind::Tabular;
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
};

struct IrlResult {
  Eigen::VectorXd reward;          ///< [S]
  Eigen::VectorXd parameters;      ///< θ: [S] (tabular) or [F] (linear)
  std::vector<double> loss_curve;  ///< regularised loss at the start and after each iteration
  int iterations = 0;
  LbfgsStop stop = LbfgsStop::IterationLimit;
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
/// MDP, a linear or mlp model is asked for an MDP without features, or a
/// hidden width is < 1.
IrlResult maxent_irl(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos, const IrlOptions& options,
                     const std::string& demos_file = "demonstrations",
                     const worlds::Demonstrations* validation = nullptr,
                     const std::string& validation_file = "validation demonstrations");

}  // namespace intent::irl
