// The loops of the sweep kernels for any MDP (sweep_loops.hpp): the sparse gathers, the softmax over
// actions, the forward passes' weights and the hard backup, apart from the structures they read (which
// sweep_kernels.cpp builds), so that the build can compile them once per instruction set. This file
// and deterministic_loops.cpp are compiled with INTENT_SWEEP_ISA, the variant's namespace, and
// INTENT_SWEEP_ISA_NAME, its name; nothing they define lies outside that namespace (see
// sweep_loops.hpp on why).

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "intent/irl/sweep_loops.hpp"

// GCC 12 reports a false 'uninitialized' inside its own AVX-512 intrinsics when Eigen's log of a
// fixed-size packet is inlined (the same family of false positives CMakeLists.txt turns off).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <Eigen/Core>

#if !defined(INTENT_SWEEP_ISA) || !defined(INTENT_SWEEP_ISA_NAME)
#error "sweep_loops.cpp is compiled with INTENT_SWEEP_ISA and INTENT_SWEEP_ISA_NAME (intent/irl/CMakeLists.txt)"
#endif

namespace intent::irl::detail::INTENT_SWEEP_ISA {

extern const DeterministicLoops kDeterministicLoops;  // deterministic_loops.cpp

namespace {

// ---------------------------------------------------------------------------
// Sparse rows and action blocks (SweepMatrix, ActionBlockMatrix)
// ---------------------------------------------------------------------------

constexpr int kSlice = SlicedRowsView::kSlice;

// One slice: rows r0 .. r0+7 with K entries each, entry (k, lane) at off + k·8 + lane.
// Lanes [l0, l1) are wanted; their outputs go to out + (lane - l0)·width.
// W > 0 fixes the width at compile time (W == 0: runtime `width`).
template <int W, class Value>
inline void gather_slice(Value value, const std::int32_t* col, std::int64_t off, int K, const double* x, int width,
                         double scale, const double* base, int base_rows, int r0, int l0, int l1, double* out) {
  constexpr int L = kSlice;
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
  constexpr int L = kSlice;
  for (int s = begin / L; s * L < end; ++s) {
    const int r0 = s * L;
    const int l0 = std::max(begin, r0) - r0, l1 = std::min(end, r0 + L) - r0;
    const int K = static_cast<int>((slice_ptr[s + 1] - slice_ptr[s]) / L);
    gather_slice<W>(value, col, slice_ptr[s], K, x, width, scale, base, base_rows, r0, l0, l1,
                    y + static_cast<std::size_t>(r0 + l0 - begin) * width);
  }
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

// f(value) with value(k) the k-th stored value of a matrix: from `index` into `table` when tabled, else
// `value`.
template <class F>
void with_values(const double* value, const std::uint8_t* index, const double* table, F&& f) {
  if (index) {
    f([=](std::int64_t k) { return table[index[k]]; });
  } else {
    f([=](std::int64_t k) { return value[k]; });
  }
}

void sliced_gather(const SlicedRowsView& m, const double* x, int width, double scale, const double* base, int base_rows,
                   int begin, int end, double* y) {
  with_values(m.value, m.index, m.table, [&](auto value) {
    dispatch_width(width, [&](auto w) {
      gather_slices<decltype(w)::value>(value, m.slice_ptr, m.col, x, width, scale, base, base_rows, begin, end, y);
    });
  });
}

// Lock-step accumulators for width 1 hold A × 8 doubles on the stack; more actions take the per-lane path.
constexpr int kLockStepActions = 16;

template <int W, class Value>
void block_gather_with(const ActionBlocksView& m, Value value, const double* x, int runtime_width, double scale,
                       const double* base, int base_rows, int begin, int end, double* y) {
  constexpr int L = kSlice;
  const int width = W > 0 ? W : runtime_width;
  const int A = m.A, S = m.S;
  const std::size_t len = static_cast<std::size_t>(end - begin) * width;
  const bool state_base = base_rows == S;
  for (int sl = begin / L; sl * L < end; ++sl) {
    const int r0 = sl * L;
    const int l0 = std::max(begin, r0) - r0, l1 = std::min(end, r0 + L) - r0;
    const std::int64_t k0 = m.slice_ptr[sl], k1 = m.slice_ptr[sl + 1];
    if (W == 1 && A <= kLockStepActions) {
      alignas(64) double acc[kLockStepActions * L] = {};
      for (std::int64_t k = k0; k < k1; ++k) {
        const std::int32_t* c = m.col + k * L;
        double xv[L];
        for (int l = 0; l < L; ++l) xv[l] = x[c[l]];
        for (int a = 0; a < A; ++a)
          for (int l = 0; l < L; ++l) acc[a * L + l] += value((k * A + a) * L + l) * xv[l];
      }
      for (int a = 0; a < A; ++a)
        for (int l = l0; l < l1; ++l) {
          const int s = r0 + l;
          const double b = base ? base[state_base ? s : static_cast<std::size_t>(a) * S + s] : 0.0;
          y[a * len + (s - begin)] = b + scale * acc[a * L + l];
        }
      continue;
    }
    for (int l = l0; l < l1; ++l) {
      const int s = r0 + l;
      for (int a = 0; a < A; ++a) std::fill_n(y + a * len + static_cast<std::size_t>(s - begin) * width, width, 0.0);
      for (std::int64_t k = k0; k < k1; ++k) {
        const double* xc = x + static_cast<std::size_t>(m.col[k * L + l]) * width;
        for (int a = 0; a < A; ++a) {
          const double p = value((k * A + a) * L + l);
          double* o = y + a * len + static_cast<std::size_t>(s - begin) * width;
          for (int j = 0; j < width; ++j) o[j] += p * xc[j];
        }
      }
      for (int a = 0; a < A; ++a) {
        double* o = y + a * len + static_cast<std::size_t>(s - begin) * width;
        const double* b =
            base ? base + (state_base ? s : static_cast<std::size_t>(a) * S + s) * static_cast<std::size_t>(width)
                 : nullptr;
        for (int j = 0; j < width; ++j) o[j] = (b ? b[j] : 0.0) + scale * o[j];
      }
    }
  }
}

void block_gather(const ActionBlocksView& m, const double* x, int width, double scale, const double* base,
                  int base_rows, int begin, int end, double* y) {
  with_values(m.value, m.index, m.table, [&](auto value) {
    dispatch_width(width, [&](auto w) {
      block_gather_with<decltype(w)::value>(m, value, x, width, scale, base, base_rows, begin, end, y);
    });
  });
}

// ---------------------------------------------------------------------------
// The softmax over actions (the general backups)
// ---------------------------------------------------------------------------

// Columns go through exp and log 16 at a time (measured faster than 8 or 32, and than whole rows), the
// last block padded, so that every column takes the same (packet) code wherever its tile starts and
// ends: an Eigen expression over a whole row takes scalar code for a head and a tail that depend on the
// tile and rounds those columns otherwise (results would then depend on the thread count).
constexpr std::size_t kColumns = 16;
using Columns = Eigen::Array<double, kColumns, 1>;

// x[i .. i + count), count <= kColumns; the others 0.
inline Columns load_columns(const double* x, std::size_t i, std::size_t count) {
  if (count == kColumns) return Eigen::Map<const Columns>(x + i);
  Columns out = Columns::Zero();
  for (std::size_t c = 0; c < count; ++c) out[c] = x[i + c];
  return out;
}

inline void store_columns(const Columns& value, std::size_t i, std::size_t count, double* y) {
  if (count == kColumns) {
    Eigen::Map<Columns>(y + i) = value;
  } else {
    for (std::size_t c = 0; c < count; ++c) y[i + c] = value[c];
  }
}

void softmax_over_actions(const double* q, std::size_t q_stride, int A, std::size_t n, double* v, double* pi,
                          std::size_t pi_stride) {
  for (std::size_t i = 0; i < n; i += kColumns) {
    const std::size_t count = std::min(kColumns, n - i);
    Columns m = load_columns(q, i, count);
    for (int a = 1; a < A; ++a) m = m.max(load_columns(q + a * q_stride, i, count));
    Columns sum = Columns::Zero();
    for (int a = 0; a < A; ++a) {
      const Columns p = (load_columns(q + a * q_stride, i, count) - m).exp();
      store_columns(p, i, count, pi + a * pi_stride);
      sum += p;
    }
    // sum >= 1 (the maximal action contributes exp(0)), so the log is finite.
    store_columns(m + sum.log(), i, count, v);
    const Columns inverse = sum.inverse();
    for (int a = 0; a < A; ++a)
      store_columns(load_columns(pi + a * pi_stride, i, count) * inverse, i, count, pi + a * pi_stride);
  }
}

void policy_from_values(const double* q, const double* v, int A, std::size_t n, double* pi) {
  for (std::size_t i = 0; i < n; i += kColumns) {
    const std::size_t count = std::min(kColumns, n - i);
    const Columns value = load_columns(v, i, count);
    for (int a = 0; a < A; ++a) store_columns((load_columns(q + a * n, i, count) - value).exp(), i, count, pi + a * n);
  }
}

// ---------------------------------------------------------------------------
// The forward passes' weights and the hard backup (any MDP)
// ---------------------------------------------------------------------------

void forward_weights(const double* d, const double* pi, std::size_t pi_stride, int A, std::size_t len,
                     std::size_t w_stride, double discount, double* w, double* mu_s, double* mu_sa) {
  for (int a = 0; a < A; ++a) {
    double* wa = w + a * w_stride;
    const double* p = pi + a * pi_stride;
    for (std::size_t i = 0; i < len; ++i) wa[i] = d[i] * p[i];
    if (mu_sa)
      for (std::size_t i = 0; i < len; ++i) mu_sa[a * w_stride + i] += discount * wa[i];
  }
  if (!mu_sa)
    for (std::size_t i = 0; i < len; ++i) mu_s[i] += discount * d[i];
}

// BATCH > 0 fixes B at compile time (the width-1 solves of meta-training then vectorise over states).
template <int BATCH>
void tangent_weights_of(int batch, int A, int S, int s0, int s1, const double* dd2, const double* pi,
                        std::size_t stride, const double* dpi, std::size_t dstride, double* w2, double* dmu_sa,
                        double discount) {
  const int B = BATCH > 0 ? BATCH : batch;
  const std::size_t B2 = 2 * static_cast<std::size_t>(B);
  for (int a = 0; a < A; ++a) {
    const double* p = pi + a * stride;
    const double* dp = dpi + a * dstride;
    double* wa = w2 + static_cast<std::size_t>(a) * S * B2;
    for (int s = s0; s < s1; ++s) {
      const std::size_t local = static_cast<std::size_t>(s - s0) * B;
      const double* dd = dd2 + s * B2;
      double* w = wa + s * B2;
      for (int b = 0; b < B; ++b) {
        w[b] = dd[b] * p[local + b];
        w[B + b] = dd[B + b] * p[local + b] + dd[b] * dp[local + b];
      }
      if (dmu_sa)
        for (int b = 0; b < B; ++b) dmu_sa[(static_cast<std::size_t>(a) * S + s) * B + b] += discount * w[B + b];
    }
  }
}

void tangent_weights(int B, int A, int S, int s0, int s1, const double* dd2, const double* pi, std::size_t pi_stride,
                     const double* dpi, std::size_t dpi_stride, double* w2, double* dmu_sa, double discount) {
  if (B == 1) return tangent_weights_of<1>(B, A, S, s0, s1, dd2, pi, pi_stride, dpi, dpi_stride, w2, dmu_sa, discount);
  tangent_weights_of<0>(B, A, S, s0, s1, dd2, pi, pi_stride, dpi, dpi_stride, w2, dmu_sa, discount);
}

void greedy_backup(const CsrRowsView& P, int S, int A, const double* next, double* best, int* action) {
  // Action by action over all states (rows a·S .. a·S + S − 1 are contiguous in P), so that the rows
  // stream. A later action replaces the best only when strictly better, so ties go to the lowest index.
  for (int s = 0; s < S; ++s) best[s] = -HUGE_VAL;
  for (int a = 0; a < A; ++a) {
    const std::int64_t* row_ptr = P.row_ptr + static_cast<std::size_t>(a) * S;
    for (int s = 0; s < S; ++s) {
      double q = 0.0;
      for (std::int64_t k = row_ptr[s]; k < row_ptr[s + 1]; ++k) q += P.value[k] * next[P.col[k]];
      const bool better = q > best[s];
      best[s] = better ? q : best[s];
      action[s] = better ? a : action[s];
    }
  }
}
}  // namespace

extern const SweepLoops kLoops = {INTENT_SWEEP_ISA_NAME, sliced_gather,      block_gather,
                                  softmax_over_actions,  policy_from_values, forward_weights,
                                  tangent_weights,       greedy_backup,      &kDeterministicLoops};

}  // namespace intent::irl::detail::INTENT_SWEEP_ISA
