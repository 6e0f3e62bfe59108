#pragma once
// What the demonstrations did not say: the Laplace approximation of the
// posterior over a block of reward parameters after MaxEnt IRL. At the fitted
// parameters the exact Hessian of the demonstrations' negative log-likelihood
// is the information they carry; with a Gaussian prior it gives the
// posterior's precision, and its inverse the covariance. The reward is taken
// to be linear in the block (r = J·φ + const: the head of every reward model,
// the weights of a linear one, the values of a tabular one), so that
// σ(s) = sqrt(J(s) Σ J(s)ᵀ) is exact under that Gaussian.

#include <Eigen/Core>

#include "intent/irl/maxent.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::irl {

/// Σ = (K · Jᵀ H J + λ I)⁻¹ [P × P]: H [R × R] the exact Hessian of the
/// per-demonstration MaxEnt loss of `demos` at `reward` ([R], state rewards)
/// in `mdp` (by P Hessian-vector products, never formed), K = demos.count
/// (the loss of all K demonstrations is K times it; at least 1), J
/// `jacobian` [R × P] the reward's derivative w.r.t. the block, λ =
/// `prior_precision` > 0 the precision of an isotropic Gaussian prior on the
/// block (which keeps Σ finite in the directions the demonstrations do not
/// constrain: there σ is 1/sqrt(λ) times the reward's sensitivity). Throws
/// intent::Error for mismatched sizes, λ <= 0 or non-finite input.
Eigen::MatrixXd laplace_covariance(const worlds::TabularMdp& mdp, const DemoStatistics& demos,
                                   const Eigen::VectorXd& reward, const Eigen::MatrixXd& jacobian,
                                   double prior_precision = 1.0);

/// The same with a Gaussian prior of precision matrix `prior_precision`
/// [P × P], symmetric positive definite (e.g. diagonal, one precision per
/// parameter): Σ = (K · Jᵀ H J + Λ)⁻¹. Throws intent::Error for a size
/// mismatch or a non-finite matrix; positive definiteness is the caller's.
Eigen::MatrixXd laplace_covariance(const worlds::TabularMdp& mdp, const DemoStatistics& demos,
                                   const Eigen::VectorXd& reward, const Eigen::MatrixXd& jacobian,
                                   const Eigen::MatrixXd& prior_precision);

/// σ(s) = sqrt(J(s) Σ J(s)ᵀ) per row of `jacobian` [S × P] (the block's
/// Jacobian in any environment the parameters apply to). Throws intent::Error
/// when the sizes do not match.
Eigen::VectorXd reward_sd(const Eigen::MatrixXd& jacobian, const Eigen::MatrixXd& covariance);

/// How well posterior standard deviations `sd` ([S]) describe the error of a
/// point estimate `reward` ([S]) against `truth` ([S]), after the affine
/// alignment truth ≈ scale·(reward − mean) + mean(truth) fitted by least
/// squares (a MaxEnt reward is known up to such a map; scale is floored at
/// 1e-12): coverage, the fraction of cells whose true reward lies within
/// ±2·scale·σ of the aligned estimate (about 0.95 for a calibrated σ), and
/// error_auc, the ROC-AUC with which σ ranks the cells whose aligned error is
/// above its median over those below it (0.5: σ says nothing of where the
/// estimate is wrong). Throws intent::Error for sizes that differ or are 0.
struct SdCalibration {
  double coverage = 0.0;
  double error_auc = 0.5;
  double scale = 1.0;
};
SdCalibration sd_calibration(const Eigen::VectorXd& truth, const Eigen::VectorXd& reward, const Eigen::VectorXd& sd);

/// The lower confidence bound r − κσ of a reward ([S]) with posterior
/// standard deviations `sd`, everywhere but at the point estimate's argmax
/// (the goal, ties to the lowest state), which keeps r: the goal is chosen by
/// the point estimate, and the penalty falls on the way there (penalising the
/// goal's own uncertainty moves the goal). κ = 0 returns `reward`. Throws
/// intent::Error naming `kappa` for κ < 0 or non-finite, `reward` for a
/// non-finite value, and `sd` for a size mismatch or a negative or
/// non-finite value.
Eigen::VectorXd risk_averse_reward(const Eigen::VectorXd& reward, const Eigen::VectorXd& sd, double kappa);

}  // namespace intent::irl
