// The FLO classifier's derivatives against central finite differences in
// double precision: the inner-loop gradient, and the second-order MAML
// meta-gradient through the inner step (in θ and in the learned step sizes).

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "goals/goal_net.hpp"

namespace intent::goals {
namespace {

namespace F = torch::nn::functional;
using torch::Tensor;

GoalNet double_net(bool coords) {
  GoalNetSpec spec;
  spec.image_px = 16;
  spec.channels = 4;
  spec.hidden = 6;
  spec.coords = coords;
  const GoalNet f(spec, 3);
  std::vector<Tensor> p;
  for (const Tensor& t : f.parameters()) p.push_back(t.detach().to(torch::kFloat64).requires_grad_(true));
  return GoalNet(spec, p);
}

Tensor images(int n, std::uint64_t seed) {
  auto g = at::detail::createCPUGenerator(seed);
  return torch::rand({n, 3, 16, 16}, g, torch::kFloat64);
}

// The meta-loss after one inner step on `support` from θ with step sizes α.
Tensor meta_loss(const GoalNet& net, const std::vector<Tensor>& theta, const std::vector<Tensor>& alphas,
                 const Tensor& support, const Tensor& query, const Tensor& labels, bool create_graph) {
  const std::vector<Tensor> phi = adapt_to_positives(net, theta, alphas, support, 1, 0, create_graph);
  return F::cross_entropy(net.forward(phi, query), labels);
}

class GoalNetDerivatives : public ::testing::TestWithParam<bool> {};

TEST_P(GoalNetDerivatives, MetaGradientMatchesCentralDifferences) {
  const GoalNet net = double_net(GetParam());
  const Tensor support = images(3, 1), query = images(4, 2);
  const Tensor labels = torch::tensor({1, 0, 1, 0}, torch::kInt64);
  std::vector<Tensor> alphas;
  auto g = at::detail::createCPUGenerator(7);
  for (const Tensor& p : net.parameters())
    alphas.push_back((0.05 + 0.1 * torch::rand(p.sizes(), g, torch::kFloat64)).requires_grad_(true));
  std::vector<Tensor> inputs = net.parameters();
  inputs.insert(inputs.end(), alphas.begin(), alphas.end());
  const auto grads =
      torch::autograd::grad({meta_loss(net, net.parameters(), alphas, support, query, labels, true)}, inputs);

  // Directional derivative along a random direction in (θ, α), both ways.
  std::vector<Tensor> direction;
  double analytic = 0.0;
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    direction.push_back(torch::randn(inputs[j].sizes(), g, torch::kFloat64));
    analytic += (grads[j] * direction[j]).sum().item<double>();
  }
  auto at = [&](double eps) {
    std::vector<Tensor> theta, a;
    for (std::size_t j = 0; j < inputs.size(); ++j) {
      const Tensor moved = (inputs[j].detach() + eps * direction[j]).requires_grad_(true);
      (j < net.parameters().size() ? theta : a).push_back(moved);
    }
    return meta_loss(net, theta, a, support, query, labels, false).item<double>();
  };
  const double h = 1e-5, numeric = (at(h) - at(-h)) / (2 * h);
  EXPECT_NEAR(analytic, numeric, 1e-6 * std::max(1.0, std::abs(numeric)))
      << "analytic " << analytic << " numeric " << numeric;
  // First-order MAML differs: it drops the inner step's curvature.
  const auto first =
      torch::autograd::grad({meta_loss(net, net.parameters(), alphas, support, query, labels, false)}, inputs);
  double first_order = 0.0;
  for (std::size_t j = 0; j < inputs.size(); ++j) first_order += (first[j] * direction[j]).sum().item<double>();
  EXPECT_GT(std::abs(first_order - analytic), 1e-3 * std::abs(analytic));
}

TEST_P(GoalNetDerivatives, InnerStepLowersThePositivesLossAndHeadOnlyLeavesTheTrunk) {
  const GoalNet net = double_net(GetParam());
  const Tensor support = images(5, 3);
  std::vector<Tensor> alphas(net.parameters().size(), torch::full({}, 0.5, torch::kFloat64));
  Tensor before;
  const auto phi = adapt_to_positives(net, net.parameters(), alphas, support, 3, 0, false, &before);
  const double after = F::cross_entropy(net.forward(phi, support), torch::ones({5}, torch::kInt64)).item<double>();
  EXPECT_LT(after, before.item<double>());
  const auto head = adapt_to_positives(net, net.parameters(), alphas, support, 1, net.head_begin(), false);
  for (std::size_t j = 0; j < net.head_begin(); ++j) EXPECT_TRUE(torch::equal(head[j], net.parameters()[j]));
  EXPECT_FALSE(torch::equal(head.back(), net.parameters().back()));
}

INSTANTIATE_TEST_SUITE_P(CoordChannels, GoalNetDerivatives, ::testing::Bool());

}  // namespace
}  // namespace intent::goals
