// The Laplace posterior over reward parameters: its precision is the exact
// Hessian (checked against central differences of the gradient), its σ is the
// spread of rewards sampled from it, and more demonstrations shrink it.

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/laplace.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/worlds/grid_world.hpp"

namespace intent::irl {
namespace {

struct SmallTask {
  explicit SmallTask(int demos, std::uint64_t seed = 4) {
    worlds::GridWorldConfig config;
    config.size = 4;
    config.seed = seed;
    scene = worlds::generate_grid_world(config);
    mdp = worlds::grid_mdp(scene);
    Rng rng(seed + 9);
    stats = demo_statistics(
        mdp, sample_demonstrations(mdp, mdp.reward, ExpertKind::Soft, demos, worlds::start_cells(scene), rng));
    Rng r(3);
    reward = Eigen::VectorXd(mdp.n_states);
    for (Eigen::Index s = 0; s < reward.size(); ++s) reward[s] = 0.3 * r.normal();
  }
  worlds::GridScene scene;
  worlds::TabularMdp mdp;
  DemoStatistics stats;
  Eigen::VectorXd reward;
};

Eigen::MatrixXd random_jacobian(int rows, int cols, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd j(rows, cols);
  for (Eigen::Index k = 0; k < j.size(); ++k) j.data()[k] = rng.normal();
  return j;
}

TEST(Laplace, PrecisionIsTheFiniteDifferenceHessianOfTheDemonstrationsNll) {
  const SmallTask t(5);
  MaxEntObjective objective(t.mdp, {t.stats});
  const Eigen::Index S = t.mdp.n_states;
  const double h = 1e-5;
  Eigen::MatrixXd hessian(S, S);
  for (Eigen::Index i = 0; i < S; ++i) {
    Eigen::VectorXd up = t.reward, down = t.reward, g_up, g_down;
    up[i] += h, down[i] -= h;
    objective.evaluate(up, &g_up);
    objective.evaluate(down, &g_down);
    hessian.col(i) = (g_up - g_down) / (2 * h);
  }
  for (const Eigen::MatrixXd& j : {Eigen::MatrixXd(Eigen::MatrixXd::Identity(S, S)), random_jacobian(S, 3, 7)}) {
    const double lambda = 0.5;
    Eigen::MatrixXd precision = t.stats.count * j.transpose() * hessian * j;
    precision.diagonal().array() += lambda;
    const Eigen::MatrixXd expected = precision.inverse();
    const Eigen::MatrixXd sigma = laplace_covariance(t.mdp, t.stats, t.reward, j, lambda);
    EXPECT_LT((sigma - expected).norm(), 1e-6 * expected.norm()) << j.cols() << " parameters";
  }
}

TEST(Laplace, SdIsTheSpreadOfRewardsSampledFromThePosterior) {
  const SmallTask t(5);
  const Eigen::MatrixXd j = random_jacobian(t.mdp.n_states, 4, 8);
  const Eigen::MatrixXd sigma = laplace_covariance(t.mdp, t.stats, t.reward, j, 1.0);
  const Eigen::VectorXd sd = reward_sd(j, sigma);
  const Eigen::MatrixXd root = sigma.llt().matrixL();
  Rng rng(11);
  const int n = 20000;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(sd.size()), squares = sum;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd z(4);
    for (Eigen::Index i = 0; i < 4; ++i) z[i] = rng.normal();
    const Eigen::VectorXd r = j * (root * z);
    sum += r, squares += r.cwiseProduct(r);
  }
  const Eigen::VectorXd sampled = (squares / n - (sum / n).cwiseProduct(sum / n)).cwiseSqrt();
  for (Eigen::Index s = 0; s < sd.size(); ++s) EXPECT_NEAR(sampled[s], sd[s], 0.03 * sd[s] + 1e-12) << s;
}

TEST(Laplace, MoreDemonstrationsShrinkTheRewardsSd) {
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(16, 16);
  const SmallTask few(2), many(32);
  const Eigen::VectorXd sd_few = reward_sd(identity, laplace_covariance(few.mdp, few.stats, few.reward, identity));
  const Eigen::VectorXd sd_many = reward_sd(identity, laplace_covariance(many.mdp, many.stats, many.reward, identity));
  EXPECT_LT(sd_many.mean(), 0.8 * sd_few.mean());
  EXPECT_TRUE((sd_many.array() <= sd_few.array() + 1e-12).all());
  // Without evidence a state's σ is the prior's: 1/sqrt(λ) through J = I.
  EXPECT_TRUE((sd_few.array() <= 1.0 + 1e-12).all());
}

// A choice between two doors: from s0, action 0 goes to s1 and action 1 to s2, both absorbing; horizon 2, so
// the first action is the only informative one and p(action 0) = σ(θ) for the reward θ on s1.
worlds::TabularMdp two_doors() {
  worlds::TabularMdp mdp;
  mdp.n_states = 3, mdp.n_actions = 2, mdp.horizon = 2, mdp.discount = 1.0;
  worlds::SparseRowsBuilder rows(6, 3);  // row a·S + s
  for (int a = 0; a < 2; ++a)
    for (int s = 0; s < 3; ++s) {
      rows.add(s == 0 ? 1 + a : s, 1.0);
      rows.end_row();
    }
  mdp.transitions = rows.finish();
  mdp.start = Eigen::Vector3d(1, 0, 0);
  worlds::validate_mdp(mdp, "two doors");
  return mdp;
}

TEST(Laplace, MatchesTheExactPosteriorOfAOneParameterRewardIntegratedNumerically) {
  // K demonstrations, k of them through door 0, a Gaussian prior of precision λ on θ: the exact posterior is
  // ∝ σ(θ)^k σ(−θ)^(K−k) e^(−λθ²/2), which a fine grid integrates. The Laplace covariance at the MAP must give its
  // variance (to the O(1/K) the Gaussian approximation misses) — an independent check of the Hessian and of the
  // K scaling, not of the algebra the code already does.
  const worlds::TabularMdp mdp = two_doors();
  const int K = 400, k = 300;
  const double lambda = 2.0;
  auto log_posterior = [&](double t) {
    const double log_sig = -std::log1p(std::exp(-t)), log_sig_neg = -std::log1p(std::exp(t));
    return k * log_sig + (K - k) * log_sig_neg - 0.5 * lambda * t * t;
  };
  // The exact posterior's mean and variance on a 1e-4 grid.
  double z = 0, m1 = 0, m2 = 0;
  const double peak = log_posterior(std::log(3.0));
  for (double t = -3; t <= 5; t += 1e-4) {
    const double w = std::exp(log_posterior(t) - peak);
    z += w, m1 += w * t, m2 += w * t * t;
  }
  const double mean = m1 / z, variance = m2 / z - mean * mean;
  // The MAP by Newton's method: K(σ(θ) − k/K) + λθ = 0.
  double map = 0;
  for (int it = 0; it < 50; ++it) {
    const double p = 1 / (1 + std::exp(-map));
    map -= (K * p - k + lambda * map) / (K * p * (1 - p) + lambda);
  }
  DemoStatistics demos;
  demos.count = K;
  demos.start = Eigen::Vector3d(1, 0, 0);
  demos.visitation = Eigen::Vector3d(1, static_cast<double>(k) / K, static_cast<double>(K - k) / K);
  const Eigen::MatrixXd jacobian = Eigen::Vector3d(0, 1, 0);
  const Eigen::MatrixXd sigma =
      laplace_covariance(mdp, demos, jacobian * Eigen::VectorXd::Constant(1, map), jacobian, lambda);
  EXPECT_NEAR(sigma(0, 0), variance, 0.03 * variance) << "exact posterior sd " << std::sqrt(variance);
  EXPECT_NEAR(map, mean, 0.1 * std::sqrt(variance));
  // The sd of the reward on s1 is the posterior's sd of θ; nothing is uncertain about s0 and s2.
  const Eigen::VectorXd sd = reward_sd(jacobian, sigma);
  EXPECT_NEAR(sd[1], std::sqrt(variance), 0.02 * std::sqrt(variance));
  EXPECT_EQ(sd[0], 0.0);
  EXPECT_EQ(sd[2], 0.0);
}

TEST(Laplace, RefusesMismatchedSizesAndANonPositivePrior) {
  const SmallTask t(2);
  const Eigen::MatrixXd j = random_jacobian(t.mdp.n_states, 2, 1);
  EXPECT_THROW(laplace_covariance(t.mdp, t.stats, t.reward, j, 0.0), Error);
  EXPECT_THROW(laplace_covariance(t.mdp, t.stats, t.reward.head(3), j), Error);
  EXPECT_THROW(reward_sd(j, Eigen::MatrixXd::Identity(3, 3)), Error);
}

TEST(RiskAverseReward, LowersEveryCellButTheGoalByKappaSigma) {
  const Eigen::VectorXd r = (Eigen::VectorXd(4) << 0.0, 5.0, -1.0, 0.5).finished();
  const Eigen::VectorXd sd = (Eigen::VectorXd(4) << 0.1, 2.0, 0.0, 0.3).finished();
  const Eigen::VectorXd lower = risk_averse_reward(r, sd, 10.0);
  EXPECT_DOUBLE_EQ(lower[1], 5.0);  // the goal: the point estimate's best cell keeps its value
  EXPECT_DOUBLE_EQ(lower[0], -1.0);
  EXPECT_DOUBLE_EQ(lower[2], -1.0);
  EXPECT_DOUBLE_EQ(lower[3], -2.5);  // an uncertain cell falls below a certain one of lower reward
  EXPECT_EQ(risk_averse_reward(r, sd, 0.0), r);
  EXPECT_THROW(risk_averse_reward(r, sd, -1.0), Error);
  EXPECT_THROW(risk_averse_reward(r, sd.head(3), 1.0), Error);
  EXPECT_THROW(risk_averse_reward(r, -sd, 1.0), Error);
}

TEST(SdCalibration, ACalibratedSdCoversNinetyFivePercentAndFindsTheLargeErrors) {
  // truth = 3·(r + σ⊙z) + 1, z ~ N(0, 1): after the affine alignment the error of cell c is 3σ_c|z_c|, so a
  // calibrated σ covers P(|z| <= 2) = 0.954 of the cells, and cells of large σ are where the large errors are.
  // Shuffled, the same σ covers about as much on average but ranks nothing (AUC near 0.5).
  Rng rng(21);
  const int n = 20000;
  Eigen::VectorXd r(n), sd(n), truth(n), shuffled(n);
  std::vector<double> values;
  for (int c = 0; c < n; ++c) {
    r[c] = rng.normal();
    sd[c] = 0.05 + 0.5 * rng.uniform();
    truth[c] = 3.0 * (r[c] + sd[c] * rng.normal()) + 1.0;
    values.push_back(sd[c]);
  }
  rng.shuffle(values);
  for (int c = 0; c < n; ++c) shuffled[c] = values[static_cast<std::size_t>(c)];
  const SdCalibration calibrated = sd_calibration(truth, r, sd);
  EXPECT_NEAR(calibrated.scale, 3.0, 0.05);
  EXPECT_NEAR(calibrated.coverage, 0.954, 0.01);  // binomial sd at n = 20000: 0.0015
  EXPECT_GT(calibrated.error_auc, 0.7);
  EXPECT_NEAR(sd_calibration(truth, r, shuffled).error_auc, 0.5, 0.02);
  // σ half as large as it should be covers P(|z| <= 1) = 0.683.
  EXPECT_NEAR(sd_calibration(truth, r, Eigen::VectorXd(0.5 * sd)).coverage, 0.683, 0.015);
  EXPECT_THROW(sd_calibration(truth, r, sd.head(3)), Error);
}

TEST(RiskAverseReward, ATieForTheGoalGoesToTheLowestState) {
  // Two cells share the best reward: the goal is the lower-numbered one, which keeps its value; the other is
  // penalised like any other cell, so the plan's goal cannot flip with the uncertainty.
  const Eigen::VectorXd r = (Eigen::VectorXd(4) << 0.0, 2.0, -1.0, 2.0).finished();
  const Eigen::VectorXd sd = (Eigen::VectorXd(4) << 0.1, 0.5, 0.2, 0.5).finished();
  const Eigen::VectorXd lower = risk_averse_reward(r, sd, 2.0);
  EXPECT_DOUBLE_EQ(lower[1], 2.0);
  EXPECT_DOUBLE_EQ(lower[3], 1.0);
  EXPECT_DOUBLE_EQ(lower[0], -0.2);
}

}  // namespace
}  // namespace intent::irl
