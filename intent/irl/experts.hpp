#pragma once
// Expert demonstrations: rollouts of the optimal or soft-optimal policy of a
// known reward, used to make test data and the shipped examples.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "intent/common/rng.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::irl {

enum class ExpertKind {
  Optimal,  // greedy w.r.t. the optimal Q_t (ties to the lowest action)
  Soft      // samples a ~ π_t(·|s) of soft value iteration (the MaxEnt model of the expert)
};
/// "optimal" or "soft".
std::string to_string(ExpertKind kind);
/// Throws intent::Error naming `field` unless `name` is optimal or soft.
ExpertKind parse_expert_kind(const std::string& name, const std::string& field = "policy");

/// A demonstrator of meta-training's mix: an expert kind and, for Soft, its rationality β.
struct Demonstrator {
  ExpertKind kind = ExpertKind::Optimal;
  double rationality = 1.0;  ///< β > 0 (Soft only)
};
/// "optimal", or "soft:β" (β as %g).
std::string to_string(const Demonstrator& demonstrator);
/// "optimal", "soft" (β = 1) or "soft:β" with β > 0 finite. Throws intent::Error naming `field` otherwise.
Demonstrator parse_demonstrator(const std::string& name, const std::string& field = "demonstrators");

/// `count` trajectories of T states (and T actions) under `reward` [S], each
/// from a start drawn uniformly from `starts` (from mdp.start when empty), moving
/// by sampling the MDP's transitions. A Soft expert of `rationality` β > 0
/// samples the MaxEnt policy of β·reward, π_t ∝ exp(β Q_t) with Q_t the soft
/// values at temperature 1/β: β = 1 is the model MaxEnt IRL assumes, smaller is
/// noisier, and β → ∞ approaches the optimal expert (rationality is not used by
/// Optimal). Deterministic given `rng`'s state. Throws intent::Error for
/// count < 1, a bad reward, starts out of range, or β not positive and finite.
worlds::Demonstrations sample_demonstrations(const worlds::TabularMdp& mdp, const Eigen::VectorXd& reward,
                                             ExpertKind kind, int count, const std::vector<int>& starts, Rng& rng,
                                             double rationality = 1.0);

}  // namespace intent::irl
