#include "intent/irl/sweep_kernels.hpp"

#include <algorithm>

#include "intent/irl/sweep_loops.hpp"

namespace intent::irl::detail {
namespace {

// Stores `values` as one-byte indices into a table of the distinct ones, and
// returns true, when the matrix they belong to takes more than 8 MiB
// (`matrix_bytes`) and they hold at most 256 distinct values. Measured on the
// reference gridworld: the table wins ~20% once the matrix is far larger than
// the caches (N = 512) and loses ~25% while it fits (N = 32), where the extra
// dependent load is what costs.
bool tabulate(const std::vector<double>& values, std::size_t matrix_bytes, std::vector<std::uint8_t>* index,
              std::vector<double>* table) {
  constexpr std::size_t kTableAboveBytes = std::size_t{8} << 20;
  if (matrix_bytes <= kTableAboveBytes) return false;
  std::vector<double> distinct = values;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() > 256) return false;
  *table = std::move(distinct);
  index->resize(values.size());
  for (std::size_t k = 0; k < values.size(); ++k)
    (*index)[k] = static_cast<std::uint8_t>(std::lower_bound(table->begin(), table->end(), values[k]) - table->begin());
  return true;
}

}  // namespace

SweepMatrix::SweepMatrix(const worlds::SparseRows& m) : n_rows_(m.n_rows) {
  constexpr int L = kSlice;
  const int n_slices = (n_rows_ + L - 1) / L;
  slice_ptr_.assign(static_cast<std::size_t>(n_slices) + 1, 0);
  for (int s = 0; s < n_slices; ++s) {
    std::int64_t longest = 0;
    for (int r = s * L; r < std::min(n_rows_, (s + 1) * L); ++r)
      longest = std::max(longest, m.row_ptr[r + 1] - m.row_ptr[r]);
    slice_ptr_[s + 1] = slice_ptr_[s] + longest * L;
  }
  col_.assign(slice_ptr_.back(), 0);
  std::vector<double> values(slice_ptr_.back(), 0.0);
  for (int r = 0; r < n_rows_; ++r) {
    const int s = r / L, lane = r % L;
    for (std::int64_t k = 0; k < m.row_ptr[r + 1] - m.row_ptr[r]; ++k) {
      col_[slice_ptr_[s] + k * L + lane] = m.col[m.row_ptr[r] + k];
      values[slice_ptr_[s] + k * L + lane] = m.value[m.row_ptr[r] + k];
    }
  }
  if (!tabulate(values, values.size() * (sizeof(double) + sizeof(std::int32_t)), &index_, &table_))
    value_ = std::move(values);
}

void SweepMatrix::gather(const double* x, int width, double scale, const double* base, int base_rows, int begin,
                         int end, double* y) const {
  const SlicedRowsView view{slice_ptr_.data(), col_.data(), index_.empty() ? value_.data() : nullptr,
                            index_.empty() ? nullptr : index_.data(), table_.data()};
  sweep_loops().sliced_gather(view, x, width, scale, base, base_rows, begin, end, y);
}

std::optional<ActionBlockMatrix> ActionBlockMatrix::build(const worlds::SparseRows& m, int n_states, int n_actions) {
  constexpr int L = kSlice;
  const int S = n_states, A = n_actions;
  // Per state, the union of its actions' successors, in increasing order.
  std::vector<std::vector<std::int32_t>> successors(S);
  for (int s = 0; s < S; ++s) {
    std::vector<std::int32_t>& u = successors[s];
    for (int a = 0; a < A; ++a)
      for (std::int64_t k = m.row_ptr[a * S + s]; k < m.row_ptr[a * S + s + 1]; ++k) u.push_back(m.col[k]);
    std::sort(u.begin(), u.end());
    u.erase(std::unique(u.begin(), u.end()), u.end());
  }
  ActionBlockMatrix b;
  b.S_ = S, b.A_ = A;
  const int n_slices = (S + L - 1) / L;
  b.slice_ptr_.assign(static_cast<std::size_t>(n_slices) + 1, 0);
  for (int sl = 0; sl < n_slices; ++sl) {
    std::size_t longest = 0;
    for (int s = sl * L; s < std::min(S, (sl + 1) * L); ++s) longest = std::max(longest, successors[s].size());
    b.slice_ptr_[sl + 1] = b.slice_ptr_[sl] + static_cast<std::int64_t>(longest);
  }
  const std::int64_t slots = b.slice_ptr_.back();
  if (static_cast<double>(slots) * L * A > 1.5 * static_cast<double>(m.nnz())) return std::nullopt;
  b.col_.assign(static_cast<std::size_t>(slots) * L, 0);
  std::vector<double> values(static_cast<std::size_t>(slots) * A * L, 0.0);
  for (int s = 0; s < S; ++s) {
    const int sl = s / L, lane = s % L;
    const std::vector<std::int32_t>& u = successors[s];
    for (std::size_t k = 0; k < u.size(); ++k) b.col_[(b.slice_ptr_[sl] + k) * L + lane] = u[k];
    for (int a = 0; a < A; ++a)
      for (std::int64_t e = m.row_ptr[a * S + s]; e < m.row_ptr[a * S + s + 1]; ++e) {
        const std::size_t k = std::lower_bound(u.begin(), u.end(), m.col[e]) - u.begin();
        values[((b.slice_ptr_[sl] + k) * A + a) * L + lane] = m.value[e];
      }
  }
  if (!tabulate(values, values.size() * sizeof(double) + b.col_.size() * sizeof(std::int32_t), &b.index_, &b.table_))
    b.value_ = std::move(values);
  return b;
}

void ActionBlockMatrix::gather(const double* x, int width, double scale, const double* base, int base_rows, int begin,
                               int end, double* y) const {
  const ActionBlocksView view{S_,
                              A_,
                              slice_ptr_.data(),
                              col_.data(),
                              index_.empty() ? value_.data() : nullptr,
                              index_.empty() ? nullptr : index_.data(),
                              table_.data()};
  sweep_loops().block_gather(view, x, width, scale, base, base_rows, begin, end, y);
}

void softmax_over_actions(const double* q, std::size_t q_stride, int A, std::size_t n, double* v, double* pi,
                          std::size_t pi_stride) {
  sweep_loops().softmax_over_actions(q, q_stride, A, n, v, pi, pi_stride);
}

void policy_from_values(const double* q, const double* v, int A, std::size_t n, double* pi) {
  sweep_loops().policy_from_values(q, v, A, n, pi);
}

}  // namespace intent::irl::detail
