// The soft-Bellman solver: hand-solved values, the exact gradient and HVP
// against central finite differences (double), symmetry and PSD-ness of the
// Hessian, batching, threading, the recompute path, and numerical safety.

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "intent/common/error.hpp"

#include "bench/dense_soft_bellman.hpp"
#include "bench/limit_soft_bellman.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/soft_bellman.hpp"
#include "intent/worlds/reference_grid.hpp"
#include "tests/support/random_mdp.hpp"

namespace intent::irl {
namespace {

using testing::random_mdp;
using testing::random_vector;

// μ for one reward from the MDP's own start distribution.
Eigen::VectorXd visitation(const worlds::TabularMdp& mdp, const Eigen::VectorXd& r, SolverOptions options = {}) {
  SoftBellmanSolver solver(mdp, options);
  solver.solve(r.transpose(), mdp.start.transpose());
  return solver.visitation().row(0).transpose();
}

DemoStatistics some_demo_statistics(const worlds::TabularMdp& mdp, int R, std::uint64_t seed) {
  DemoStatistics d;
  d.start = mdp.start;
  d.visitation = random_vector(R, seed).cwiseAbs();
  d.count = 1;
  return d;
}

double relative_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / std::max(1e-12, std::max(a.norm(), b.norm()));
}

TEST(SoftBellman, TwoStateMdpSolvedByHand) {
  // Action 0 stays, action 1 switches; T = 2, γ = 1, r = (0, 1), start in state 0.
  worlds::TabularMdp mdp;
  mdp.n_states = 2;
  mdp.n_actions = 2;
  mdp.horizon = 2;
  mdp.discount = 1.0;
  worlds::SparseRowsBuilder b(4, 2);
  b.add(0, 1.0), b.end_row();  // (s0, stay)
  b.add(1, 1.0), b.end_row();  // (s1, stay)
  b.add(1, 1.0), b.end_row();  // (s0, switch)
  b.add(0, 1.0), b.end_row();  // (s1, switch)
  mdp.transitions = b.finish();
  mdp.start = Eigen::Vector2d(1.0, 0.0);
  worlds::validate_mdp(mdp, "test");

  SoftBellmanSolver solver(mdp);
  solver.solve(Eigen::RowVector2d(0.0, 1.0), mdp.start.transpose());
  const double e = std::exp(1.0);
  // V_1(s) = r(s) + log 2;  V_0(0) = log(e^{V_1(0)} + e^{V_1(1)}) = log 2 + log(1 + e).
  EXPECT_NEAR(solver.value(0, 1, 0), std::log(2.0), 1e-14);
  EXPECT_NEAR(solver.value(0, 1, 1), 1.0 + std::log(2.0), 1e-14);
  EXPECT_NEAR(solver.value(0, 0, 0), std::log(2.0) + std::log(1.0 + e), 1e-14);
  EXPECT_NEAR(solver.start_value()[0], std::log(2.0) + std::log(1.0 + e), 1e-14);
  EXPECT_NEAR(std::exp(solver.log_policy(0, 0, 0, 1)), e / (1.0 + e), 1e-14);
  EXPECT_NEAR(std::exp(solver.log_policy(0, 1, 0, 1)), 0.5, 1e-14);
  // μ = D_0 + D_1 = (1, 0) + (1/(1+e), e/(1+e)).
  EXPECT_NEAR(solver.visitation()(0, 0), 1.0 + 1.0 / (1.0 + e), 1e-14);
  EXPECT_NEAR(solver.visitation()(0, 1), e / (1.0 + e), 1e-14);
}

class SoftBellmanDerivatives : public ::testing::TestWithParam<double> {};

TEST_P(SoftBellmanDerivatives, VisitationSumsToDiscountedHorizon) {
  const double gamma = GetParam();
  const auto mdp = random_mdp(12, 3, 3, 9, gamma, 1);
  const Eigen::VectorXd mu = visitation(mdp, random_vector(12, 2));
  double expected = 0.0;
  for (int t = 0; t < mdp.horizon; ++t) expected += std::pow(gamma, t);
  EXPECT_NEAR(mu.sum(), expected, 1e-12);
  EXPECT_TRUE((mu.array() >= 0).all());
}

TEST_P(SoftBellmanDerivatives, GradientMatchesCentralDifferences) {
  const auto mdp = random_mdp(10, 3, 3, 8, GetParam(), 3);
  MaxEntObjective objective(mdp, {some_demo_statistics(mdp, 10, 4)});
  const Eigen::VectorXd r = random_vector(10, 5);
  Eigen::VectorXd gradient;
  objective.evaluate(r, &gradient);
  Eigen::VectorXd numeric(10);
  const double h = 1e-5;
  for (int i = 0; i < 10; ++i) {
    Eigen::VectorXd up = r, down = r;
    up[i] += h, down[i] -= h;
    numeric[i] = (objective.evaluate(up, nullptr) - objective.evaluate(down, nullptr)) / (2 * h);
  }
  EXPECT_LT(relative_error(gradient, numeric), 1e-8) << gradient.transpose() << "\n" << numeric.transpose();
}

TEST_P(SoftBellmanDerivatives, HvpMatchesCentralDifferencesOfVisitation) {
  const auto mdp = random_mdp(10, 3, 3, 8, GetParam(), 6);
  const Eigen::VectorXd r = random_vector(10, 7), v = random_vector(10, 8);
  MaxEntObjective objective(mdp, {some_demo_statistics(mdp, 10, 9)});
  objective.evaluate(r, nullptr);
  const Eigen::VectorXd hv = objective.hvp(v);
  const double h = 1e-5;
  // μ from the demonstrations' start distribution, which is what the objective uses.
  auto mu = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd g;
    objective.evaluate(x, &g);
    return Eigen::VectorXd(g + objective.demos()[0].visitation);
  };
  const Eigen::VectorXd numeric = (mu(r + h * v) - mu(r - h * v)) / (2 * h);
  EXPECT_LT(relative_error(hv, numeric), 1e-8) << hv.transpose() << "\n" << numeric.transpose();
}

