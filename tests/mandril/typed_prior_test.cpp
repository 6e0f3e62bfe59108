// The typed reward head's promises to a user whose objects the prior never
// saw: relabelling object types changes nothing, a type absent from every
// training scene starts where a trained one does, and the constant shift (a
// direction MaxEnt cannot see) gets no step and no posterior variance. Each
// property is checked against the per-cell MLP, which breaks it, so that each
// test can fail.

#include <algorithm>
#include <cstdio>
#include <map>
#include <numeric>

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
#include "intent/worlds/grid_tasks.hpp"
#include "intent/worlds/sprite_tasks.hpp"
#include "intent/worlds/sprites.hpp"
#include "tests/support/temp_dir.hpp"

namespace intent::irl::mandril {
namespace {

// A few meta-iterations on the grid family's training split (types 6 and 7 never appear).
std::string tiny_grid_prior(const testing::TempDir& dir, const std::string& architecture) {
  MetaTrainConfig c;
  c.family = TaskFamily::Grid;
  c.architecture = architecture;
  c.counts = worlds::ObjectCounts::Random;
  c.hidden = 8;
  c.iterations = 20;
  c.meta_batch = 4;
  c.inner_steps = 2;
  c.learn_alpha = true;
  c.inner_loss = InnerLoss::Sum;
  c.query = QueryLoss::Expected;
  c.validation_every = 0;
  c.threads = 1;
  c.seed = 4;
  const std::string path = dir.file(architecture + ".pt");
  meta_train(c, path, false);
  return path;
}

worlds::GridScene held_out_scene(std::uint64_t seed) {
  worlds::GridWorldConfig config;
  config.seed = seed;
  config.counts = worlds::ObjectCounts::Random;
  return worlds::generate_grid_split_world(worlds::TaskSplit::TestUnseen, config);
}

worlds::Demonstrations demos_of(const worlds::GridScene& scene, int k) {
  const worlds::TabularMdp mdp = worlds::grid_mdp(scene);
  Rng rng(11);
  return sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, k, worlds::start_cells(scene), rng);
}

// `scene` with every object type t renamed permutation[t] (the task's types too).
worlds::GridScene relabelled(const worlds::GridScene& scene, const std::vector<int>& permutation) {
  worlds::GridScene out = scene;
  for (int& o : out.object)
    if (o >= 0) o = permutation[o];
  out.task->goal_type = permutation[scene.task->goal_type];
  for (int& t : out.task->obstacle_types) t = permutation[t];
  return out;
}

TEST(TypedPrior, RelabellingObjectTypesLeavesTheAdaptedRewardUnchanged) {
  testing::TempDir dir;
  std::vector<int> permutation(8);
  std::iota(permutation.begin(), permutation.end(), 0);
  Rng(3).shuffle(permutation);
  for (const char* architecture : {"typed", "mlp"}) {
    const RewardPrior prior = RewardPrior::load(tiny_grid_prior(dir, architecture));
    double largest = 0.0, spread = 0.0;
    for (std::uint64_t seed : {1, 2, 3}) {
      const worlds::GridScene a = held_out_scene(seed), b = worlds::rearrange(a, seed + 10);
      const worlds::Demonstrations demos = demos_of(a, 2);  // the same states in both labellings
      const Eigen::VectorXd r = prior.adapted(a, demos, {5}).reward(b);
      const Eigen::VectorXd s =
          prior.adapted(relabelled(a, permutation), demos, {5}).reward(relabelled(b, permutation));
      largest = std::max(largest, (r - s).lpNorm<Eigen::Infinity>());
      spread = std::max(spread, r.maxCoeff() - r.minCoeff());
    }
    ASSERT_GT(spread, 0.1) << architecture;
    if (std::string(architecture) == "typed")
      EXPECT_LT(largest, 1e-12 * spread) << "the typed reward depends on the labels";
    else
      EXPECT_GT(largest, 1e-3 * spread) << "the MLP control should read the labels (else this test cannot fail)";
  }
}

TEST(TypedPrior, ATypeNoTrainingSceneHeldStartsWhereATrainedTypeDoes) {
  // Type 7 is held out of the training split; type 0 is in every kind of role there.
  testing::TempDir dir;
  worlds::GridScene scene = held_out_scene(5);
  scene.object.assign(scene.cells(), -1);
  scene.terrain.assign(scene.cells(), 1);
  scene.object[3] = 0, scene.object[20] = 7;
  for (const char* architecture : {"typed", "mlp"}) {
    const Eigen::VectorXd r = RewardPrior::load(tiny_grid_prior(dir, architecture)).reward(scene);
    if (std::string(architecture) == "typed")
      EXPECT_EQ(r[3], r[20]) << "an unseen type is read otherwise than a seen one";
    else
      EXPECT_GT(std::abs(r[3] - r[20]), 1e-3) << "the MLP control should tell them apart (else this test cannot fail)";
  }
}

TEST(TypedPrior, TheConstantShiftGetsNoStepAndNoPosteriorVariance) {
  // Every cell has one terrain, so adding c to every terrain weight adds c to every reward.
  testing::TempDir dir;
  const std::string path = tiny_grid_prior(dir, "typed");
  const worlds::GridScene a = held_out_scene(7), b = worlds::rearrange(a, 8);
  const worlds::Demonstrations demos = demos_of(a, 4);
  const RewardPrior prior = RewardPrior::load(path);
  const RewardPrior adapted = prior.adapted(a, demos, {5});
  adapted.with_posterior(a, demos, 1.0).save(dir.file("adapted.pt"), nullptr);
  const LoadedModel before = load_model(path), after = load_model(dir.file("adapted.pt"));
  const torch::Tensor step = after.model.parameters()[0] - before.model.parameters()[0];
  EXPECT_GT(step.abs().max().item<double>(), 1e-6) << "the terrain weights should adapt";
  EXPECT_LT(std::abs(step.sum().item<double>()), 1e-12) << "the step moved the reward by a constant";
  torch::Tensor covariance;
  for (const auto& [name, t] : after.extra)
    if (name == "posterior.covariance") covariance = t;
  ASSERT_TRUE(covariance.defined());
  torch::Tensor shift = torch::zeros({covariance.size(0)}, torch::kFloat64);
  shift.narrow(0, 0, a.n_terrain_types()).fill_(1.0);
  EXPECT_LT(torch::mv(covariance, shift).abs().max().item<double>(), 1e-12);
  // What remains is informative: cells far from every demonstration are less certain than cells on them.
  const Eigen::VectorXd sd = adapted.with_posterior(a, demos, 1.0).reward_sd(b);
  EXPECT_GT(sd.maxCoeff(), 2.0 * sd.minCoeff());
}

TEST(TypedPrior, MapAdaptationMovesFurtherUnderAWeakerImplicitPriorAndFindsTheGoal) {
  // The implicit prior of n gradient steps has precision 1/(n·α): few steps keep the prior's reward, many
  // let the demonstrations speak. Only a model linear in what it adapts has a convex MAP problem.
  testing::TempDir dir;
  const RewardPrior prior = RewardPrior::load(tiny_grid_prior(dir, "typed"));
  const worlds::GridScene a = held_out_scene(12), b = worlds::rearrange(a, 13);
  const worlds::Demonstrations demos = demos_of(a, 4);
  const Eigen::VectorXd start = prior.reward(a);
  double moved_before = 0.0;
  for (int n : {1, 10, 1000}) {
    const RewardPrior adapted = prior.map_adapted(a, demos, n);
    const double moved = (adapted.reward(a) - start).norm();
    EXPECT_GT(moved, moved_before) << n;
    moved_before = moved;
    if (n == 1000) {
      Eigen::Index best = 0;
      adapted.reward(b).maxCoeff(&best);
      const std::vector<int> goals = worlds::goal_cells(b);
      EXPECT_NE(std::find(goals.begin(), goals.end(), static_cast<int>(best)), goals.end());
    }
  }
  EXPECT_THROW(prior.map_adapted(a, demos, -1), Error);
  EXPECT_THROW(RewardPrior::load(tiny_grid_prior(dir, "mlp")).map_adapted(a, demos, 10), Error);
}

TEST(TypedPrior, TheImplicitPriorGivesATypeTheDemonstrationsNeverSawThePriorVarianceOfItsSteps) {
  // With prior_precision 0 the posterior's prior is that of the model's own gradient steps: precision
  // K / (scale · n · α) per parameter. A type absent from the scene has no likelihood term (its Jacobian
  // column is 0), so its variance is exactly that prior's, n · α_u · scale / K (the `sum` loss: scale = K).
  testing::TempDir dir;
  const std::string path = tiny_grid_prior(dir, "typed");
  const RewardPrior prior = RewardPrior::load(path);
  const worlds::GridScene a = held_out_scene(14);
  const worlds::Demonstrations demos = demos_of(a, 3);
  int absent = -1;
  for (int t = 0; t < a.n_object_types && absent < 0; ++t)
    if (std::find(a.object.begin(), a.object.end(), t) == a.object.end()) absent = t;
  ASSERT_GE(absent, 0);
  prior.with_posterior(a, demos, 0.0).save(dir.file("p.pt"), nullptr);
  const LoadedModel saved = load_model(dir.file("p.pt"));
  torch::Tensor covariance, alpha_u;
  for (const auto& [name, t] : saved.extra) {
    if (name == "posterior.covariance") covariance = t;
    if (name == "alpha.2") alpha_u = t;
  }
  ASSERT_TRUE(covariance.defined() && alpha_u.defined());
  const int u = a.n_terrain_types() + 1 + absent;
  const double expected = prior.inner_steps() * alpha_u.item<double>();  // scale / K = 1 for the sum loss
  EXPECT_NEAR(covariance[u][u].item<double>(), expected, 1e-9 * expected);
  EXPECT_THROW(prior.with_posterior(a, demos, -1.0), Error);
}

TEST(TypedPixelsPrior, ItsReadOutGivesEverySpriteItNeverSawACodeOfItsOwn) {
  // The read-out is trained on training sprites (0..79) only. What the typed head needs of a held-out
  // sprite (80..99) is a type code of its own: the code it reads in most of its cells (so that u learns
  // it from the demonstrations there) and no other sprite's, so that no two roles merge. A cell read
  // otherwise falls back to the prior of an unknown object (b < 0): safe for an obstacle, a lost cell for
  // a goal of several. Its attributes (shape, colour, pattern) are new combinations of seen ones; reading
  // them right is the way to such a code: measured (0.93 of the attributes, 0.90 of the cells reading
  // their sprite's code) and printed, not required.
  testing::TempDir dir;
  MetaTrainConfig c;
  c.family = TaskFamily::Sprite;
  c.architecture = "typed-pixels";
  c.counts = worlds::ObjectCounts::Random;
  c.iterations = 1;
  c.validation_every = 0;
  c.threads = 1;
  meta_train(c, dir.file("p.pt"), false);
  const RewardModel model = load_model(dir.file("p.pt")).model;
  std::map<int, std::map<int, int>> codes;  // held-out sprite -> code -> cells
  int right = 0, attributes = 0, objects_right = 0, cells = 0;
  for (std::uint64_t seed = 0; seed < 16; ++seed) {
    worlds::SpriteWorldConfig config;
    config.counts = worlds::ObjectCounts::Random;
    const worlds::GridScene scene = worlds::generate_sprite_world(worlds::TaskSplit::TestUnseen, config, seed);
    torch::NoGradGuard no_grad;
    const torch::Tensor logits = model.readout_logits(model.parameters(), observe(scene));
    for (int cell = 0; cell < scene.cells(); ++cell) {
      const int o = scene.object[cell];
      objects_right += (logits[cell][2].item<double>() > 0) == (o >= 0), ++cells;
      if (o < 0) continue;
      ASSERT_TRUE(worlds::is_held_out_sprite(o));
      const worlds::SpriteLook look = worlds::sprite_look(o);
      const int shape = logits[cell].narrow(0, 3, 5).argmax().item<int>();
      const int colour = logits[cell].narrow(0, 8, 5).argmax().item<int>();
      const int pattern = logits[cell].narrow(0, 13, 4).argmax().item<int>();
      right += (shape == look.shape) + (colour == look.colour) + (pattern == look.pattern), attributes += 3;
      ++codes[o][shape * 20 + colour * 4 + pattern];
    }
  }
  EXPECT_GT(static_cast<double>(objects_right) / cells, 0.99) << objects_right << " of " << cells;
  std::map<int, int> owner;  // each sprite's most frequent code -> the sprite
  int consistent = 0, total = 0;
  for (const auto& [sprite, counts] : codes) {
    auto top = std::max_element(counts.begin(), counts.end(), [](auto& a, auto& b) { return a.second < b.second; });
    int cells_of_sprite = 0;
    for (const auto& [code, n] : counts) cells_of_sprite += n;
    EXPECT_GT(2 * top->second, cells_of_sprite) << "sprite " << sprite << " reads no code in most of its cells";
    consistent += top->second, total += cells_of_sprite;
    EXPECT_EQ(owner.count(top->first), 0u) << "sprites " << owner[top->first] << " and " << sprite << " share a code";
    owner[top->first] = sprite;
  }
  EXPECT_GE(codes.size(), 15u);
  std::printf("held-out attribute accuracy %.3f (%d of %d); cells reading their sprite's code %.3f\n",
              static_cast<double>(right) / attributes, right, attributes, static_cast<double>(consistent) / total);
}

TEST(TypedPixelsPrior, ItsPosteriorIsTheLaplaceOfTheFiniteDifferenceJacobian) {
  // σ from with_posterior (whose Jacobian is the head's features, one forward pass) against the Laplace
  // covariance of a Jacobian by central differences of the reward w.r.t. w, b and u, restricted by
  // Gram–Schmidt to the directions orthogonal to the shift (every terrain weight at once).
  testing::TempDir dir;
  const worlds::GridScene a = worlds::generate_sprite_world(worlds::TaskSplit::Train, {}, 21),
                          b = worlds::rearrange(a, 22);
  const worlds::Demonstrations demos = demos_of(a, 4);
  const RewardPrior model = RewardPrior::random("typed-pixels", a, 3, 0.1).adapted(a, demos, {3, 0.05});
  model.save(dir.file("m.pt"), nullptr);
  RewardModel net = load_model(dir.file("m.pt")).model;
  auto& p = net.parameters();
  auto fd_jacobian = [&](const Observation& obs) {
    torch::NoGradGuard no_grad;
    const std::size_t first = p.size() - 3;
    std::int64_t columns = 0;
    for (std::size_t j = first; j < p.size(); ++j) columns += p[j].numel();
    Eigen::MatrixXd jac(obs.image.size(1) / 10 * (obs.image.size(2) / 10), columns);
    const double h = 1e-6;
    int column = 0;
    for (std::size_t j = first; j < p.size(); ++j)
      for (std::int64_t k = 0; k < p[j].numel(); ++k, ++column) {
        const double saved = p[j].view(-1)[k].item<double>();
        p[j].view(-1)[k] = saved + h;
        const torch::Tensor up = net.forward(obs).clone();
        p[j].view(-1)[k] = saved - h;
        const torch::Tensor down = net.forward(obs).clone();
        p[j].view(-1)[k] = saved;
        const torch::Tensor d = ((up - down) / (2 * h)).contiguous();
        jac.col(column) = Eigen::Map<const Eigen::VectorXd>(d.data_ptr<double>(), d.numel());
      }
    return jac;
  };
  const Eigen::MatrixXd j_a = fd_jacobian(observe(a)), j_b = fd_jacobian(observe(b));
  const Eigen::Index P = j_a.cols();
  Eigen::VectorXd shift = Eigen::VectorXd::Zero(P);
  shift.head(a.n_terrain_types()).setOnes();
  ASSERT_LT((j_a * shift - Eigen::VectorXd::Ones(j_a.rows())).lpNorm<Eigen::Infinity>(), 1e-6);
  Eigen::MatrixXd q(P, P - 1);  // Gram–Schmidt of the unit vectors e_1.. against the shift
  for (Eigen::Index c = 0, e = 0; c < P - 1; ++e) {
    Eigen::VectorXd v = Eigen::VectorXd::Unit(P, e);
    v -= v.dot(shift) / shift.squaredNorm() * shift;
    for (Eigen::Index d = 0; d < c; ++d) v -= v.dot(q.col(d)) * q.col(d);
    if (v.norm() < 1e-9) continue;
    q.col(c++) = v.normalized();
  }
  const worlds::TabularMdp mdp = worlds::grid_mdp(a);
  const Eigen::MatrixXd sigma =
      laplace_covariance(mdp, demo_statistics(mdp, demos, RewardKind::State, "demos"), model.reward(a), j_a * q, 1.0);
  const Eigen::VectorXd expected = irl::reward_sd(j_b * q, sigma);
  const Eigen::VectorXd sd = model.with_posterior(a, demos, 1.0).reward_sd(b);
  EXPECT_LT((sd - expected).norm(), 1e-5 * expected.norm());
  EXPECT_GT(expected.maxCoeff(), 0.0);
}

TEST(TypedPixelsPrior, ReadsSpriteWorldsOfAnotherSizeCellByCellAndFindsTheGoalThere) {
  // The read-out is per cell, so the 8×8-trained prior reads a 16×16 world (as does the cell prior,
  // sprite.pt); a CNN, whose receptive field spans cells (trained on 8×8 borders), still refuses it.
  const std::string priors = std::string(INTENT_SOURCE_DIR) + "/data/priors/";
  const RewardPrior prior = RewardPrior::load(priors + "sprite-typed.pt");
  int found = 0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    worlds::SpriteWorldConfig config;
    config.size = 16;
    config.counts = worlds::ObjectCounts::Random;
    const worlds::GridScene a = worlds::generate_sprite_world(worlds::TaskSplit::TestUnseen, config, seed);
    const worlds::GridScene b = worlds::rearrange(a, seed + 50);
    const Eigen::VectorXd r = prior.map_adapted(a, demos_of(a, 4)).reward(b);
    ASSERT_EQ(r.size(), 256);
    Eigen::Index best = 0;
    r.maxCoeff(&best);
    const std::vector<int> goals = worlds::goal_cells(b);
    found += std::find(goals.begin(), goals.end(), static_cast<int>(best)) != goals.end();
  }
  EXPECT_GE(found, 3) << "the goal was the 16×16 reward's argmax in " << found << " of 4 worlds";
  worlds::SpriteWorldConfig config;
  config.size = 16;
  const worlds::GridScene big = worlds::generate_sprite_world(worlds::TaskSplit::TestUnseen, config, 9);
  EXPECT_EQ(RewardPrior::load(priors + "sprite.pt").reward(big).size(), 256);
  worlds::SpriteWorldConfig small;
  const worlds::GridScene eight = worlds::generate_sprite_world(worlds::TaskSplit::TestUnseen, small, 9);
  try {
    RewardPrior::random("cnn", eight, 1, 0.1).reward(big);
    ADD_FAILURE() << "a CNN prior of 8x8 worlds read a 16x16 world";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("16x16"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace intent::irl::mandril
