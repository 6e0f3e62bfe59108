#pragma once
// Small random MDPs with stochastic transitions, for derivative and agreement tests.

#include "intent/common/rng.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::testing {

/// S states, A actions, each (s, a) with `branching` random successors and
/// random probabilities; random start distribution; horizon T, discount γ;
/// F random features.
inline worlds::TabularMdp random_mdp(int S, int A, int branching, int T, double gamma, std::uint64_t seed, int F = 0) {
  Rng rng(seed);
  worlds::TabularMdp mdp;
  mdp.n_states = S;
  mdp.n_actions = A;
  mdp.horizon = T;
  mdp.discount = gamma;
  worlds::SparseRowsBuilder builder(S * A, S);
  for (int row = 0; row < S * A; ++row) {
    std::vector<double> w(branching);
    double total = 0;
    for (double& x : w) total += (x = 0.1 + rng.uniform());
    for (int k = 0; k < branching; ++k) builder.add(static_cast<int>(rng.below(S)), w[k] / total);
    builder.end_row();
  }
  mdp.transitions = builder.finish();
  mdp.start = Eigen::VectorXd(S);
  for (int s = 0; s < S; ++s) mdp.start[s] = 0.1 + rng.uniform();
  mdp.start /= mdp.start.sum();
  if (F > 0) {
    mdp.features.resize(S, F);
    for (int s = 0; s < S; ++s)
      for (int f = 0; f < F; ++f) mdp.features(s, f) = rng.normal();
  }
  return mdp;
}

/// Like random_mdp, but every action of a state reaches the same `branching`
/// random successors with its own random probabilities: a slip model, the
/// case the solver's action blocks are for.
inline worlds::TabularMdp random_slip_mdp(int S, int A, int branching, int T, double gamma, std::uint64_t seed) {
  worlds::TabularMdp mdp = random_mdp(S, A, 1, T, gamma, seed);
  Rng rng(seed + 1);
  std::vector<std::vector<int>> successors(S);
  for (auto& u : successors)
    for (int k = 0; k < branching; ++k) u.push_back(static_cast<int>(rng.below(S)));
  worlds::SparseRowsBuilder builder(S * A, S);
  for (int a = 0; a < A; ++a)
    for (int s = 0; s < S; ++s) {
      std::vector<double> w(branching);
      double total = 0;
      for (double& x : w) total += (x = 0.1 + rng.uniform());
      for (int k = 0; k < branching; ++k) builder.add(successors[s][k], w[k] / total);
      builder.end_row();
    }
  mdp.transitions = builder.finish();
  return mdp;
}

inline Eigen::VectorXd random_vector(int n, std::uint64_t seed, double scale = 1.0) {
  Rng rng(seed);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = scale * rng.normal();
  return v;
}

}  // namespace intent::testing