TEST_P(SoftBellmanDerivatives, HessianIsSymmetricPositiveSemiDefinite) {
  const int S = 9;
  const auto mdp = random_mdp(S, 4, 2, 7, GetParam(), 10);
  MaxEntObjective objective(mdp, {some_demo_statistics(mdp, S, 11)});
  objective.evaluate(random_vector(S, 12, 2.0), nullptr);
  Eigen::MatrixXd H(S, S);
  for (int i = 0; i < S; ++i) H.col(i) = objective.hvp(Eigen::VectorXd::Unit(S, i));
  EXPECT_LE((H - H.transpose()).norm(), 1e-12 * H.norm());  // <=: at γ = 0, H = 0
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (H + H.transpose()));
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12);
  // Adding a constant to every state's reward changes nothing: H·1 = 0.
  EXPECT_LT((H * Eigen::VectorXd::Ones(S)).norm(), 1e-12);
}

// The MaxEnt gradient and the HVP for `kind` rewards on `mdp` against central differences of the loss
// and of the gradient; `policy_cache_bytes` 0 recomputes the policy (on a deterministic MDP with state
// rewards: the policy-free passes from the successor weights).
void expect_derivatives_match_central_differences(const worlds::TabularMdp& mdp, RewardKind kind, std::uint64_t seed,
                                                  std::size_t policy_cache_bytes = SolverOptions{}.policy_cache_bytes) {
  const int R = kind == RewardKind::State ? mdp.n_states : mdp.n_states * mdp.n_actions;
  SolverOptions options;
  options.reward = kind;
  options.policy_cache_bytes = policy_cache_bytes;
  MaxEntObjective objective(mdp, {some_demo_statistics(mdp, R, seed)}, options);
  const Eigen::VectorXd r = random_vector(R, seed + 1), v = random_vector(R, seed + 2);
  Eigen::VectorXd gradient;
  objective.evaluate(r, &gradient);
  const Eigen::VectorXd hv = objective.hvp(v);
  const double h = 1e-5;
  Eigen::VectorXd numeric(R);
  for (int i = 0; i < R; ++i) {
    Eigen::VectorXd up = r, down = r;
    up[i] += h, down[i] -= h;
    numeric[i] = (objective.evaluate(up, nullptr) - objective.evaluate(down, nullptr)) / (2 * h);
  }
  EXPECT_LT(relative_error(gradient, numeric), 1e-8);
  Eigen::VectorXd g_up, g_down;
  objective.evaluate(r + h * v, &g_up);
  objective.evaluate(r - h * v, &g_down);
  EXPECT_LT(relative_error(hv, (g_up - g_down) / (2 * h)), 1e-8);
}

