#include "intent/irl/maxent_irl.hpp"

#include <functional>
#include <memory>
#include <optional>

#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/progress.hpp"
#include "intent/irl/laplace.hpp"
#include "intent/irl/lbfgs.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/mlp_reward.hpp"

namespace intent::irl {
namespace {

// θ ↦ r(θ) [S] and (θ, g) ↦ J(θ)ᵀ g for the three models, and where θ starts.
struct RewardParameterization {
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> reward;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&, const Eigen::VectorXd&)> pullback;
  Eigen::VectorXd initial;
};

RewardParameterization parameterization(const worlds::TabularMdp& mdp, const IrlOptions& options) {
  const Eigen::MatrixXd& phi = mdp.features;
  if (options.model != RewardModelKind::Tabular && phi.cols() == 0)
    throw Error("", "model",
                std::string("a ") + (options.model == RewardModelKind::Linear ? "linear" : "mlp") +
                    " reward needs per-state features, and this MDP has none");
  switch (options.model) {
    case RewardModelKind::Tabular:
      return {[](const Eigen::VectorXd& theta) { return theta; },
              [](const Eigen::VectorXd&, const Eigen::VectorXd& g) { return g; },
              Eigen::VectorXd::Zero(options.reward == RewardKind::State ? mdp.n_states : mdp.n_states * mdp.n_actions)};
    case RewardModelKind::Linear:
      return {[&phi](const Eigen::VectorXd& theta) { return Eigen::VectorXd(phi * theta); },
              [&phi](const Eigen::VectorXd&, const Eigen::VectorXd& g) { return Eigen::VectorXd(phi.transpose() * g); },
              Eigen::VectorXd::Zero(phi.cols())};
    case RewardModelKind::Mlp:
      break;
  }
  auto mlp = std::make_shared<const MlpReward>(phi, options.hidden);
  return {[mlp](const Eigen::VectorXd& theta) { return mlp->reward(theta); },
          [mlp](const Eigen::VectorXd& theta, const Eigen::VectorXd& g) { return mlp->pullback(theta, g); },
          mlp->initial_parameters(options.seed)};
}

}  // namespace

namespace {

constexpr std::array<EnumName<RewardModelKind>, 3> kRewardModelNames{
    {{RewardModelKind::Tabular, "tabular"}, {RewardModelKind::Linear, "linear"}, {RewardModelKind::Mlp, "mlp"}}};
constexpr std::array<EnumName<RewardKind>, 2> kRewardKindNames{
    {{RewardKind::State, "state"}, {RewardKind::StateAction, "state-action"}}};

}  // namespace

std::string to_string(RewardModelKind kind) { return name_of(kRewardModelNames, kind); }

RewardModelKind parse_reward_model(const std::string& name, const std::string& field) {
  return value_of(kRewardModelNames, name, field);
}

std::string to_string(RewardKind kind) { return name_of(kRewardKindNames, kind); }

RewardKind parse_reward_kind(const std::string& name, const std::string& field) {
  return value_of(kRewardKindNames, name, field);
}

void IrlOptions::validate() const {
  require_known(to_string(model), "model");
  require_known(to_string(reward), "reward");
  if (model != RewardModelKind::Tabular && reward == RewardKind::StateAction)
    throw Error("", "model", "state-action rewards are tabular (a value per state and action)");
  require_at_least(max_iterations, 0, "max_iterations");
  require_finite_at_least(l2, 0.0, "l2");
  if (!prior_mean.allFinite()) throw Error("", "prior_mean", "expected finite values");
  if (!prior_precision.allFinite() || (prior_precision.array() < 0).any())
    throw Error("", "prior_precision", "expected finite precisions >= 0");
  require_finite_at_least(gradient_tolerance, 0.0, "gradient_tolerance");
  require_in_range(threads, 1, kMaxThreads, "threads");
  for (int w : hidden)
    if (w < 1) throw Error("", "hidden", "expected widths >= 1, got " + std::to_string(w));
  require_at_least(patience, 1, "patience");
}

