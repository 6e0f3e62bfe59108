// What a user of a reward prior relies on: a per-cell model reads each cell
// alone, adaptation grows with the evidence and adapts what the prior says,
// and the shipped prior knows the sprite tasks (a random model does not).

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/laplace.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/irl/mandril/reward_model.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/worlds/sprite_tasks.hpp"
#include "tests/support/temp_dir.hpp"

namespace intent::irl::mandril {
namespace {

TEST(EnumNames, EveryMandrilEnumValueRoundTripsThroughItsName) {
  for (Architecture v : {Architecture::Linear, Architecture::Mlp, Architecture::Cnn, Architecture::Cell,
                         Architecture::Typed, Architecture::TypedPixels})
    EXPECT_EQ(parse_architecture(to_string(v)), v);
  for (TaskFamily v : {TaskFamily::Sprite, TaskFamily::Grid}) EXPECT_EQ(parse_task_family(to_string(v)), v);
  for (QueryLoss v : {QueryLoss::Demos, QueryLoss::Expected}) EXPECT_EQ(parse_query_loss(to_string(v)), v);
  for (AdaptedTensors v : {AdaptedTensors::All, AdaptedTensors::Head})
    EXPECT_EQ(parse_adapted_tensors(to_string(v)), v);
  for (InnerLoss v : {InnerLoss::Mean, InnerLoss::Sum}) EXPECT_EQ(parse_inner_loss(to_string(v)), v);
}

using torch::Tensor;

worlds::GridScene sprite_scene(std::uint64_t seed) {
  return worlds::generate_sprite_world(worlds::TaskSplit::Train, {}, seed);
}

worlds::Demonstrations optimal_demos(const worlds::GridScene& scene, int k, std::uint64_t seed) {
  const worlds::TabularMdp mdp = worlds::grid_mdp(scene);
  Rng rng(seed);
  return sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, k, worlds::start_cells(scene), rng);
}

// The observation with the pixels of cells a and b exchanged.
Observation swapped(const Observation& obs, int a, int b, int n, int px) {
  Observation out = obs;
  out.image = obs.image.clone();
  auto block = [&](const Tensor& image, int c) {
    return image.narrow(1, (c / n) * px, px).narrow(2, (c % n) * px, px);
  };
  block(out.image, a).copy_(block(obs.image, b));
  block(out.image, b).copy_(block(obs.image, a));
  return out;
}

TEST(CellModel, ACellsRewardFollowsItsPixelsWhereverTheyAre) {
  const worlds::GridScene scene = sprite_scene(3);
  const int a = 9, b = 54;  // (1, 1) and (6, 6): far apart
  const Observation obs = observe(scene), moved = swapped(obs, a, b, scene.size, 10);
  for (Architecture arch : {Architecture::Cell, Architecture::Cnn}) {
    ModelSpec spec;
    spec.architecture = arch;
    const RewardModel model(spec, 5);
    torch::NoGradGuard no_grad;
    const Tensor before = model.forward(obs), after = model.forward(moved);
    const double spread = (before.max() - before.min()).item<double>();
    ASSERT_GT(spread, 0.0);
    double largest_other_change = 0.0;
    for (int c = 0; c < scene.cells(); ++c)
      if (c != a && c != b)
        largest_other_change = std::max(largest_other_change, std::abs((after[c] - before[c]).item<double>()));
    if (arch == Architecture::Cell) {
      EXPECT_NEAR(after[a].item<double>(), before[b].item<double>(), 1e-12 * spread);
      EXPECT_NEAR(after[b].item<double>(), before[a].item<double>(), 1e-12 * spread);
      EXPECT_LT(largest_other_change, 1e-12 * spread);
    } else {  // the 5×5-cell receptive field: moving pixels changes the neighbours' rewards
      EXPECT_GT(largest_other_change, 1e-3 * spread);
    }
  }
}

TEST(RewardPrior, AnAdaptationPathHoldsTheModelsOfSeparateRuns) {
  const worlds::GridScene scene = sprite_scene(4);
  const worlds::Demonstrations demos = optimal_demos(scene, 4, 1);
  const RewardPrior model = RewardPrior::random("cell", scene, 2, 0.05);
  for (const Adaptation& how : {Adaptation{5, 0.05}, Adaptation{5, 0.01, true, 0.1}}) {
    const std::vector<RewardPrior> path = model.adaptation_path(scene, demos, how, {0, 2, 5});
    ASSERT_EQ(path.size(), 3u);
    EXPECT_EQ(path[0].reward(scene), model.reward(scene));
    for (int n : {1, 2}) {
      Adaptation separate = how;
      separate.steps = n == 1 ? 2 : 5;
      EXPECT_EQ(path[n].reward(scene), model.adapted(scene, demos, separate).reward(scene)) << n;
    }
  }
  EXPECT_THROW(model.adaptation_path(scene, demos, {5}, {3, 2}), Error);  // not ascending
  EXPECT_THROW(model.adapted(scene, demos, {5, 0.0, true}), Error);       // Adam without a step size
}

TEST(RewardPrior, AdamAdaptationFromScratchFitsTheDemonstrations) {
  const worlds::GridScene scene = sprite_scene(6);
  const worlds::TabularMdp mdp = worlds::grid_mdp(scene);
  const worlds::Demonstrations demos = optimal_demos(scene, 8, 2);
  const RewardPrior model = RewardPrior::random("cell", scene, 3, 0.1);
  const RewardPrior fitted = model.adapted(scene, demos, {100, 0.03, true});
  EXPECT_LT(demo_action_nll(mdp, fitted.reward(scene), demos), 0.5 * demo_action_nll(mdp, model.reward(scene), demos));
  EXPECT_EQ(fitted.metadata().at("adaptation").at("optimizer"), "adam");
}

MetaTrainConfig tiny_sprite_prior() {
  MetaTrainConfig c;
  c.architecture = "cell";
  c.hidden = 8;
  c.iterations = 2;
  c.meta_batch = 2;
  c.validation_every = 0;
  c.adapt = AdaptedTensors::Head;
  c.learn_alpha = true;
  c.alpha_per_element = true;
  c.threads = 1;
  return c;
}

// The parameters of `prior` adapted to `demos` minus the prior's own.
std::vector<Tensor> adaptation_steps(const RewardPrior& prior, const std::string& path, const worlds::GridScene& scene,
                                     const worlds::Demonstrations& demos) {
  testing::TempDir dir;
  prior.adapted(scene, demos, {1}).save(dir.file("adapted.pt"), {});
  const auto before = load_model(path).model.parameters();
  const auto after = load_model(dir.file("adapted.pt")).model.parameters();
  std::vector<Tensor> delta;
  for (std::size_t j = 0; j < before.size(); ++j) delta.push_back(after[j] - before[j]);
  return delta;
}

TEST(RewardPrior, AHeadPriorAdaptsItsHeadAndASumLossStepsFurtherWithMoreEvidence) {
  testing::TempDir dir;
  const worlds::GridScene scene = sprite_scene(8);
  const worlds::Demonstrations one = optimal_demos(scene, 1, 3);
  worlds::Demonstrations twice = one;  // the same demonstration twice: twice the evidence, the same mean
  twice.trajectories.push_back(one.trajectories[0]);
  for (InnerLoss loss : {InnerLoss::Mean, InnerLoss::Sum}) {
    MetaTrainConfig c = tiny_sprite_prior();
    c.inner_loss = loss;
    const std::string path = dir.file(to_string(loss) + ".pt");
    meta_train(c, path, false);
    const std::size_t head = load_model(path).model.parameters().size() - 2;  // the head's weight
    {
      // The head's weight starts at 0, so that the stored float parameters after one step hold the step
      // itself at full precision: from a nonzero value the step is a few float ulps of it, and the ratio of
      // two such rounded steps is not 2 (it was 11/6 in one build).
      LoadedModel m = load_model(path);
      torch::NoGradGuard no_grad;
      m.model.parameters()[head].zero_();
      save_model(path, m.model, m.metadata, m.extra);
    }
    const RewardPrior prior = RewardPrior::load(path);
    const std::vector<Tensor> d1 = adaptation_steps(prior, path, scene, one);
    const std::vector<Tensor> d2 = adaptation_steps(prior, path, scene, twice);
    // Only the head's weight moves: not the layers below, and not its bias, the constant shift.
    for (std::size_t j = 0; j < d1.size(); ++j) {
      if (j != head) {
        EXPECT_EQ(d1[j].abs().max().item<double>(), 0.0) << j;
      }
    }
    const double ratio = d2[head].abs().max().item<double>() / d1[head].abs().max().item<double>();
    EXPECT_GT(d1[head].abs().max().item<double>(), 0.0);
    EXPECT_NEAR(ratio, loss == InnerLoss::Sum ? 2.0 : 1.0, 1e-9) << to_string(loss);
  }
}

TEST(RewardPrior, HeadPosteriorIsTheLaplaceOfTheFiniteDifferenceJacobianAndTravelsWithTheModel) {
  // σ from with_posterior against the Laplace covariance of a head Jacobian
  // taken by central differences of the reward w.r.t. the head's parameters.
  testing::TempDir dir;
  const worlds::GridScene a = sprite_scene(9), b = worlds::rearrange(a, 10);
  const worlds::Demonstrations demos = optimal_demos(a, 4, 5);
  const RewardPrior model = RewardPrior::random("cell", a, 4, 0.1).adapted(a, demos, {5, 0.05});
  EXPECT_FALSE(model.has_posterior());
  EXPECT_THROW(model.reward_sd(b), Error);
  const RewardPrior posterior = model.with_posterior(a, demos, 2.0);
  posterior.save(dir.file("p.pt"), nullptr);
  RewardModel net = load_model(dir.file("p.pt")).model;
  auto& p = net.parameters();
  const Observation obs_a = observe(a), obs_b = observe(b);
  auto fd_jacobian = [&](const Observation& obs) {
    torch::NoGradGuard no_grad;
    std::vector<Tensor*> head{&p[p.size() - 2], &p.back()};
    Eigen::MatrixXd j(obs.features.size(0), head[0]->numel() + head[1]->numel());
    const double h = 1e-6;
    int column = 0;
    for (Tensor* t : head)
      for (std::int64_t k = 0; k < t->numel(); ++k, ++column) {
        const double saved = t->view(-1)[k].item<double>();
        t->view(-1)[k] = saved + h;
        const Tensor up = net.forward(obs).clone();
        t->view(-1)[k] = saved - h;
        const Tensor down = net.forward(obs).clone();
        t->view(-1)[k] = saved;
        const Tensor d = ((up - down) / (2 * h)).contiguous();
        j.col(column) = Eigen::Map<const Eigen::VectorXd>(d.data_ptr<double>(), d.numel());
      }
    return j;
  };
  // The bias (the last column) moves every cell's reward alike, which MaxEnt cannot see: the posterior is
  // over the head's weights alone, the bias with no variance.
  const worlds::TabularMdp mdp = worlds::grid_mdp(a);
  const Eigen::MatrixXd j_a = fd_jacobian(obs_a), j_b = fd_jacobian(obs_b);
  const Eigen::Index weights = j_a.cols() - 1;
  ASSERT_LT((j_a.col(weights).array() - 1.0).abs().maxCoeff(), 1e-6);
  const Eigen::MatrixXd sigma = laplace_covariance(mdp, demo_statistics(mdp, demos, RewardKind::State, "demos"),
                                                   model.reward(a), j_a.leftCols(weights), 2.0);
  const Eigen::VectorXd expected = irl::reward_sd(j_b.leftCols(weights), sigma), sd = posterior.reward_sd(b);
  EXPECT_LT((sd - expected).norm(), 1e-5 * expected.norm());
  EXPECT_GT(expected.minCoeff(), 0.0);
  EXPECT_EQ(RewardPrior::load(dir.file("p.pt")).reward_sd(b), sd);  // saved with the model
  // More demonstrations, tighter posterior.
  const worlds::Demonstrations more = optimal_demos(a, 16, 5);
  EXPECT_LT(model.with_posterior(a, more, 2.0).reward_sd(b).mean(), sd.mean());
}

}  // namespace
}  // namespace intent::irl::mandril