TEST_P(SoftBellmanDerivatives, StateActionGradientAndHvpMatchCentralDifferences) {
  expect_derivatives_match_central_differences(random_mdp(7, 3, 3, 6, GetParam(), 13), RewardKind::StateAction, 14);
}

TEST_P(SoftBellmanDerivatives, DeterministicKernelGradientAndHvpMatchCentralDifferences) {
  // One successor per (s, a): the solver takes the fused deterministic kernel, whose derivatives are
  // checked here on their own.
  const auto mdp = random_mdp(11, 4, 1, 8, GetParam(), 17);
  ASSERT_TRUE(detail::DeterministicSweeps::build(mdp.transitions, 11, 4).has_value());
  for (RewardKind kind : {RewardKind::State, RewardKind::StateAction})
    expect_derivatives_match_central_differences(mdp, kind, 18);
  // The policy-free forward and tangent passes (the policy read from the weights, not stored).
  SolverOptions no_cache;
  no_cache.policy_cache_bytes = 0;
  ASSERT_TRUE(SoftBellmanSolver(mdp, no_cache).paths().policy_from_weights);
  expect_derivatives_match_central_differences(mdp, RewardKind::State, 18, 0);
}

// 0: a myopic expert (only the first step counts), which imitation's tests cover too.
INSTANTIATE_TEST_SUITE_P(Discounts, SoftBellmanDerivatives, ::testing::Values(0.0, 0.9, 1.0));

TEST(SoftBellman, BatchedEqualsUnbatched) {
  const auto mdp = random_mdp(15, 4, 3, 10, 0.95, 17);
  const int B = 3;
  BatchMatrix rewards(B, 15), starts(B, 15), tangents(B, 15);
  for (int b = 0; b < B; ++b) {
    rewards.row(b) = random_vector(15, 20 + b).transpose();
    tangents.row(b) = random_vector(15, 30 + b).transpose();
    Eigen::VectorXd p = random_vector(15, 40 + b).cwiseAbs();
    starts.row(b) = (p / p.sum()).transpose();
  }
  SolverOptions options;
  options.batch = B;
  SoftBellmanSolver batched(mdp, options);
  batched.solve(rewards, starts);
  BatchMatrix hv;
  batched.hvp(tangents, &hv);
  for (int b = 0; b < B; ++b) {
    SoftBellmanSolver single(mdp);
    single.solve(rewards.row(b), starts.row(b));
    BatchMatrix hv1;
    single.hvp(tangents.row(b), &hv1);
    EXPECT_NEAR(batched.start_value()[b], single.start_value()[0], 1e-12);
    EXPECT_LT(relative_error(batched.visitation().row(b).transpose(), single.visitation().row(0).transpose()), 1e-13);
    EXPECT_LT(relative_error(hv.row(b).transpose(), hv1.row(0).transpose()), 1e-13);
    EXPECT_NEAR(batched.log_policy(b, 3, 4, 2), single.log_policy(0, 3, 4, 2), 1e-12);
  }
}

