#include "intent/irl/soft_bellman.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/irl/sweep_kernels.hpp"

namespace intent::irl {
namespace {

// Values per tile: [A × tile] scratch stays in L1/L2 for the usual action counts.
constexpr int kTileElements = 512;
constexpr int kPropagateRows = 256;

template <class Vec>
void to_batch_innermost(const BatchMatrix& m, Vec& out) {
  const Eigen::Index B = m.rows(), n = m.cols();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index b = 0; b < B; ++b) out[static_cast<std::size_t>(i * B + b)] = m(b, i);
}

template <class Vec>
void from_batch_innermost(const Vec& in, BatchMatrix& m) {
  const Eigen::Index B = m.rows(), n = m.cols();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index b = 0; b < B; ++b) m(b, i) = in[static_cast<std::size_t>(i * B + b)];
}

void check_shape(const BatchMatrix& m, int rows, int cols, const char* what) {
  if (m.rows() != rows || m.cols() != cols)
    throw Error("", what,
                "expected a " + std::to_string(rows) + " x " + std::to_string(cols) + " matrix, got " +
                    std::to_string(m.rows()) + " x " + std::to_string(m.cols()));
}

int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

// `mdp`, once `options` passed validate(): the first member's initialiser, so that nothing is built
// (the transposed transitions first) from options out of range.
const worlds::TabularMdp& validated(const worlds::TabularMdp& mdp, const SolverOptions& options) {
  options.validate();
  return mdp;
}

}  // namespace

void SolverOptions::validate() const {
  if (reward != RewardKind::State && reward != RewardKind::StateAction)
    throw Error("", "reward", "expected a RewardKind (state or state-action)");
  require_in_range(batch, 1, kMaxBatch, "batch");
  require_in_range(threads, 1, kMaxThreads, "threads");
  require_positive(max_bytes, "max_bytes");
}

SoftBellmanSolver::SoftBellmanSolver(const worlds::TabularMdp& mdp, const SolverOptions& options)
    : mdp_(validated(mdp, options)),
      PT_(mdp.transitions.transposed()),
      S_(mdp.n_states),
      A_(mdp.n_actions),
      T_(mdp.horizon),
      B_(options.batch),
      R_(options.reward == RewardKind::State ? mdp.n_states : mdp.n_states * mdp.n_actions),
      threads_(options.threads),
      gamma_(mdp.discount) {
  if (options.deterministic_kernel) P_det_ = detail::DeterministicSweeps::build(mdp.transitions, S_, A_);
  // The deterministic kernel with state rewards keeps successor weights and 1 / Z_t: [T][S][B] each at most.
  const bool weighted = P_det_ && R_ == S_;
  {
    // The values V [T+1][S][B] and the visitation D [T][S][B] at the least (and the weights); the policy
    // cache is optional.
    const double bytes = (weighted ? 4.0 : 2.0) * (static_cast<double>(T_) + 1) * S_ * B_ * sizeof(double);
    if (bytes > options.max_bytes)
      throw Error("", "horizon",
                  "horizon " + std::to_string(T_) + " x " + std::to_string(S_) + " states x batch " +
                      std::to_string(B_) + " needs " + std::to_string(bytes / (1u << 30)) + " GiB, more than the " +
                      std::to_string(options.max_bytes / (1u << 30)) + " GiB allowed (SolverOptions::max_bytes)");
  }
  if (!P_det_ && options.action_blocks) P_blocks_ = detail::ActionBlockMatrix::build(mdp.transitions, S_, A_);
  if (!P_det_ && !P_blocks_) P_.emplace(mdp.transitions);
  tile_states_ = std::max(1, kTileElements / B_);
  n_tiles_ = (S_ + tile_states_ - 1) / tile_states_;
  const std::size_t SB = static_cast<std::size_t>(S_) * B_;
  const std::size_t ASB = SB * A_;
  cache_policy_ = static_cast<double>(T_) * ASB * sizeof(double) <= static_cast<double>(options.policy_cache_bytes);
  const std::size_t tile = static_cast<std::size_t>(A_) * tile_states_ * B_;
  scratch_.resize(threads_);
  for (TileScratch& s : scratch_) {
    s.q.resize(tile);
    s.pi.resize(tile);
  }
  r_.resize(static_cast<std::size_t>(R_) * B_);
  start_.resize(SB);
  V_.resize((static_cast<std::size_t>(T_) + 1) * SB);
  // π_t from the weights (a gather per use) instead of from a stored policy (a read from memory) once
  // the policy would be far larger than the caches: measured on 32 × 32 grids, the stored policy wins
  // at batch 1 (5 MB) and loses at batch 8 (38 MB).
  constexpr double kPolicyFromWeightsAboveBytes = 8 << 20;
  policy_from_weights_ =
      weighted && (!cache_policy_ || static_cast<double>(T_) * ASB * sizeof(double) > kPolicyFromWeightsAboveBytes);
  // With the policy from weights, the cache is allocated only if a step's values spread too far for them.
  if (cache_policy_ && !policy_from_weights_) pi_.resize(static_cast<std::size_t>(T_) * ASB);
  // dπ_t is cheap to recompute on a deterministic MDP (one gather of dV, no exps), and storing it
  // doubles the HVP's memory traffic, which is what bounds its sweeps.
  cache_tangent_policy_ = cache_policy_ && !P_det_;
  if (weighted) {
    shift_.resize(B_);
    // Every step's when the policy is read from them (and the forward passes step D from them without a
    // policy), else one step's at a time.
    weights_.resize((policy_from_weights_ ? static_cast<std::size_t>(T_) : 1) * SB);
    inv_z_.resize((policy_from_weights_ ? static_cast<std::size_t>(T_) : 1) * SB);
    weighted_at_.assign(T_, false);
  }
  d_.resize(SB);
  d_next_.resize(SB);
  w_.resize(ASB);
  mu_.resize(static_cast<std::size_t>(R_) * B_);
  start_value_.resize(B_);
  visitation_.resize(B_, R_);
}

