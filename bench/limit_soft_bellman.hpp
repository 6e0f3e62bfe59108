#pragma once
// The limit reference of `intent bench solver`: one state reward, soft value
// iteration + visitation and nothing else, written the way a one-off kernel for
// this hardware would be. P is stored per slice of 8 states in lock-step, each
// state with the union of its actions' successors and their probabilities for
// every action (one gather of V(s') serves all actions); the backward pass is
// K gather-FMA steps per slice, the forward pass scatters through the same
// blocks (no transpose); the policy of every step is stored; exp/log loops are
// compiled with -Ofast so that they vectorise (glibc's libmvec). It has no
// batch, no threads, no HVP, no state-action rewards, no tiling and no checks,
// which is what makes it a ceiling rather than a competitor: the solver is
// measured against it in the same process.

#include <cstdint>
#include <vector>

#include "intent/worlds/mdp.hpp"

namespace intent::bench {

class LimitSoftBellman {
 public:
  /// Copies the transitions of `mdp` (valid, see worlds::validate_mdp) and allocates every array:
  /// T·A·S doubles for the policy.
  explicit LimitSoftBellman(const worlds::TabularMdp& mdp);

  /// μ [S] = Σ_{t<T} γ^t D_t for the state reward `r` [S] from `p0` [S]; returns Σ_s p0(s) V_0(s).
  double visitation(const double* r, const double* p0, double* mu);

 private:
  static constexpr int kLanes = 8;
  static constexpr int kMaxActions = 16;

  int S_, A_, T_, slices_;
  double gamma_;
  std::vector<std::int64_t> slot_ptr_;  ///< first slot of each slice
  std::vector<std::int32_t> col_;       ///< [slots × 8]: successor of (slot, lane); padding: 0
  std::vector<double> value_;           ///< [slots × A × 8]: P(successor | state, a); padding: 0.0
  std::vector<double> r_, v_, v_next_;  ///< [slices × 8]
  std::vector<double> q_;               ///< [A × slices × 8]
  std::vector<double> sum_;             ///< [slices × 8]
  std::vector<double> pi_;              ///< [T × A × slices × 8]
  std::vector<double> d_, d_next_;      ///< [slices × 8]
};

}  // namespace intent::bench
