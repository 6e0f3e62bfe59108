// The experts that demonstrations come from: the soft expert of rationality β samples its actions from
// exp(β Q) normalised (a χ² test against the closed form of a two-step MDP), and a large β behaves as
// the optimal expert.

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/irl/experts.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::irl {
namespace {

// Three states, three actions: action a leads to state a from anywhere. Horizon 2 from state 0: at
// temperature 1/β, V_1(s) = β r(s) + log 3 and Q_0(0, a) = β r(0) + γ V_1(a), so π_0(a | 0) ∝ exp(γ β r(a)).
worlds::TabularMdp three_doors(double discount) {
  worlds::TabularMdp mdp;
  mdp.n_states = 3;
  mdp.n_actions = 3;
  mdp.horizon = 2;
  mdp.discount = discount;
  worlds::SparseRowsBuilder rows(9, 3);
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 3; ++s) rows.add(a, 1.0), rows.end_row();  // row a·S + s
  mdp.transitions = rows.finish();
  mdp.start = Eigen::Vector3d(1, 0, 0);
  mdp.reward = Eigen::Vector3d(0.0, 0.5, 1.0);
  worlds::validate_mdp(mdp, "three doors");
  return mdp;
}

// Pearson's χ² of the first actions' counts against probabilities p.
double chi_squared(const worlds::Demonstrations& demos, const Eigen::Vector3d& p) {
  Eigen::Vector3d counts = Eigen::Vector3d::Zero();
  for (const worlds::Trajectory& t : demos.trajectories) counts[t.actions.front()] += 1;
  const double n = static_cast<double>(demos.trajectories.size());
  double chi2 = 0.0;
  for (int a = 0; a < 3; ++a) chi2 += std::pow(counts[a] - n * p[a], 2) / (n * p[a]);
  return chi2;
}

TEST(SoftExpert, ItsFirstActionsFollowExpOfRationalityTimesQ) {
  const double gamma = 0.9;
  const worlds::TabularMdp mdp = three_doors(gamma);
  // χ² with 2 degrees of freedom: 13.8 is its 0.999 quantile. Each β is tested against its own closed form
  // and against the other's, which it must fail (the test can tell the rationalities apart).
  const auto closed_form = [&](double beta) {
    Eigen::Vector3d p = (gamma * beta * mdp.reward).array().exp();
    return Eigen::Vector3d(p / p.sum());
  };
  for (double beta : {1.0, 3.0}) {
    Rng rng(7);
    const worlds::Demonstrations demos = sample_demonstrations(mdp, mdp.reward, ExpertKind::Soft, 20000, {}, rng, beta);
    EXPECT_LT(chi_squared(demos, closed_form(beta)), 13.8) << "beta " << beta;
    EXPECT_GT(chi_squared(demos, closed_form(beta == 1.0 ? 3.0 : 1.0)), 100.0) << "beta " << beta;
  }
}

TEST(SoftExpert, AVeryRationalOneActsAsTheOptimalExpert) {
  const worlds::TabularMdp mdp = three_doors(0.9);
  Rng soft_rng(3), optimal_rng(3);
  const worlds::Demonstrations soft = sample_demonstrations(mdp, mdp.reward, ExpertKind::Soft, 200, {}, soft_rng, 1e3);
  const worlds::Demonstrations optimal =
      sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, 200, {}, optimal_rng);
  for (std::size_t k = 0; k < soft.trajectories.size(); ++k)
    EXPECT_EQ(soft.trajectories[k].actions.front(), optimal.trajectories[k].actions.front()) << k;
  EXPECT_EQ(optimal.trajectories.front().actions.front(), 2) << "the door of the highest reward";
}

TEST(ExpertKind, EveryValueRoundTripsThroughItsName) {
  for (ExpertKind kind : {ExpertKind::Optimal, ExpertKind::Soft}) EXPECT_EQ(parse_expert_kind(to_string(kind)), kind);
  EXPECT_THROW(parse_expert_kind("greedy"), Error);
}

TEST(Demonstrator, ItsNameRoundTripsAndABadOneIsRefusedNamingTheField) {
  for (const char* name : {"optimal", "soft:1", "soft:0.3", "soft:3"})
    EXPECT_EQ(to_string(parse_demonstrator(name)), name);
  EXPECT_EQ(parse_demonstrator("soft").rationality, 1.0);
  EXPECT_EQ(parse_demonstrator("soft:2.5").kind, ExpertKind::Soft);
  for (const char* bad : {"soft:", "soft:0", "soft:-1", "soft:x", "soft:inf", "optimal:2", "greedy"}) {
    try {
      parse_demonstrator(bad, "demonstrators");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "demonstrators") << bad;
    }
  }
}

TEST(SoftExpert, RefusesARationalityThatIsNotPositiveAndFinite) {
  const worlds::TabularMdp mdp = three_doors(0.9);
  for (double beta : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    Rng rng(1);
    try {
      sample_demonstrations(mdp, mdp.reward, ExpertKind::Soft, 1, {}, rng, beta);
      ADD_FAILURE() << "sampled at rationality " << beta;
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "rationality");
    }
  }
}

}  // namespace
}  // namespace intent::irl