SolverPaths SoftBellmanSolver::paths() const {
  SolverPaths p;
  p.backup = P_det_      ? SolverPaths::Backup::Deterministic
             : P_blocks_ ? SolverPaths::Backup::ActionBlocks
                         : SolverPaths::Backup::Rows;
  p.policy_from_weights = policy_from_weights_;
  p.weighted_steps = static_cast<int>(std::count(weighted_at_.begin(), weighted_at_.end(), true));
  p.policy_cached = !pi_.empty();
  return p;
}

const char* sweep_instruction_set() { return detail::sweep_loops().name; }

template <class F>
void SoftBellmanSolver::parallel_for(int n, F&& f) const {
  // One thread runs the loop itself: an OpenMP region, even of one thread, costs about a microsecond,
  // which is most of a step of a small MDP (a 32 × 32 grid's step is ~10 µs).
  if (threads_ == 1) {
    for (int i = 0; i < n; ++i) f(i);
    return;
  }
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int i = 0; i < n; ++i) f(i);
}

template <class F>
void SoftBellmanSolver::for_each_tile(F&& f) {
  parallel_for(n_tiles_, [&](int tile) {
    const int s0 = tile * tile_states_;
    f(s0, std::min(S_, s0 + tile_states_), scratch_[thread_id()]);
  });
}

template <class F>
void SoftBellmanSolver::for_each_row_block(F&& f) const {
  parallel_for((S_ + kPropagateRows - 1) / kPropagateRows, [&](int block) {
    const int begin = block * kPropagateRows;
    f(begin, std::min(S_, begin + kPropagateRows));
  });
}

void SoftBellmanSolver::tile_action_values(const double* r, const double* v_next, int s0, int s1, double* q) const {
  const std::size_t len = static_cast<std::size_t>(s1 - s0) * B_;
  // Row a·S + s takes its reward from row s (state rewards) or a·S + s (state-action): base row = row mod R.
  if (P_det_) return P_det_->gather(v_next, B_, gamma_, r, R_, s0, s1, q);
  if (P_blocks_) return P_blocks_->gather(v_next, B_, gamma_, r, R_, s0, s1, q);
  for (int a = 0; a < A_; ++a) P_->gather(v_next, B_, gamma_, r, R_, a * S_ + s0, a * S_ + s1, q + a * len);
}

