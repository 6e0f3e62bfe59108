#pragma once
// A reward file's model on another MDP's states. A linear or mlp reward is a
// function of the per-state features, so it carries to any world described by
// the same features (a rearranged one, another size); its stored values, like
// a tabular reward's, describe only the states they were computed for.

#include <string>

#include <Eigen/Core>

#include "intent/worlds/mdp.hpp"
#include "intent/worlds/reward_io.hpp"

namespace intent::irl {

/// [S]: the reward `reward` (read from `file`) gives each state of `mdp`:
/// linear, weights · φ(s); mlp, the recorded network on φ(s) standardised as
/// its training states' features were. Throws intent::Error naming `file`
/// when the model is neither (field `model`), when the file records no
/// weights or network, or when `mdp`'s features differ from the model's in
/// number, or in name where both have names (field `features`).
Eigen::VectorXd apply_feature_reward(const worlds::RewardFile& reward, const worlds::TabularMdp& mdp,
                                     const std::string& file);

/// The file `reward` (from `file`) as it reads on `mdp`: apply_feature_reward's
/// values, the model (weights or network) kept, and `mdp`'s state digest and
/// grid shape. The posterior sd, which describes the old states, is dropped.
worlds::RewardFile reward_on(const worlds::RewardFile& reward, const worlds::TabularMdp& mdp, const std::string& file);

}  // namespace intent::irl
