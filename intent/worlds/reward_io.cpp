#include "intent/worlds/reward_io.hpp"

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"

namespace intent::worlds {

RewardFile reward_from_json(const nlohmann::json& document, const std::string& file) {
  const JsonField root(document, file, "");
  root.expect_format("intent.reward", 1);
  RewardFile reward;
  reward.model = root.at("model").string();
  const int S = static_cast<int>(root.at("n_states").integer(1, INT32_MAX));
  const std::vector<double> values = root.at("values").numbers(S);
  reward.values = Eigen::Map<const Eigen::VectorXd>(values.data(), S);
  if (root.has("sd")) {
    const std::vector<double> sd = root.at("sd").numbers(S);
    for (double v : sd)
      if (!(v >= 0)) root.at("sd").fail("standard deviations >= 0, one per state");
    reward.sd = Eigen::Map<const Eigen::VectorXd>(sd.data(), S);
  }
  if (root.has("grid")) {
    const auto grid = root.at("grid").integers(1, INT32_MAX, 2);
    if (grid[0] * grid[1] != S)
      root.at("grid").fail("[rows, cols] with rows * cols == n_states (" + std::to_string(S) + ")");
    reward.grid_rows = static_cast<int>(grid[0]);
    reward.grid_cols = static_cast<int>(grid[1]);
  }
  if (root.has("weights")) {
    const std::vector<double> w = root.at("weights").numbers();
    reward.weights = Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
    if (root.has("feature_names")) {
      const JsonField names = root.at("feature_names");
      names.expect_array_size(w.size());
      for (std::size_t i = 0; i < w.size(); ++i) reward.feature_names.push_back(names.at(i).string());
    }
  }
  if (root.has("mlp")) {
    const JsonField mlp = root.at("mlp");
    for (std::int64_t w : mlp.at("hidden").integers(1, 1 << 20)) reward.mlp_hidden.push_back(static_cast<int>(w));
    const std::vector<double> mean = mlp.at("feature_mean").numbers();
    const std::size_t F = mean.size();
    if (F == 0) mlp.at("feature_mean").fail("a mean per feature (at least one)");
    const std::vector<double> scale = mlp.at("feature_scale").numbers(static_cast<long>(F));
    for (double v : scale)
      if (!(v > 0)) mlp.at("feature_scale").fail("scales > 0, one per feature");
    long long count = 0, in = static_cast<long long>(F);
    for (int w : reward.mlp_hidden) count += (in + 1) * w, in = w;
    count += in + 1;
    const std::vector<double> theta = mlp.at("parameters").numbers(static_cast<long>(count));
    reward.feature_mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), static_cast<Eigen::Index>(F));
    reward.feature_scale = Eigen::Map<const Eigen::VectorXd>(scale.data(), static_cast<Eigen::Index>(F));
    reward.mlp_parameters = Eigen::Map<const Eigen::VectorXd>(theta.data(), static_cast<Eigen::Index>(count));
  }
  if (root.has("states_digest")) {
    reward.states_digest = root.at("states_digest").string();
    if (reward.states_digest.size() != 16 ||
        reward.states_digest.find_first_not_of("0123456789abcdef") != std::string::npos)
      root.at("states_digest").fail("16 lower-case hex digits");
  }
  if (root.has("info")) {
    if (!root.at("info").json().is_object()) root.at("info").fail("an object");
    reward.info = root.at("info").json();
  }
  return reward;
}

RewardFile read_reward(const std::string& path) { return reward_from_json(read_json_file(path), path); }

nlohmann::json reward_to_json(const RewardFile& reward) {
  nlohmann::json j = new_document("intent.reward", 1);
  j["model"] = reward.model;
  j["n_states"] = reward.values.size();
  j["values"] = std::vector<double>(reward.values.data(), reward.values.data() + reward.values.size());
  if (reward.sd.size() > 0) j["sd"] = std::vector<double>(reward.sd.data(), reward.sd.data() + reward.sd.size());
  if (reward.grid_rows > 0) j["grid"] = {reward.grid_rows, reward.grid_cols};
  if (reward.weights.size() > 0) {
    j["weights"] = std::vector<double>(reward.weights.data(), reward.weights.data() + reward.weights.size());
    if (!reward.feature_names.empty()) j["feature_names"] = reward.feature_names;
  }
  if (reward.mlp_parameters.size() > 0) {
    const auto list = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
    j["mlp"] = {{"hidden", reward.mlp_hidden},
                {"parameters", list(reward.mlp_parameters)},
                {"feature_mean", list(reward.feature_mean)},
                {"feature_scale", list(reward.feature_scale)}};
  }
  if (!reward.states_digest.empty()) j["states_digest"] = reward.states_digest;
  j["info"] = reward.info;
  return j;
}

void check_reward_fits(const RewardFile& reward, const TabularMdp& mdp, const std::string& file,
                       const std::string& target) {
  check_reward_fits(reward, mdp.n_states, state_digest(mdp), file, target);
}

void check_reward_fits(const RewardFile& reward, int n_states, const std::string& digest, const std::string& file,
                       const std::string& target) {
  if (reward.values.size() != n_states)
    throw Error(file, "n_states",
                "the reward has " + std::to_string(reward.values.size()) + " states, " + target + " has " +
                    std::to_string(n_states));
  if (!reward.states_digest.empty() && reward.states_digest != digest)
    throw Error(file, "states_digest",
                "the values were computed for another world's states than " + target +
                    "'s (another layout, or the same world rearranged); a linear or mlp reward can be applied to "
                    "these states (infer --model with this file, or intent.apply_reward), any other reward "
                    "inferred here");
}

void write_reward(const std::string& path, const RewardFile& reward) { write_json_file(path, reward_to_json(reward)); }

}  // namespace intent::worlds