const double* SoftBellmanSolver::tile_policy(int t, int s0, int s1, TileScratch& scratch, std::size_t* stride) const {
  const std::size_t SB = static_cast<std::size_t>(S_) * B_;
  const std::size_t len = static_cast<std::size_t>(s1 - s0) * B_;
  if (policy_free(t)) {
    P_det_->weighted_policy(weights_.data() + t * SB, inv_z_.data() + t * SB + static_cast<std::size_t>(s0) * B_, B_,
                            s0, s1, scratch.pi.data(), len);
    *stride = len;
    return scratch.pi.data();
  }
  if (cache_policy_) {
    *stride = SB;
    return pi_.data() + t * SB * A_ + static_cast<std::size_t>(s0) * B_;
  }
  tile_action_values(r_.data(), V_.data() + (t + 1) * SB, s0, s1, scratch.q.data());
  detail::policy_from_values(scratch.q.data(), V_.data() + t * SB + static_cast<std::size_t>(s0) * B_, A_, len,
                             scratch.pi.data());
  *stride = len;
  return scratch.pi.data();
}

const double* SoftBellmanSolver::tile_tangent_policy(int t, int s0, int s1, const double* pi, std::size_t stride,
                                                     TileScratch& scratch, std::size_t* dstride) const {
  const std::size_t SB = static_cast<std::size_t>(S_) * B_;
  const std::size_t len = static_cast<std::size_t>(s1 - s0) * B_;
  const std::size_t offset = static_cast<std::size_t>(s0) * B_;
  if (cache_tangent_policy_) {
    *dstride = SB;
    return dpi_.data() + t * SB * A_ + offset;
  }
  *dstride = len;
  if (P_det_) {
    // dV_t comes out again, bit-identical, into scratch.dq; dπ_t into scratch.dpi.
    P_det_->tangent_backup(v_.data(), R_, dV_.data() + (t + 1) * SB, B_, gamma_, s0, s1, pi, stride, scratch.dq.data(),
                           scratch.dpi.data(), len);
    return scratch.dpi.data();
  }
  double* dq = scratch.dq.data();
  tile_action_values(v_.data(), dV_.data() + (t + 1) * SB, s0, s1, dq);
  const double* dv = dV_.data() + t * SB + offset;
  for (int a = 0; a < A_; ++a)
    for (std::size_t i = 0; i < len; ++i) scratch.dpi[a * len + i] = pi[a * stride + i] * (dq[a * len + i] - dv[i]);
  return scratch.dpi.data();
}

void SoftBellmanSolver::propagate(const double* w, int width, double* d_next) const {
  for_each_row_block([&](int begin, int end) {
    PT_.gather(w, width, 1.0, nullptr, 1, begin, end, d_next + static_cast<std::size_t>(begin) * width);
  });
}

void SoftBellmanSolver::weighted_forward_step(int t, double discount) {
  const std::size_t SB = static_cast<std::size_t>(S_) * B_;
  const double* inv_z = inv_z_.data() + t * SB;
  double* u = w_.data();  // D_t / Z_t: the first [S × B] of the forward scratch
  for_each_tile([&](int s0, int s1, TileScratch&) {
    for (std::size_t i = static_cast<std::size_t>(s0) * B_; i < static_cast<std::size_t>(s1) * B_; ++i) {
      mu_[i] += discount * d_[i];
      u[i] = d_[i] * inv_z[i];
    }
  });
  if (t + 1 == T_) return;
  for_each_row_block([&](int begin, int end) {
    P_det_->weighted_forward(u, weights_.data() + t * SB, B_, begin, end, d_next_.data());
  });
  std::swap(d_, d_next_);
}

void SoftBellmanSolver::weighted_tangent_backup_step(int t) {
  const std::size_t SB = static_cast<std::size_t>(S_) * B_;
  const double* w = weights_.data() + t * SB;
  const double* dv_next = dV_.data() + (t + 1) * SB;
  double* x = w2_.data();  // w_t ⊙ dV_{t+1}: the first [S × B] of the HVP's forward scratch
  for_each_tile([&](int s0, int s1, TileScratch&) {
    for (std::size_t i = static_cast<std::size_t>(s0) * B_; i < static_cast<std::size_t>(s1) * B_; ++i)
      x[i] = w[i] * dv_next[i];
  });
  for_each_tile([&](int s0, int s1, TileScratch&) {
    const std::size_t offset = static_cast<std::size_t>(s0) * B_;
    P_det_->weighted_tangent_backup(v_.data(), x, inv_z_.data() + t * SB + offset, B_, gamma_, s0, s1,
                                    dV_.data() + t * SB + offset);
  });
}

