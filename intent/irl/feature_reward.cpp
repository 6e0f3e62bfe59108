#include "intent/irl/feature_reward.hpp"

#include "intent/common/error.hpp"
#include "intent/irl/mlp_reward.hpp"

namespace intent::irl {

namespace {

void check_features(const worlds::RewardFile& reward, const worlds::TabularMdp& mdp, Eigen::Index model_features,
                    const std::string& file) {
  if (mdp.features.cols() != model_features)
    throw Error(file, "features",
                "the " + reward.model + " reward reads " + std::to_string(model_features) +
                    " features per state; these states have " + std::to_string(mdp.features.cols()));
  if (!reward.feature_names.empty() && !mdp.feature_names.empty() && reward.feature_names != mdp.feature_names)
    throw Error(file, "feature_names", "the reward's features are named otherwise than these states' features");
}

}  // namespace

Eigen::VectorXd apply_feature_reward(const worlds::RewardFile& reward, const worlds::TabularMdp& mdp,
                                     const std::string& file) {
  if (reward.model == "linear") {
    if (reward.weights.size() == 0) throw Error(file, "weights", "a linear reward needs its weights to be applied");
    check_features(reward, mdp, reward.weights.size(), file);
    return mdp.features * reward.weights;
  }
  if (reward.model == "mlp") {
    if (reward.mlp_parameters.size() == 0)
      throw Error(file, "mlp", "the file records no network (written before networks were kept): infer it again");
    check_features(reward, mdp, reward.feature_mean.size(), file);
    const MlpReward network(mdp.features, reward.mlp_hidden, reward.feature_mean.transpose(),
                            reward.feature_scale.transpose());
    if (network.n_parameters() != reward.mlp_parameters.size())
      throw Error(file, "mlp.parameters", "expected " + std::to_string(network.n_parameters()) + " parameters");
    return network.reward(reward.mlp_parameters);
  }
  throw Error(file, "model",
              "a " + reward.model +
                  " reward's values describe the states they were computed for and nothing else; only linear and "
                  "mlp rewards (functions of the features) apply to other states");
}

worlds::RewardFile reward_on(const worlds::RewardFile& reward, const worlds::TabularMdp& mdp, const std::string& file) {
  worlds::RewardFile out = reward;
  out.values = apply_feature_reward(reward, mdp, file);
  out.sd.resize(0);
  out.grid_rows = mdp.grid_rows, out.grid_cols = mdp.grid_cols;
  out.states_digest = worlds::state_digest(mdp);
  return out;
}

}  // namespace intent::irl
