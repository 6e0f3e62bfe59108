#include "bench/limit_soft_bellman.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace intent::bench {

LimitSoftBellman::LimitSoftBellman(const worlds::TabularMdp& mdp)
    : S_(mdp.n_states),
      A_(mdp.n_actions),
      T_(mdp.horizon),
      slices_((mdp.n_states + kLanes - 1) / kLanes),
      gamma_(mdp.discount) {
  if (A_ > kMaxActions) throw std::invalid_argument("LimitSoftBellman: at most 16 actions");
  const int S = S_, A = A_, L = kLanes;
  const worlds::SparseRows& P = mdp.transitions;
  std::vector<std::vector<std::int32_t>> successors(S);
  for (int s = 0; s < S; ++s) {
    for (int a = 0; a < A; ++a)
      for (std::int64_t k = P.row_ptr[a * S + s]; k < P.row_ptr[a * S + s + 1]; ++k) successors[s].push_back(P.col[k]);
    std::sort(successors[s].begin(), successors[s].end());
    successors[s].erase(std::unique(successors[s].begin(), successors[s].end()), successors[s].end());
  }
  slot_ptr_.assign(slices_ + 1, 0);
  for (int sl = 0; sl < slices_; ++sl) {
    std::size_t longest = 0;
    for (int s = sl * L; s < std::min(S, (sl + 1) * L); ++s) longest = std::max(longest, successors[s].size());
    slot_ptr_[sl + 1] = slot_ptr_[sl] + static_cast<std::int64_t>(longest);
  }
  col_.assign(slot_ptr_.back() * L, 0);
  value_.assign(slot_ptr_.back() * A * L, 0.0);
  for (int s = 0; s < S; ++s) {
    const std::vector<std::int32_t>& u = successors[s];
    const std::int64_t first = slot_ptr_[s / L];
    for (std::size_t k = 0; k < u.size(); ++k) col_[(first + k) * L + s % L] = u[k];
    for (int a = 0; a < A; ++a)
      for (std::int64_t e = P.row_ptr[a * S + s]; e < P.row_ptr[a * S + s + 1]; ++e) {
        const std::int64_t k = std::lower_bound(u.begin(), u.end(), P.col[e]) - u.begin();
        value_[((first + k) * A + a) * L + s % L] = P.value[e];
      }
  }
  const std::size_t n = static_cast<std::size_t>(slices_) * L;  // states padded to whole slices
  r_.assign(n, 0.0);
  v_.assign(n, 0.0);
  v_next_.assign(n, 0.0);
  q_.assign(A * n, 0.0);
  sum_.assign(n, 0.0);
  pi_.assign(static_cast<std::size_t>(T_) * A * n, 0.0);
  d_.assign(n, 0.0);
  d_next_.assign(n, 0.0);
}

double LimitSoftBellman::visitation(const double* r, const double* p0, double* mu) {
  const int S = S_, A = A_, L = kLanes;
  const std::size_t n = static_cast<std::size_t>(slices_) * L;
  const std::int32_t* col = col_.data();
  const double* p = value_.data();
  std::copy(r, r + S, r_.begin());
  double* v = v_.data();
  double* v_next = v_next_.data();
  double* q = q_.data();
  double* sum = sum_.data();
  std::fill(v_next, v_next + n, 0.0);
  for (int t = T_ - 1; t >= 0; --t) {
    for (int sl = 0; sl < slices_; ++sl) {
      double acc[kMaxActions * kLanes] = {};
      for (std::int64_t k = slot_ptr_[sl]; k < slot_ptr_[sl + 1]; ++k) {
        double x[kLanes];
        for (int l = 0; l < L; ++l) x[l] = v_next[col[k * L + l]];
        for (int a = 0; a < A; ++a)
          for (int l = 0; l < L; ++l) acc[a * L + l] += p[(k * A + a) * L + l] * x[l];
      }
      for (int a = 0; a < A; ++a)
        for (int l = 0; l < L; ++l) q[a * n + sl * L + l] = r_[sl * L + l] + gamma_ * acc[a * L + l];
    }
    // v = max_a q; π = exp(q - v) / Σ_a exp(q - v); v += log Σ_a exp(q - v): one exp per pair.
    double* pi = pi_.data() + static_cast<std::size_t>(t) * A * n;
    std::copy(q, q + n, v);
    for (int a = 1; a < A; ++a)
      for (std::size_t i = 0; i < n; ++i) v[i] = std::max(v[i], q[a * n + i]);
    std::fill(sum, sum + n, 0.0);
    for (int a = 0; a < A; ++a)
      for (std::size_t i = 0; i < n; ++i) sum[i] += pi[a * n + i] = std::exp(q[a * n + i] - v[i]);
    for (std::size_t i = 0; i < n; ++i) v[i] += std::log(sum[i]), sum[i] = 1.0 / sum[i];
    for (int a = 0; a < A; ++a)
      for (std::size_t i = 0; i < n; ++i) pi[a * n + i] *= sum[i];
    std::swap(v, v_next);
  }
  double start_value = 0.0;
  for (int s = 0; s < S; ++s) start_value += p0[s] * v_next[s];

  double* d = d_.data();
  double* d_next = d_next_.data();
  std::fill(d, d + n, 0.0);  // padded states carry no mass
  std::copy(p0, p0 + S, d);
  std::fill(mu, mu + S, 0.0);
  double discount = 1.0;
  for (int t = 0; t < T_; ++t, discount *= gamma_) {
    for (int s = 0; s < S; ++s) mu[s] += discount * d[s];
    if (t + 1 == T_) break;
    std::fill(d_next, d_next + n, 0.0);
    const double* pi = pi_.data() + static_cast<std::size_t>(t) * A * n;
    for (int sl = 0; sl < slices_; ++sl) {
      double w[kMaxActions * kLanes];
      for (int a = 0; a < A; ++a)
        for (int l = 0; l < L; ++l) w[a * L + l] = d[sl * L + l] * pi[a * n + sl * L + l];
      for (std::int64_t k = slot_ptr_[sl]; k < slot_ptr_[sl + 1]; ++k) {
        double out[kLanes] = {};
        for (int a = 0; a < A; ++a)
          for (int l = 0; l < L; ++l) out[l] += p[(k * A + a) * L + l] * w[a * L + l];
        for (int l = 0; l < L; ++l) d_next[col[k * L + l]] += out[l];
      }
    }
    std::swap(d, d_next);
  }
  return start_value;
}

}  // namespace intent::bench
