#pragma once
// The IRL part of one second-order meta-iteration, as `intent bench meta` and
// bench/solver_bench.cpp time it: for a batch of tasks on a grid-family MDP
// (deterministic moves: the solver's fused kernel), a batched support solve, a
// batched query solve and a batched HVP. Rewards and tangents ~ N(0, 1), seed 3;
// μ_D = 0 (a solve costs the same for any demonstrations).

#include <vector>

#include "intent/common/rng.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/worlds/grid_world.hpp"

namespace intent::bench {

class IrlPart {
 public:
  /// A `grid` × `grid` world of horizon `horizon`, `batch` tasks, solvers with `options`.
  IrlPart(int grid, int horizon, int batch, const irl::SolverOptions& options)
      : mdp_(make_mdp(grid, horizon)),
        demos_(batch, empty_demos(mdp_)),
        support_(mdp_, demos_, options),
        query_(mdp_, demos_, options),
        rewards_(batch, mdp_.n_states),
        tangents_(batch, mdp_.n_states) {
    Rng rng(3);
    for (Eigen::Index i = 0; i < rewards_.size(); ++i)
      rewards_.data()[i] = rng.normal(), tangents_.data()[i] = rng.normal();
  }

  /// Two batched solves and one batched HVP.
  void run() {
    support_.evaluate(rewards_, &loss_, &gradient_);
    query_.evaluate(rewards_, &loss_, &gradient_);
    support_.hvp(tangents_, &hvp_);
  }

 private:
  static worlds::TabularMdp make_mdp(int grid, int horizon) {
    worlds::GridWorldConfig config;
    config.size = grid;
    config.horizon = horizon;
    return worlds::grid_mdp(worlds::generate_grid_world(config));
  }
  static irl::DemoStatistics empty_demos(const worlds::TabularMdp& mdp) {
    irl::DemoStatistics d;
    d.start = mdp.start;
    d.visitation = Eigen::VectorXd::Zero(mdp.n_states);
    return d;
  }

  worlds::TabularMdp mdp_;
  std::vector<irl::DemoStatistics> demos_;
  irl::MaxEntObjective support_, query_;
  irl::BatchMatrix rewards_, tangents_, gradient_, hvp_;
  Eigen::VectorXd loss_;
};

}  // namespace intent::bench
