#include "irl/maxent_irl.hpp"

#include <memory>

#include "common/error.hpp"
#include "common/progress.hpp"
#include "irl/lbfgs.hpp"
#include "irl/maxent.hpp"

namespace intent::irl {

IrlResult maxent_irl(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos, const IrlOptions& options,
                     const std::string& demos_file) {
  const bool linear = options.model == RewardModelKind::Linear;
  if (linear && mdp.features.cols() == 0)
    throw Error("", "--model", "a linear reward needs per-state features, and this MDP has none");
  if (!(options.l2 >= 0.0)) throw Error("", "--l2", "expected a number >= 0");
  if (options.max_iterations < 0) throw Error("", "--steps", "expected an integer >= 0");
  SolverOptions solver_options;
  solver_options.threads = options.threads;
  MaxEntObjective objective(mdp, {demo_statistics(mdp, demos, RewardKind::State, demos_file)}, solver_options);

  const Eigen::MatrixXd& phi = mdp.features;
  Eigen::VectorXd grad_r;
  auto reward_of = [&](const Eigen::VectorXd& theta) -> Eigen::VectorXd {
    return linear ? Eigen::VectorXd(phi * theta) : theta;
  };
  const SmoothObjective f = [&](const Eigen::VectorXd& theta, Eigen::VectorXd* gradient) {
    const double loss = objective.evaluate(reward_of(theta), &grad_r);
    *gradient = linear ? Eigen::VectorXd(phi.transpose() * grad_r) : grad_r;
    *gradient += options.l2 * theta;
    return loss + 0.5 * options.l2 * theta.squaredNorm();
  };

  LbfgsOptions lbfgs;
  lbfgs.max_iterations = options.max_iterations;
  lbfgs.gradient_tolerance = options.gradient_tolerance;
  std::unique_ptr<Progress> progress;
  if (options.show_progress) progress = std::make_unique<Progress>("infer", options.max_iterations);
  const Eigen::VectorXd theta0 = Eigen::VectorXd::Zero(linear ? phi.cols() : mdp.n_states);
  const LbfgsResult fit = minimize_lbfgs(f, theta0, lbfgs, [&](int it, double loss) {
    if (progress) progress->update(it, "loss " + std::to_string(loss));
  });
  if (progress) progress->finish(describe(fit.stop));

  IrlResult result;
  result.parameters = fit.x;
  result.reward = reward_of(fit.x);
  result.loss_curve = fit.loss_curve;
  result.iterations = fit.iterations;
  result.stop = fit.stop;
  objective.evaluate(result.reward, &grad_r);
  result.visitation_gap = grad_r.lpNorm<Eigen::Infinity>();
  return result;
}

}  // namespace intent::irl