void SoftBellmanSolver::weighted_tangent_forward_step(int t, double discount) {
  const std::size_t SB = static_cast<std::size_t>(S_) * B_;
  const int B2 = 2 * B_;
  const double* inv_z = inv_z_.data() + t * SB;
  const double* dv = dV_.data() + t * SB;
  double* y = w2_.data();  // [D_t / Z_t, α / Z_t] per state: the first [S × 2B] of the forward scratch
  for_each_tile([&](int s0, int s1, TileScratch&) {
    for (int s = s0; s < s1; ++s)
      for (int b = 0; b < B_; ++b) {
        const std::size_t i = static_cast<std::size_t>(s) * B_ + b, k = static_cast<std::size_t>(s) * B2 + b;
        const double d = dd2_[k], dd = dd2_[k + B_];
        dmu_[i] += discount * dd;
        y[k] = d * inv_z[i];
        y[k + B_] = (dd + d * (v_[i] - dv[i])) * inv_z[i];
      }
  });
  if (t + 1 == T_) return;
  for_each_row_block([&](int begin, int end) {
    P_det_->weighted_tangent_forward(y, weights_.data() + t * SB, dV_.data() + (t + 1) * SB, B_, gamma_, begin, end,
                                     dd2_next_.data());
  });
  std::swap(dd2_, dd2_next_);
}

void SoftBellmanSolver::backward_pass() {
  const std::size_t SB = static_cast<std::size_t>(S_) * B_;
  const std::size_t ASB = SB * A_;
  // Backward: soft value iteration from V_T = 0, a tile of states at a time.
  std::fill(V_.begin() + T_ * SB, V_.end(), 0.0);
  for (int t = T_ - 1; t >= 0; --t) {
    const double* v_next = V_.data() + (t + 1) * SB;
    const std::size_t step = policy_from_weights_ ? t * SB : 0;  // where this step's weights go
    const bool weighted =
        !weighted_at_.empty() && P_det_->successor_weights(v_next, B_, gamma_, shift_.data(), weights_.data() + step);
    if (!weighted_at_.empty()) weighted_at_[t] = weighted;
    // The first step whose values spread too far for the weights: the policy cache after all (once).
    if (!weighted && cache_policy_ && pi_.empty()) pi_.resize(static_cast<std::size_t>(T_) * ASB);
    for_each_tile([&](int s0, int s1, TileScratch& scratch) {
      const std::size_t len = static_cast<std::size_t>(s1 - s0) * B_;
      const std::size_t offset = static_cast<std::size_t>(s0) * B_;
      double* v = V_.data() + t * SB + offset;
      if (weighted)
        return P_det_->weighted_backup(r_.data(), weights_.data() + step, shift_.data(), B_, s0, s1, v,
                                       inv_z_.data() + step + offset,
                                       policy_from_weights_ ? nullptr : pi_.data() + t * ASB + offset, SB);
      double* pi = cache_policy_ ? pi_.data() + t * ASB + offset : scratch.pi.data();
      const std::size_t stride = cache_policy_ ? SB : len;
      if (P_det_) return P_det_->soft_backup(r_.data(), R_, v_next, B_, gamma_, s0, s1, v, pi, stride);
      tile_action_values(r_.data(), v_next, s0, s1, scratch.q.data());
      detail::softmax_over_actions(scratch.q.data(), len, A_, len, v, pi, stride);
    });
  }
  for (int b = 0; b < B_; ++b) {
    double v = 0.0;
    for (int s = 0; s < S_; ++s) v += start_[s * B_ + b] * V_[s * B_ + b];
    start_value_[b] = v;
  }
}

