#pragma once
// The read-out a perfect trunk would give for a scene, and a head at its
// initial values: the cells heads' tests run on them, so that what they
// measure is the head, not a trained trunk.

#include <vector>

#include <torch/torch.h>

#include "intent/goals/cell_head.hpp"

namespace intent::goals::cells {

/// [N × kReadout × kGrid × kGrid]: confident logits for the dense targets of `scenes`, exact offsets.
inline torch::Tensor oracle_readout(const std::vector<worlds::TabletopScene>& scenes) {
  namespace F = torch::nn::functional;
  const DenseTargets t = dense_targets(scenes);
  const std::int64_t n = static_cast<std::int64_t>(scenes.size());
  torch::Tensor r = torch::zeros({n, kReadout, kGrid * kGrid});
  r.select(1, kObjectness).copy_(16.0 * t.objectness - 8.0);
  const torch::Tensor owned = t.owned.to(torch::kBool);
  auto one_hot = [&](const torch::Tensor& labels, int classes) {
    return F::one_hot(labels.clamp_min(0), classes).permute({0, 2, 1}).to(torch::kFloat32) * 10.0;
  };
  r.narrow(1, kShape, worlds::kTabletopShapes).copy_(one_hot(t.shape, worlds::kTabletopShapes) * owned.unsqueeze(1));
  r.narrow(1, kColour, worlds::kTabletopColours)
      .copy_(one_hot(t.colour, worlds::kTabletopColours) * owned.unsqueeze(1));
  r.narrow(1, kZone, kZoneClasses).copy_(one_hot(t.zone, kZoneClasses));
  r.narrow(1, kOffset, 2).copy_(t.offset);
  return r.view({n, kReadout, kGrid, kGrid});
}

/// The tensors of `head` at their initial values (prototypes zero), each requiring grad.
inline std::vector<torch::Tensor> initial_head(CellHead head) {
  std::vector<torch::Tensor> out;
  for (const HeadTensor& h : head_tensors(head)) out.push_back(torch::full(h.shape, h.initial).requires_grad_(true));
  return out;
}

}  // namespace intent::goals::cells
