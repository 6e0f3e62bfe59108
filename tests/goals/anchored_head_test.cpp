// The anchored head on a perfect read-out (tests/goals/oracle_readout.hpp):
// its pairs are those of the subject the unary scores pick, and a few
// gradient steps on five positives from zero prototypes, with features
// centred on random scenes, rank held-out positives above hard negatives.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "intent/common/statistics.hpp"
#include "intent/goals/anchored_head.hpp"
#include "tests/goals/oracle_readout.hpp"

namespace intent::goals::cells {
namespace {

namespace F = torch::nn::functional;
using torch::Tensor;

std::vector<Tensor> zero_head() { return initial_head(CellHead::Anchored); }

// Four objects of distinct types; the subject is picked by a large unary score on its type.
struct BuiltScene {
  worlds::TabletopScene scene;
  Detections detections;
};
BuiltScene four_objects() {
  worlds::TabletopScene s;
  s.objects = {{5, 20, 20}, {17, 34, 22}, {40, 22, 42}, {61, 44, 40}};
  return {s, detect(oracle_readout({s}))};
}

// ∂ logit / ∂ pair_bumps with the unary score of `subject_type` raised far above the others.
Tensor bump_gradient(const Detections& d, int subject_type) {
  std::vector<Tensor> head = zero_head();
  {
    torch::NoGradGuard no_grad;
    head[kUnaryType][subject_type] = 30.0;
  }
  return torch::autograd::grad({anchored_logit(d, head).sum()}, {head[kPairBumps]})[0];
}

TEST(AnchoredHead, ThePairPoolsGradientReachesOnlyPairsWithTheSubject) {
  const BuiltScene built = four_objects();
  const Detections& d = built.detections;
  // The subject's detection, and what the gradient is with its pairs alone: each partner j (at zero prototypes,
  // in proportion to its weight) contributes type_j ⊗ bumps(x_A − x_j).
  const int subject = d.type[0].select(1, 5).argmax().item<int>();
  const Tensor phi = relation_features(d.position)[0].narrow(2, 0, kBumpFeatures);  // [D × D × bumps]
  Tensor partner = d.log_weight[0].exp().clone();
  partner[subject] = 0;
  partner = partner / partner.sum();
  const Tensor expected = torch::einsum("j,jt,jf->tf", {partner, d.type[0], phi[subject]});
  const Tensor gradient = bump_gradient(d, 5);
  const double scale = expected.abs().max().item<double>();
  ASSERT_GT(scale, 0.1);
  EXPECT_LT((gradient - expected).abs().max().item<double>(), 1e-3 * scale);
  // The same scene with another subject gets another gradient: the subject is what chooses the pairs.
  EXPECT_GT((bump_gradient(d, 40) - expected).abs().max().item<double>(), 0.5 * scale);
}

// ROC-AUC of held-out positives against hard negatives after `steps` steps on
// five positives from the zero prototypes, the background means taken on 64
// random scenes, with the initial step sizes of meta-training (inner_lr 10
// times each tensor's step scale).
double auc_after_steps(const worlds::Concept& c, int steps) {
  const worlds::ConceptSplit split = worlds::ConceptSplit::Test;
  const std::vector<HeadTensor> tensors = anchored_head_tensors();
  Rng rng(11);
  std::vector<worlds::TabletopScene> support, query, background;
  std::vector<int> labels;
  for (int k = 0; k < 5; ++k) support.push_back(worlds::sample_positive(c, split, rng));
  for (int k = 0; k < 40; ++k) {
    query.push_back(k < 20 ? worlds::sample_positive(c, split, rng) : worlds::sample_hard_negative(c, split, rng));
    labels.push_back(k < 20);
  }
  for (int k = 0; k < 64; ++k) background.push_back(worlds::sample_random_scene(worlds::ConceptSplit::Train, rng));
  std::vector<Tensor> head = zero_head();
  const std::vector<Tensor> means = background_means(detect(oracle_readout(background)));
  for (int k = 0; k < kAnchoredPrototypes; ++k) head[kBackground + k] = means[static_cast<std::size_t>(k)];
  const Detections positives = detect(oracle_readout(support));
  for (int step = 0; step < steps; ++step) {
    const Tensor logit = anchored_logit(positives, head);
    const Tensor loss = F::binary_cross_entropy_with_logits(logit, torch::ones_like(logit));
    const std::vector<Tensor> prototypes(head.begin(), head.begin() + kAnchoredPrototypes);
    const auto grads = torch::autograd::grad({loss}, prototypes);
    for (int k = 0; k < kAnchoredPrototypes; ++k) {
      const double alpha = 10.0 * tensors[static_cast<std::size_t>(k)].step_scale;
      head[k] = (head[k] - alpha * grads[static_cast<std::size_t>(k)]).detach().requires_grad_(true);
    }
  }
  torch::NoGradGuard no_grad;
  const Tensor scores = anchored_logit(detect(oracle_readout(query)), head);
  std::vector<double> s(scores.data_ptr<float>(), scores.data_ptr<float>() + scores.numel());
  return roc_auc(s, labels);
}

TEST(AnchoredHead, TwoStepsOnPositivesRankHeldOutPositivesAboveHardNegatives) {
  // Held-out types against look-alikes, near misses, mirrored and turned offsets, zones just missed.
  // Measured: present 1.000, zone 0.950 (its near misses lie 0.5 px outside), near 0.998, offsets 1.000 and 0.983.
  auto auc = [](const char* spec) { return auc_after_steps(worlds::parse_concept(spec), 2); };
  EXPECT_GT(auc("present(0)"), 0.97);
  EXPECT_GT(auc("zone(18,3)"), 0.9);
  for (const char* spec : {"near(13,40,17)", "offset(31,40,17,0,4)", "offset(31,40,-12,12,4)"})
    EXPECT_GT(auc(spec), 0.95) << spec;
}

}  // namespace
}  // namespace intent::goals::cells