void SoftBellmanSolver::forward_pass() {
  const std::size_t SB = static_cast<std::size_t>(S_) * B_;
  // Forward: W_t = D_t ⊙ π_t per tile, then D_{t+1} = P^T W_t; μ accumulates on the way. Where the policy
  // is read from the weights (a policy too large to store well), a step with weights takes
  // D_{t+1} = w_t ⊙ (predecessor sum of D_t / Z_t) instead: no policy, no A·S array. (With a stored policy,
  // at batch 1 say, the vectorised gather over 8 states of the stored π is faster.)
  std::copy(start_.begin(), start_.end(), d_.begin());
  std::fill(mu_.begin(), mu_.end(), 0.0);
  const bool state_reward = R_ == S_;
  double discount = 1.0;
  for (int t = 0; t < T_; ++t) {
    if (policy_free(t)) {
      weighted_forward_step(t, discount);
      discount *= gamma_;
      continue;
    }
    for_each_tile([&](int s0, int s1, TileScratch& scratch) {
      std::size_t stride;
      const double* pi = tile_policy(t, s0, s1, scratch, &stride);
      const std::size_t len = static_cast<std::size_t>(s1 - s0) * B_;
      const std::size_t offset = static_cast<std::size_t>(s0) * B_;
      double* mu = mu_.data() + offset;
      detail::sweep_loops().forward_weights(d_.data() + offset, pi, stride, A_, len, SB, discount, w_.data() + offset,
                                            state_reward ? mu : nullptr, state_reward ? nullptr : mu);
    });
    if (t + 1 < T_) {
      propagate(w_.data(), B_, d_next_.data());
      std::swap(d_, d_next_);
    }
    discount *= gamma_;
  }
}

void SoftBellmanSolver::solve(const BatchMatrix& rewards, const BatchMatrix& start) {
  check_shape(rewards, B_, R_, "reward");
  check_shape(start, B_, S_, "start");
  if (!rewards.allFinite()) {
    for (int b = 0; b < B_; ++b)
      for (int i = 0; i < R_; ++i)
        if (!std::isfinite(rewards(b, i)))
          throw Error(
              "", "reward",
              "value " + std::to_string(i) + (B_ > 1 ? " of batch item " + std::to_string(b) : "") + " is not finite");
  }
  to_batch_innermost(rewards, r_);
  to_batch_innermost(start, start_);
  backward_pass();
  forward_pass();
  from_batch_innermost(mu_, visitation_);
  solved_ = true;
}

double SoftBellmanSolver::log_policy(int b, int t, int s, int a) const {
  if (!solved_) throw Error("", "solve", "the policy needs a solve first (call solve, then read it)");
  const std::size_t SB = static_cast<std::size_t>(S_) * B_;
  const int row = mdp_.row(s, a);
  const double* v_next = V_.data() + (t + 1) * SB;
  double future = 0.0;
  for (std::int64_t k = mdp_.transitions.row_ptr[row]; k < mdp_.transitions.row_ptr[row + 1]; ++k)
    future += mdp_.transitions.value[k] * v_next[static_cast<std::size_t>(mdp_.transitions.col[k]) * B_ + b];
  const double q = r_[static_cast<std::size_t>(R_ == S_ ? s : row) * B_ + b] + gamma_ * future;
  return q - V_[t * SB + static_cast<std::size_t>(s) * B_ + b];
}

Eigen::MatrixXd SoftBellmanSolver::policy(int b, int t) const {
  if (!solved_) throw Error("", "solve", "the policy needs a solve first (call solve, then read it)");
  Eigen::MatrixXd pi(A_, S_);
  for (int a = 0; a < A_; ++a)
    for (int s = 0; s < S_; ++s) pi(a, s) = std::exp(log_policy(b, t, s, a));
  return pi;
}