IrlResult maxent_irl(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos, const IrlOptions& options,
                     const std::string& demos_file, const worlds::Demonstrations* validation,
                     const std::string& validation_file) {
  options.validate();
  RewardParameterization model = parameterization(mdp, options);
  const Eigen::Index P = model.initial.size();
  for (const auto& [v, field] :
       {std::pair{&options.prior_mean, "prior_mean"}, {&options.prior_precision, "prior_precision"}})
    if (v->size() != 0 && v->size() != P)
      throw Error("", field,
                  "expected " + std::to_string(P) + " values (one per parameter), got " + std::to_string(v->size()));
  const Eigen::VectorXd mean = options.prior_mean.size() ? options.prior_mean : Eigen::VectorXd::Zero(P);
  const Eigen::VectorXd precision =
      options.prior_precision.size() ? options.prior_precision : Eigen::VectorXd::Constant(P, options.l2);
  if (options.prior_mean.size() && options.model != RewardModelKind::Mlp) model.initial = mean;
  SolverOptions solver_options;
  solver_options.threads = options.threads;
  solver_options.reward = options.reward;
  MaxEntObjective objective(mdp, {demo_statistics(mdp, demos, options.reward, demos_file)}, solver_options);
  std::optional<MaxEntObjective> held_out;
  if (validation)
    held_out.emplace(mdp, std::vector{demo_statistics(mdp, *validation, options.reward, validation_file)},
                     solver_options);

  Eigen::VectorXd grad_r;
  const SmoothObjective f = [&](const Eigen::VectorXd& theta, Eigen::VectorXd* gradient) {
    const double loss = objective.evaluate(model.reward(theta), &grad_r);
    *gradient = model.pullback(theta, grad_r);
    const Eigen::VectorXd offset = theta - mean;
    *gradient += precision.cwiseProduct(offset);
    return loss + 0.5 * offset.dot(precision.cwiseProduct(offset));
  };

  IrlResult result;
  Eigen::VectorXd best;
  double best_loss = 0.0;
  // The held-out loss at θ; returns false once it has not improved for `patience` iterations.
  const auto validate = [&](int iteration, const Eigen::VectorXd& theta) {
    const double loss = held_out->evaluate(model.reward(theta), nullptr);
    result.validation_curve.push_back(loss);
    if (result.best_iteration < 0 || loss < best_loss)
      best_loss = loss, best = theta, result.best_iteration = iteration;
    return iteration - result.best_iteration < options.patience;
  };

  LbfgsOptions lbfgs;
  lbfgs.max_iterations = options.max_iterations;
  lbfgs.gradient_tolerance = options.gradient_tolerance;
  std::unique_ptr<Progress> progress;
  if (options.show_progress) progress = std::make_unique<Progress>("infer", options.max_iterations);
  if (held_out) validate(0, model.initial);
  const LbfgsResult fit =
      minimize_lbfgs(f, model.initial, lbfgs, [&](int it, double loss, const Eigen::VectorXd& theta) {
        const bool go_on = !held_out || validate(it, theta);
        if (progress)
          progress->update(it, "loss " + std::to_string(loss) +
                                   (held_out ? ", held-out " + std::to_string(result.validation_curve.back()) : ""));
        return go_on;
      });
  if (progress) progress->finish(describe(fit.stop));

  result.parameters = held_out ? best : fit.x;
  result.reward = model.reward(result.parameters);
  result.loss_curve = fit.loss_curve;
  result.iterations = fit.iterations;
  result.stop = fit.stop;
  objective.evaluate(result.reward, &grad_r);
  result.visitation_gap = grad_r.lpNorm<Eigen::Infinity>();
  return result;
}

Eigen::VectorXd maxent_reward_sd(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos,
                                 const Eigen::VectorXd& reward, const IrlOptions& options, double prior_precision,
                                 const std::string& demos_file) {
  options.validate();
  if (options.model == RewardModelKind::Mlp)
    throw Error("", "model", "has no Laplace posterior for an mlp reward: use a linear or tabular one");
  if (options.reward != RewardKind::State) throw Error("", "model", "the posterior is of state rewards");
  if (options.model == RewardModelKind::Tabular && mdp.n_states > kMaxTabularPosteriorStates)
    throw Error("", "model",
                "a tabular posterior needs one Hessian-vector product per state; this MDP has " +
                    std::to_string(mdp.n_states) + " (at most " + std::to_string(kMaxTabularPosteriorStates) +
                    "): use a linear model");
  const Eigen::MatrixXd jacobian = options.model == RewardModelKind::Linear
                                       ? Eigen::MatrixXd(mdp.features)
                                       : Eigen::MatrixXd::Identity(mdp.n_states, mdp.n_states);
  const DemoStatistics stats = demo_statistics(mdp, demos, RewardKind::State, demos_file);
  // The fit's penalty (l2/2)|θ|² is on the per-demonstration loss; over all K it is a prior of precision K·l2.
  const double precision = prior_precision + stats.count * options.l2;
  return reward_sd(jacobian, laplace_covariance(mdp, stats, reward, jacobian, precision));
}

}  // namespace intent::irl
