#include "intent/irl/mandril/prior_block.hpp"

#include <torch/torch.h>

#include "intent/irl/mandril/maxent_bridge.hpp"

namespace intent::irl::mandril {

using torch::Tensor;

std::vector<std::size_t> posterior_block(const RewardModel& model) {
  const std::size_t n = model.parameters().size();
  const Architecture a = model.spec().architecture;
  if (a == Architecture::Linear || a == Architecture::Typed) {
    std::vector<std::size_t> all(n);
    for (std::size_t j = 0; j < n; ++j) all[j] = j;
    return all;
  }
  if (a == Architecture::TypedPixels) return {n - 3, n - 2, n - 1};  // w, b, u: not the read-out
  return {n - 2, n - 1};
}

std::int64_t head_size(const RewardModel& model) {
  std::int64_t n = 0;
  for (std::size_t j : posterior_block(model)) n += model.parameters()[j].numel();
  return n;
}

// [S × P] the derivative of the reward of `obs` w.r.t. the block at the
// model's parameters: the reward is linear in the block, so column k is the
// reward with the block set to the k-th unit vector (in the block's tensor
// order, each flattened).
Eigen::MatrixXd head_jacobian(const RewardModel& model, const Observation& obs) {
  torch::NoGradGuard no_grad;
  const Architecture a = model.spec().architecture;
  if (is_typed(a)) {  // the features it reads: one forward pass
    const Tensor f = model.typed_features(model.parameters(), obs).contiguous();
    return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        f.data_ptr<double>(), f.size(0), f.size(1));
  }
  std::vector<Tensor> p;
  for (const Tensor& t : model.parameters()) p.push_back(t.detach());
  const std::vector<std::size_t> block = posterior_block(model);
  Eigen::MatrixXd j;
  Eigen::Index column = 0;
  for (std::size_t unit : block)
    for (std::int64_t k = 0; k < p[unit].numel(); ++k, ++column) {
      for (std::size_t b : block) p[b] = torch::zeros_like(model.parameters()[b]);
      p[unit].view(-1)[k] = 1.0;
      const Eigen::VectorXd r = to_eigen(model.forward(p, obs));
      if (j.size() == 0) j.resize(r.size(), head_size(model));
      j.col(column) = r;
    }
  return j;
}

Eigen::VectorXd flattened(const std::vector<Tensor>& tensors) {
  Eigen::Index size = 0;
  for (const Tensor& t : tensors) size += t.numel();
  Eigen::VectorXd out(size);
  Eigen::Index k = 0;
  for (const Tensor& t : tensors) {
    const Eigen::VectorXd values = to_eigen(t);
    out.segment(k, values.size()) = values, k += values.size();
  }
  return out;
}

Eigen::VectorXd block_values(const RewardModel& model) {
  std::vector<Tensor> block;
  for (std::size_t j : posterior_block(model)) block.push_back(model.parameters()[j]);
  return flattened(block);
}

}  // namespace intent::irl::mandril