// One function of ~85 lines on purpose: its two passes (the backward tangent
// dQ, dV, dπ, then the forward pass of (D, dD) together) share the lazily
// allocated tangent buffers and the tiling set up at its top, and read in the
// order of the derivation (DESIGN §2); split, each piece would need all of it.
void SoftBellmanSolver::tangent_backward_pass() {
  const std::size_t SB = static_cast<std::size_t>(S_) * B_;
  const std::size_t ASB = SB * A_;
  // Backward tangent: dQ_t = v + γ P dV_{t+1},  dV_t = Σ_a π_t dQ_t,  dπ_t = π_t (dQ_t - dV_t).
  std::fill(dV_.begin() + T_ * SB, dV_.end(), 0.0);
  for (int t = T_ - 1; t >= 0; --t) {
    if (policy_free(t)) {
      weighted_tangent_backup_step(t);
      continue;
    }
    for_each_tile([&](int s0, int s1, TileScratch& scratch) {
      std::size_t stride;
      const double* pi = tile_policy(t, s0, s1, scratch, &stride);
      const std::size_t len = static_cast<std::size_t>(s1 - s0) * B_;
      const std::size_t offset = static_cast<std::size_t>(s0) * B_;
      double* dv = dV_.data() + t * SB + offset;
      if (P_det_)
        return P_det_->tangent_backup(v_.data(), R_, dV_.data() + (t + 1) * SB, B_, gamma_, s0, s1, pi, stride, dv,
                                      cache_tangent_policy_ ? dpi_.data() + t * ASB + offset : nullptr, SB);
      double* dq = scratch.dq.data();
      tile_action_values(v_.data(), dV_.data() + (t + 1) * SB, s0, s1, dq);
      std::fill(dv, dv + len, 0.0);
      for (int a = 0; a < A_; ++a)
        for (std::size_t i = 0; i < len; ++i) dv[i] += pi[a * stride + i] * dq[a * len + i];
      if (cache_tangent_policy_) {
        for (int a = 0; a < A_; ++a) {
          double* dpi = dpi_.data() + t * ASB + a * SB + offset;
          for (std::size_t i = 0; i < len; ++i) dpi[i] = pi[a * stride + i] * (dq[a * len + i] - dv[i]);
        }
      }
    });
  }
}

void SoftBellmanSolver::tangent_forward_pass() {
  // Forward: (D, dD) together, interleaved per state so one gather moves both:
  // dD_{t+1} = P^T (dD_t ⊙ π_t + D_t ⊙ dπ_t).
  const int B2 = 2 * B_;
  for (int s = 0; s < S_; ++s)
    for (int b = 0; b < B_; ++b) {
      dd2_[s * B2 + b] = start_[s * B_ + b];
      dd2_[s * B2 + B_ + b] = 0.0;
    }
  std::fill(dmu_.begin(), dmu_.end(), 0.0);
  const bool state_reward = R_ == S_;
  double discount = 1.0;
  for (int t = 0; t < T_; ++t) {
    if (policy_free(t)) {
      weighted_tangent_forward_step(t, discount);
      discount *= gamma_;
      continue;
    }
    for_each_tile([&](int s0, int s1, TileScratch& scratch) {
      std::size_t stride, dstride;
      const double* pi = tile_policy(t, s0, s1, scratch, &stride);
      const double* dpi = tile_tangent_policy(t, s0, s1, pi, stride, scratch, &dstride);
      detail::sweep_loops().tangent_weights(B_, A_, S_, s0, s1, dd2_.data(), pi, stride, dpi, dstride, w2_.data(),
                                            state_reward ? nullptr : dmu_.data(), discount);
      if (state_reward)
        for (int s = s0; s < s1; ++s)
          for (int b = 0; b < B_; ++b) dmu_[s * B_ + b] += discount * dd2_[s * B2 + B_ + b];
    });
    if (t + 1 < T_) {
      propagate(w2_.data(), B2, dd2_next_.data());
      std::swap(dd2_, dd2_next_);
    }
    discount *= gamma_;
  }
}

void SoftBellmanSolver::hvp(const BatchMatrix& tangents, BatchMatrix* out) {
  if (!solved_) throw Error("", "tangents", "a Hessian-vector product needs a solve first (call solve, then hvp)");
  check_shape(tangents, B_, R_, "tangent");
  const std::size_t SB = static_cast<std::size_t>(S_) * B_;
  const std::size_t ASB = SB * A_;
  if (v_.empty()) {
    const std::size_t tile = static_cast<std::size_t>(A_) * tile_states_ * B_;
    for (TileScratch& s : scratch_) {
      s.dq.resize(tile);
      s.dpi.resize(tile);
    }
    v_.resize(static_cast<std::size_t>(R_) * B_);
    dV_.resize((static_cast<std::size_t>(T_) + 1) * SB);
    if (cache_tangent_policy_) dpi_.resize(static_cast<std::size_t>(T_) * ASB);
    dd2_.resize(2 * SB);
    dd2_next_.resize(2 * SB);
    w2_.resize(2 * ASB);
    dmu_.resize(static_cast<std::size_t>(R_) * B_);
  }
  to_batch_innermost(tangents, v_);
  tangent_backward_pass();
  tangent_forward_pass();
  out->resize(B_, R_);
  from_batch_innermost(dmu_, *out);
}

}  // namespace intent::irl