TEST(SoftBellman, ThreadCountDoesNotChangeResults) {
  const auto mdp = worlds::reference_gridworld(24, 20);
  const Eigen::VectorXd v = random_vector(mdp.n_states, 1);
  SolverOptions one, two;
  two.threads = 2;
  SoftBellmanSolver a(mdp, one), b(mdp, two);
  a.solve(mdp.reward.transpose(), mdp.start.transpose());
  b.solve(mdp.reward.transpose(), mdp.start.transpose());
  EXPECT_EQ(a.start_value()[0], b.start_value()[0]);
  EXPECT_TRUE(a.visitation() == b.visitation());
  BatchMatrix ha, hb;
  a.hvp(v.transpose(), &ha);
  b.hvp(v.transpose(), &hb);
  EXPECT_TRUE(ha == hb);
}

TEST(SoftBellman, RecomputedPolicyEqualsStoredPolicy) {
  const auto mdp = random_mdp(20, 5, 4, 12, 0.97, 18);
  const Eigen::VectorXd r = random_vector(20, 19), v = random_vector(20, 20);
  SolverOptions stored, recomputed;
  recomputed.policy_cache_bytes = 0;
  SoftBellmanSolver a(mdp, stored), b(mdp, recomputed);
  a.solve(r.transpose(), mdp.start.transpose());
  b.solve(r.transpose(), mdp.start.transpose());
  EXPECT_LT(relative_error(a.visitation().row(0).transpose(), b.visitation().row(0).transpose()), 1e-14);
  BatchMatrix ha, hb;
  a.hvp(v.transpose(), &ha);
  b.hvp(v.transpose(), &hb);
  EXPECT_LT(relative_error(ha.row(0).transpose(), hb.row(0).transpose()), 1e-13);
}

// A faster layout of the sweeps against the FD-verified general rows (the same
// derivation over another format): values, visitation and HVP agree to
// rounding for state and state-action rewards, with the policy stored or
// recomputed, at each batch width; and the fast layout gives bit-identical
// results for 1 and 2 threads. `to_reference` turns the fast options into the
// reference's; the fast solver must run `fast_backup` and the reference another
// (SoftBellmanSolver::paths). Rewards are normal with standard deviation
// `reward_scale`, and HVPs agree to `hvp_tolerance` (relative).
template <class ToReference>
void expect_agrees_with_rows(const worlds::TabularMdp& mdp, std::initializer_list<int> batches,
                             SolverPaths::Backup fast_backup, ToReference to_reference, double reward_scale = 2.0,
                             double hvp_tolerance = 1e-12) {
  const int S = mdp.n_states, A = mdp.n_actions;
  for (int B : batches)
    for (RewardKind kind : {RewardKind::State, RewardKind::StateAction})
      for (std::size_t cache : {std::size_t{256} << 20, std::size_t{0}}) {
        BatchMatrix one_thread_visitation, one_thread_hvp;  // the fast results must not depend on the threads
        for (int threads : {1, 2}) {
          const int R = kind == RewardKind::State ? S : S * A;
          SolverOptions fast;
          fast.reward = kind, fast.batch = B, fast.threads = threads, fast.policy_cache_bytes = cache;
          SolverOptions rows = fast;
          to_reference(rows);
          // The reference stores its policy: recomputed from the values, it is itself ~1e-13 off.
          rows.policy_cache_bytes = SolverOptions{}.policy_cache_bytes;
          SoftBellmanSolver a(mdp, fast), b(mdp, rows);
          ASSERT_EQ(a.paths().backup, fast_backup) << "the fast options must run the code under test";
          ASSERT_NE(b.paths().backup, fast_backup) << "the reference must run another";
          BatchMatrix r(B, R), v(B, R), start(B, S);
          for (int i = 0; i < B; ++i) {
            r.row(i) = random_vector(R, 40 + i, reward_scale).transpose();
            v.row(i) = random_vector(R, 50 + i).transpose();
            start.row(i) = mdp.start.transpose();
          }
          a.solve(r, start);
          b.solve(r, start);
          SCOPED_TRACE(std::string(kind == RewardKind::State ? "state" : "state-action") + " rewards of scale " +
                       std::to_string(reward_scale) + ", batch " + std::to_string(B) + ", " + std::to_string(threads) +
                       " threads, cache " + std::to_string(cache));
          for (int i = 0; i < B; ++i) {
            EXPECT_LT(relative_error(a.visitation().row(i).transpose(), b.visitation().row(i).transpose()), 1e-13);
            EXPECT_NEAR(a.start_value()[i], b.start_value()[i], 1e-13 * std::abs(b.start_value()[i]));
            for (int t : {0, mdp.horizon / 2})
              for (int s = 0; s < S; s += 7)
                EXPECT_NEAR(a.value(i, t, s), b.value(i, t, s), 1e-12 * std::max(1.0, std::abs(b.value(i, t, s))));
          }
          BatchMatrix ha, hb;
          a.hvp(v, &ha);
          b.hvp(v, &hb);
          for (int i = 0; i < B; ++i)
            EXPECT_LT(relative_error(ha.row(i).transpose(), hb.row(i).transpose()), hvp_tolerance);
          if (threads == 1) {
            one_thread_visitation = a.visitation(), one_thread_hvp = ha;
          } else {
            EXPECT_EQ(a.visitation(), one_thread_visitation);
            EXPECT_EQ(ha, one_thread_hvp);
          }
        }
      }
}

