// The loops of the deterministic kernel (sweep_loops.hpp, DeterministicSweeps), apart from the
// successor lists they read (which deterministic_sweeps.cpp builds), compiled once per instruction set
// as sweep_loops.cpp is (its header says how and why).

#include <algorithm>
#include <cstring>

#include "intent/irl/sweep_loops.hpp"

// GCC 12 reports a false 'uninitialized' inside its own AVX-512 intrinsics when Eigen's log of a
// fixed-size packet is inlined (the same family of false positives CMakeLists.txt turns off).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <Eigen/Core>
#ifdef __AVX512F__
#include <immintrin.h>
#endif

#if !defined(INTENT_SWEEP_ISA)
#error "deterministic_loops.cpp is compiled with INTENT_SWEEP_ISA (intent/irl/CMakeLists.txt)"
#endif

namespace intent::irl::detail::INTENT_SWEEP_ISA {
namespace {

// Outputs are processed 8 at a time: one AVX-512 register of doubles, two of AVX2.
constexpr int L = 8;
using Lanes = Eigen::Array<double, L, 1>;

// How the outputs of a group map to (state, column): width 1 (lane l is state s0 + l), a width that
// is a multiple of 8 (one state, 8 consecutive columns: contiguous loads) or any other width.
enum class Layout { One, Rows, Any };

// The outputs e0 .. e0 + count - 1 of a range of states: per lane its state and column. Lanes past
// `count` repeat the last output, so that they read valid memory; their results are never stored.
struct Group {
  std::size_t e0;
  int count;
  int state[L];
  int column[L];
};

template <Layout K, class F>
void for_each_group(int begin, int end, int width, F&& f) {
  const std::size_t len = static_cast<std::size_t>(end - begin) * width;
  Group g{};
  int s = begin, j = 0;  // the state and column of output e0 (Layout::Any)
  for (g.e0 = 0; g.e0 < len; g.e0 += L) {
    g.count = static_cast<int>(std::min<std::size_t>(L, len - g.e0));
    if constexpr (K == Layout::Rows) {
      g.state[0] = begin + static_cast<int>(g.e0 / width);
      g.column[0] = static_cast<int>(g.e0 % width);
    } else if constexpr (K == Layout::One) {
      for (int l = 0; l < L; ++l) g.state[l] = begin + static_cast<int>(g.e0) + std::min(l, g.count - 1);
    } else {
      for (int l = 0; l < L; ++l) {
        g.state[l] = s, g.column[l] = j;
        if (l + 1 < g.count && ++j == width) j = 0, ++s;
      }
      if (++j == width) j = 0, ++s;  // output e0 + 8 follows the last lane
    }
    f(g);
  }
}

// x(offset + state, column) for the lanes of g: rewards (offset 0 for state rewards, a·S for
// state-action ones), contiguous except in the general layout.
template <Layout K>
inline Lanes load_rows(const double* x, int width, const Group& g, int offset) {
  if (K == Layout::Rows || (K == Layout::One && g.count == L))
    return Eigen::Map<const Lanes>(x + static_cast<std::size_t>(offset + g.state[0]) * width + g.column[0]);
  Lanes out;
  for (int l = 0; l < L; ++l)
    out[l] = x[static_cast<std::size_t>(offset + g.state[l]) * width + (K == Layout::One ? 0 : g.column[l])];
  return out;
}

// x(next[state], column) for the lanes of g: the values of the successors.
template <Layout K>
inline Lanes load_successors(const double* x, int width, const Group& g, const std::int32_t* next) {
  if constexpr (K == Layout::Rows) {
    return Eigen::Map<const Lanes>(x + static_cast<std::size_t>(next[g.state[0]]) * width + g.column[0]);
  } else {
    Lanes out;
#ifdef __AVX512F__
    // Width 1: lane l is state s0 + l, one hardware gather (compilers do not emit it for this loop).
    if (K == Layout::One && g.count == L) {
      const __m256i index = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(next + g.state[0]));
      _mm512_storeu_pd(out.data(), _mm512_i32gather_pd(index, x, sizeof(double)));
      return out;
    }
#endif
    for (int l = 0; l < L; ++l)
      out[l] = x[static_cast<std::size_t>(next[g.state[l]]) * width + (K == Layout::One ? 0 : g.column[l])];
    return out;
  }
}

// The first g.count lanes from y + e0 (the others 0): what store() wrote.
inline Lanes load_outputs(const double* y, const Group& g) {
  if (g.count == L) return Eigen::Map<const Lanes>(y + g.e0);
  Lanes out = Lanes::Zero();
  for (int l = 0; l < g.count; ++l) out[l] = y[g.e0 + l];
  return out;
}

// Stores the first g.count lanes at y + e0.
inline void store(const Lanes& v, const Group& g, double* y) {
  if (g.count == L) {
    Eigen::Map<Lanes>(y + g.e0) = v;
  } else {
    for (int l = 0; l < g.count; ++l) y[g.e0 + l] = v[l];
  }
}

// exp(x) for x <= 0 to within 1 ulp, without the division of Eigen's rational approximation: the
// exps are most of a backup's work. x = k ln2 + r, |r| <= ln2/2, exp(r) by its Taylor polynomial of
// degree 13 (remainder < 5e-18), 2^k from the exponent bits; below -708 the result is 0 (where
// exp(x) < 4e-308, against a softmax sum >= 1).
inline Lanes exp_nonpositive(const Lanes& x) {
  constexpr double kLog2e = 1.4426950408889634, kLn2Hi = 0.6931471803691238, kLn2Lo = 1.9082149292705877e-10;
  constexpr double kRound = 6755399441055744.0;  // 1.5 · 2^52: adding it rounds to an integer held in the low bits
  constexpr double kInverseFactorial[] = {
      1.0,        1.0,         1.0 / 2,      1.0 / 6,       1.0 / 24,       1.0 / 120,       1.0 / 720,
      1.0 / 5040, 1.0 / 40320, 1.0 / 362880, 1.0 / 3628800, 1.0 / 39916800, 1.0 / 479001600, 1.0 / 6227020800};
  std::int64_t round_bits;
  std::memcpy(&round_bits, &kRound, sizeof round_bits);
  Lanes out;
  for (int l = 0; l < L; ++l) {
    const double xc = std::max(x[l], -708.0);
    const double shifted = xc * kLog2e + kRound;
    const double k = shifted - kRound;
    const double r = (xc - k * kLn2Hi) - k * kLn2Lo;
    double p = kInverseFactorial[13];
    for (int n = 12; n >= 0; --n) p = p * r + kInverseFactorial[n];
    std::int64_t bits;
    std::memcpy(&bits, &shifted, sizeof bits);
    const std::int64_t exponent = (bits - round_bits + 1023) << 52;  // 2^k, k in [-1022, 0]
    double scale;
    std::memcpy(&scale, &exponent, sizeof scale);
    out[l] = x[l] < -708.0 ? 0.0 : p * scale;
  }
  return out;
}

// f(std::integral_constant<Layout, K>) for the layout of `width`.
template <class F>
void dispatch_layout(int width, F&& f) {
  if (width == 1) return f(std::integral_constant<Layout, Layout::One>{});
  if (width % L == 0) return f(std::integral_constant<Layout, Layout::Rows>{});
  return f(std::integral_constant<Layout, Layout::Any>{});
}

// f(layout, g) for every group g of the outputs of states [begin, end) at `width`, with
// decltype(layout)::value the groups' Layout (a compile-time constant).
template <class F>
void for_each_output_group(int begin, int end, int width, F&& f) {
  dispatch_layout(width, [&](auto layout) {
    for_each_group<decltype(layout)::value>(begin, end, width, [&](const Group& g) { f(layout, g); });
  });
}

constexpr int kMaxActions = SuccessorsView::kMaxActions;
constexpr double kMaxWeightSpread = SuccessorsView::kMaxWeightSpread;

// succ(·, a) for the states: [S].
inline const std::int32_t* successors(const SuccessorsView& succ, int a) {
  return succ.successor + static_cast<std::size_t>(a) * succ.S;
}

// d_next(s', ·) = w(s', ·) · Σ_pred u(pred, ·) for one state, WIDTH lanes at a time (0: any width).
template <int WIDTH>
void forward_state(const double* u, const double* w, int width, const std::int32_t* pred, const std::int32_t* pred_end,
                   std::size_t out, double* d_next) {
  const int n = WIDTH > 0 ? WIDTH : width;
  double sum[WIDTH > 0 ? WIDTH : 1] = {};
  if constexpr (WIDTH > 0) {
    for (const std::int32_t* p = pred; p != pred_end; ++p) {
      const double* up = u + static_cast<std::size_t>(*p) * WIDTH;
      for (int j = 0; j < WIDTH; ++j) sum[j] += up[j];
    }
    for (int j = 0; j < WIDTH; ++j) d_next[out + j] = w[out + j] * sum[j];
  } else {
    for (int j = 0; j < n; ++j) {
      double s = 0.0;
      for (const std::int32_t* p = pred; p != pred_end; ++p) s += u[static_cast<std::size_t>(*p) * width + j];
      d_next[out + j] = w[out + j] * s;
    }
  }
}

void weighted_tangent_backup(const SuccessorsView& succ, const double* u, const double* x, const double* inv_z,
                             int width, double gamma, int begin, int end, double* dv) {
  for (int s = begin; s < end; ++s) {
    const std::size_t row = static_cast<std::size_t>(s) * width, i = static_cast<std::size_t>(s - begin) * width;
    for (int j = 0; j < width; ++j) dv[i + j] = 0.0;
    for (int a = 0; a < succ.A; ++a) {
      const double* xs = x + static_cast<std::size_t>(successors(succ, a)[s]) * width;
      for (int j = 0; j < width; ++j) dv[i + j] += xs[j];
    }
    for (int j = 0; j < width; ++j) dv[i + j] = u[row + j] + gamma * inv_z[i + j] * dv[i + j];
  }
}

void weighted_tangent_forward(const SuccessorsView& succ, const double* y, const double* w, const double* dv_next,
                              int width, double gamma, int begin, int end, double* dd2_next) {
  const std::size_t width2 = 2 * static_cast<std::size_t>(width);
  for (int s = begin; s < end; ++s) {
    double* out = dd2_next + static_cast<std::size_t>(s) * width2;
    for (std::size_t j = 0; j < width2; ++j) out[j] = 0.0;
    for (std::int32_t k = succ.predecessor_ptr[s]; k < succ.predecessor_ptr[s + 1]; ++k) {
      const double* yp = y + static_cast<std::size_t>(succ.predecessor[k]) * width2;
      for (std::size_t j = 0; j < width2; ++j) out[j] += yp[j];
    }
    const std::size_t row = static_cast<std::size_t>(s) * width;
    for (int j = 0; j < width; ++j) {
      const double sum_d = out[j];
      out[j] = w[row + j] * sum_d;
      out[width + j] = w[row + j] * (out[width + j] + gamma * dv_next[row + j] * sum_d);
    }
  }
}

void weighted_forward(const SuccessorsView& succ, const double* u, const double* w, int width, int begin, int end,
                      double* d_next) {
  for (int s = begin; s < end; ++s) {
    const std::int32_t* pred = succ.predecessor + succ.predecessor_ptr[s];
    const std::int32_t* pred_end = succ.predecessor + succ.predecessor_ptr[s + 1];
    const std::size_t out = static_cast<std::size_t>(s) * width;
    if (width == 8) {
      forward_state<8>(u, w, width, pred, pred_end, out, d_next);
    } else if (width == 1) {
      forward_state<1>(u, w, width, pred, pred_end, out, d_next);
    } else {
      forward_state<0>(u, w, width, pred, pred_end, out, d_next);
    }
  }
}

void gather(const SuccessorsView& succ, const double* x, int width, double scale, const double* base, int base_rows,
            int begin, int end, double* y) {
  const std::size_t len = static_cast<std::size_t>(end - begin) * width;
  const bool state_base = base_rows == succ.S;
  for (int a = 0; a < succ.A; ++a) {
    const std::int32_t* next = succ.successor + static_cast<std::size_t>(a) * succ.S;
    double* out = y + a * len;
    for (int s = begin; s < end; ++s) {
      const double* xs = x + static_cast<std::size_t>(next[s]) * width;
      const double* b = base ? base + static_cast<std::size_t>(state_base ? s : a * succ.S + s) * width : nullptr;
      double* o = out + static_cast<std::size_t>(s - begin) * width;
      // (b + scale · (0 + 1 · x)) is what a one-entry sparse row computes: the same rounding.
      for (int j = 0; j < width; ++j) o[j] = (b ? b[j] : 0.0) + scale * xs[j];
    }
  }
}

void soft_backup(const SuccessorsView& succ, const double* r, int reward_rows, const double* v_next, int width,
                 double gamma, int begin, int end, double* v, double* pi, std::size_t pi_stride) {
  const bool state_reward = reward_rows == succ.S;
  const int A = succ.A, S = succ.S;
  for_each_output_group(begin, end, width, [&](auto layout, const Group& g) {
    constexpr Layout K = decltype(layout)::value;
    Lanes q[kMaxActions];
    for (int a = 0; a < A; ++a) {
      const Lanes reward = load_rows<K>(r, width, g, state_reward ? 0 : a * S);
      q[a] = reward + gamma * load_successors<K>(v_next, width, g, successors(succ, a));
    }
    Lanes m = q[0];
    for (int a = 1; a < A; ++a) m = m.max(q[a]);
    Lanes sum = Lanes::Zero();
    for (int a = 0; a < A; ++a) {
      q[a] = exp_nonpositive(q[a] - m);
      sum += q[a];
    }
    // sum >= 1 (the maximal action contributes exp(0)), so the log is finite.
    store(m + sum.log(), g, v);
    const Lanes inverse = sum.inverse();
    for (int a = 0; a < A; ++a) store(q[a] * inverse, g, pi + a * pi_stride);
  });
}

bool successor_weights(const SuccessorsView& succ, const double* v_next, int width, double gamma, double* shift,
                       double* w) {
  const std::size_t n = static_cast<std::size_t>(succ.S) * width;
  double* lo = w;  // w's first row holds the columns' minima until the weights overwrite it
  std::copy(v_next, v_next + width, lo);
  std::copy(v_next, v_next + width, shift);
  for (std::size_t row = width; row < n; row += width)
    for (int j = 0; j < width; ++j)
      lo[j] = std::min(lo[j], v_next[row + j]), shift[j] = std::max(shift[j], v_next[row + j]);
  for (int j = 0; j < width; ++j) {
    if (!(gamma * (shift[j] - lo[j]) <= kMaxWeightSpread)) return false;
    shift[j] *= gamma;
  }
  for (std::size_t row = 0; row < n; row += width)
    for (int j = 0; j < width; ++j) w[row + j] = gamma * v_next[row + j] - shift[j];
  std::size_t i = 0;
  for (; i + L <= n; i += L) Eigen::Map<Lanes>(w + i) = exp_nonpositive(Eigen::Map<const Lanes>(w + i));
  for (; i < n; ++i) w[i] = exp_nonpositive(Lanes::Constant(w[i]))[0];
  return true;
}

void weighted_backup(const SuccessorsView& succ, const double* r, const double* w, const double* shift, int width,
                     int begin, int end, double* v, double* inv_z, double* pi, std::size_t pi_stride) {
  const int A = succ.A;
  for_each_output_group(begin, end, width, [&](auto layout, const Group& g) {
    constexpr Layout K = decltype(layout)::value;
    Lanes e[kMaxActions];
    Lanes z = Lanes::Zero();
    for (int a = 0; a < A; ++a) {
      e[a] = load_successors<K>(w, width, g, successors(succ, a));
      z += e[a];
    }
    Lanes c;
    if constexpr (K == Layout::Rows) {
      c = Eigen::Map<const Lanes>(shift + g.column[0]);
    } else {
      for (int l = 0; l < L; ++l) c[l] = shift[K == Layout::One ? 0 : g.column[l]];
    }
    // z >= e^-kMaxWeightSpread (every weight is), so the log is finite.
    store(load_rows<K>(r, width, g, 0) + c + z.log(), g, v);
    const Lanes inverse = z.inverse();
    store(inverse, g, inv_z);
    if (pi)
      for (int a = 0; a < A; ++a) store(e[a] * inverse, g, pi + a * pi_stride);
  });
}

void weighted_policy(const SuccessorsView& succ, const double* w, const double* inv_z, int width, int begin, int end,
                     double* pi, std::size_t pi_stride) {
  const int A = succ.A;
  for_each_output_group(begin, end, width, [&](auto layout, const Group& g) {
    constexpr Layout K = decltype(layout)::value;
    const Lanes scale = load_outputs(inv_z, g);
    for (int a = 0; a < A; ++a)
      store(load_successors<K>(w, width, g, successors(succ, a)) * scale, g, pi + a * pi_stride);
  });
}

void tangent_backup(const SuccessorsView& succ, const double* u, int reward_rows, const double* dv_next, int width,
                    double gamma, int begin, int end, const double* pi, std::size_t pi_stride, double* dv, double* dpi,
                    std::size_t dpi_stride) {
  const bool state_reward = reward_rows == succ.S;
  const int A = succ.A, S = succ.S;
  const auto policy = [&](int a, const Group& g) { return load_outputs(pi + a * pi_stride, g); };
  for_each_output_group(begin, end, width, [&](auto layout, const Group& g) {
    constexpr Layout K = decltype(layout)::value;
    Lanes dq[kMaxActions];
    Lanes total = Lanes::Zero();
    for (int a = 0; a < A; ++a) {
      const Lanes tangent = load_rows<K>(u, width, g, state_reward ? 0 : a * S);
      dq[a] = tangent + gamma * load_successors<K>(dv_next, width, g, successors(succ, a));
      total += policy(a, g) * dq[a];
    }
    store(total, g, dv);
    if (dpi)
      for (int a = 0; a < A; ++a) store(policy(a, g) * (dq[a] - total), g, dpi + a * dpi_stride);
  });
}
}  // namespace

extern const DeterministicLoops kDeterministicLoops = {
    gather,          soft_backup,      successor_weights,       weighted_backup,
    weighted_policy, weighted_forward, weighted_tangent_backup, weighted_tangent_forward,
    tangent_backup};

}  // namespace intent::irl::detail::INTENT_SWEEP_ISA
