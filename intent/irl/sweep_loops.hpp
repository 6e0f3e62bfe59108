#pragma once
// The inner loops of the sweep kernels (sweep_kernels.hpp, deterministic_sweeps.hpp),
// compiled once per instruction set and chosen when the library loads. Internal to irl/.
//
// A native build (INTENT_MARCH=native, the default) compiles them once, for the
// build machine. A build for other CPUs (`--preset portable`, -march=x86-64-v2)
// compiles them for its own -march and for each wider level, x86-64-v3 (AVX2) and
// x86-64-v4 (AVX-512), and runs the widest the CPU supports, so that the solver's
// hot path is as fast as a native build's wherever the library is installed. The
// wider variants are compiled without floating-point contraction: they then round
// as the baseline code that recomputes some of their results does
// (SoftBellmanSolver::log_policy's Q).
//
// The loops read the kernels' structures through the plain views below; their
// contracts are those of the member functions that call them (same names).
// sweep_loops.cpp and deterministic_loops.cpp must define nothing outside their
// variant's namespace (a copy of a shared inline function compiled for AVX-512
// could otherwise be linked into code that runs on any CPU); the build checks
// their objects for that (cmake/check_isa_objects.cmake).

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace intent::irl::detail {

/// SweepMatrix's slices: values either direct (value) or as indices into a table (index, table).
struct SlicedRowsView {
  static constexpr int kSlice = 8;  ///< rows per slice, of ActionBlocksView's too
  const std::int64_t* slice_ptr;
  const std::int32_t* col;
  const double* value;        ///< null when tabled
  const std::uint8_t* index;  ///< null when not tabled
  const double* table;
};

/// ActionBlockMatrix's blocks, values as in SlicedRowsView.
struct ActionBlocksView {
  int S, A;
  const std::int64_t* slice_ptr;
  const std::int32_t* col;
  const double* value;
  const std::uint8_t* index;
  const double* table;
};

/// DeterministicSweeps' successors [A × S] and predecessor lists (CSR over S).
struct SuccessorsView {
  static constexpr int kMaxActions = 16;             ///< DeterministicSweeps::kMaxActions
  static constexpr double kMaxWeightSpread = 256.0;  ///< DeterministicSweeps::kMaxWeightSpread
  int S, A;
  const std::int32_t* successor;
  const std::int32_t* predecessor_ptr;
  const std::int32_t* predecessor;
};

/// Rows of a CSR matrix (worlds::SparseRows' arrays).
struct CsrRowsView {
  const std::int64_t* row_ptr;
  const std::int32_t* col;
  const double* value;
};

/// One compiled variant of the deterministic kernel's loops (deterministic_loops.cpp).
struct DeterministicLoops {
  void (*gather)(const SuccessorsView&, const double* x, int width, double scale, const double* base, int base_rows,
                 int begin, int end, double* y);
  void (*soft_backup)(const SuccessorsView&, const double* r, int reward_rows, const double* v_next, int width,
                      double gamma, int begin, int end, double* v, double* pi, std::size_t pi_stride);
  bool (*successor_weights)(const SuccessorsView&, const double* v_next, int width, double gamma, double* shift,
                            double* w);
  void (*weighted_backup)(const SuccessorsView&, const double* r, const double* w, const double* shift, int width,
                          int begin, int end, double* v, double* inv_z, double* pi, std::size_t pi_stride);
  void (*weighted_policy)(const SuccessorsView&, const double* w, const double* inv_z, int width, int begin, int end,
                          double* pi, std::size_t pi_stride);
  void (*weighted_forward)(const SuccessorsView&, const double* u, const double* w, int width, int begin, int end,
                           double* d_next);
  void (*weighted_tangent_backup)(const SuccessorsView&, const double* u, const double* x, const double* inv_z,
                                  int width, double gamma, int begin, int end, double* dv);
  void (*weighted_tangent_forward)(const SuccessorsView&, const double* y, const double* w, const double* dv_next,
                                   int width, double gamma, int begin, int end, double* dd2_next);
  void (*tangent_backup)(const SuccessorsView&, const double* u, int reward_rows, const double* dv_next, int width,
                         double gamma, int begin, int end, const double* pi, std::size_t pi_stride, double* dv,
                         double* dpi, std::size_t dpi_stride);
};

/// One compiled variant of the loops (sweep_loops.cpp, with its deterministic_loops.cpp).
struct SweepLoops {
  const char* name;  ///< "native", or the -march it was compiled for ("x86-64-v2", "x86-64-v3", ...)

  void (*sliced_gather)(const SlicedRowsView&, const double* x, int width, double scale, const double* base,
                        int base_rows, int begin, int end, double* y);
  void (*block_gather)(const ActionBlocksView&, const double* x, int width, double scale, const double* base,
                       int base_rows, int begin, int end, double* y);
  void (*softmax_over_actions)(const double* q, std::size_t q_stride, int A, std::size_t n, double* v, double* pi,
                               std::size_t pi_stride);
  void (*policy_from_values)(const double* q, const double* v, int A, std::size_t n, double* pi);
  /// The forward pass's weights of a tile of len outputs (SoftBellmanSolver::forward_pass): for a < A,
  /// w[a·w_stride + i] = d[i] · pi[a·pi_stride + i], and mu_sa[a·w_stride + i] += discount · w[...] when
  /// mu_sa is not null (state-action rewards), else mu_s[i] += discount · d[i].
  void (*forward_weights)(const double* d, const double* pi, std::size_t pi_stride, int A, std::size_t len,
                          std::size_t w_stride, double discount, double* w, double* mu_s, double* mu_sa);
  /// The HVP's forward weights of states [s0, s1) at batch B, (D, dD) interleaved per state in dd2 [S × 2B]
  /// (SoftBellmanSolver::tangent_forward_pass): W = D π and dW = dD π + D dπ into w2 [A × S × 2B], and
  /// dmu_sa [A·S × B] += discount · dW when not null (state-action rewards). pi and dpi are the tile's
  /// ([A × (s1 − s0)·B], strides pi_stride and dpi_stride).
  void (*tangent_weights)(int B, int A, int S, int s0, int s1, const double* dd2, const double* pi,
                          std::size_t pi_stride, const double* dpi, std::size_t dpi_stride, double* w2, double* dmu_sa,
                          double discount);
  /// One step of hard value iteration (irl::optimal_policy) over P's rows a·S + s: for every state s,
  /// best[s] = max_a Σ_k P(s'|s,a) next[s'] and action[s] = the lowest a that attains it.
  void (*greedy_backup)(const CsrRowsView& P, int S, int A, const double* next, double* best, int* action);

  const DeterministicLoops* deterministic;  ///< the deterministic kernel's loops, of the same variant
};

/// An allocator of T on 64-byte boundaries (a cache line, one AVX-512 register) in every build: the
/// loops may run AVX-512 in a build whose Eigen aligns only to 16 bytes, where vectors that straddle
/// cache lines made a batch-8 IRL step on 32 × 32 grids ~15% slower.
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlignment{64};
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlignment)); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, kAlignment); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const CacheLineAllocator<U>&) const {
    return false;
  }
};

/// The variants this build holds that this CPU runs, narrowest first (at least one).
const std::vector<const SweepLoops*>& runnable_sweep_loops();

/// The variant the kernels use: the environment's INTENT_SWEEP_ISA when set (one of
/// runnable_sweep_loops' names), else the widest runnable. Chosen once, on first use.
/// Throws intent::Error naming INTENT_SWEEP_ISA and the runnable names when it names another.
const SweepLoops& sweep_loops();

}  // namespace intent::irl::detail
