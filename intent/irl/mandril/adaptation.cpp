#include "intent/irl/mandril/adaptation.hpp"

#include <torch/torch.h>

namespace intent::irl::mandril {

double inner_scale(InnerLoss loss, int k) { return loss == InnerLoss::Sum ? static_cast<double>(k) : 1.0; }

void adaptation_step(std::vector<torch::Tensor>& phi, const std::vector<torch::Tensor>& alphas,
                     const torch::Tensor& loss, StepGraph graph) {
  std::vector<torch::Tensor> wrt;
  for (std::size_t j = 0; j < phi.size(); ++j)
    if (alphas[j].defined()) wrt.push_back(phi[j]);
  const bool keep = graph != StepGraph::Detached;
  const auto grads = torch::autograd::grad({loss}, wrt, {}, keep, graph == StepGraph::SecondOrder);
  for (std::size_t j = 0, n = 0; j < phi.size(); ++j) {
    if (!alphas[j].defined()) continue;
    const torch::Tensor& g = grads[n++];
    switch (graph) {
      case StepGraph::SecondOrder:
        phi[j] = phi[j] - alphas[j] * g;
        break;
      case StepGraph::FirstOrder:
        phi[j] = phi[j] - alphas[j] * g.detach();
        break;
      case StepGraph::Detached:
        phi[j] = (phi[j] - alphas[j] * g).detach().set_requires_grad(true);
        break;
    }
  }
}

}  // namespace intent::irl::mandril
