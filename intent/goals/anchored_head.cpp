#include "intent/goals/anchored_head.hpp"

#include <torch/torch.h>

namespace intent::goals::cells {

using torch::Tensor;

std::vector<HeadTensor> anchored_head_tensors() {
  const std::int64_t types = worlds::kTabletopTypes;
  constexpr HeadRole kPrototype = HeadRole::Prototype, kTrained = HeadRole::MetaTrained, kConstant = HeadRole::Constant;
  std::vector<HeadTensor> t{{"head.unary_type", {types}, kPrototype, 0.0, 3.0},
                            {"head.unary_type_zone", {kTypeZone}, kPrototype, 0.0, 3.0},
                            {"head.pair_second", {types}, kPrototype, 0.0, 3.0},
                            {"head.pair_bumps", {types, kBumpFeatures}, kPrototype, 0.0, 0.5},
                            // Larger: five positives of an offset must span its tolerance disc (chosen on
                            // training concepts, tests/goals/anchored_head_test.cpp).
                            {"head.pair_coarse_bumps", {types, kCoarseBumpFeatures}, kPrototype, 0.0, 10.0},
                            {"head.pair_distance", {types, kDistanceFeatures}, kPrototype, 0.0, 1.0},
                            // p = 0.27 before adaptation: "not the goal" until positives say what is.
                            {"head.bias", {1}, kTrained, -1.0, 0.0},
                            {"head.scale", {1}, kTrained, 1.0, 0.0},
                            {"head.relative", {1}, kTrained, 0.0, 0.0},
                            {"head.threshold", {1}, kTrained, 0.0, 0.0}};
  static const char* const kBackgroundNames[kAnchoredPrototypes] = {
      "head.background.unary_type", "head.background.unary_type_zone",   "head.background.pair_second",
      "head.background.pair_bumps", "head.background.pair_coarse_bumps", "head.background.pair_distance"};
  for (int k = 0; k < kAnchoredPrototypes; ++k)
    t.push_back({kBackgroundNames[k], t[static_cast<std::size_t>(k)].shape, kConstant, 0.0, 0.0});
  t.push_back({"head.shift", {1}, kConstant, 0.0, 0.0});
  return t;
}

Tensor coarse_bumps(const Tensor& position) {
  const Tensor delta = position.unsqueeze(2) - position.unsqueeze(1);  // [N × D × D × 2]
  return displacement_bumps(delta, kCoarseBumpSide, kCoarseBumpStep, kCoarseBumpSigma);
}

namespace {

// The unary scores u [N × D].
Tensor unary_scores(const Detections& d, const std::vector<Tensor>& head) {
  return torch::matmul(d.type, head[kUnaryType]) + torch::matmul(d.type_zone, head[kUnaryTypeZone]);
}

// The pooled score without centring: LME_i u_i + Σ_i a_i LME_{j≠i} q_ij.
Tensor pooled_score(const Detections& d, const std::vector<Tensor>& head) {
  const Tensor u = unary_scores(d, head);
  const Tensor unary_pool = torch::logsumexp(u + d.log_weight, 1) - torch::logsumexp(d.log_weight, 1);
  const Tensor subject = torch::softmax(u + d.log_weight, 1);  // [N × D]
  const Tensor phi = relation_features(d.position);            // [N × D × D × Φ], phi[i][j] of x_i − x_j
  const Tensor bumps = phi.narrow(3, 0, kBumpFeatures), distance = phi.narrow(3, kBumpFeatures, kDistanceFeatures);
  // Partner j of subject i: its type, and its type bound to the displacement and to the distance.
  const auto bind = [&](int k, const Tensor& features) {
    return (torch::matmul(d.type, head[k]).unsqueeze(1) * features).sum(3);
  };
  const Tensor bound = bind(kPairBumps, bumps) + bind(kPairCoarseBumps, coarse_bumps(d.position)) +
                       bind(kPairDistance, distance);  // [N × D × D]
  const Tensor partner_weight = d.log_weight.unsqueeze(1) + self_pair_mask(bound);
  const Tensor partner = torch::matmul(d.type, head[kPairSecond]).unsqueeze(1) + bound + partner_weight;
  const Tensor pair_pool = torch::logsumexp(partner, 2) - torch::logsumexp(partner_weight, 2);  // [N × D]
  return unary_pool + (subject * pair_pool).sum(1);
}

}  // namespace

Tensor subject_weights(const Detections& d, const std::vector<Tensor>& head) {
  return torch::softmax(unary_scores(d, head) + d.log_weight, 1);
}

Tensor anchored_evidence(const Detections& d, const std::vector<Tensor>& head) {
  Tensor centring = torch::zeros({1}, d.type.options());
  for (int k = 0; k < kAnchoredPrototypes; ++k) centring = centring + (head[k] * head[kBackground + k]).sum();
  return pooled_score(d, head) - centring;
}

Tensor anchored_logit(const Detections& d, const std::vector<Tensor>& head) {
  return head[kBias] + head[kScale] * anchored_evidence(d, head) - head[kShift];
}

std::vector<Tensor> background_means(const Detections& background) {
  std::vector<Tensor> head;
  for (const HeadTensor& h : anchored_head_tensors())
    head.push_back(torch::zeros(h.shape, background.type.options()).requires_grad_(h.role == HeadRole::Prototype));
  const Detections d{background.log_weight.detach(), background.type.detach(), background.zone.detach(),
                     background.type_zone.detach(), background.position.detach()};
  const std::vector<Tensor> prototypes(head.begin(), head.begin() + kAnchoredPrototypes);
  std::vector<Tensor> means = torch::autograd::grad({pooled_score(d, head).mean()}, prototypes);
  for (Tensor& m : means) m = m.detach();
  return means;
}

Tensor anchored_shift(const Detections& support, const std::vector<Tensor>& head) {
  return head[kRelative] * head[kScale] * anchored_evidence(support, head).mean() + head[kThreshold];
}

}  // namespace intent::goals::cells
