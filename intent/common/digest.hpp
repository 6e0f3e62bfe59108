#pragma once
// FNV-1a 64: a digest that names content bit for bit (a model's tensors, the
// states a reward describes). Not cryptographic: it catches mix-ups, not forgery.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace intent {

/// `v` as 16 lower-case hex digits.
inline std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

class Fnv1a {
 public:
  /// Folds `n` bytes at `data` into the digest.
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * kPrime;
  }
  std::uint64_t value() const { return h_; }
  std::string hex() const { return hex16(h_); }

 private:
  static constexpr std::uint64_t kPrime = 1099511628211ULL;
  std::uint64_t h_ = 1469598103934665603ULL;
};

}  // namespace intent
