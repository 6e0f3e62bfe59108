#pragma once
// Finite-horizon discounted soft value iteration, expected visitation, and the
// exact Hessian-vector product of the MaxEnt IRL loss (DESIGN §2).
//
//   V_T = 0,  Q_t(s,a) = r(s[,a]) + γ Σ_s' P(s'|s,a) V_{t+1}(s'),  V_t = logsumexp_a Q_t
//   π_t(a|s) = exp(Q_t(s,a) - V_t(s))
//   D_0 = p0,  D_{t+1}(s') = Σ_{s,a} D_t(s) π_t(a|s) P(s'|s,a),  μ = Σ_{t<T} γ^t D_t
//
// Everything is computed in log space (rewards are never exponentiated), so
// any finite reward gives finite values, policies and visitations.

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include "intent/irl/deterministic_sweeps.hpp"
#include "intent/irl/sweep_kernels.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::irl {

/// Rewards on states, r ∈ R^S, or on state-action pairs, r ∈ R^{A·S} (index a·S + s).
enum class RewardKind { State, StateAction };

inline constexpr int kMaxBatch = 65536;
inline constexpr int kMaxThreads = 256;

struct SolverOptions {
  RewardKind reward = RewardKind::State;
  /// B >= 1 rewards solved together in one sweep over the shared transitions.
  int batch = 1;
  /// OpenMP threads for the sweeps, [1, kMaxThreads]. Results are bit-identical for any count.
  int threads = 1;
  /// The most memory the solver's values, visitation and successor weights may take, > 0; a larger
  /// MDP × batch is refused rather than a bad_alloc. The policy cache is not counted: it is bounded by
  /// policy_cache_bytes, and left out (the policy recomputed) when it would need more.
  double max_bytes = 64.0 * (1ull << 30);
  /// The time-indexed policy π_t (T·A·S·B doubles) is stored when it fits in
  /// this many bytes, and otherwise recomputed from the stored V on the forward
  /// pass (one more sparse sweep, far less memory).
  std::size_t policy_cache_bytes = std::size_t{256} << 20;
  /// The backward sweeps read P as blocks of all actions of a state when the
  /// actions share successors (detail::ActionBlockMatrix: a gradient ~20%
  /// faster on the reference gridworld); false, or actions that reach
  /// different states: one row per (state, action). Results agree to rounding.
  bool action_blocks = true;
  /// When every action leads to one state with probability 1 (grid and sprite task MDPs), the
  /// backward sweeps store only the successor of each (state, action), fuse Q, the softmax over
  /// actions and the policy's store into one pass, and with state rewards take one exp per successor
  /// state instead of one per (state, action) (detail::DeterministicSweeps, DESIGN §2); false: the
  /// general sparse path. Results agree to rounding (tested to 1e-12).
  bool deterministic_kernel = true;

  /// Throws intent::Error naming the first field out of range: reward not a RewardKind, batch outside
  /// [1, kMaxBatch], threads outside [1, kMaxThreads], max_bytes not positive.
  void validate() const;
};

/// The code a solver's sweeps run, as SoftBellmanSolver::paths() reports it (tests and benchmarks read it
/// to know which branch they measured).
struct SolverPaths {
  /// How the backward sweeps read P: the deterministic kernel (successors only), blocks of all actions
  /// of a state, or one row per (state, action).
  enum class Backup { Deterministic, ActionBlocks, Rows } backup = Backup::Rows;
  /// π_t is recomputed from the successor weights wherever it is read (deterministic kernel, state
  /// rewards, a policy that would be over 8 MiB or not cached).
  bool policy_from_weights = false;
  /// Steps t of the last solve() whose backup took the successor weights (the others: the per-state
  /// backup, their values spreading too far); 0 without weights.
  int weighted_steps = 0;
  /// The policy cache π_t is allocated: from construction, or (with policy_from_weights) lazily at the
  /// first step whose values spread too far for the weights.
  bool policy_cached = false;
};

/// The instruction set the sweeps' loops run in: "native" in a build for its own machine (INTENT_MARCH
/// native), else the -march of the variant chosen for this CPU ("x86-64-v2", "x86-64-v3", "x86-64-v4"),
/// or the one the environment's INTENT_SWEEP_ISA names. Throws intent::Error when INTENT_SWEEP_ISA names
/// a variant this build lacks or this CPU cannot run.
const char* sweep_instruction_set();

