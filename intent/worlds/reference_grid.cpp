#include "intent/worlds/reference_grid.hpp"

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"

namespace intent::worlds {

SparseRows five_action_grid_transitions(int n, double intended) {
  constexpr int kActions = 5;
  static const int moves[kActions][2] = {{0, 0}, {-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  const int S = n * n;
  SparseRowsBuilder builder(S * kActions, S, static_cast<std::int64_t>(S) * kActions * kActions);
  for (int a = 0; a < kActions; ++a) {
    for (int s = 0; s < S; ++s) {
      for (int b = 0; b < kActions; ++b) {
        const int r = s / n + moves[b][0], c = s % n + moves[b][1];
        const int next = (r < 0 || r >= n || c < 0 || c >= n) ? s : r * n + c;
        builder.add(next, b == a ? intended : (1.0 - intended) / (kActions - 1));
      }
      builder.end_row();
    }
  }
  return builder.finish();
}

TabularMdp reference_gridworld(int n, int horizon, std::uint64_t seed) {
  if (n < 2 || n > 8192) throw Error("", "size", "expected grid sizes in [2, 8192], got " + std::to_string(n));
  if (horizon < 1) throw Error("", "horizon", "expected an integer >= 1");
  const int S = n * n;
  TabularMdp mdp;
  mdp.n_states = S;
  mdp.n_actions = 5;
  mdp.horizon = horizon;
  mdp.discount = 1.0;
  mdp.grid_rows = n;
  mdp.grid_cols = n;
  mdp.action_names = {"stay", "up", "down", "left", "right"};
  mdp.transitions = five_action_grid_transitions(n, 0.9);
  mdp.start = Eigen::VectorXd::Zero(S);
  for (int r = 0; r < n; ++r) mdp.start[r * n] = 1.0 / n;
  Rng rng(seed);
  mdp.reward.resize(S);
  for (int s = 0; s < S; ++s) mdp.reward[s] = rng.normal();
  return mdp;
}

}  // namespace intent::worlds
