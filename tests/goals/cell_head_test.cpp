// The cells head on a perfect read-out (the dense targets written as logits):
// detections find every object where it is and what it is, and one gradient
// step on five positives, from the zero prototypes, binds shape with colour
// and type with displacement well enough to rank held-out positives above
// look-alikes, mirrored offsets and near misses.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "intent/common/statistics.hpp"
#include "intent/goals/cell_head.hpp"
#include "tests/goals/oracle_readout.hpp"

namespace intent::goals::cells {
namespace {

namespace F = torch::nn::functional;
using torch::Tensor;

std::vector<Tensor> initial_head() { return cells::initial_head(CellHead::Pooled); }

TEST(CellHead, DetectionsOfAPerfectReadOutAreTheScenesObjects) {
  Rng rng(4);
  std::vector<worlds::TabletopScene> scenes;
  for (int i = 0; i < 12; ++i) scenes.push_back(worlds::sample_random_scene(worlds::ConceptSplit::Test, rng));
  const Detections d = detect(oracle_readout(scenes));
  for (std::size_t i = 0; i < scenes.size(); ++i)
    for (const worlds::TableObject& o : scenes[i].objects) {
      bool found = false;
      for (int k = 0; k < kDetections; ++k) {
        const Tensor at = d.position[static_cast<std::int64_t>(i)][k];
        if (std::hypot(at[0].item<double>() - o.x, at[1].item<double>() - o.y) > 1e-3) continue;
        found = true;
        EXPECT_GT(d.log_weight[static_cast<std::int64_t>(i)][k].item<double>(), -1e-3);
        EXPECT_EQ(d.type[static_cast<std::int64_t>(i)][k].argmax().item<int>(), o.type);
      }
      EXPECT_TRUE(found) << "scene " << i << " object at " << o.x << ", " << o.y;
    }
  // Cells that hold no object are weightless.
  const Tensor weight = d.log_weight.exp().sum(1);
  for (std::size_t i = 0; i < scenes.size(); ++i)
    EXPECT_NEAR(weight[static_cast<std::int64_t>(i)].item<double>(), static_cast<double>(scenes[i].objects.size()),
                0.01);
}

// ROC-AUC of held-out positives against hard negatives after one step on K
// positives, with step size `alpha` for the unary and pair-type prototypes and
// `relation_alpha` for the displacement-bound ones (whose features are larger).
double auc_after_one_step(const std::string& spec, double alpha = 50, double relation_alpha = 5) {
  const worlds::Concept c = worlds::parse_concept(spec);
  Rng rng(11);
  std::vector<worlds::TabletopScene> support, query;
  std::vector<int> labels;
  for (int k = 0; k < 5; ++k) support.push_back(worlds::sample_positive(c, worlds::ConceptSplit::Test, rng));
  for (int k = 0; k < 40; ++k) {
    query.push_back(k < 20 ? worlds::sample_positive(c, worlds::ConceptSplit::Test, rng)
                           : worlds::sample_hard_negative(c, worlds::ConceptSplit::Test, rng));
    labels.push_back(k < 20);
  }
  const std::vector<Tensor> head = initial_head();
  const Tensor logit = head_logit(detect(oracle_readout(support)), head);
  const Tensor loss = F::binary_cross_entropy_with_logits(logit, torch::ones_like(logit));
  const auto grads = torch::autograd::grad({loss}, head);
  std::vector<Tensor> adapted;
  const std::vector<HeadTensor> tensors = head_tensors();
  for (std::size_t j = 0; j < head.size(); ++j) {
    const std::string name = tensors[j].name;
    const double step = tensors[j].role != HeadRole::Prototype     ? 0.0
                        : name.rfind("head.pair_relation", 0) == 0 ? relation_alpha
                                                                   : alpha;
    adapted.push_back(head[j].detach() - step * grads[j]);
  }
  const Tensor scores = head_logit(detect(oracle_readout(query)), adapted);
  std::vector<double> s(scores.data_ptr<float>(), scores.data_ptr<float>() + scores.numel());
  return roc_auc(s, labels);
}

TEST(CellHead, OneStepOnPositivesBindsTypesAndDisplacements) {
  // Held-out types (new shape-colour pairs) against look-alikes, mirrored
  // and turned offsets, near misses and zones just missed (hard negatives
  // only). Offsets are the hardest: a third of their negatives lie 0.5–4 px
  // beyond the tolerance, and 5 positives outline the target only roughly.
  EXPECT_GT(auc_after_one_step("present(0)"), 0.95);
  EXPECT_GT(auc_after_one_step("zone(18,3)"), 0.95);
  EXPECT_GT(auc_after_one_step("near(13,40,17)"), 0.95);
  EXPECT_GT(auc_after_one_step("offset(31,40,17,0,4)"), 0.8);
  EXPECT_GT(auc_after_one_step("offset(31,40,-12,12,4)"), 0.8);
  // One step size for everything cannot serve both: what meta-learning's per-tensor step sizes are for.
  EXPECT_LT(auc_after_one_step("offset(31,40,17,0,4)", 50, 0.5), auc_after_one_step("offset(31,40,17,0,4)") - 0.05);
}

TEST(CellHead, ThePriorScoresEveryImageAtItsBiasAndTheEmbeddingIsOrderFree) {
  Rng rng(2);
  std::vector<worlds::TabletopScene> scenes;
  for (int i = 0; i < 4; ++i) scenes.push_back(worlds::sample_random_scene(worlds::ConceptSplit::Train, rng));
  const Detections d = detect(oracle_readout(scenes));
  const Tensor logit = head_logit(d, initial_head());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(logit[i].item<double>(), -1.0, 1e-4);
  // Drawing the objects in another order changes nothing the head sees.
  std::vector<worlds::TabletopScene> reversed = scenes;
  for (auto& s : reversed) std::reverse(s.objects.begin(), s.objects.end());
  EXPECT_TRUE(torch::allclose(pooled_embedding(d), pooled_embedding(detect(oracle_readout(reversed))), 1e-4, 1e-4));
}

}  // namespace
}  // namespace intent::goals::cells
