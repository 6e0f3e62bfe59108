#include "intent/common/torch/data_parallel.hpp"

#include "intent/common/distributed.hpp"

namespace intent {

GradientBlocks::GradientBlocks(std::vector<torch::Tensor> trained, int scalars)
    : trained_(std::move(trained)), scalars_(scalars) {
  for (const torch::Tensor& t : trained_) n_ += t.numel();
}

void GradientBlocks::add(const std::vector<torch::Tensor>& gradients, const std::vector<double>& scalars) {
  TORCH_CHECK(static_cast<int>(scalars.size()) == scalars_, "GradientBlocks::add: wrong scalar count");
  TORCH_CHECK(gradients.size() == trained_.size(), "GradientBlocks::add: wrong tensor count");
  const std::size_t at = blocks_.size();
  blocks_.resize(at + static_cast<std::size_t>(n_) + scalars_, 0.0);
  double* out = blocks_.data() + at;
  for (std::size_t j = 0; j < gradients.size(); ++j) {
    if (gradients[j].defined()) {
      TORCH_CHECK(gradients[j].numel() == trained_[j].numel(), "GradientBlocks::add: wrong tensor shape");
      const torch::Tensor g = gradients[j].detach().to(torch::kFloat64).contiguous();
      std::copy(g.data_ptr<double>(), g.data_ptr<double>() + g.numel(), out);
    }
    out += trained_[j].numel();
  }
  std::copy(scalars.begin(), scalars.end(), out);
}

std::vector<double> GradientBlocks::reduce() {
  const std::vector<double> all = distributed::all_gather(blocks_);
  blocks_.clear();
  const std::size_t width = static_cast<std::size_t>(n_) + scalars_;
  std::vector<double> sum(width, 0.0);
  for (std::size_t at = 0; at + width <= all.size(); at += width)
    for (std::size_t k = 0; k < width; ++k) sum[k] += all[at + k];
  torch::NoGradGuard no_grad;
  const double* in = sum.data();
  for (torch::Tensor& t : trained_) {
    const torch::Tensor g = torch::from_blob(const_cast<double*>(in), t.sizes(), torch::kFloat64).to(t.scalar_type());
    if (t.grad().defined())
      t.mutable_grad().copy_(g);
    else
      t.mutable_grad() = g.clone();
    in += t.numel();
  }
  return std::vector<double>(sum.end() - scalars_, sum.end());
}

}  // namespace intent