TEST(SoftBellman, ActionBlocksAgreeWithRowsForStateAndStateActionRewards) {
  // 400 states: more than one tile of 170 (B = 3), so that 2 threads split the sweeps.
  const int S = 400;
  const auto mdp = testing::random_slip_mdp(S, 5, 4, 9, 0.93, 31);
  ASSERT_TRUE(detail::ActionBlockMatrix::build(mdp.transitions, S, 5).has_value());
  ASSERT_FALSE(detail::ActionBlockMatrix::build(random_mdp(29, 5, 4, 9, 0.93, 31).transitions, 29, 5).has_value())
      << "actions with different successors must keep the row layout";
  expect_agrees_with_rows(mdp, {3}, SolverPaths::Backup::ActionBlocks,
                          [](SolverOptions& o) { o.action_blocks = false; });
}

TEST(SoftBellman, DeterministicKernelAgreesWithRowsAtEveryBatchLayout) {
  // One successor per (s, a) with probability 1: the fused kernel, its successor weights for state
  // rewards, and (cache 0) the policy recomputed from them. 603 states: 2 tiles at B = 1 (the last with
  // a partial group of 8 states), 4 at B = 3 (groups straddling states), 10 at B = 8 (the batch as the
  // SIMD lane); horizon 11.
  const int S = 603, A = 9;
  const auto mdp = random_mdp(S, A, 1, 11, 0.95, 61);
  ASSERT_TRUE(detail::DeterministicSweeps::build(mdp.transitions, S, A).has_value());
  ASSERT_FALSE(detail::DeterministicSweeps::build(testing::random_slip_mdp(40, A, 2, 5, 0.9, 3).transitions, 40, A))
      << "a slip MDP must keep the general path";
  const auto general = [](SolverOptions& o) { o.deterministic_kernel = false; };
  const auto kernel = SolverPaths::Backup::Deterministic;
  expect_agrees_with_rows(mdp, {1, 3, 8}, kernel, general);
  // Rewards of scale 100 spread the values beyond what the kernel's successor weights take
  // (DeterministicSweeps::kMaxWeightSpread) at all but the last steps: the per-state backup takes those
  // steps, and the policy comes from weights at some steps and from the cache or the values at others.
  // With values of ~1e3, π recomputed as exp(Q − V) (cache 0, at the steps without weights) is ~1e-13
  // off, as the general path's own recomputation is, and the HVP ~1e-12.
  expect_agrees_with_rows(mdp, {1, 3, 8}, kernel, general, 100.0, 1e-11);
  // Which steps took the weights: every one at scale 2, some but not all at scale 100.
  for (const auto& [scale, all] : {std::pair{2.0, true}, {100.0, false}}) {
    SolverOptions o;
    o.batch = 3;
    SoftBellmanSolver solver(mdp, o);
    BatchMatrix r(3, S), start(3, S);
    for (int i = 0; i < 3; ++i)
      r.row(i) = random_vector(S, 40 + i, scale).transpose(), start.row(i) = mdp.start.transpose();
    solver.solve(r, start);
    const SolverPaths paths = solver.paths();
    EXPECT_FALSE(paths.policy_from_weights) << "a 1.4 MB policy is cached";
    if (all) {
      EXPECT_EQ(paths.weighted_steps, mdp.horizon);
    } else {
      EXPECT_GT(paths.weighted_steps, 0);
      EXPECT_LT(paths.weighted_steps, mdp.horizon);
    }
  }
}