/// One row per batch item: [B × n], row-major.
using BatchMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The soft-Bellman solver for one MDP. Construction allocates every array the
/// sweeps use; solve() and hvp() allocate nothing (hvp's tangent arrays are
/// allocated on its first call, and on a deterministic MDP the policy cache on
/// the first solve whose values spread too far for the kernel's weights).
/// Not thread-safe: one solver per thread.
class SoftBellmanSolver {
 public:
  /// Keeps a reference to `mdp` (which must be valid, see worlds::validate_mdp,
  /// and outlive the solver). Throws intent::Error as options.validate() does,
  /// or naming "horizon" when the values, visitation and weights would need
  /// more than `options.max_bytes`.
  explicit SoftBellmanSolver(const worlds::TabularMdp& mdp, const SolverOptions& options = {});

  int batch() const { return B_; }
  int n_states() const { return S_; }
  int n_actions() const { return A_; }
  int horizon() const { return T_; }
  /// S for state rewards, A·S for state-action rewards.
  int reward_size() const { return R_; }
  const worlds::TabularMdp& mdp() const { return mdp_; }
  /// The code the sweeps run, and what the last solve() chose step by step.
  SolverPaths paths() const;

  /// Runs the backward and forward passes for `rewards` [B × R] from start
  /// distributions `start` [B × S] (each row non-negative, summing to 1).
  /// Throws intent::Error when a shape is wrong or a reward is NaN or infinite.
  void solve(const BatchMatrix& rewards, const BatchMatrix& start);

  /// [B]: Σ_s start(s) V_0(s), the log-partition term of the MaxEnt loss.
  const Eigen::VectorXd& start_value() const { return start_value_; }
  /// [B × R]: μ, the discounted expected visitation of states (or state-action pairs).
  const BatchMatrix& visitation() const { return visitation_; }
  /// V_t(s) of batch item b, t in [0, T].
  double value(int b, int t, int s) const { return V_[(static_cast<std::size_t>(t) * S_ + s) * B_ + b]; }
  /// Whether solve() has run: before it, start_value, visitation and value hold no solution.
  bool solved() const { return solved_; }
  /// log π_t(a|s) of batch item b, t in [0, T), computed exactly as Q_t - V_t
  /// (so it stays finite where π_t underflows to 0). Throws intent::Error
  /// (field `solve`) before any solve().
  double log_policy(int b, int t, int s, int a) const;
  /// π_t(a|s) of batch item b for all states and actions: [A × S], (a, s).
  /// Throws intent::Error (field `solve`) before any solve().
  Eigen::MatrixXd policy(int b, int t) const;

  /// H·v = d/dε μ(r + ε v), exactly (forward-mode through both passes), for
  /// each batch item at the rewards and starts of the last solve():
  /// `tangents` [B × R] → `out` [B × R]. Throws intent::Error (field `tangents`) before any solve().
  void hvp(const BatchMatrix& tangents, BatchMatrix* out);

