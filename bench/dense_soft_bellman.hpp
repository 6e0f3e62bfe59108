#pragma once
// Soft value iteration and visitation with dense transition matrices, one
// [S × S] matrix per action: the direct transcription of DESIGN §2 that a
// numpy implementation would be (in log space, so it does not overflow). It is
// the baseline the sparse solver is measured against in `intent bench solver`,
// and an independent implementation the tests compare the solver with.

#include <vector>

#include <Eigen/Dense>

#include "intent/worlds/mdp.hpp"

namespace intent::bench {

class DenseSoftBellman {
 public:
  explicit DenseSoftBellman(const worlds::TabularMdp& mdp) : mdp_(mdp), P_(mdp.n_actions) {
    for (int a = 0; a < mdp.n_actions; ++a) {
      P_[a] = Eigen::MatrixXd::Zero(mdp.n_states, mdp.n_states);
      for (int s = 0; s < mdp.n_states; ++s) {
        const int row = mdp.row(s, a);
        for (std::int64_t k = mdp.transitions.row_ptr[row]; k < mdp.transitions.row_ptr[row + 1]; ++k)
          P_[a](s, mdp.transitions.col[k]) = mdp.transitions.value[k];
      }
    }
  }

  /// μ [S] for state reward `r` from `p0`; V_0 into *v0 when given.
  Eigen::VectorXd visitation(const Eigen::VectorXd& r, const Eigen::VectorXd& p0, Eigen::VectorXd* v0 = nullptr) const {
    const int S = mdp_.n_states, A = mdp_.n_actions, T = mdp_.horizon;
    const double gamma = mdp_.discount;
    std::vector<Eigen::MatrixXd> pi(T, Eigen::MatrixXd(S, A));
    Eigen::VectorXd V = Eigen::VectorXd::Zero(S);
    Eigen::MatrixXd Q(S, A);
    for (int t = T - 1; t >= 0; --t) {
      for (int a = 0; a < A; ++a) Q.col(a) = r + gamma * (P_[a] * V);
      const Eigen::VectorXd m = Q.rowwise().maxCoeff();
      const Eigen::MatrixXd E = (Q.colwise() - m).array().exp().matrix();
      V = m.array() + E.rowwise().sum().array().log();
      pi[t] = (Q.colwise() - V).array().exp().matrix();
    }
    if (v0) *v0 = V;
    Eigen::VectorXd D = p0, mu = Eigen::VectorXd::Zero(S);
    double discount = 1.0;
    for (int t = 0; t < T; ++t, discount *= gamma) {
      mu += discount * D;
      Eigen::VectorXd next = Eigen::VectorXd::Zero(S);
      for (int a = 0; a < A; ++a) next += P_[a].transpose() * D.cwiseProduct(pi[t].col(a));
      D = next;
    }
    return mu;
  }

 private:
  const worlds::TabularMdp& mdp_;
  std::vector<Eigen::MatrixXd> P_;
};

}  // namespace intent::bench
