// MAP MaxEnt IRL of a linear reward under a diagonal Gaussian prior: Newton reaches the unique
// optimum from any start (where fixed gradient steps of too large a size diverge), and the implicit
// meta-gradient of a query loss through that optimum matches central differences.

#include <cmath>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/linear_map.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/worlds/grid_world.hpp"

namespace intent::irl {
namespace {

// A 5×5 gridworld (per-cell features: terrain and object one-hots) with K soft demonstrations.
struct FeatureTask {
  FeatureTask(std::uint64_t seed, int demos) {
    worlds::GridWorldConfig config;
    config.size = 5;
    config.seed = seed;
    config.n_object_types = 4;
    scene = worlds::generate_grid_world(config);
    mdp = worlds::grid_mdp(scene);
    Rng rng(seed + 11);
    stats = demo_statistics(
        mdp, sample_demonstrations(mdp, mdp.reward, ExpertKind::Soft, demos, worlds::start_cells(scene), rng));
  }
  Eigen::Index parameters() const { return mdp.features.cols(); }
  worlds::GridScene scene;
  worlds::TabularMdp mdp;
  DemoStatistics stats;
};

Eigen::VectorXd random_vector(Eigen::Index n, double lo, double hi, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = lo + (hi - lo) * rng.uniform();
  return v;
}

TEST(LinearMap, ReachesTheOneOptimumFromAnyStart) {
  const FeatureTask t(3, 4);
  MaxEntObjective objective(t.mdp, {t.stats});
  const Eigen::Index P = t.parameters();
  const Eigen::VectorXd mean = random_vector(P, -0.5, 0.5, 1), precision = Eigen::VectorXd::Constant(P, 0.2);
  const LinearMapResult from_mean = linear_map(objective, t.mdp.features, mean, precision);
  ASSERT_TRUE(from_mean.converged);
  EXPECT_LE(from_mean.gradient_norm, 1e-6);
  for (const double far : {-6.0, 8.0}) {
    const LinearMapResult r = linear_map(objective, t.mdp.features, mean, precision, Eigen::VectorXd::Constant(P, far));
    ASSERT_TRUE(r.converged) << "from " << far;
    EXPECT_LT((r.weights - from_mean.weights).lpNorm<Eigen::Infinity>(), 1e-6) << "from " << far;
  }
  // The optimum is not the prior's mean: the demonstrations moved it.
  EXPECT_GT((from_mean.weights - mean).norm(), 0.1);
}

TEST(LinearMap, FixedGradientStepsOfTooLargeASizeDivergeWhereTheMapDoesNot) {
  const FeatureTask t(5, 4);
  MaxEntObjective objective(t.mdp, {t.stats});
  const Eigen::Index P = t.parameters();
  const double lambda = 1.0;
  const Eigen::VectorXd mean = Eigen::VectorXd::Zero(P), precision = Eigen::VectorXd::Constant(P, lambda);
  // Gradient steps θ ← θ − α∇F with α·λ = 3: the prior's own curvature alone makes each step overshoot by 2×.
  const double alpha = 3.0 / lambda, k = t.stats.count;
  Eigen::VectorXd theta = mean, g;
  double first_gradient = -1.0, gradient = 0.0;
  for (int step = 0; step < 40 && theta.allFinite(); ++step) {
    objective.evaluate(Eigen::VectorXd(t.mdp.features * theta), &g);
    const Eigen::VectorXd full = k * t.mdp.features.transpose() * g + precision.cwiseProduct(theta - mean);
    gradient = full.norm();
    if (first_gradient < 0) first_gradient = gradient;
    theta -= alpha * full;
  }
  EXPECT_TRUE(!theta.allFinite() || gradient > 1e3 * first_gradient)
      << "gradient steps did not diverge: |grad F| " << first_gradient << " -> " << gradient;
  const LinearMapResult map = linear_map(objective, t.mdp.features, mean, precision);
  EXPECT_TRUE(map.converged);
  EXPECT_LE(map.gradient_norm, 1e-6);
}

TEST(LinearMap, MoreDemonstrationsMoveTheMapFurtherFromThePrior) {
  const Eigen::Index P = FeatureTask(7, 1).parameters();
  const Eigen::VectorXd mean = Eigen::VectorXd::Zero(P), precision = Eigen::VectorXd::Constant(P, 1.0);
  double previous = 0.0;
  for (int k : {1, 4, 16}) {
    const FeatureTask t(7, k);
    MaxEntObjective objective(t.mdp, {t.stats});
    const double moved = (linear_map(objective, t.mdp.features, mean, precision).weights - mean).norm();
    EXPECT_GT(moved, previous) << "K = " << k;
    previous = moved;
  }
}

// The meta-gradient of `query` (a loss of b's reward b.features·θ*) through the MAP on a's demonstrations,
// against central differences of the query loss at MAPs solved to 1e-11.
void expect_meta_gradient_matches_central_differences(const FeatureTask& a, const FeatureTask& b,
                                                      const QueryObjective& query) {
  MaxEntObjective support(a.mdp, {a.stats});
  const Eigen::Index P = a.parameters();
  const Eigen::VectorXd mean = random_vector(P, -0.4, 0.4, 2);
  const Eigen::VectorXd log_precision = random_vector(P, std::log(0.3), std::log(3.0), 3);
  LinearMapOptions tight;
  tight.gradient_tolerance = 1e-11;
  const PriorMetaGradient g =
      prior_meta_gradient(support, a.mdp.features, query, b.mdp.features, mean, log_precision.array().exp(), tight);
  ASSERT_TRUE(g.map.converged);
  auto query_loss = [&](const Eigen::VectorXd& mu, const Eigen::VectorXd& rho) {
    const LinearMapResult m = linear_map(support, a.mdp.features, mu, rho.array().exp(), {}, tight);
    EXPECT_TRUE(m.converged);
    Eigen::VectorXd unused;
    return query(Eigen::VectorXd(b.mdp.features * m.weights), &unused);
  };
  const double h = 1e-5;
  Eigen::VectorXd fd_mean(P), fd_log_precision(P);
  for (Eigen::Index i = 0; i < P; ++i) {
    Eigen::VectorXd up = mean, down = mean;
    up[i] += h, down[i] -= h;
    fd_mean[i] = (query_loss(up, log_precision) - query_loss(down, log_precision)) / (2 * h);
    up = log_precision, down = log_precision;
    up[i] += h, down[i] -= h;
    fd_log_precision[i] = (query_loss(mean, up) - query_loss(mean, down)) / (2 * h);
  }
  EXPECT_LE((g.d_mean - fd_mean).norm(), 1e-5 * fd_mean.norm()) << g.d_mean.transpose() << "\n" << fd_mean.transpose();
  EXPECT_LE((g.d_log_precision - fd_log_precision).norm(), 1e-5 * fd_log_precision.norm())
      << g.d_log_precision.transpose() << "\n"
      << fd_log_precision.transpose();
}

TEST(PriorMetaGradient, OfTheQueryDemonstrationsMaxEntLossMatchesCentralDifferencesThroughTheMap) {
  const FeatureTask a(9, 3), b(10, 5);
  ASSERT_EQ(a.parameters(), b.parameters());
  MaxEntObjective query(b.mdp, {b.stats});
  expect_meta_gradient_matches_central_differences(a, b, maxent_query_loss(query));
}

TEST(PriorMetaGradient, OfTheSoftPolicysTrueReturnMatchesCentralDifferencesThroughTheMap) {
  const FeatureTask a(9, 3), b(10, 5);
  DemoStatistics start_only = b.stats;
  start_only.visitation.setZero();
  MaxEntObjective policy(b.mdp, {start_only});
  expect_meta_gradient_matches_central_differences(a, b, soft_return_query_loss(policy, b.mdp.reward));
  // The loss is the negated return: a reward equal to the true one earns more than its negation.
  Eigen::VectorXd unused;
  const QueryObjective loss = soft_return_query_loss(policy, b.mdp.reward);
  EXPECT_LT(loss(b.mdp.reward, &unused), loss(Eigen::VectorXd(-b.mdp.reward), &unused));
  EXPECT_THROW(soft_return_query_loss(policy, Eigen::VectorXd::Zero(3)), Error);
  MaxEntObjective with_demos(b.mdp, {b.stats});
  EXPECT_THROW(soft_return_query_loss(with_demos, b.mdp.reward), Error);
}

TEST(LinearMap, RefusesAPriorThatDoesNotFitTheBlock) {
  const FeatureTask t(3, 2);
  MaxEntObjective objective(t.mdp, {t.stats});
  const Eigen::Index P = t.parameters();
  const Eigen::VectorXd mean = Eigen::VectorXd::Zero(P), precision = Eigen::VectorXd::Ones(P);
  auto refused_naming = [&](const std::string& field, const Eigen::VectorXd& mu, const Eigen::VectorXd& lambda,
                            const Eigen::MatrixXd& features) {
    try {
      linear_map(objective, features, mu, lambda);
      ADD_FAILURE() << "accepted a bad " << field;
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), field);
    }
  };
  refused_naming("prior_mean", Eigen::VectorXd::Zero(P + 1), precision, t.mdp.features);
  refused_naming("prior_precision", mean, Eigen::VectorXd::Zero(P), t.mdp.features);
  refused_naming("features", mean, precision, Eigen::MatrixXd(t.mdp.features.topRows(3)));
  LinearMapOptions none;
  none.max_iterations = 0;
  EXPECT_THROW(linear_map(objective, t.mdp.features, mean, precision, {}, none), Error);
}

}  // namespace
}  // namespace intent::irl
