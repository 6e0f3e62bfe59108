#pragma once
// The project's random source. Every random choice in intent flows from one of
// these, seeded from a --seed; its streams are defined here bit for bit (not by
// the standard library's implementation-defined distributions), so the same
// seed gives the same output on every machine and compiler.

#include <cstdint>
#include <vector>

namespace intent {

/// xoshiro256** seeded through splitmix64.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  /// A child stream keyed by `key`, independent of this one's future draws and
  /// of children with other keys: Rng(seed).split(i) is the stream for item i.
  Rng split(std::uint64_t key) const;

  std::uint64_t next_u64();
  /// Uniform on [0, 1).
  double uniform();
  /// Uniform integer on [0, n); n must be > 0.
  std::uint64_t below(std::uint64_t n);
  /// Standard normal (Box–Muller, one value per call).
  double normal();
  /// Index drawn with probability proportional to weights[i] (>= 0, sum > 0).
  std::size_t categorical(const double* weights, std::size_t n);
  /// Fisher–Yates shuffle of `v`.
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[below(i)]);
  }
  /// Moves `count` (<= v.size()) distinct elements of `v`, drawn uniformly,
  /// to its front, in draw order: a partial Fisher–Yates shuffle from the front.
  template <class T>
  void draw_front(std::vector<T>& v, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k) std::swap(v[k], v[k + below(v.size() - k)]);
  }

 private:
  std::uint64_t s_[4];
  std::uint64_t seed_;
};

}  // namespace intent
