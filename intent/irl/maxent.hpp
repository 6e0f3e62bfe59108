#pragma once
// The MaxEnt IRL loss (DESIGN §2) for one or a batch of tasks sharing one MDP:
//
//   L(r) = Σ_s p̂0(s) V_0(s) - μ_D · r,   ∇L = μ - μ_D,   ∇²L · v = d/dε μ(r + ε v)
//
// with μ computed from the demonstrations' own start distribution p̂0.

#include <vector>

#include <Eigen/Core>

#include "intent/irl/soft_bellman.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::irl {

/// What the loss needs from a set of demonstrations.
struct DemoStatistics {
  Eigen::VectorXd start;       ///< [S] p̂0, the empirical distribution of first states
  Eigen::VectorXd visitation;  ///< [R] μ_D = (1/K) Σ_k Σ_t γ^t 1[s_t = s] (or of (s_t, a_t) pairs)
  int count = 0;               ///< K
};

/// Statistics of `demos` under `mdp`'s discount. For state-action rewards only
/// steps with a recorded action count. Throws intent::Error naming `file` if
/// the demonstrations do not fit the MDP (see worlds::check_demos_fit).
DemoStatistics demo_statistics(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos,
                               RewardKind kind = RewardKind::State, const std::string& file = "demonstrations");

class MaxEntObjective {
 public:
  /// One batch item per entry of `demos` (at least one); `options.batch` is
  /// set from it. Keeps a reference to `mdp`, which must outlive the objective.
  MaxEntObjective(const worlds::TabularMdp& mdp, std::vector<DemoStatistics> demos, SolverOptions options = {});

  /// Losses [B] and gradients [B × R] at `rewards` [B × R]; `gradient` may be null.
  /// Throws intent::Error for NaN/inf rewards.
  void evaluate(const BatchMatrix& rewards, Eigen::VectorXd* loss, BatchMatrix* gradient);
  /// Hessian-vector products at the rewards of the last evaluate(): [B × R] → [B × R].
  void hvp(const BatchMatrix& tangents, BatchMatrix* out);

  /// Single-task forms (B = 1): the loss, and ∇L into `gradient` unless null.
  double evaluate(const Eigen::VectorXd& reward, Eigen::VectorXd* gradient);
  Eigen::VectorXd hvp(const Eigen::VectorXd& tangent);

  /// Replaces the demonstrations (one per batch item, of this objective's
  /// reward kind): lets one objective, and its allocations, serve many tasks.
  /// Throws intent::Error (field `demos`) on a count or size mismatch.
  void set_demos(std::vector<DemoStatistics> demos);

  SoftBellmanSolver& solver() { return solver_; }
  const SoftBellmanSolver& solver() const { return solver_; }
  const std::vector<DemoStatistics>& demos() const { return demos_; }

 private:
  SoftBellmanSolver solver_;
  std::vector<DemoStatistics> demos_;
  BatchMatrix start_;
};

/// -(1/K) Σ_k Σ_t γ^t log π_t(a_t | s_t) over the recorded actions of `demos`,
/// under the soft-optimal policy of the solver's last solve() (batch item b).
/// Equals L(r) under deterministic dynamics when every step has an action.
/// Throws intent::Error if the demonstrations do not fit the MDP.
double action_nll(const SoftBellmanSolver& solver, const worlds::Demonstrations& demos, int b = 0);

}  // namespace intent::irl
