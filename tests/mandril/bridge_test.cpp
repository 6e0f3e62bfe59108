// The autograd bridge against a reference that unrolls soft value iteration in
// plain LibTorch autograd (dense transitions): loss, gradient and Hessian-vector
// products of model parameters agree to 1e-6 relative in double precision, for
// the linear, MLP and CNN reward models, and so does a second-order MAML
// meta-gradient through one inner step.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "intent/irl/experts.hpp"
#include "intent/irl/mandril/maxent_bridge.hpp"
#include "intent/irl/mandril/reward_model.hpp"
#include "intent/worlds/sprite_tasks.hpp"

namespace intent::irl::mandril {
namespace {

using torch::Tensor;

// L(r) = p̂0 · V_0 - μ_D · r, with V unrolled in autograd from dense P [A, S, S].
Tensor reference_loss(const worlds::TabularMdp& mdp, const DemoStatistics& demos, const Tensor& r) {
  const int S = mdp.n_states, A = mdp.n_actions;
  Tensor P = torch::zeros({A, S, S}, torch::kFloat64);
  auto acc = P.accessor<double, 3>();
  for (int a = 0; a < A; ++a)
    for (int s = 0; s < S; ++s) {
      const int row = mdp.row(s, a);
      for (std::int64_t k = mdp.transitions.row_ptr[row]; k < mdp.transitions.row_ptr[row + 1]; ++k)
        acc[a][s][mdp.transitions.col[k]] = mdp.transitions.value[k];
    }
  const Tensor p0 = torch::from_blob(const_cast<double*>(demos.start.data()), {S}, torch::kFloat64).clone();
  const Tensor mu_d = torch::from_blob(const_cast<double*>(demos.visitation.data()), {S}, torch::kFloat64).clone();
  Tensor V = torch::zeros({S}, torch::kFloat64);
  for (int t = mdp.horizon - 1; t >= 0; --t) {
    const Tensor Q = r.unsqueeze(0) + mdp.discount * torch::matmul(P, V);  // [A, S]
    V = torch::logsumexp(Q, 0);
  }
  return torch::dot(p0, V) - torch::dot(mu_d, r);
}

Tensor flat(const std::vector<Tensor>& ts) {
  std::vector<Tensor> f;
  for (const auto& t : ts) f.push_back(t.reshape({-1}));
  return torch::cat(f);
}

double relative_error(const Tensor& a, const Tensor& b) {
  return (a - b).norm().item<double>() / std::max(1e-12, std::max(a.norm().item<double>(), b.norm().item<double>()));
}

struct Fixture {
  Fixture() : scene(worlds::generate_sprite_world(worlds::TaskSplit::Train, {}, 4)), mdp(worlds::grid_mdp(scene)) {
    Rng rng(1);
    demos = demo_statistics(mdp, sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, 3, {}, rng));
    obs = observe(scene);
  }
  worlds::GridScene scene;
  worlds::TabularMdp mdp;
  DemoStatistics demos;
  Observation obs;
};

RewardModel make_model(Architecture a, const Fixture& f) {
  ModelSpec spec;
  spec.architecture = a;
  spec.n_features = static_cast<int>(f.obs.features.size(1));
  spec.hidden = 8;
  return RewardModel(spec, 7);
}

class BridgeMatchesUnrolledAutograd : public ::testing::TestWithParam<Architecture> {};

TEST_P(BridgeMatchesUnrolledAutograd, LossGradientAndHvpOfParameters) {
  const Fixture f;
  RewardModel model = make_model(GetParam(), f);
  auto& params = model.parameters();
  MaxEntSlot slot(f.mdp, 1);
  slot.set_demos({f.demos});

  const Tensor r = model.forward(f.obs);
  const Tensor loss_bridge = maxent_loss(r.unsqueeze(0), slot)[0];
  const Tensor loss_ref = reference_loss(f.mdp, f.demos, model.forward(f.obs));
  EXPECT_NEAR(loss_bridge.item<double>(), loss_ref.item<double>(), 1e-9 * std::abs(loss_ref.item<double>()));

  const auto g_bridge = torch::autograd::grad({loss_bridge}, params, {}, true, true);
  const auto g_ref = torch::autograd::grad({loss_ref}, params, {}, true, true);
  EXPECT_LT(relative_error(flat(g_bridge), flat(g_ref)), 1e-6);

  torch::manual_seed(3);
  std::vector<Tensor> v;
  for (const auto& p : params) v.push_back(torch::randn_like(p));
  auto dot = [&](const std::vector<Tensor>& g) {
    Tensor s = torch::zeros({}, torch::kFloat64);
    for (std::size_t i = 0; i < g.size(); ++i) s = s + (g[i] * v[i]).sum();
    return s;
  };
  const auto hv_bridge = torch::autograd::grad({dot(g_bridge)}, params, {}, true, false, true);
  const auto hv_ref = torch::autograd::grad({dot(g_ref)}, params, {}, true, false, true);
  EXPECT_LT(relative_error(flat(hv_bridge), flat(hv_ref)), 1e-6);
  EXPECT_GT(flat(hv_ref).norm().item<double>(), 0.0);
}

TEST_P(BridgeMatchesUnrolledAutograd, SecondOrderMamlMetaGradient) {
  // meta-loss = L_query(θ - α ∇θ L_support(θ)), support and query in the same MDP
  // with different demonstrations: the exact second-order MAML objective.
  const Fixture f;
  RewardModel model = make_model(GetParam(), f);
  auto& theta = model.parameters();
  Rng rng(9);
  const DemoStatistics query =
      demo_statistics(f.mdp, sample_demonstrations(f.mdp, f.mdp.reward, ExpertKind::Soft, 5, {}, rng));
  const double alpha = 0.05;
  MaxEntSlot support_slot(f.mdp, 1), query_slot(f.mdp, 1);
  support_slot.set_demos({f.demos});
  query_slot.set_demos({query});

  auto meta_gradient = [&](const std::function<Tensor(const Tensor&, bool)>& loss) {
    const auto g = torch::autograd::grad({loss(model.forward(theta, f.obs), true)}, theta, {}, true, true);
    std::vector<Tensor> phi;
    for (std::size_t i = 0; i < theta.size(); ++i) phi.push_back(theta[i] - alpha * g[i]);
    return flat(torch::autograd::grad({loss(model.forward(phi, f.obs), false)}, theta));
  };
  const Tensor bridge = meta_gradient([&](const Tensor& r, bool support) {
    return maxent_loss(r.unsqueeze(0), support ? support_slot : query_slot)[0];
  });
  const Tensor reference =
      meta_gradient([&](const Tensor& r, bool support) { return reference_loss(f.mdp, support ? f.demos : query, r); });
  EXPECT_LT(relative_error(bridge, reference), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Models, BridgeMatchesUnrolledAutograd,
                         ::testing::Values(Architecture::Linear, Architecture::Mlp, Architecture::Cnn,
                                           Architecture::Cell),
                         [](const auto& info) { return to_string(info.param); });

TEST(Bridge, BatchedLossesAreThePerTaskLosses) {
  const Fixture f;
  Rng rng(2);
  const DemoStatistics other =
      demo_statistics(f.mdp, sample_demonstrations(f.mdp, f.mdp.reward, ExpertKind::Soft, 4, {}, rng));
  MaxEntSlot slot(f.mdp, 2);
  slot.set_demos({f.demos, other});
  torch::manual_seed(4);
  const Tensor r = torch::randn({2, f.mdp.n_states}, torch::kFloat64).requires_grad_(true);
  const Tensor losses = maxent_loss(r, slot);
  EXPECT_NEAR(losses[0].item<double>(), reference_loss(f.mdp, f.demos, r[0]).item<double>(), 1e-9);
  EXPECT_NEAR(losses[1].item<double>(), reference_loss(f.mdp, other, r[1]).item<double>(), 1e-9);
  const Tensor g = torch::autograd::grad({losses.sum()}, {r})[0];
  const Tensor g1 = torch::autograd::grad({reference_loss(f.mdp, other, r[1])}, {r})[0];
  EXPECT_LT(relative_error(g[1], g1[1]), 1e-9);
}

TEST(Bridge, BackwardAfterTheSlotWasReusedFailsLoudly) {
  const Fixture f;
  MaxEntSlot slot(f.mdp, 1);
  slot.set_demos({f.demos});
  const Tensor r = torch::zeros({1, f.mdp.n_states}, torch::kFloat64).requires_grad_(true);
  const Tensor first = maxent_loss(r, slot);
  const auto g = torch::autograd::grad({first.sum()}, {r}, {}, true, true)[0];
  maxent_loss(r * 2, slot);  // replaces the solver state the HVP of `first` needs
  EXPECT_THROW(torch::autograd::grad({g.sum()}, {r}), std::exception);
}

}  // namespace
}  // namespace intent::irl::mandril
