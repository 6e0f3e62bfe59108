#include "intent/goals/cell_head.hpp"

#include <cmath>

#include <torch/torch.h>

#include "intent/goals/anchored_head.hpp"

namespace intent::goals::cells {

using torch::Tensor;
namespace F = torch::nn::functional;

namespace {

constexpr int kCells = kGrid * kGrid;
constexpr int kBumpSide = 25;  // bump centres −24, −22, …, 24 px on each axis
static_assert(kBumpSide * kBumpSide == kBumpFeatures);
constexpr double kBumpStep = 2.0, kBumpSigma = 1.5;
constexpr int kSteps = kDistanceFeatures;  // ρ = 10, 11, …, 30 px
constexpr double kStepFirst = 10.0, kStepWidth = 0.5;

}  // namespace

int relation_feature_count() { return kBumpSide * kBumpSide + kSteps; }

Detections detect(const Tensor& readout) {
  const std::int64_t n = readout.size(0);
  const Tensor objectness = readout.select(1, kObjectness);  // [N × G × G]
  Tensor idx;
  {
    torch::NoGradGuard no_grad;
    const Tensor o = objectness.detach().unsqueeze(1);
    const Tensor peak = o >= F::max_pool2d(o, F::MaxPool2dFuncOptions(3).stride(1).padding(1));
    idx = std::get<1>((o - 1e4 * (~peak).to(o.scalar_type())).flatten(1).topk(kDetections, 1));  // [N × D]
  }
  const Tensor at = readout.flatten(2).gather(2, idx.unsqueeze(1).expand({n, kReadout, kDetections})).transpose(1, 2);
  Detections d;
  d.log_weight = F::logsigmoid(at.select(2, kObjectness));
  const Tensor shape = torch::softmax(at.narrow(2, kShape, worlds::kTabletopShapes), 2);
  const Tensor colour = torch::softmax(at.narrow(2, kColour, worlds::kTabletopColours), 2);
  d.zone = torch::softmax(at.narrow(2, kZone, kZoneClasses), 2);
  d.type = (shape.unsqueeze(3) * colour.unsqueeze(2)).flatten(2);  // type = shape · 8 + colour
  d.type_zone = (d.type.unsqueeze(3) * d.zone.unsqueeze(2)).flatten(2);
  const Tensor cell_x = idx.remainder(kGrid).to(readout.scalar_type()),
               cell_y = idx.div(kGrid, "floor").to(readout.scalar_type());
  const Tensor centre = torch::stack({cell_x, cell_y}, 2) * kCellPx + kCellPx / 2.0;
  d.position = centre + kCellPx * at.narrow(2, kOffset, 2);
  return d;
}

std::vector<SceneDetections> scene_detections(const Detections& d, double min_weight) {
  const Tensor weight = d.log_weight.detach().exp().to(torch::kFloat64).contiguous();
  const Tensor type = d.type.detach().to(torch::kFloat64).contiguous();
  const Tensor zone = d.zone.detach().to(torch::kFloat64).contiguous();
  const Tensor position = d.position.detach().to(torch::kFloat64).contiguous();
  auto w = weight.accessor<double, 2>();
  auto t = type.accessor<double, 3>(), z = zone.accessor<double, 3>(), x = position.accessor<double, 3>();
  std::vector<SceneDetections> out(static_cast<std::size_t>(weight.size(0)));
  for (std::int64_t i = 0; i < weight.size(0); ++i)
    for (std::int64_t k = 0; k < weight.size(1); ++k) {
      if (w[i][k] < min_weight) continue;
      Detection det;
      det.x = x[i][k][0], det.y = x[i][k][1], det.weight = w[i][k];
      for (int c = 0; c < worlds::kTabletopTypes; ++c) det.type[static_cast<std::size_t>(c)] = t[i][k][c];
      for (int c = 0; c < kZoneClasses; ++c) det.zone[static_cast<std::size_t>(c)] = z[i][k][c];
      out[static_cast<std::size_t>(i)].push_back(det);
    }
  return out;
}

Tensor displacement_bumps(const Tensor& delta, int side, double step, double sigma) {
  const Tensor axis = (torch::arange(side, delta.options()) - (side - 1) / 2) * step;
  const std::vector<Tensor> grid = torch::meshgrid({axis, axis}, "ij");
  const Tensor centres = torch::stack({grid[1].flatten(), grid[0].flatten()}, 1);  // (dx, dy)
  const Tensor d2 = (delta.unsqueeze(3) - centres).pow(2).sum(4);
  return torch::exp(-d2 / (2 * sigma * sigma));
}

Tensor relation_features(const Tensor& position) {
  const Tensor delta = position.unsqueeze(2) - position.unsqueeze(1);  // [N × D × D × 2]
  const Tensor bumps = displacement_bumps(delta, kBumpSide, kBumpStep, kBumpSigma);
  // +1e-6: the distance stays differentiable at i = j (whose pairs the head masks).
  const Tensor r = (delta.pow(2).sum(3, true) + 1e-6).sqrt();
  const Tensor rho = torch::arange(kSteps, position.options()) + kStepFirst;
  return torch::cat({bumps, torch::sigmoid((rho - r) / kStepWidth)}, 3);
}

std::vector<HeadTensor> head_tensors(CellHead head) {
  if (head == CellHead::Anchored) return anchored_head_tensors();
  const std::int64_t types = worlds::kTabletopTypes;
  constexpr HeadRole kPrototype = HeadRole::Prototype;
  // The bias starts at p = 0.27: "not the goal" until positives say what is.
  return {{"head.unary_type", {types}, kPrototype, 0.0, 3.0},
          {"head.unary_type_zone", {kTypeZone}, kPrototype, 0.0, 3.0},
          {"head.pair_first", {types}, kPrototype, 0.0, 3.0},
          {"head.pair_second", {types}, kPrototype, 0.0, 3.0},
          {"head.pair_relation", {types, relation_feature_count()}, kPrototype, 0.0, 0.5},
          {"head.pair_relation_second", {types, relation_feature_count()}, kPrototype, 0.0, 0.5},
          {"head.bias", {1}, HeadRole::MetaTrained, -1.0, 0.0}};
}

Tensor self_pair_mask(const Tensor& like) { return torch::eye(kDetections, like.options()).unsqueeze(0) * -1e4; }

Tensor head_logit(const Detections& d, const std::vector<Tensor>& head) {
  const Tensor &unary_type = head[0], &unary_type_zone = head[1], &first = head[2], &second = head[3],
               &relation = head[4], &relation_second = head[5], &bias = head[6];
  const Tensor unary = torch::matmul(d.type, unary_type) + torch::matmul(d.type_zone, unary_type_zone);  // [N × D]
  // Log-mean-exp under the detection weights: 0 for scores of 0, whatever the number of objects, so that the
  // prior's logit is its bias, and near the best score minus log(objects) once one object stands out.
  const Tensor unary_pool = torch::logsumexp(unary + d.log_weight, 1) - torch::logsumexp(d.log_weight, 1);
  const Tensor phi = relation_features(d.position);  // [N × D × D × Φ]
  // Each object's type bound to the pair's displacement, from either end: a look-alike of one in the other's
  // place matches half.
  const Tensor bound = (torch::matmul(d.type, relation).unsqueeze(2) * phi).sum(3) +
                       (torch::matmul(d.type, relation_second).unsqueeze(1) * phi).sum(3);  // [N × D × D]
  const Tensor pair = torch::matmul(d.type, first).unsqueeze(2) + torch::matmul(d.type, second).unsqueeze(1) + bound +
                      d.log_weight.unsqueeze(2) + d.log_weight.unsqueeze(1) + self_pair_mask(bound);
  const Tensor pair_weight = d.log_weight.unsqueeze(2) + d.log_weight.unsqueeze(1) + self_pair_mask(bound);
  const Tensor pair_pool = torch::logsumexp(pair.flatten(1), 1) - torch::logsumexp(pair_weight.flatten(1), 1);
  // No learned scale on either pool: a scale that meta-training drives to 0 takes the inner loop's gradient
  // on that pool's prototypes with it, and never comes back (the first trained prior lost its pairs so).
  return bias + unary_pool + pair_pool;
}

Tensor pooled_embedding(const Detections& d) {
  const Tensor w = d.log_weight.exp();  // [N × D]
  const Tensor unary = (w.unsqueeze(2) * d.type_zone).sum(1);
  const Tensor pair_w = (w.unsqueeze(2) * w.unsqueeze(1)) * (1 - torch::eye(kDetections, w.options()));
  const Tensor phi = relation_features(d.position);  // [N × D × D × Φ]
  // Σ_ij w_ij type_i ⊗ φ_ij = Σ_i type_i ⊗ (Σ_j w_ij φ_ij)
  const Tensor per_first = (pair_w.unsqueeze(3) * phi).sum(2);                        // [N × D × Φ]
  const Tensor pair = torch::einsum("nit,nif->ntf", {d.type, per_first}).flatten(1);  // [N × 64Φ]
  return torch::cat({unary, pair}, 1);
}

DenseTargets dense_targets(const std::vector<worlds::TabletopScene>& scenes) {
  const std::int64_t n = static_cast<std::int64_t>(scenes.size());
  DenseTargets t;
  t.objectness = torch::zeros({n, kCells});
  t.shape = torch::full({n, kCells}, -1, torch::kInt64);
  t.colour = torch::full({n, kCells}, -1, torch::kInt64);
  t.zone = torch::zeros({n, kCells}, torch::kInt64);
  t.offset = torch::zeros({n, 2, kCells});
  t.owned = torch::zeros({n, kCells});
  auto objectness = t.objectness.accessor<float, 2>(), owned = t.owned.accessor<float, 2>();
  auto shape = t.shape.accessor<std::int64_t, 2>(), colour = t.colour.accessor<std::int64_t, 2>(),
       zone = t.zone.accessor<std::int64_t, 2>();
  auto offset = t.offset.accessor<float, 3>();
  for (std::int64_t i = 0; i < n; ++i) {
    const worlds::TabletopScene& s = scenes[static_cast<std::size_t>(i)];
    auto zone_at = [&](double x, double y) -> std::int64_t {
      for (const worlds::TableZone& z : s.zones)
        if (z.contains(x, y)) return 1 + z.colour;
      return 0;
    };
    for (int cy = 0; cy < kGrid; ++cy)
      for (int cx = 0; cx < kGrid; ++cx) {
        const int c = cy * kGrid + cx;
        const double x = cx * kCellPx + kCellPx / 2.0, y = cy * kCellPx + kCellPx / 2.0;
        const worlds::TableObject* owner = nullptr;
        double best = 1e9;
        for (const worlds::TableObject& o : s.objects) {
          const int ox = static_cast<int>(o.x / kCellPx), oy = static_cast<int>(o.y / kCellPx);
          const double d = std::hypot(o.x - x, o.y - y);
          if (std::abs(ox - cx) <= 1 && std::abs(oy - cy) <= 1 && d < best) owner = &o, best = d;
        }
        if (!owner) {
          zone[i][c] = zone_at(x, y);
          continue;
        }
        owned[i][c] = 1.0f;
        objectness[i][c] = static_cast<int>(owner->x / kCellPx) == cx && static_cast<int>(owner->y / kCellPx) == cy;
        shape[i][c] = owner->type / worlds::kTabletopColours;
        colour[i][c] = owner->type % worlds::kTabletopColours;
        zone[i][c] = zone_at(owner->x, owner->y);
        offset[i][0][c] = static_cast<float>((owner->x - x) / kCellPx);
        offset[i][1][c] = static_cast<float>((owner->y - y) / kCellPx);
      }
  }
  return t;
}

Tensor dense_loss(const Tensor& readout, const DenseTargets& t, DenseTerms terms, double object_zone_weight) {
  const Tensor r = readout.flatten(2);  // [N × kReadout × 256]
  const auto ignore = F::CrossEntropyFuncOptions().ignore_index(-1);
  const Tensor objectness = F::binary_cross_entropy_with_logits(
      r.select(1, kObjectness), t.objectness.to(r.scalar_type()),
      F::BinaryCrossEntropyWithLogitsFuncOptions().pos_weight(torch::full({1}, 4.0, r.options())));
  const Tensor shape = F::cross_entropy(r.narrow(1, kShape, worlds::kTabletopShapes), t.shape, ignore);
  // A small β: nearly L1, so sub-pixel errors still pull (offsets decide offset concepts at 0.5 px).
  const Tensor off = F::smooth_l1_loss(r.narrow(1, kOffset, 2), t.offset.to(r.scalar_type()),
                                       F::SmoothL1LossFuncOptions().reduction(torch::kNone).beta(0.05));
  const Tensor owned = t.owned.to(r.scalar_type());
  const Tensor offset = (off.sum(1) * owned).sum() / owned.sum().clamp_min(1.0);
  if (terms == DenseTerms::ColourFree) return objectness + shape + 4.0 * offset;
  const Tensor colour = F::cross_entropy(r.narrow(1, kColour, worlds::kTabletopColours), t.colour, ignore);
  const Tensor zone = F::cross_entropy(r.narrow(1, kZone, kZoneClasses), t.zone);
  // This order: the shipped nets were trained with it.
  Tensor loss = terms == DenseTerms::ShapeFree ? objectness + colour + zone + 4.0 * offset
                                               : objectness + shape + colour + zone + 4.0 * offset;
  if (object_zone_weight > 0) {
    const Tensor per_cell = F::cross_entropy(r.narrow(1, kZone, kZoneClasses), t.zone,
                                             F::CrossEntropyFuncOptions().reduction(torch::kNone));
    loss = loss + object_zone_weight * (per_cell * owned).sum() / owned.sum().clamp_min(1.0);
  }
  return loss;
}

}  // namespace intent::goals::cells
