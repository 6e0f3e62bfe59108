#include "intent/irl/sweep_kernels.hpp"

#include <algorithm>
#include <type_traits>

#include <Eigen/Core>

namespace intent::irl::detail {
namespace {

using ArrayMap = Eigen::Map<Eigen::ArrayXd>;
using ConstArrayMap = Eigen::Map<const Eigen::ArrayXd>;
constexpr std::size_t kChunk = 512;

// One slice: rows r0 .. r0+7 with K entries each, entry (k, lane) at off + k·8 + lane.
// Lanes [l0, l1) are wanted; their outputs go to out + (lane - l0)·width.
// W > 0 fixes the width at compile time (W == 0: runtime `width`).
template <int W, class Value>
inline void gather_slice(Value value, const std::int32_t* col, std::int64_t off, int K, const double* x, int width,
                         double scale, const double* base, int base_rows, int r0, int l0, int l1, double* out) {
  constexpr int L = SweepMatrix::kSlice;
  if constexpr (W == 1) {
    double acc[L] = {};
    for (int k = 0; k < K; ++k)
      for (int l = 0; l < L; ++l) acc[l] += value(off + k * L + l) * x[col[off + k * L + l]];
    int base_row = (r0 + l0) % base_rows;
    for (int l = l0; l < l1; ++l) {
      out[l - l0] = (base ? base[base_row] : 0.0) + scale * acc[l];
      if (++base_row == base_rows) base_row = 0;
    }
  } else {
    const int w = W > 0 ? W : width;
    int base_row = (r0 + l0) % base_rows;
    for (int l = l0; l < l1; ++l) {
      double* o = out + static_cast<std::size_t>(l - l0) * w;
      std::fill(o, o + w, 0.0);
      for (int k = 0; k < K; ++k) {
        const std::int64_t e = off + k * L + l;
        const double p = value(e);
        const double* xc = x + static_cast<std::size_t>(col[e]) * w;
        for (int j = 0; j < w; ++j) o[j] += p * xc[j];
      }
      const double* b = base ? base + static_cast<std::size_t>(base_row) * w : nullptr;
      for (int j = 0; j < w; ++j) o[j] = (b ? b[j] : 0.0) + scale * o[j];
      if (++base_row == base_rows) base_row = 0;
    }
  }
}

template <int W, class Value>
void gather_slices(Value value, const std::int64_t* slice_ptr, const std::int32_t* col, const double* x, int width,
                   double scale, const double* base, int base_rows, int begin, int end, double* y) {
  constexpr int L = SweepMatrix::kSlice;
  for (int s = begin / L; s * L < end; ++s) {
    const int r0 = s * L;
    const int l0 = std::max(begin, r0) - r0, l1 = std::min(end, r0 + L) - r0;
    const int K = static_cast<int>((slice_ptr[s + 1] - slice_ptr[s]) / L);
    gather_slice<W>(value, col, slice_ptr[s], K, x, width, scale, base, base_rows, r0, l0, l1,
                    y + static_cast<std::size_t>(r0 + l0 - begin) * width);
  }
}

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

// Calls f(std::integral_constant<int, W>) with W the width for the common widths (0: any other), so that
// the kernels' inner loops have a compile-time trip count.
template <class F>
void dispatch_width(int width, F&& f) {
  switch (width) {
    case 1:
      return f(std::integral_constant<int, 1>{});
    case 2:
      return f(std::integral_constant<int, 2>{});
    case 4:
      return f(std::integral_constant<int, 4>{});
    case 8:
      return f(std::integral_constant<int, 8>{});
    case 16:  // (D, dD) of a batch of 8 in the HVP's forward pass
      return f(std::integral_constant<int, 16>{});
    default:
      return f(std::integral_constant<int, 0>{});
  }
}

// f(value) with value(k) the k-th stored value of a matrix: from `index` into `table` when tabled (see
// tabulate), else `value`.
template <class F>
void with_values(const std::vector<double>& value, const std::vector<std::uint8_t>& index,
                 const std::vector<double>& table, F&& f) {
  if (!index.empty()) {
    const std::uint8_t* i = index.data();
    const double* t = table.data();
    f([=](std::int64_t k) { return t[i[k]]; });
  } else {
    const double* v = value.data();
    f([=](std::int64_t k) { return v[k]; });
  }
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
  with_values(value_, index_, table_, [&](auto value) {
    dispatch_width(width, [&](auto w) {
      gather_slices<decltype(w)::value>(value, slice_ptr_.data(), col_.data(), x, width, scale, base, base_rows, begin,
                                        end, y);
    });
  });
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

// Lock-step accumulators for width 1 hold A × 8 doubles on the stack; more actions take the per-lane path.
constexpr int kLockStepActions = 16;

template <int W, class Value>
void ActionBlockMatrix::gather_with(Value value, const double* x, int runtime_width, double scale, const double* base,
                                    int base_rows, int begin, int end, double* y) const {
  constexpr int L = kSlice;
  const int width = W > 0 ? W : runtime_width;
  const int A = A_;
  const std::size_t len = static_cast<std::size_t>(end - begin) * width;
  const bool state_base = base_rows == S_;
  for (int sl = begin / L; sl * L < end; ++sl) {
    const int r0 = sl * L;
    const int l0 = std::max(begin, r0) - r0, l1 = std::min(end, r0 + L) - r0;
    const std::int64_t k0 = slice_ptr_[sl], k1 = slice_ptr_[sl + 1];
    if (W == 1 && A <= kLockStepActions) {
      alignas(64) double acc[kLockStepActions * L] = {};
      for (std::int64_t k = k0; k < k1; ++k) {
        const std::int32_t* c = col_.data() + k * L;
        double xv[L];
        for (int l = 0; l < L; ++l) xv[l] = x[c[l]];
        for (int a = 0; a < A; ++a)
          for (int l = 0; l < L; ++l) acc[a * L + l] += value((k * A + a) * L + l) * xv[l];
      }
      for (int a = 0; a < A; ++a)
        for (int l = l0; l < l1; ++l) {
          const int s = r0 + l;
          const double b = base ? base[state_base ? s : static_cast<std::size_t>(a) * S_ + s] : 0.0;
          y[a * len + (s - begin)] = b + scale * acc[a * L + l];
        }
      continue;
    }
    for (int l = l0; l < l1; ++l) {
      const int s = r0 + l;
      for (int a = 0; a < A; ++a) std::fill_n(y + a * len + static_cast<std::size_t>(s - begin) * width, width, 0.0);
      for (std::int64_t k = k0; k < k1; ++k) {
        const double* xc = x + static_cast<std::size_t>(col_[k * L + l]) * width;
        for (int a = 0; a < A; ++a) {
          const double p = value((k * A + a) * L + l);
          double* o = y + a * len + static_cast<std::size_t>(s - begin) * width;
          for (int j = 0; j < width; ++j) o[j] += p * xc[j];
        }
      }
      for (int a = 0; a < A; ++a) {
        double* o = y + a * len + static_cast<std::size_t>(s - begin) * width;
        const double* b =
            base ? base + (state_base ? s : static_cast<std::size_t>(a) * S_ + s) * static_cast<std::size_t>(width)
                 : nullptr;
        for (int j = 0; j < width; ++j) o[j] = (b ? b[j] : 0.0) + scale * o[j];
      }
    }
  }
}

void ActionBlockMatrix::gather(const double* x, int width, double scale, const double* base, int base_rows, int begin,
                               int end, double* y) const {
  with_values(value_, index_, table_, [&](auto value) {
    dispatch_width(width, [&](auto w) {
      gather_with<decltype(w)::value>(value, x, width, scale, base, base_rows, begin, end, y);
    });
  });
}

void softmax_over_actions(const double* q, std::size_t q_stride, int A, std::size_t n, double* v, double* pi,
                          std::size_t pi_stride) {
  alignas(64) double max_buf[kChunk];
  alignas(64) double sum_buf[kChunk];
  for (std::size_t i0 = 0; i0 < n; i0 += kChunk) {
    const Eigen::Index len = static_cast<Eigen::Index>(std::min(kChunk, n - i0));
    ArrayMap m(max_buf, len);
    ArrayMap sum(sum_buf, len);
    m = ConstArrayMap(q + i0, len);
    for (int a = 1; a < A; ++a) m = m.max(ConstArrayMap(q + a * q_stride + i0, len));
    sum.setZero();
    for (int a = 0; a < A; ++a) {
      ArrayMap p(pi + a * pi_stride + i0, len);
      p = (ConstArrayMap(q + a * q_stride + i0, len) - m).exp();
      sum += p;
    }
    // sum >= 1 (the maximal action contributes exp(0)), so the log is finite.
    ArrayMap(v + i0, len) = m + sum.log();
    sum = sum.inverse();
    for (int a = 0; a < A; ++a) ArrayMap(pi + a * pi_stride + i0, len) *= sum;
  }
}

void policy_from_values(const double* q, const double* v, int A, std::size_t n, double* pi) {
  const Eigen::Index len = static_cast<Eigen::Index>(n);
  for (int a = 0; a < A; ++a) ArrayMap(pi + a * n, len) = (ConstArrayMap(q + a * n, len) - ConstArrayMap(v, len)).exp();
}

}  // namespace intent::irl::detail
