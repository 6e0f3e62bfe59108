#include "bench/limit_soft_bellman.hpp"

#include <algorithm>
#include <cmath>

namespace intent::bench {

LimitSoftBellman::Ell LimitSoftBellman::to_ell(const worlds::SparseRows& m) {
  Ell e;
  e.rows = m.n_rows;
  for (int i = 0; i < m.n_rows; ++i) e.K = std::max<int>(e.K, static_cast<int>(m.row_ptr[i + 1] - m.row_ptr[i]));
  e.col.assign(static_cast<std::size_t>(e.K) * e.rows, 0);  // padding: (0, 0.0) adds exactly +0
  e.value.assign(e.col.size(), 0.0);
  for (int i = 0; i < m.n_rows; ++i)
    for (std::int64_t k = m.row_ptr[i]; k < m.row_ptr[i + 1]; ++k) {
      const std::size_t at = static_cast<std::size_t>(k - m.row_ptr[i]) * e.rows + i;
      e.col[at] = m.col[k];
      e.value[at] = m.value[k];
    }
  return e;
}

void LimitSoftBellman::gather(const Ell& m, const double* x, double* y_out) {
  const int n = m.rows;
  double* __restrict y = y_out;  // x never aliases y: the loop below vectorises (AVX gathers)
  std::fill(y, y + n, 0.0);
  for (int k = 0; k < m.K; ++k) {
    const std::int32_t* __restrict col = m.col.data() + static_cast<std::size_t>(k) * n;
    const double* __restrict value = m.value.data() + static_cast<std::size_t>(k) * n;
    for (int i = 0; i < n; ++i) y[i] += value[i] * x[col[i]];
  }
}

LimitSoftBellman::LimitSoftBellman(const worlds::TabularMdp& mdp)
    : S_(mdp.n_states),
      A_(mdp.n_actions),
      T_(mdp.horizon),
      gamma_(mdp.discount),
      P_(to_ell(mdp.transitions)),
      PT_(to_ell(mdp.transitions.transposed())),
      v_(S_),
      v_next_(S_),
      q_(static_cast<std::size_t>(A_) * S_),
      w_(q_.size()),
      sum_(S_),
      pi_(static_cast<std::size_t>(T_) * A_ * S_),
      d_(S_) {}

double LimitSoftBellman::visitation(const double* r, const double* p0, double* mu) {
  const int S = S_, A = A_;
  double* v = v_.data();
  double* v_next = v_next_.data();
  double* q = q_.data();
  double* sum = sum_.data();
  std::fill(v_next, v_next + S, 0.0);
  for (int t = T_ - 1; t >= 0; --t) {
    gather(P_, v_next, q);
    for (int a = 0; a < A; ++a)
      for (int s = 0; s < S; ++s) q[a * S + s] = r[s] + gamma_ * q[a * S + s];
    // v = max_a q; π = exp(q - v) / Σ_a exp(q - v); v += log Σ_a exp(q - v): one exp per pair.
    double* pi = pi_.data() + static_cast<std::size_t>(t) * A * S;
    std::copy(q, q + S, v);
    for (int a = 1; a < A; ++a)
      for (int s = 0; s < S; ++s) v[s] = std::max(v[s], q[a * S + s]);
    std::fill(sum, sum + S, 0.0);
    for (int a = 0; a < A; ++a)
      for (int s = 0; s < S; ++s) sum[s] += pi[a * S + s] = std::exp(q[a * S + s] - v[s]);
    for (int s = 0; s < S; ++s) v[s] += std::log(sum[s]), sum[s] = 1.0 / sum[s];
    for (int a = 0; a < A; ++a)
      for (int s = 0; s < S; ++s) pi[a * S + s] *= sum[s];
    std::swap(v, v_next);
  }
  double start_value = 0.0;
  for (int s = 0; s < S; ++s) start_value += p0[s] * v_next[s];

  double* d = d_.data();
  double* w = w_.data();
  std::copy(p0, p0 + S, d);
  std::fill(mu, mu + S, 0.0);
  double discount = 1.0;
  for (int t = 0; t < T_; ++t, discount *= gamma_) {
    for (int s = 0; s < S; ++s) mu[s] += discount * d[s];
    if (t + 1 == T_) break;
    const double* pi = pi_.data() + static_cast<std::size_t>(t) * A * S;
    for (int a = 0; a < A; ++a)
      for (int s = 0; s < S; ++s) w[a * S + s] = d[s] * pi[a * S + s];
    gather(PT_, w, d);
  }
  return start_value;
}

}  // namespace intent::bench