TEST(SoftBellman, DeterministicKernelMixesWeightsWithALazilyAllocatedPolicyCache) {
  // Meta-training's regime on 32 x 32 grids at batch 8: a policy over 8 MiB is recomputed from the
  // successor weights, and the cache is allocated only at the first step whose values spread too far for
  // them, which then reads its policy from the cache while the other steps read theirs from the weights.
  // 1,400 states x 9 actions x batch 8 x horizon 11 (as the layout test's): 8.9 MB of policy.
  const int S = 1400;
  const auto mdp = random_mdp(S, 9, 1, 11, 0.95, 62);
  SolverOptions o;
  o.batch = 8;
  SoftBellmanSolver solver(mdp, o);
  BatchMatrix r(8, S), start(8, S);
  for (int i = 0; i < 8; ++i)
    r.row(i) = random_vector(S, 40 + i, 0.5).transpose(), start.row(i) = mdp.start.transpose();
  solver.solve(r, start);
  EXPECT_TRUE(solver.paths().policy_from_weights);
  EXPECT_FALSE(solver.paths().policy_cached) << "no step needed it";
  for (int i = 0; i < 8; ++i) r.row(i) = random_vector(S, 40 + i, 100.0).transpose();
  solver.solve(r, start);
  const SolverPaths paths = solver.paths();
  EXPECT_TRUE(paths.policy_from_weights);
  EXPECT_TRUE(paths.policy_cached);
  EXPECT_GT(paths.weighted_steps, 0);
  EXPECT_LT(paths.weighted_steps, mdp.horizon);
  // The tolerances of the layout test at this scale (its comment says why).
  const auto general = [](SolverOptions& ref) { ref.deterministic_kernel = false; };
  expect_agrees_with_rows(mdp, {8}, SolverPaths::Backup::Deterministic, general, 100.0, 1e-11);
}

TEST(SoftBellman, DeterministicKernelOnAGridTaskAgreesWithRows) {
  // The MDPs meta-training solves: a 9-move grid world, moves off the grid staying put.
  auto mdp = worlds::reference_gridworld(16, 20);
  worlds::SparseRowsBuilder b(mdp.n_states * mdp.n_actions, mdp.n_states);
  for (int row = 0; row < mdp.n_states * mdp.n_actions; ++row) {
    // The most likely successor of each row, with probability 1: the same grid without slip.
    std::int64_t best = mdp.transitions.row_ptr[row];
    for (std::int64_t k = best; k < mdp.transitions.row_ptr[row + 1]; ++k)
      if (mdp.transitions.value[k] > mdp.transitions.value[best]) best = k;
    b.add(mdp.transitions.col[best], 1.0), b.end_row();
  }
  mdp.transitions = b.finish();
  worlds::validate_mdp(mdp, "test");
  ASSERT_TRUE(detail::DeterministicSweeps::build(mdp.transitions, mdp.n_states, mdp.n_actions).has_value());
  expect_agrees_with_rows(mdp, {1, 8}, SolverPaths::Backup::Deterministic,
                          [](SolverOptions& o) { o.deterministic_kernel = false; });
}

