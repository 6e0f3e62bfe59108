#pragma once
// The kernels every sweep of the soft-Bellman solver is made of: a batched
// sparse gather over a range of rows, and a numerically stable softmax over
// actions. Internal to irl/; single-threaded (the solver threads over tiles).
// Their loops run in the instruction set chosen at load time (sweep_loops.hpp).
//
// Arrays are "batch-innermost": element (row, j) of a [rows × width] block is at
// row * width + j, so a gather loads `width` contiguous values per nonzero and
// a batch of rewards costs one pass over the sparse structure.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "intent/irl/sweep_loops.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::irl::detail {

/// A sparse matrix laid out for gathers, in sliced ELLPACK form: rows in
/// slices of 8, each slice padded to its longest row and stored column-major
/// (entry k of all 8 rows together). A slice's rows then run in lock-step with
/// a fixed trip count, which vectorises across rows (AVX gathers) and removes
/// the branch mispredictions of rows of varying length. Padding entries are
/// (column 0, value 0) and add exactly +0, so every row sums its entries in
/// column order starting from 0, as a plain CSR loop would.
///
/// When the matrix is far larger than the caches and has at most 256 distinct
/// values (typical: a gridworld's transitions take a handful), each value is
/// stored as a one-byte index into a table of them, cutting the bytes read per
/// entry from 12 to 5: large sweeps are bound by those reads. The values are
/// unchanged, so results are bit-identical either way.
class SweepMatrix {
 public:
  static constexpr int kSlice = SlicedRowsView::kSlice;

  explicit SweepMatrix(const worlds::SparseRows& m);

  /// For rows i in [begin, end) and j < width:
  ///   y[(i - begin) · width + j] = base(i mod base_rows, j) + scale · Σ_k value_k · x(col_k, j)
  /// base may be null (then 0).
  void gather(const double* x, int width, double scale, const double* base, int base_rows, int begin, int end,
              double* y) const;

  bool uses_value_table() const { return !index_.empty(); }

 private:
  int n_rows_;
  std::vector<std::int64_t> slice_ptr_;  ///< first entry of each slice; slice s holds (ptr[s+1] - ptr[s]) / 8 per row
  std::vector<std::int32_t> col_;
  std::vector<double> value_;        ///< when not tabled
  std::vector<std::uint8_t> index_;  ///< when tabled
  std::vector<double> table_;        ///< distinct values, when tabled
};

/// P with the A actions of a state as one block: per state, the union of the
/// states its actions lead to (K of them) and a [K × A] table of
/// probabilities, for slices of 8 states in lock-step. One index read and one
/// gather of x(s') then serve A multiply-adds instead of one: on MDPs whose
/// actions share successors (slip and noise models: a gridworld's 5 actions
/// reach the same 5 cells) the backward sweeps cost less than with SweepMatrix
/// (measured on the reference gridworld: a gradient ~20% faster at N = 32 and
/// 128). Missing (action, successor) pairs are stored as 0.0 and add exactly +0.
/// The same blocks for P^T (the forward sweep: A loads from the action-major
/// weights per index) were measured slower than SweepMatrix, so P^T keeps rows.
///
/// Values are tabled (one byte each) exactly when SweepMatrix would table them:
/// far larger than the caches and at most 256 distinct probabilities.
class ActionBlockMatrix {
 public:
  static constexpr int kSlice = SlicedRowsView::kSlice;

  /// The blocks of `transitions` (rows a·S + s, S = n_states, A = n_actions), or nothing when they
  /// would hold more than 1.5× its entries (actions that reach different states, e.g. a deterministic
  /// gridworld, where SweepMatrix is the better layout).
  static std::optional<ActionBlockMatrix> build(const worlds::SparseRows& transitions, int n_states, int n_actions);

  /// For states s in [begin, end), actions a < A and j < width, with len = (end - begin) · width:
  ///   y[a · len + (s - begin) · width + j] = base(row, j) + scale · Σ_s' P(s'|s,a) · x(s', j)
  /// where row = s when base_rows == S (state rewards) and a·S + s when base_rows == A·S; base may be null (then 0).
  void gather(const double* x, int width, double scale, const double* base, int base_rows, int begin, int end,
              double* y) const;

 private:
  ActionBlockMatrix() = default;

  int S_ = 0, A_ = 0;
  std::vector<std::int64_t> slice_ptr_;  ///< first slot of each slice; slot k of lane l at (ptr + k)·8 + l
  std::vector<std::int32_t> col_;        ///< [slots × 8]: the successor of the slot
  std::vector<double> value_;            ///< [slots × A × 8]: (slot k, action a, lane l) at ((ptr + k)·A + a)·8 + l
  std::vector<std::uint8_t> index_;      ///< the same, as indices into table_, when tabled
  std::vector<double> table_;
};

/// For n columns i of the A rows q[a·q_stride + i]:
///   v[i] = log Σ_a exp(q[a·q_stride + i]),  pi[a·pi_stride + i] = exp(q[a·q_stride + i] - v[i]),
/// without overflow for any finite q. pi may alias q when the strides agree.
void softmax_over_actions(const double* q, std::size_t q_stride, int A, std::size_t n, double* v, double* pi,
                          std::size_t pi_stride);

/// pi[a·n + i] = exp(q[a·n + i] - v[i]): the policy from stored values.
void policy_from_values(const double* q, const double* v, int A, std::size_t n, double* pi);

}  // namespace intent::irl::detail
