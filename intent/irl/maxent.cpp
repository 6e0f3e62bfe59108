#include "intent/irl/maxent.hpp"

#include "intent/common/error.hpp"

namespace intent::irl {

DemoStatistics demo_statistics(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos, RewardKind kind,
                               const std::string& file) {
  worlds::check_demos_fit(demos, mdp, file);
  const int S = mdp.n_states;
  DemoStatistics stats;
  stats.count = static_cast<int>(demos.trajectories.size());
  stats.start = Eigen::VectorXd::Zero(S);
  stats.visitation = Eigen::VectorXd::Zero(kind == RewardKind::State ? S : S * mdp.n_actions);
  const double weight = 1.0 / stats.count;
  for (const worlds::Trajectory& t : demos.trajectories) {
    stats.start[t.states[0]] += weight;
    double discount = weight;
    for (std::size_t i = 0; i < t.states.size(); ++i, discount *= mdp.discount) {
      if (kind == RewardKind::State)
        stats.visitation[t.states[i]] += discount;
      else if (i < t.actions.size())
        stats.visitation[mdp.row(t.states[i], t.actions[i])] += discount;
    }
  }
  return stats;
}

namespace {

SolverOptions with_batch(SolverOptions options, std::size_t batch) {
  if (batch == 0) throw Error("", "demos", "expected at least one demonstration set");
  options.batch = static_cast<int>(batch);
  return options;
}

}  // namespace

MaxEntObjective::MaxEntObjective(const worlds::TabularMdp& mdp, std::vector<DemoStatistics> demos,
                                 SolverOptions options)
    : solver_(mdp, with_batch(options, demos.size())) {
  set_demos(std::move(demos));
}

void MaxEntObjective::set_demos(std::vector<DemoStatistics> demos) {
  if (static_cast<int>(demos.size()) != solver_.batch())
    throw Error("", "demos",
                "expected " + std::to_string(solver_.batch()) + " demonstration sets (the batch), got " +
                    std::to_string(demos.size()));
  start_.resize(solver_.batch(), solver_.n_states());
  for (int b = 0; b < solver_.batch(); ++b) {
    if (demos[b].visitation.size() != solver_.reward_size() || demos[b].start.size() != solver_.n_states())
      throw Error("", "demos", "demonstration statistics of another size or reward kind than the objective's");
    start_.row(b) = demos[b].start.transpose();
  }
  demos_ = std::move(demos);
}

void MaxEntObjective::evaluate(const BatchMatrix& rewards, Eigen::VectorXd* loss, BatchMatrix* gradient) {
  solver_.solve(rewards, start_);
  const int B = solver_.batch();
  if (loss) {
    loss->resize(B);
    for (int b = 0; b < B; ++b)
      (*loss)[b] = solver_.start_value()[b] - demos_[b].visitation.dot(rewards.row(b).transpose());
  }
  if (gradient) {
    *gradient = solver_.visitation();
    for (int b = 0; b < B; ++b) gradient->row(b) -= demos_[b].visitation.transpose();
  }
}

void MaxEntObjective::hvp(const BatchMatrix& tangents, BatchMatrix* out) { solver_.hvp(tangents, out); }

double MaxEntObjective::evaluate(const Eigen::VectorXd& reward, Eigen::VectorXd* gradient) {
  const BatchMatrix r = reward.transpose();
  Eigen::VectorXd loss;
  BatchMatrix g;
  evaluate(r, &loss, gradient ? &g : nullptr);
  if (gradient) *gradient = g.row(0).transpose();
  return loss[0];
}

Eigen::VectorXd MaxEntObjective::hvp(const Eigen::VectorXd& tangent) {
  const BatchMatrix v = tangent.transpose();
  BatchMatrix out;
  hvp(v, &out);
  return out.row(0).transpose();
}

double action_nll(const SoftBellmanSolver& solver, const worlds::Demonstrations& demos, int b) {
  worlds::check_demos_fit(demos, solver.mdp(), "demonstrations");
  const double gamma = solver.mdp().discount;
  double total = 0.0;
  for (const worlds::Trajectory& t : demos.trajectories) {
    double discount = 1.0;
    for (std::size_t i = 0; i < t.actions.size(); ++i, discount *= gamma)
      total -= discount * solver.log_policy(b, static_cast<int>(i), t.states[i], t.actions[i]);
  }
  return total / static_cast<double>(demos.trajectories.size());
}

}  // namespace intent::irl
