#include "intent/irl/laplace.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "intent/common/error.hpp"
#include "intent/common/statistics.hpp"

namespace intent::irl {

Eigen::MatrixXd laplace_covariance(const worlds::TabularMdp& mdp, const DemoStatistics& demos,
                                   const Eigen::VectorXd& reward, const Eigen::MatrixXd& jacobian,
                                   double prior_precision) {
  if (!(prior_precision > 0 && std::isfinite(prior_precision)))
    throw Error("", "prior_precision", "expected a positive number");
  const Eigen::Index P = jacobian.cols();
  return laplace_covariance(mdp, demos, reward, jacobian,
                            Eigen::MatrixXd(prior_precision * Eigen::MatrixXd::Identity(P, P)));
}

Eigen::MatrixXd laplace_covariance(const worlds::TabularMdp& mdp, const DemoStatistics& demos,
                                   const Eigen::VectorXd& reward, const Eigen::MatrixXd& jacobian,
                                   const Eigen::MatrixXd& prior_precision) {
  if (prior_precision.rows() != jacobian.cols() || prior_precision.cols() != jacobian.cols() ||
      !prior_precision.allFinite())
    throw Error(
        "", "prior_precision",
        "expected a finite " + std::to_string(jacobian.cols()) + " x " + std::to_string(jacobian.cols()) + " matrix");
  if (reward.size() != mdp.n_states || jacobian.rows() != mdp.n_states)
    throw Error("", "jacobian",
                "expected " + std::to_string(mdp.n_states) + " state rewards and Jacobian rows, got " +
                    std::to_string(reward.size()) + " and " + std::to_string(jacobian.rows()));
  if (!jacobian.allFinite()) throw Error("", "jacobian", "expected finite values");
  MaxEntObjective objective(mdp, {demos});
  objective.evaluate(reward, nullptr);  // throws for non-finite rewards
  const Eigen::Index P = jacobian.cols();
  Eigen::MatrixXd hj(mdp.n_states, P);
  for (Eigen::Index j = 0; j < P; ++j) hj.col(j) = objective.hvp(jacobian.col(j));
  Eigen::MatrixXd precision = jacobian.transpose() * hj;
  precision = 0.5 * (precision + precision.transpose()) * static_cast<double>(std::max(1, demos.count));
  precision += 0.5 * (prior_precision + prior_precision.transpose());
  return precision.ldlt().solve(Eigen::MatrixXd::Identity(P, P));
}

Eigen::VectorXd reward_sd(const Eigen::MatrixXd& jacobian, const Eigen::MatrixXd& covariance) {
  if (covariance.rows() != jacobian.cols() || covariance.cols() != jacobian.cols())
    throw Error("", "posterior",
                "the covariance is over " + std::to_string(covariance.rows()) + " parameters, the Jacobian has " +
                    std::to_string(jacobian.cols()) + " columns");
  // Rounding can leave a variance a hair below 0 where it is ~0.
  return (jacobian * covariance).cwiseProduct(jacobian).rowwise().sum().cwiseMax(0.0).cwiseSqrt();
}

Eigen::VectorXd risk_averse_reward(const Eigen::VectorXd& reward, const Eigen::VectorXd& sd, double kappa) {
  if (!(kappa >= 0 && std::isfinite(kappa))) throw Error("", "kappa", "expected a finite number >= 0");
  if (sd.size() != reward.size())
    throw Error("", "sd",
                "expected " + std::to_string(reward.size()) + " standard deviations, got " + std::to_string(sd.size()));
  if (!reward.allFinite()) throw Error("", "reward", "expected finite values");
  if (!(sd.array() >= 0).all() || !sd.allFinite()) throw Error("", "sd", "expected finite standard deviations >= 0");
  if (kappa == 0 || reward.size() == 0) return reward;
  Eigen::Index goal = 0;
  reward.maxCoeff(&goal);
  Eigen::VectorXd out = reward - kappa * sd;
  out[goal] = reward[goal];
  return out;
}

SdCalibration sd_calibration(const Eigen::VectorXd& truth, const Eigen::VectorXd& reward, const Eigen::VectorXd& sd) {
  if (reward.size() == 0 || truth.size() != reward.size() || sd.size() != reward.size())
    throw Error("", "sd", "expected truth, reward and sd of one non-zero size");
  const double n = static_cast<double>(reward.size());
  const double mr = reward.mean(), mt = truth.mean();
  const double var = (reward.array() - mr).square().sum();
  SdCalibration c;
  c.scale = var > 0 ? std::max(1e-12, ((reward.array() - mr) * (truth.array() - mt)).sum() / var) : 1e-12;
  const Eigen::ArrayXd error = (truth.array() - (c.scale * (reward.array() - mr) + mt)).abs();
  c.coverage = (error <= 2 * c.scale * sd.array()).cast<double>().sum() / n;
  const double median = quantile(std::vector<double>(error.data(), error.data() + error.size()), 0.5);
  std::vector<int> labels;
  for (Eigen::Index k = 0; k < error.size(); ++k) labels.push_back(error[k] > median);
  c.error_auc = roc_auc(std::vector<double>(sd.data(), sd.data() + sd.size()), labels);
  return c;
}

}  // namespace intent::irl