 private:
  using Buffer = std::vector<double, detail::CacheLineAllocator<double>>;
  // Per-thread tile scratch, [A × tile] each.
  struct TileScratch {
    Buffer q, pi, dq, dpi;
  };
  // Runs f(i) for i in [0, n) over the threads (in this thread when there is one).
  template <class F>
  void parallel_for(int n, F&& f) const;
  // Runs f(s0, s1, scratch) for every tile [s0, s1) of states, over the threads.
  // Tiles do not depend on the thread count, so neither do the results.
  template <class F>
  void for_each_tile(F&& f);
  // Runs f(begin, end) for every block [begin, end) of destination states (fixed blocks), over the threads:
  // the forward passes' gathers into D_{t+1}.
  template <class F>
  void for_each_row_block(F&& f) const;
  // Step t of the forward passes steps D from the successor weights alone (policy_from_weights_ and a
  // step that took the weights).
  bool policy_free(int t) const { return policy_from_weights_ && weighted_at_[t]; }
  // Q_t (or dQ_t, given tangents and dV) on states [s0, s1), all actions: [A × len].
  void tile_action_values(const double* r, const double* v_next, int s0, int s1, double* q) const;
  // π_t on a tile: the stored one (stride S·B) or recomputed into scratch (stride len).
  const double* tile_policy(int t, int s0, int s1, TileScratch& scratch, std::size_t* stride) const;
  // dπ_t on a tile, after the HVP's backward pass: the stored one (stride S·B) or recomputed into
  // scratch.dpi (stride len) from π_t on the tile (`pi`, `stride`) and the stored dV.
  const double* tile_tangent_policy(int t, int s0, int s1, const double* pi, std::size_t stride, TileScratch& scratch,
                                    std::size_t* dstride) const;
  // solve()'s passes: soft value iteration from V_T = 0 (the policy, the weights, Σ start V_0), then the
  // visitation D_t and μ.
  void backward_pass();
  void forward_pass();
  // hvp()'s: dV_t (and dπ_t where stored), then (D, dD)_t and dμ.
  void tangent_backward_pass();
  void tangent_forward_pass();
  // D_{t+1} = P^T w, for `width` interleaved columns.
  void propagate(const double* w, int width, double* d_next) const;
  // With policy_from_weights_, forward step t at a step with successor weights: μ += γ^t D_t, then
  // D_{t+1} from w_t and 1 / Z_t alone (DeterministicSweeps::weighted_forward), into d_.
  void weighted_forward_step(int t, double discount);
  // With policy_from_weights_, the HVP's steps t with successor weights, policy-free: dV_t from w_t ⊙ dV_{t+1} and 1 /
  // Z_t (DeterministicSweeps::weighted_tangent_backup); dμ += γ^t dD_t, then (D, dD)_{t+1}
  // (DeterministicSweeps::weighted_tangent_forward).
  void weighted_tangent_backup_step(int t);
  void weighted_tangent_forward_step(int t, double discount);

  const worlds::TabularMdp& mdp_;
  // P for the backward sweeps: the successors alone when the MDP is deterministic
  // (SolverOptions::deterministic_kernel), else as blocks of all actions of a state when the actions share
  // successors (SolverOptions::action_blocks), else row a·S + s lists (s', P(s'|s,a)). Exactly one is set.
  std::optional<detail::DeterministicSweeps> P_det_;
  std::optional<detail::ActionBlockMatrix> P_blocks_;
  std::optional<detail::SweepMatrix> P_;
  detail::SweepMatrix PT_;  ///< P^T: row s' lists (a·S + s, P(s'|s,a))
  int S_, A_, T_, B_, R_, threads_;
  double gamma_;
  int tile_states_;
  int n_tiles_;
  bool cache_policy_;
  bool cache_tangent_policy_;  ///< dπ_t stored by the HVP's backward pass (else recomputed on its forward pass)
  bool solved_ = false;
  std::vector<TileScratch> scratch_;  ///< one per thread

  Buffer r_;           ///< [R × B]
  Buffer start_;       ///< [S × B]
  Buffer V_;           ///< [(T+1) × S × B]
  Buffer pi_;          ///< [T × A × S × B] when cached
  Buffer d_, d_next_;  ///< [S × B]
  Buffer w_;           ///< [A × S × B]: D_t(s) π_t(a|s)
  Buffer mu_;          ///< [R × B]
  // The deterministic kernel with state rewards backs up the steps t whose values the weights can take
  // (weighted_at_[t]) from one exp per successor; with policy_from_weights_, π_t(a|s) = w_t(succ(s, a)) / Z_t(s)
  // is recomputed where it is used instead of stored.
  bool policy_from_weights_ = false;
  Buffer shift_;                   ///< [B]: the weights' shift of the current step
  Buffer weights_;                 ///< [T × S × B]: w_t with policy_from_weights_, else [S × B] of one step
  Buffer inv_z_;                   ///< 1 / Z_t, the same shape
  std::vector<bool> weighted_at_;  ///< [T]; empty without weights
  Eigen::VectorXd start_value_;
  BatchMatrix visitation_;

  // Tangent arrays for hvp(), allocated on first use.
  Buffer v_;               ///< [R × B]
  Buffer dV_;              ///< [(T+1) × S × B]
  Buffer dpi_;             ///< [T × A × S × B] when cache_tangent_policy_
  Buffer dd2_, dd2_next_;  ///< [S × 2B]: (D_t, dD_t) interleaved per state
  Buffer w2_;              ///< [A × S × 2B]: (W_t, dW_t)
  Buffer dmu_;             ///< [R × B]
};

}  // namespace intent::irl
