#pragma once
// The inner loops of the sweep kernels (sweep_kernels.hpp, deterministic_sweeps.hpp),
// compiled once per instruction set and chosen when the library loads. Internal to irl/.
//
// A native build (INTENT_MARCH=native, the default) compiles them once, for the
// build machine. A build for other CPUs (`--preset portable`, -march=x86-64-v2)
// compiles them three times: for its own -march, for x86-64-v3 (AVX2, FMA) and for
// x86-64-v4 (AVX-512), and runs the widest the CPU supports, so that the solver's
// hot path is as fast as a native build's wherever the library is installed.
//
// The loops read the kernels' structures through the plain views below; their
// contracts are those of the member functions that call them (same names).
// sweep_loops.cpp must define nothing outside its variant's namespace (a copy of
// a shared inline function compiled for AVX-512 could otherwise be linked into
// code that runs on any CPU); the build checks its objects for that
// (cmake/check_isa_objects.cmake).

#include <cstddef>
#include <cstdint>
#include <new>
#include <string>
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

/// One compiled variant of the loops.
struct SweepLoops {
  const char* name;  ///< "native", or the -march it was compiled for ("x86-64-v2", "x86-64-v3", ...)

  void (*sliced_gather)(const SlicedRowsView&, const double* x, int width, double scale, const double* base,
                        int base_rows, int begin, int end, double* y);
  void (*block_gather)(const ActionBlocksView&, const double* x, int width, double scale, const double* base,
                       int base_rows, int begin, int end, double* y);
  void (*softmax_over_actions)(const double* q, std::size_t q_stride, int A, std::size_t n, double* v, double* pi,
                               std::size_t pi_stride);
  void (*policy_from_values)(const double* q, const double* v, int A, std::size_t n, double* pi);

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

/// An allocator of T on 64-byte boundaries (a cache line, one AVX-512 register) in every build: the
/// loops may run AVX-512 in a build whose Eigen aligns only to 16 bytes, where vectors that straddle
/// cache lines made the deterministic sweeps ~10% slower.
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
