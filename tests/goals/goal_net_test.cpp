// The FLO classifiers' derivatives against central finite differences in
// double precision: the inner-loop gradient, and the second-order MAML
// meta-gradient through the inner step (in θ and in the learned step sizes),
// for both architectures (convnet with and without coordinate channels, cells).

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "intent/goals/anchored_head.hpp"
#include "intent/goals/flo.hpp"
#include "intent/goals/goal_net.hpp"
#include "intent/goals/goal_net_spec.hpp"

namespace intent::goals {
namespace {

namespace F = torch::nn::functional;

TEST(EnumNames, EveryGoalEnumValueRoundTripsAndTheShortNamesParse) {
  for (GoalArchitecture v : {GoalArchitecture::Convnet, GoalArchitecture::Cells})
    EXPECT_EQ(parse_goal_architecture(to_string(v)), v);
  EXPECT_EQ(parse_goal_architecture("cells"), GoalArchitecture::Cells);
  EXPECT_EQ(to_string(GoalArchitecture::Cells), "flo-cells");  // what files record
  for (Curriculum v : {Curriculum::None, Curriculum::Ladder}) EXPECT_EQ(parse_curriculum(to_string(v)), v);
  for (CellHead v : {CellHead::Pooled, CellHead::Anchored}) EXPECT_EQ(parse_cell_head(to_string(v)), v);
}
using torch::Tensor;

struct Variant {
  GoalArchitecture architecture;
  bool coords;
  CellHead head = CellHead::Pooled;
  bool pooled = false;  // convnet: channel means beside the keypoints
};

bool anchored(const GoalNet& net) { return net.spec().head == CellHead::Anchored; }

GoalNet double_net(const Variant& v) {
  GoalNetSpec spec;
  spec.architecture = v.architecture;
  spec.image_px = v.architecture == GoalArchitecture::Cells ? 64 : 16;
  spec.channels = 4;
  spec.hidden = 6;
  spec.coords = v.coords;
  spec.head = v.head;
  spec.pooled = v.pooled;
  const GoalNet f(spec, 3);
  std::vector<Tensor> p;
  for (const Tensor& t : f.parameters()) p.push_back(t.detach().to(torch::kFloat64).requires_grad_(true));
  if (v.head == CellHead::Anchored) {
    // Background means and a relative threshold that are not zero, so that both paths are differentiated.
    torch::NoGradGuard no_grad;
    auto g = at::detail::createCPUGenerator(5);
    for (int k = 0; k < cells::kAnchoredPrototypes; ++k)
      p[f.head_begin() + cells::kBackground + k].copy_(0.1 *
                                                       torch::randn(p[f.head_begin() + k].sizes(), g, torch::kFloat64));
    p[f.head_begin() + cells::kRelative].fill_(0.5);
  }
  return GoalNet(spec, p);
}

Tensor images(const GoalNet& net, int n, std::uint64_t seed) {
  auto g = at::detail::createCPUGenerator(seed);
  const std::int64_t px = net.spec().image_px;
  return torch::rand({n, 3, px, px}, g, torch::kFloat64);
}

// Cells nets adapt their head alone, with one step size per tensor.
std::size_t first_adapted(const GoalNet& net) {
  return net.spec().architecture == GoalArchitecture::Cells ? net.head_begin() : 0;
}

// The meta-loss after one inner step on `support` from θ with step sizes α.
Tensor meta_loss(const GoalNet& net, const std::vector<Tensor>& theta, const std::vector<Tensor>& alphas,
                 const Tensor& support, const Tensor& query, const Tensor& labels, bool create_graph) {
  const std::vector<Tensor> phi = adapt_to_positives(net, theta, alphas, support, 1, first_adapted(net), create_graph);
  return F::cross_entropy(net.forward(phi, query), labels);
}

class GoalNetDerivatives : public ::testing::TestWithParam<Variant> {};

TEST_P(GoalNetDerivatives, MetaGradientMatchesCentralDifferences) {
  const GoalNet net = double_net(GetParam());
  const Tensor support = images(net, 3, 1), query = images(net, 4, 2);
  const Tensor labels = torch::tensor({1, 0, 1, 0}, torch::kInt64);
  std::vector<Tensor> alphas;
  auto g = at::detail::createCPUGenerator(7);
  const bool cells = net.spec().architecture == GoalArchitecture::Cells;
  for (const Tensor& p : net.parameters())
    alphas.push_back((anchored(net) ? 1.0 + torch::rand({2}, g, torch::kFloat64)
                      : cells       ? 1.0 + torch::rand({}, g, torch::kFloat64)
                                    : 0.05 + 0.1 * torch::rand(p.sizes(), g, torch::kFloat64))
                         .requires_grad_(true));
  std::vector<Tensor> inputs = net.parameters();
  inputs.insert(inputs.end(), alphas.begin(), alphas.end());
  // The step sizes of tensors a cells net does not adapt are unused: their gradient is zero.
  auto gradient = [&](bool second_order) {
    auto g = torch::autograd::grad({meta_loss(net, net.parameters(), alphas, support, query, labels, second_order)},
                                   inputs, {}, false, false, true);
    for (std::size_t j = 0; j < g.size(); ++j)
      if (!g[j].defined()) g[j] = torch::zeros_like(inputs[j]);
    return g;
  };
  const auto grads = gradient(true);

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
  // h = 1e-7: at 1e-6 the pooled convnet's difference straddles a ReLU kink (the analytic value holds as h
  // shrinks: 0.26304 at 1e-5, 0.263029 from 1e-7 on), and double precision still has digits to spare.
  const double h = 1e-7, numeric = (at(h) - at(-h)) / (2 * h);
  EXPECT_NEAR(analytic, numeric, 1e-6 * std::max(1.0, std::abs(numeric)))
      << "analytic " << analytic << " numeric " << numeric;
  // First-order MAML differs: it drops the inner step's curvature.
  const auto first = gradient(false);
  double first_order = 0.0;
  for (std::size_t j = 0; j < inputs.size(); ++j) first_order += (first[j] * direction[j]).sum().item<double>();
  EXPECT_GT(std::abs(first_order - analytic), 1e-3 * std::abs(analytic));
}

TEST_P(GoalNetDerivatives, InnerStepLowersThePositivesLossAndHeadOnlyLeavesTheTrunk) {
  const GoalNet net = double_net(GetParam());
  const Tensor support = images(net, 5, 3);
  std::vector<Tensor> alphas(net.parameters().size(), torch::full({}, 0.5, torch::kFloat64));
  Tensor before;
  auto phi = adapt_to_positives(net, net.parameters(), alphas, support, 3, first_adapted(net), false, &before);
  // The loss the inner loop lowers is the one before the anchored head's threshold moves.
  if (anchored(net)) phi[net.head_begin() + cells::kShift] = torch::zeros({1}, torch::kFloat64);
  const double after = F::cross_entropy(net.forward(phi, support), torch::ones({5}, torch::kInt64)).item<double>();
  EXPECT_LT(after, before.item<double>());
  const auto head = adapt_to_positives(net, net.parameters(), alphas, support, 1, net.head_begin(), false);
  for (std::size_t j = 0; j < net.head_begin(); ++j) EXPECT_TRUE(torch::equal(head[j], net.parameters()[j]));
  EXPECT_FALSE(torch::equal(head.back(), net.parameters().back()));
}

INSTANTIATE_TEST_SUITE_P(Architectures, GoalNetDerivatives,
                         ::testing::Values(Variant{GoalArchitecture::Convnet, false},
                                           Variant{GoalArchitecture::Convnet, true},
                                           Variant{GoalArchitecture::Convnet, false, CellHead::Pooled, true},
                                           Variant{GoalArchitecture::Cells, false},
                                           Variant{GoalArchitecture::Cells, false, CellHead::Anchored}),
                         [](const auto& info) {
                           return std::string(info.param.architecture == GoalArchitecture::Cells ? "Cells"
                                                                                                 : "Convnet") +
                                  (info.param.coords ? "Coords" : "") + (info.param.pooled ? "PooledMeans" : "") +
                                  (info.param.head == CellHead::Anchored ? "Anchored" : "");
                         });

}  // namespace
}  // namespace intent::goals