TEST(SoftBellman, AgreesWithTheDenseAndTheLimitImplementations) {
  const auto mdp = random_mdp(25, 4, 5, 15, 0.9, 21);
  const Eigen::VectorXd r = random_vector(25, 22, 3.0);
  const bench::DenseSoftBellman dense(mdp);
  Eigen::VectorXd v0;
  const Eigen::VectorXd mu_dense = dense.visitation(r, mdp.start, &v0);
  SoftBellmanSolver solver(mdp);
  solver.solve(r.transpose(), mdp.start.transpose());
  EXPECT_LT(relative_error(solver.visitation().row(0).transpose(), mu_dense), 1e-12);
  for (int s = 0; s < 25; ++s) EXPECT_NEAR(solver.value(0, 0, s), v0[s], 1e-11 * std::abs(v0[s]) + 1e-12);
  // The bench's ceiling (-Ofast: vectorised exp/log within a few ulp) computes the same quantities.
  bench::LimitSoftBellman limit(mdp);
  Eigen::VectorXd mu_limit(25);
  const double start_value = limit.visitation(r.data(), mdp.start.data(), mu_limit.data());
  EXPECT_LT(relative_error(mu_limit, mu_dense), 1e-12);
  EXPECT_NEAR(start_value, mdp.start.dot(v0), 1e-11 * std::abs(mdp.start.dot(v0)));
}

TEST(SoftBellman, ExtremeRewardsStayFinite) {
  // ±1e3 on a 32 x 32 grid with discount 1 and horizon 64: exponentiating
  // rewards would overflow (e^1000); log space must not.
  auto mdp = worlds::reference_gridworld(32, 64);
  Eigen::VectorXd r(mdp.n_states);
  for (int s = 0; s < mdp.n_states; ++s) r[s] = (s % 3 == 0) ? 1e3 : -1e3;
  SoftBellmanSolver solver(mdp);
  solver.solve(r.transpose(), mdp.start.transpose());
  EXPECT_TRUE(std::isfinite(solver.start_value()[0]));
  EXPECT_TRUE(solver.visitation().allFinite());
  EXPECT_NEAR(solver.visitation().sum(), 64.0, 1e-9);
  EXPECT_TRUE(std::isfinite(solver.log_policy(0, 0, 1, 2)));
  BatchMatrix hv;
  solver.hvp(random_vector(mdp.n_states, 3).transpose(), &hv);
  EXPECT_TRUE(hv.allFinite());
}

TEST(SoftBellman, RejectsNonFiniteRewards) {
  const auto mdp = random_mdp(5, 2, 2, 3, 1.0, 23);
  SoftBellmanSolver solver(mdp);
  Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(5);
  r[2] = std::nan("");
  EXPECT_THROW(solver.solve(r, mdp.start.transpose()), Error);
  r[2] = INFINITY;
  EXPECT_THROW(solver.solve(r, mdp.start.transpose()), Error);
}

TEST(SoftBellman, LossEqualsActionNllUnderDeterministicDynamics) {
  // Deterministic random MDP (branching 1); demos of full length with every action.
  const auto mdp = random_mdp(8, 3, 1, 6, 0.9, 24);
  worlds::Demonstrations demos;
  demos.n_states = 8;
  demos.n_actions = 3;
  Rng rng(25);
  for (int k = 0; k < 4; ++k) {
    worlds::Trajectory t;
    int s = static_cast<int>(rng.below(8));
    for (int i = 0; i < mdp.horizon; ++i) {
      const int a = static_cast<int>(rng.below(3));
      t.states.push_back(s);
      t.actions.push_back(a);
      s = mdp.transitions.col[mdp.transitions.row_ptr[mdp.row(s, a)]];
    }
    demos.trajectories.push_back(t);
  }
  MaxEntObjective objective(mdp, {demo_statistics(mdp, demos)});
  const double loss = objective.evaluate(random_vector(8, 26), nullptr);
  EXPECT_NEAR(loss, action_nll(objective.solver(), demos), 1e-11);
}

}  // namespace
}  // namespace intent::irl

