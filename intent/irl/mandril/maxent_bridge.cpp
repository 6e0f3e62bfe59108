#include "intent/irl/mandril/maxent_bridge.hpp"

#include <chrono>
#include <stdexcept>

#include <torch/torch.h>

namespace intent::irl::mandril {
namespace {

using torch::autograd::AutogradContext;
using torch::autograd::tensor_list;

BatchMatrix to_matrix(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat64).contiguous();
  return Eigen::Map<const BatchMatrix>(c.data_ptr<double>(), c.size(0), c.size(1));
}

torch::Tensor to_tensor(const BatchMatrix& m) {
  torch::Tensor t = torch::empty({m.rows(), m.cols()}, torch::kFloat64);
  Eigen::Map<BatchMatrix>(t.data_ptr<double>(), m.rows(), m.cols()) = m;
  return t;
}

MaxEntSlot* slot_of(AutogradContext* ctx) { return reinterpret_cast<MaxEntSlot*>(ctx->saved_data["slot"].toInt()); }

// Forward: returns μ - μ_D of the slot's last solve. Backward: H · grad.
struct VisitationGap : torch::autograd::Function<VisitationGap> {
  static torch::Tensor forward(AutogradContext* ctx, torch::Tensor rewards, MaxEntSlot* slot, std::int64_t generation) {
    (void)rewards;  // an input only so that autograd routes its gradient here
    ctx->saved_data["slot"] = reinterpret_cast<std::int64_t>(slot);
    ctx->saved_data["generation"] = generation;
    return slot->gap().clone();
  }
  static tensor_list backward(AutogradContext* ctx, tensor_list grad) {
    const auto generation = static_cast<std::uint64_t>(ctx->saved_data["generation"].toInt());
    return {slot_of(ctx)->hvp(grad[0], generation), torch::Tensor(), torch::Tensor()};
  }
};

// Forward: the losses. Backward: grad_out · (μ - μ_D), itself differentiable.
struct MaxEntLoss : torch::autograd::Function<MaxEntLoss> {
  static torch::Tensor forward(AutogradContext* ctx, torch::Tensor rewards, MaxEntSlot* slot) {
    torch::Tensor losses = slot->solve(rewards);
    ctx->save_for_backward({rewards});
    ctx->saved_data["slot"] = reinterpret_cast<std::int64_t>(slot);
    ctx->saved_data["generation"] = static_cast<std::int64_t>(slot->generation());
    return losses;
  }
  static tensor_list backward(AutogradContext* ctx, tensor_list grad) {
    const torch::Tensor rewards = ctx->get_saved_variables()[0];
    const std::int64_t generation = ctx->saved_data["generation"].toInt();
    const torch::Tensor gap = VisitationGap::apply(rewards, slot_of(ctx), generation);
    return {gap * grad[0].unsqueeze(1), torch::Tensor()};
  }
};

}  // namespace

namespace {

// Stand-in demonstrations until set_demos: the MDP's start, no visitation.
std::vector<DemoStatistics> no_demos(const worlds::TabularMdp& mdp, int batch, RewardKind kind) {
  DemoStatistics none;
  none.start = mdp.start;
  none.visitation = Eigen::VectorXd::Zero(kind == RewardKind::State ? mdp.n_states : mdp.n_states * mdp.n_actions);
  return std::vector<DemoStatistics>(batch, none);
}

}  // namespace

MaxEntSlot::MaxEntSlot(const worlds::TabularMdp& mdp, int batch, SolverOptions options)
    : objective_(mdp, no_demos(mdp, batch, options.reward), options) {}

torch::Tensor MaxEntSlot::solve(const torch::Tensor& rewards) {
  const auto t0 = std::chrono::steady_clock::now();
  ++generation_;
  Eigen::VectorXd losses;
  BatchMatrix gap;
  objective_.evaluate(to_matrix(rewards), &losses, &gap);
  gap_ = to_tensor(gap);
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return torch::from_blob(losses.data(), {losses.size()}, torch::kFloat64).clone();
}

torch::Tensor MaxEntSlot::hvp(const torch::Tensor& tangents, std::uint64_t generation) {
  if (generation != generation_)
    throw std::logic_error("MaxEntSlot: a backward pass needs a solve that this slot has since replaced");
  const auto t0 = std::chrono::steady_clock::now();
  BatchMatrix out;
  objective_.hvp(to_matrix(tangents), &out);
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return to_tensor(out);
}

torch::Tensor maxent_loss(const torch::Tensor& rewards, MaxEntSlot& slot) { return MaxEntLoss::apply(rewards, &slot); }

Eigen::VectorXd to_eigen(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat64).contiguous();
  return Eigen::Map<const Eigen::VectorXd>(c.data_ptr<double>(), c.numel());
}

}  // namespace intent::irl::mandril
