// The sweep loops of every variant this build holds and this CPU runs (intent/irl/sweep_loops.hpp):
// the softmax over actions gives a column the same bits wherever the tile that holds it starts and
// ends, which is what makes the solver's results independent of its thread count (tiles follow the
// threads). The solver's own tests run on each variant too (tests/irl/CMakeLists.txt).

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "intent/common/rng.hpp"
#include "intent/irl/sweep_loops.hpp"

namespace intent::irl::detail {
namespace {

constexpr int kActions = 9;
constexpr std::size_t kColumns = 600;

// [kActions × kColumns] action values of a wide spread (exps from 1 down to underflow).
std::vector<double> action_values(std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> q(kActions * kColumns);
  for (double& x : q) x = 40.0 * rng.normal();
  return q;
}

// Columns [begin, end) of q, copied to a buffer of their own that starts `shift` doubles past an
// allocation's start (so that the tile's alignment varies too): [kActions × (end - begin)].
std::vector<double> tile_of(const std::vector<double>& q, std::size_t begin, std::size_t end, std::size_t shift,
                            double** tile) {
  const std::size_t n = end - begin;
  std::vector<double> buffer(shift + kActions * n);
  for (int a = 0; a < kActions; ++a) std::memcpy(&buffer[shift + a * n], &q[a * kColumns + begin], n * sizeof(double));
  *tile = buffer.data() + shift;
  return buffer;
}

bool same_bits(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }

TEST(SweepLoops, TheSoftmaxGivesEveryColumnTheSameBitsWhereverItsTileStartsAndEnds) {
  const std::vector<double> q = action_values(5);
  for (const SweepLoops* loops : runnable_sweep_loops()) {
    SCOPED_TRACE(loops->name);
    std::vector<double> v(kColumns), pi(kActions * kColumns), policy(kActions * kColumns);
    loops->softmax_over_actions(q.data(), kColumns, kActions, kColumns, v.data(), pi.data(), kColumns);
    loops->policy_from_values(q.data(), v.data(), kActions, kColumns, policy.data());
    for (std::size_t begin : {std::size_t{1}, std::size_t{7}, std::size_t{13}, std::size_t{301}}) {
      for (std::size_t shift : {0, 1, 3}) {
        SCOPED_TRACE("tile [" + std::to_string(begin) + ", 600), shifted by " + std::to_string(shift));
        const std::size_t n = kColumns - begin;
        double* tile = nullptr;
        const std::vector<double> buffer = tile_of(q, begin, kColumns, shift, &tile);
        std::vector<double> tile_v(n), tile_pi(kActions * n), tile_policy(kActions * n);
        loops->softmax_over_actions(tile, n, kActions, n, tile_v.data(), tile_pi.data(), n);
        loops->policy_from_values(tile, tile_v.data(), kActions, n, tile_policy.data());
        EXPECT_TRUE(same_bits(tile_v.data(), &v[begin], n));
        for (int a = 0; a < kActions; ++a) {
          EXPECT_TRUE(same_bits(&tile_pi[a * n], &pi[a * kColumns + begin], n)) << "action " << a;
          EXPECT_TRUE(same_bits(&tile_policy[a * n], &policy[a * kColumns + begin], n)) << "action " << a;
        }
      }
    }
  }
}

TEST(SweepLoops, TheSoftmaxIsADistributionOverActionsAndItsLogNormaliserBoundsEveryAction) {
  const std::vector<double> q = action_values(6);
  for (const SweepLoops* loops : runnable_sweep_loops()) {
    SCOPED_TRACE(loops->name);
    std::vector<double> v(kColumns), pi(kActions * kColumns);
    loops->softmax_over_actions(q.data(), kColumns, kActions, kColumns, v.data(), pi.data(), kColumns);
    for (std::size_t i = 0; i < kColumns; ++i) {
      double sum = 0.0, largest = q[i];
      for (int a = 0; a < kActions; ++a) sum += pi[a * kColumns + i], largest = std::max(largest, q[a * kColumns + i]);
      EXPECT_NEAR(sum, 1.0, 1e-14) << "column " << i;
      EXPECT_GE(v[i], largest) << "column " << i;
      EXPECT_LE(v[i], largest + std::log(static_cast<double>(kActions)) + 1e-12) << "column " << i;
    }
  }
}

}  // namespace
}  // namespace intent::irl::detail