namespace intent::irl {
namespace {

TEST(SweepMatrix, ValueTableGivesTheSameSumsAsPlainValues) {
  // Large enough for the one-byte value table (a 256 x 256 grid's transitions).
  const auto mdp = worlds::reference_gridworld(256, 2);
  const detail::SweepMatrix P(mdp.transitions);
  ASSERT_TRUE(P.uses_value_table());
  const Eigen::VectorXd x = testing::random_vector(mdp.n_states, 1);
  const int begin = 1000, end = 1200;
  std::vector<double> y(end - begin);
  P.gather(x.data(), 1, 0.5, nullptr, 1, begin, end, y.data());
  const auto& m = mdp.transitions;
  for (int i = begin; i < end; ++i) {
    double acc = 0.0, magnitude = 0.0;
    for (std::int64_t k = m.row_ptr[i]; k < m.row_ptr[i + 1]; ++k)
      acc += m.value[k] * x[m.col[k]], magnitude += std::abs(m.value[k] * x[m.col[k]]);
    // The same terms; the kernel may add them in another order (or fuse a
    // multiply-add), so agreement is to rounding of the terms' magnitude.
    EXPECT_NEAR(y[i - begin], 0.5 * acc, 1e-14 * magnitude);
  }
  EXPECT_FALSE(detail::SweepMatrix(worlds::reference_gridworld(8, 2).transitions).uses_value_table());
}

TEST(ActionBlockMatrix, GivesTheRowSumsOfEveryActionForAnyWidthTabledOrNot) {
  // A 256 x 256 grid's blocks are tabled, an 8 x 8 grid's are not; the range
  // starts and ends inside slices; state and state-action bases.
  for (int n : {256, 8}) {
    const auto mdp = worlds::reference_gridworld(n, 2);
    const int S = mdp.n_states, A = mdp.n_actions;
    const auto blocks = detail::ActionBlockMatrix::build(mdp.transitions, S, A);
    ASSERT_TRUE(blocks.has_value());
    const int begin = n == 256 ? 1003 : 3, end = n == 256 ? 1200 : 61;
    for (int width : {1, 3})
      for (int base_rows : {S, A * S}) {
        const Eigen::VectorXd x = testing::random_vector(S * width, 1), base = testing::random_vector(A * S * width, 2);
        const std::size_t len = static_cast<std::size_t>(end - begin) * width;
        std::vector<double> y(A * len);
        blocks->gather(x.data(), width, 0.5, base.data(), base_rows, begin, end, y.data());
        const auto& m = mdp.transitions;
        for (int a = 0; a < A; ++a)
          for (int s = begin; s < end; ++s)
            for (int j = 0; j < width; ++j) {
              const int row = a * S + s;
              double acc = 0.0, magnitude = 0.0;
              for (std::int64_t k = m.row_ptr[row]; k < m.row_ptr[row + 1]; ++k) {
                const double term = m.value[k] * x[m.col[k] * width + j];
                acc += term, magnitude += std::abs(term);
              }
              const double b = base[(base_rows == S ? s : row) * width + j];
              EXPECT_NEAR(y[a * len + (s - begin) * width + j], b + 0.5 * acc, 1e-14 * (magnitude + std::abs(b)))
                  << "N " << n << " width " << width << " action " << a << " state " << s;
            }
      }
  }
}

}  // namespace
}  // namespace intent::irl
