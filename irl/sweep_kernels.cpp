#include "irl/sweep_kernels.hpp"

#include <algorithm>

#include <Eigen/Core>

namespace intent::irl::detail {
namespace {

using ArrayMap = Eigen::Map<Eigen::ArrayXd>;
using ConstArrayMap = Eigen::Map<const Eigen::ArrayXd>;
constexpr std::size_t kChunk = 512;

// Fixed width W keeps the accumulators in registers; W == 0 is the general
// case. `value(k)` reads the k-th stored value. The base row wraps with a
// counter: a modulo per row would cost more than the row's arithmetic.
template <int W, class Value>
void gather_impl(const std::int64_t* row_ptr, const std::int32_t* col, Value value, const double* x, int width,
                 double scale, const double* base, int base_rows, int begin, int end, double* y) {
  int base_row = begin % base_rows;
  for (int i = begin; i < end; ++i) {
    double* out = y + static_cast<std::size_t>(i - begin) * width;
    const double* b = base ? base + static_cast<std::size_t>(base_row) * width : nullptr;
    if (++base_row == base_rows) base_row = 0;
    if constexpr (W > 0) {
      double acc[W] = {};
      for (std::int64_t k = row_ptr[i]; k < row_ptr[i + 1]; ++k) {
        const double p = value(k);
        const double* xc = x + static_cast<std::size_t>(col[k]) * W;
        for (int j = 0; j < W; ++j) acc[j] += p * xc[j];
      }
      for (int j = 0; j < W; ++j) out[j] = (b ? b[j] : 0.0) + scale * acc[j];
    } else {
      std::fill(out, out + width, 0.0);
      for (std::int64_t k = row_ptr[i]; k < row_ptr[i + 1]; ++k) {
        const double p = value(k);
        const double* xc = x + static_cast<std::size_t>(col[k]) * width;
        for (int j = 0; j < width; ++j) out[j] += p * xc[j];
      }
      for (int j = 0; j < width; ++j) out[j] = (b ? b[j] : 0.0) + scale * out[j];
    }
  }
}

template <class Value>
void gather_width(const std::int64_t* row_ptr, const std::int32_t* col, Value value, const double* x, int width,
                  double scale, const double* base, int base_rows, int begin, int end, double* y) {
  switch (width) {
    case 1: return gather_impl<1>(row_ptr, col, value, x, width, scale, base, base_rows, begin, end, y);
    case 2: return gather_impl<2>(row_ptr, col, value, x, width, scale, base, base_rows, begin, end, y);
    case 4: return gather_impl<4>(row_ptr, col, value, x, width, scale, base, base_rows, begin, end, y);
    case 8: return gather_impl<8>(row_ptr, col, value, x, width, scale, base, base_rows, begin, end, y);
    case 16: return gather_impl<16>(row_ptr, col, value, x, width, scale, base, base_rows, begin, end, y);
    default: return gather_impl<0>(row_ptr, col, value, x, width, scale, base, base_rows, begin, end, y);
  }
}

}  // namespace

SweepMatrix::SweepMatrix(const worlds::SparseRows& m) : n_rows_(m.n_rows), row_ptr_(m.row_ptr), col_(m.col) {
  // Measured on the reference gridworld: the table wins ~20% once the matrix
  // is far larger than the caches (N = 512) and loses ~25% while it fits (N = 32),
  // where the extra dependent load is what costs.
  constexpr std::size_t kTableAboveBytes = std::size_t{8} << 20;
  if (m.value.size() * (sizeof(double) + sizeof(std::int32_t)) <= kTableAboveBytes) {
    value_ = m.value;
    return;
  }
  std::vector<double> distinct(m.value);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() > 256) {
    value_ = m.value;
    return;
  }
  table_ = std::move(distinct);
  index_.resize(m.value.size());
  for (std::size_t k = 0; k < m.value.size(); ++k)
    index_[k] = static_cast<std::uint8_t>(std::lower_bound(table_.begin(), table_.end(), m.value[k]) - table_.begin());
}

void SweepMatrix::gather(const double* x, int width, double scale, const double* base, int base_rows, int begin,
                         int end, double* y) const {
  if (!index_.empty()) {
    const std::uint8_t* index = index_.data();
    const double* table = table_.data();
    gather_width(row_ptr_.data(), col_.data(), [=](std::int64_t k) { return table[index[k]]; }, x, width, scale, base,
                 base_rows, begin, end, y);
  } else {
    const double* value = value_.data();
    gather_width(row_ptr_.data(), col_.data(), [=](std::int64_t k) { return value[k]; }, x, width, scale, base,
                 base_rows, begin, end, y);
  }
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
