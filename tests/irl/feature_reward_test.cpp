// A reward inferred in one world, applied to another: a linear or mlp reward
// is a function of the features and carries (its stored values do not); a
// file refuses to describe states other than those its values were computed
// for.

#include <algorithm>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/feature_reward.hpp"
#include "intent/irl/maxent_irl.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/irl/mlp_reward.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/meta_tasks.hpp"
#include "intent/worlds/reward_io.hpp"

namespace intent::irl {
namespace {

struct TwoWorlds {
  TwoWorlds() {
    worlds::GridWorldConfig config;
    config.seed = 3;
    a = worlds::generate_grid_world(config);
    b = worlds::rearrange(a, 4);
    mdp_a = worlds::grid_mdp(a), mdp_b = worlds::grid_mdp(b);
    Rng rng(5);
    demos = sample_demonstrations(mdp_a, mdp_a.reward, ExpertKind::Soft, 8, {}, rng);
  }
  // A reward file as `intent infer --model kind` writes it in world A.
  worlds::RewardFile inferred(RewardModelKind kind) const {
    IrlOptions options;
    options.model = kind, options.hidden = {8};
    const IrlResult fit = maxent_irl(mdp_a, demos, options);
    worlds::RewardFile file;
    file.model = to_string(kind);
    file.values = fit.reward;
    file.feature_names = mdp_a.feature_names;
    file.states_digest = worlds::state_digest(mdp_a);
    if (kind == RewardModelKind::Linear) file.weights = fit.parameters;
    if (kind == RewardModelKind::Mlp) {
      const MlpReward network(mdp_a.features, options.hidden);
      file.mlp_hidden = options.hidden, file.mlp_parameters = fit.parameters;
      file.feature_mean = network.feature_mean().transpose(), file.feature_scale = network.feature_scale().transpose();
    }
    return worlds::reward_from_json(worlds::reward_to_json(file), "a.json");  // through the file format
  }
  worlds::GridScene a, b;
  worlds::TabularMdp mdp_a, mdp_b;
  worlds::Demonstrations demos;
};

int argmax(const Eigen::VectorXd& v) {
  Eigen::Index i = 0;
  v.maxCoeff(&i);
  return static_cast<int>(i);
}

TEST(FeatureReward, ALinearRewardFromWorldAFindsTheGoalOfTheRearrangedWorldB) {
  const TwoWorlds w;
  const worlds::RewardFile file = w.inferred(RewardModelKind::Linear);
  const Eigen::VectorXd on_b = apply_feature_reward(file, w.mdp_b, "a.json");
  EXPECT_LT((on_b - w.mdp_b.features * file.weights).cwiseAbs().maxCoeff(), 1e-12);
  const std::vector<int> goal = worlds::goal_cells(w.b);
  EXPECT_NE(std::find(goal.begin(), goal.end(), argmax(on_b)), goal.end());
  // A's values read in B put the goal where A had it: a cell of B that is not B's goal.
  EXPECT_EQ(std::find(goal.begin(), goal.end(), argmax(file.values)), goal.end());
  EXPECT_LT(expected_value_difference(w.mdp_b, w.mdp_b.reward, on_b),
            expected_value_difference(w.mdp_b, w.mdp_b.reward, file.values));
}

TEST(FeatureReward, AnMlpRewardAppliedElsewhereIsTheTrainedNetworkOnThoseFeatures) {
  const TwoWorlds w;
  const worlds::RewardFile file = w.inferred(RewardModelKind::Mlp);
  const MlpReward trained(w.mdp_a.features, file.mlp_hidden);
  EXPECT_LT((apply_feature_reward(file, w.mdp_a, "a.json") - file.values).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((apply_feature_reward(file, w.mdp_b, "a.json") - trained.reward(file.mlp_parameters, w.mdp_b.features))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
}

TEST(FeatureReward, ValuesOfOtherStatesAreRefusedNamingTheFile) {
  const TwoWorlds w;
  // A world's digest without its MDP (what plan computes) is its MDP's.
  EXPECT_EQ(worlds::state_digest(w.b), worlds::state_digest(w.mdp_b));
  EXPECT_NE(worlds::state_digest(w.a), worlds::state_digest(w.b));
  const worlds::RewardFile tabular = w.inferred(RewardModelKind::Tabular);
  EXPECT_NO_THROW(worlds::check_reward_fits(tabular, w.mdp_a, "a.json", "A"));
  try {
    worlds::check_reward_fits(tabular, w.mdp_b, "a.json", "B");
    FAIL() << "the rearranged world's states were accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "a.json");
    EXPECT_EQ(e.field(), "states_digest");
  }
  try {
    apply_feature_reward(tabular, w.mdp_b, "a.json");
    FAIL() << "a tabular reward was applied to other states";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "model");
  }
  // A file without a digest (written before digests) is taken at its word.
  worlds::RewardFile old = tabular;
  old.states_digest.clear();
  EXPECT_NO_THROW(worlds::check_reward_fits(old, w.mdp_b, "a.json", "B"));
  // Other features: refused by count.
  worlds::TabularMdp fewer = w.mdp_b;
  fewer.features = w.mdp_b.features.leftCols(3);
  fewer.feature_names.resize(3);
  EXPECT_THROW(apply_feature_reward(w.inferred(RewardModelKind::Linear), fewer, "a.json"), Error);
}

}  // namespace
}  // namespace intent::irl
