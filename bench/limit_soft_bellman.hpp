#pragma once
// The limit reference of `intent bench solver`: one state reward, soft value
// iteration + visitation and nothing else, written the way a one-off kernel for
// this hardware would be. P and P^T are stored column-major ELL (entry k of
// every row together, rows padded to one length) so that each sweep is K
// contiguous gather-FMA passes over all rows, which vectorise; the policy of
// every step is stored; the exp/log loops are compiled with -Ofast so that they
// vectorise too (glibc's libmvec). It has no batch, no threads, no HVP, no
// state-action rewards, no tiling and no checks, which is what makes it a
// ceiling rather than a competitor: the solver is measured against it in the
// same process.

#include <cstdint>
#include <vector>

#include "worlds/mdp.hpp"

namespace intent::bench {

class LimitSoftBellman {
 public:
  /// Copies the transitions of `mdp` (valid, see worlds::validate_mdp) and allocates every array:
  /// T·A·S doubles for the policy.
  explicit LimitSoftBellman(const worlds::TabularMdp& mdp);

  /// μ [S] = Σ_{t<T} γ^t D_t for the state reward `r` [S] from `p0` [S]; returns Σ_s p0(s) V_0(s).
  double visitation(const double* r, const double* p0, double* mu);

 private:
  // A sparse matrix as K columns of (index, value) over all rows: row i's entry k at k·rows + i.
  struct Ell {
    int rows = 0, K = 0;
    std::vector<std::int32_t> col;
    std::vector<double> value;
  };
  static Ell to_ell(const worlds::SparseRows& m);
  // y[i] = Σ_k value(k, i) · x[col(k, i)] for every row i (y is overwritten).
  static void gather(const Ell& m, const double* x, double* y);

  int S_, A_, T_;
  double gamma_;
  Ell P_, PT_;                      ///< P: rows a·S + s; P^T: rows s', columns a·S + s
  std::vector<double> v_, v_next_;  ///< [S]
  std::vector<double> q_, w_;       ///< [A × S]
  std::vector<double> sum_;         ///< [S]
  std::vector<double> pi_;          ///< [T × A × S]
  std::vector<double> d_;           ///< [S]
};

}  // namespace intent::bench
