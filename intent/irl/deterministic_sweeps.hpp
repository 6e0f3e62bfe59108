#pragma once
// The backward sweeps of the soft-Bellman solver for MDPs in which every
// action leads to one state with probability 1 (the grid and sprite task MDPs
// the meta-learners train on: slip 0, 9 moves). Internal to irl/;
// single-threaded (the solver threads over tiles).
//
// A general sparse row costs an index read, a probability read and a multiply
// per (s, a) before the softmax reads its Q back from scratch; here the
// successor index is all that is stored, and Q, the max, the exps, the sum and
// the policy of 8 outputs at a time stay in registers from the gather of
// V(s') to the store of π (the batch, when it is a multiple of 8, is the SIMD
// lane; at width 1 the states are). Arrays are batch-innermost as in
// sweep_kernels.hpp: element (row, j) of a [rows × width] block is at
// row · width + j. The loops run in the instruction set chosen at load time
// (sweep_loops.hpp).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "intent/irl/sweep_loops.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::irl::detail {

class DeterministicSweeps {
 public:
  /// The fused backups keep A values per output in registers; more actions take the general path.
  static constexpr int kMaxActions = SuccessorsView::kMaxActions;

  /// The successors of `transitions` (rows a·S + s, S = n_states, A = n_actions), or nothing when
  /// A > kMaxActions or some row does not hold exactly one entry of probability exactly 1.
  static std::optional<DeterministicSweeps> build(const worlds::SparseRows& transitions, int n_states, int n_actions);

  /// For states s in [begin, end), actions a < A and j < width, with len = (end - begin) · width:
  ///   y[a · len + (s - begin) · width + j] = base(row, j) + scale · x(succ(s, a), j)
  /// where row = s when base_rows == S (state rewards) and a·S + s when base_rows == A·S; base may be
  /// null (then 0). Bit-identical to SweepMatrix::gather on the same rows.
  void gather(const double* x, int width, double scale, const double* base, int base_rows, int begin, int end,
              double* y) const;

  /// One soft Bellman backup on states [begin, end) for `width` interleaved rewards, i = (s - begin)·width + j:
  ///   Q(a) = r(row, j) + γ · v_next(succ(s, a), j),  v[i] = log Σ_a exp Q(a),  pi[a·pi_stride + i] = exp(Q(a) - v[i])
  /// with row as in gather (reward_rows S or A·S). Overflow-free for any finite input.
  void soft_backup(const double* r, int reward_rows, const double* v_next, int width, double gamma, int begin, int end,
                   double* v, double* pi, std::size_t pi_stride) const;

  /// The widest spread γ·(max − min) over states of a column of v_next for which successor_weights
  /// succeeds: the weights are then >= e^-256, far from underflow, and exact to ~256 ulp at worst.
  static constexpr double kMaxWeightSpread = SuccessorsView::kMaxWeightSpread;

  /// With state rewards, π_t(a|s) ∝ exp(γ V_{t+1}(succ(s, a))): one exp per successor state serves
  /// every (state, action) that reaches it, A times fewer than soft_backup takes. For the S states and
  /// j < width: shift[j] = γ · max_s v_next(s, j) and w(s, j) = exp(γ · v_next(s, j) − shift[j]).
  /// Returns false, with w unspecified, when a column spreads over more than kMaxWeightSpread (then
  /// soft_backup, which shifts per state, must be used).
  bool successor_weights(const double* v_next, int width, double gamma, double* shift, double* w) const;

  /// soft_backup for state rewards r [S × width] from successor_weights' shift and w, on states
  /// [begin, end): Z = Σ_a w(succ(s, a), j), v[i] = r(s, j) + shift[j] + log Z, inv_z[i] = 1 / Z (from
  /// which weighted_policy gives π_t) and, when pi is not null, pi[a·pi_stride + i] = w(succ(s, a), j) / Z.
  /// Equal to soft_backup's to rounding.
  void weighted_backup(const double* r, const double* w, const double* shift, int width, int begin, int end, double* v,
                       double* inv_z, double* pi, std::size_t pi_stride) const;

