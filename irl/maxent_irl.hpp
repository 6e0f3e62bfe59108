#pragma once
// Tabular and linear MaxEnt IRL: fit a reward to demonstrations in one MDP.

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
  Linear    // r = features · θ, with the MDP's per-state features
};

struct IrlOptions {
  RewardModelKind model = RewardModelKind::Tabular;
  int max_iterations = 200;
  /// λ of the penalty (λ/2)·||θ||². Needed in practice: demonstrations from a
  /// deterministic expert make the unregularised optimum lie at infinity.
  double l2 = 0.01;
  double gradient_tolerance = 1e-6;
  int threads = 1;
  bool show_progress = false;
};

struct IrlResult {
  Eigen::VectorXd reward;          ///< [S]
  Eigen::VectorXd parameters;      ///< θ: [S] (tabular) or [F] (linear)
  std::vector<double> loss_curve;  ///< regularised loss at the start and after each iteration
  int iterations = 0;
  LbfgsStop stop = LbfgsStop::IterationLimit;
  bool converged() const { return stop == LbfgsStop::GradientTolerance || stop == LbfgsStop::LossTolerance; }
  double visitation_gap = 0.0;  ///< ||μ - μ_D||_∞ at the result
};

/// Fits the model to `demos` by minimising L(r(θ)) + (λ/2)||θ||² with L-BFGS
/// from θ = 0. Throws intent::Error if the demonstrations do not fit the MDP
/// or a linear model is asked for an MDP without features.
IrlResult maxent_irl(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos, const IrlOptions& options,
                     const std::string& demos_file = "demonstrations");

}  // namespace intent::irl
