// Every options struct of irl/ validates itself (validate() names the first bad field), per class of
// field: a range, finiteness, an enum; and the library's entry calls it before it builds anything.

#include <limits>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/irl/lbfgs.hpp"
#include "intent/irl/maxent_irl.hpp"
#include "intent/irl/soft_bellman.hpp"
#include "intent/worlds/reference_grid.hpp"
#include "tests/support/option_fields.hpp"

namespace intent::irl {
namespace {

using testing::expect_field_refused;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(SolverOptions, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      SolverOptions{}, [](SolverOptions& o) { o.batch = 0; }, "batch");
  expect_field_refused(
      SolverOptions{}, [](SolverOptions& o) { o.threads = kMaxThreads + 1; }, "threads");
  expect_field_refused(
      SolverOptions{}, [](SolverOptions& o) { o.max_bytes = kNan; }, "max_bytes");
  expect_field_refused(
      SolverOptions{}, [](SolverOptions& o) { o.reward = static_cast<RewardKind>(7); }, "reward");
}

TEST(SolverOptions, TheSolverRefusesThemBeforeBuildingAnything) {
  const worlds::TabularMdp mdp = worlds::reference_gridworld(4, 5);
  SolverOptions o;
  o.batch = kMaxBatch + 1;
  testing::expect_refused_naming([&] { SoftBellmanSolver solver(mdp, o); }, "batch", "built a solver for batch 65537");
}

TEST(IrlOptions, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      IrlOptions{}, [](IrlOptions& o) { o.max_iterations = -1; }, "max_iterations");
  expect_field_refused(
      IrlOptions{}, [](IrlOptions& o) { o.l2 = kNan; }, "l2");
  expect_field_refused(
      IrlOptions{}, [](IrlOptions& o) { o.gradient_tolerance = -1; }, "gradient_tolerance");
  expect_field_refused(
      IrlOptions{}, [](IrlOptions& o) { o.prior_mean = Eigen::VectorXd::Constant(2, kNan); }, "prior_mean");
  expect_field_refused(
      IrlOptions{}, [](IrlOptions& o) { o.prior_precision = -Eigen::VectorXd::Ones(2); }, "prior_precision");
  expect_field_refused(
      IrlOptions{},
      [](IrlOptions& o) {
        o.hidden = {8, 0};
      },
      "hidden");
  expect_field_refused(
      IrlOptions{}, [](IrlOptions& o) { o.patience = 0; }, "patience");
  expect_field_refused(
      IrlOptions{}, [](IrlOptions& o) { o.threads = 0; }, "threads");
  expect_field_refused(
      IrlOptions{}, [](IrlOptions& o) { o.model = static_cast<RewardModelKind>(9); }, "model");
  expect_field_refused(
      IrlOptions{}, [](IrlOptions& o) { o.reward = static_cast<RewardKind>(9); }, "reward");
  expect_field_refused(
      IrlOptions{}, [](IrlOptions& o) { o.model = RewardModelKind::Linear, o.reward = RewardKind::StateAction; },
      "model");
}

TEST(IrlOptions, MaxentIrlRefusesThemAtItsEntry) {
  const worlds::TabularMdp mdp = worlds::reference_gridworld(4, 5);
  worlds::Demonstrations demos;
  demos.trajectories.push_back({{0, 1}, {0, 0}});
  IrlOptions o;
  o.l2 = -1;
  testing::expect_refused_naming([&] { maxent_irl(mdp, demos, o); }, "l2", "fitted with l2 < 0");
}

TEST(LbfgsOptions, ValidateNamesTheFieldOfEachClassOfBadValue) {
  expect_field_refused(
      LbfgsOptions{}, [](LbfgsOptions& o) { o.memory = 0; }, "memory");
  expect_field_refused(
      LbfgsOptions{}, [](LbfgsOptions& o) { o.max_iterations = -1; }, "max_iterations");
  expect_field_refused(
      LbfgsOptions{}, [](LbfgsOptions& o) { o.loss_tolerance = kNan; }, "loss_tolerance");
  expect_field_refused(
      LbfgsOptions{}, [](LbfgsOptions& o) { o.gradient_tolerance = -1e-9; }, "gradient_tolerance");
  expect_field_refused(
      LbfgsOptions{}, [](LbfgsOptions& o) { o.max_line_search_steps = 0; }, "max_line_search_steps");
}

}  // namespace
}  // namespace intent::irl