  /// π_t on states [begin, end) from weighted_backup's w and inv_z (inv_z[0] is state begin's):
  /// pi[a·pi_stride + i] = w(succ(s, a), j) · inv_z[i]. A gather and a multiply, no exps: cheaper than
  /// reading a stored policy (T·A·S·B doubles) back from memory.
  void weighted_policy(const double* w, const double* inv_z, int width, int begin, int end, double* pi,
                       std::size_t pi_stride) const;

  /// The forward pass's step from successor weights, without the policy: π_t(a|s) = w_t(succ(s, a)) / Z_t(s)
  /// depends on succ(s, a) only through w_t, so for s' in [begin, end) and j < width
  ///   d_next(s', j) = w(s', j) · Σ_{(s, a): succ(s, a) = s'} u(s, j),   u = D_t ⊙ inv_z  [S × width],
  /// a gather over the predecessor states of s' (each once per action that leads there). Equal to
  /// Σ_{s, a} D_t(s) π_t(a|s) [succ(s, a) = s'] to rounding; no A·S-sized array is read or written.
  /// u, w and d_next are [S × width] (all states); d_next's rows [begin, end) are written.
  void weighted_forward(const double* u, const double* w, int width, int begin, int end, double* d_next) const;

  /// The tangent of weighted_backup, without the policy (state rewards): for states s in [begin, end) and
  /// j < width, i = (s - begin)·width + j,
  ///   dv[i] = u(s, j) + γ · inv_z[i] · Σ_a x(succ(s, a), j),   x = w_t ⊙ dv_next  [S × width],
  /// x the caller's, over all states. Equal to tangent_backup at the weights' policy to rounding.
  void weighted_tangent_backup(const double* u, const double* x, const double* inv_z, int width, double gamma,
                               int begin, int end, double* dv) const;

  /// The HVP's forward step from successor weights, without the policy, on (D, dD) interleaved per state
  /// ([S × 2·width]: D_t in a state's first width columns, dD_t in the next): from y = [D_t / Z_t, α / Z_t]
  /// per state, α = dD_t + D_t ⊙ (u − dV_t) (the caller's, all states), for s' in [begin, end)
  ///   D_{t+1}(s') = w(s') Σ_pred y_D,   dD_{t+1}(s') = w(s') (Σ_pred y_α + γ dv_next(s') Σ_pred y_D)
  /// into dd2_next's rows [begin, end) (w and dv_next [S × width]): dπ = π (dQ − dV) summed over the
  /// actions that lead to s', as weighted_forward sums π.
  void weighted_tangent_forward(const double* y, const double* w, const double* dv_next, int width, double gamma,
                                int begin, int end, double* dd2_next) const;

  /// The tangent of soft_backup at the policy `pi` (stride pi_stride), for tangents u of the rewards:
  ///   dQ(a) = u(row, j) + γ · dv_next(succ(s, a), j),  dv[i] = Σ_a π(a) dQ(a),
  /// and, when dpi is not null, dpi[a·dpi_stride + i] = π(a) (dQ(a) - dv[i]).
  void tangent_backup(const double* u, int reward_rows, const double* dv_next, int width, double gamma, int begin,
                      int end, const double* pi, std::size_t pi_stride, double* dv, double* dpi,
                      std::size_t dpi_stride) const;

 private:
  DeterministicSweeps() = default;

  SuccessorsView view() const { return {S_, A_, successor_.data(), predecessor_ptr_.data(), predecessor_.data()}; }

  int S_ = 0, A_ = 0;
  std::vector<std::int32_t> successor_;  ///< [A × S]: the state that (s, a) leads to, at a·S + s
  /// The predecessors of each state s' (CSR, ascending s; s once per action that leads to s'):
  /// predecessor_[predecessor_ptr_[s'] .. predecessor_ptr_[s' + 1]).
  std::vector<std::int32_t> predecessor_ptr_, predecessor_;
};

}  // namespace intent::irl::detail
